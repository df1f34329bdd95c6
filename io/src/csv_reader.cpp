// exoleg io: the CSV reader of io/csv_reader.hpp.
#include "io/csv_reader.hpp"

#include <algorithm>

namespace exoleg::io {

std::vector<std::string> split_csv_line(const std::string& line) {
  constexpr const char* kSpace = " \t\r";
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    const std::size_t end = comma == std::string::npos ? line.size() : comma;
    const std::size_t first = line.find_first_not_of(kSpace, start);
    if (first == std::string::npos || first >= end) {
      fields.emplace_back();
    } else {
      const std::size_t last = line.find_last_not_of(kSpace, end - 1);
      fields.push_back(line.substr(first, last + 1 - first));
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

bool is_blank_csv_line(const std::string& line) {
  return line.find_first_not_of(" \t\r") == std::string::npos;
}

CsvReader::CsvReader(const std::string& text) : in_(text) {}

bool CsvReader::read_header() {
  std::string line;
  if (!std::getline(in_, line)) return false;
  line_ = 1;
  header_ = split_csv_line(line);
  return true;
}

long CsvReader::column(const std::string& name) const {
  const auto it = std::find(header_.begin(), header_.end(), name);
  return it == header_.end() ? -1 : static_cast<long>(it - header_.begin());
}

bool CsvReader::next_row() {
  std::string line;
  while (std::getline(in_, line)) {
    ++line_;
    if (is_blank_csv_line(line)) continue;
    fields_ = split_csv_line(line);
    return true;
  }
  return false;
}

}  // namespace exoleg::io
