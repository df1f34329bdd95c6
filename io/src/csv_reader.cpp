// exoleg io: the CSV reader and the splitter of comma lists of io/csv_reader.hpp.
#include "io/csv_reader.hpp"

#include <algorithm>
#include <utility>

namespace exoleg::io {

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> items;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    if (comma == std::string::npos) {
      items.push_back(text.substr(start));
      return items;
    }
    items.push_back(text.substr(start, comma - start));
    start = comma + 1;
  }
}

std::vector<std::string> split_csv_line(const std::string& line) {
  constexpr const char* kSpace = " \t\r";
  std::vector<std::string> fields = split_list(line);
  for (std::string& f : fields) {
    const std::size_t first = f.find_first_not_of(kSpace);
    if (first == std::string::npos) {
      f.clear();
    } else {
      f = f.substr(first, f.find_last_not_of(kSpace) + 1 - first);
    }
  }
  return fields;
}

bool is_blank_csv_line(const std::string& line) {
  return line.find_first_not_of(" \t\r") == std::string::npos;
}

std::string where_in_file(const std::string& option, const std::string& file, long line) {
  return (option.empty() ? "" : option + ": ") + file + ":" + std::to_string(line) + ": ";
}

CsvReader::CsvReader(const std::string& text, std::string file, std::string option,
                     bool comments)
    : in_(text), file_(std::move(file)), option_(std::move(option)), comments_(comments) {}

bool CsvReader::skipped(const std::string& line) const {
  return is_blank_csv_line(line) || (comments_ && line[0] == '#');
}

bool CsvReader::read_header() {
  std::string line;
  while (std::getline(in_, line)) {
    ++line_;
    if (comments_ && skipped(line)) continue;
    header_ = split_csv_line(line);
    return true;
  }
  return false;
}

long CsvReader::column(const std::string& name) const {
  const auto it = std::find(header_.begin(), header_.end(), name);
  return it == header_.end() ? -1 : static_cast<long>(it - header_.begin());
}

bool CsvReader::next_row() {
  std::string line;
  while (std::getline(in_, line)) {
    ++line_;
    if (skipped(line)) continue;
    fields_ = split_csv_line(line);
    return true;
  }
  return false;
}


void CsvReader::fail(const std::string& message) const { throw InputError(where() + message); }

void CsvReader::require_header_width() const {
  if (fields_.size() != header_.size()) {
    fail("expected " + std::to_string(header_.size()) + " fields, got " +
         std::to_string(fields_.size()));
  }
}

}  // namespace exoleg::io
