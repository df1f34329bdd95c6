// exoleg io: the one reader of a CSV text with a header line (the log of `identify --input`,
// the recording of `control --reference mirror:`): the header's names, then the rows one at a
// time with the line of the file each came from. It splits and trims only: which columns a
// file needs, how a field is parsed and what a defect is called belong to its caller.
#pragma once

#include <sstream>
#include <string>
#include <vector>

#include "io/error.hpp"

namespace exoleg::io {

/// The fields of one CSV line: split at every comma (no quoting: exoleg's files have none),
/// each trimmed of spaces, tabs and '\r' (CRLF files): "a, b\r" -> "a", "b"; "a,,b" has 3
/// fields, "a," 2, "" 1.
std::vector<std::string> split_csv_line(const std::string& line);

/// True for a line of nothing but spaces, tabs and '\r', which every reader skips.
bool is_blank_csv_line(const std::string& line);

/// A CSV text read as a header line and rows. Blank lines (only spaces, tabs, CR) after the
/// header are skipped but counted, so that line() is the line of the file (1: the header).
class CsvReader {
 public:
  explicit CsvReader(const std::string& text);

  /// Reads the header line; false when the text has none (it is empty).
  bool read_header();
  /// The header's names (after read_header()).
  [[nodiscard]] const std::vector<std::string>& header() const noexcept { return header_; }
  /// The index of the column `name` in the header, -1 when there is none.
  [[nodiscard]] long column(const std::string& name) const;

  /// Reads the next row that is not blank; false at the end of the text.
  bool next_row();
  /// The fields of the row last read.
  [[nodiscard]] const std::vector<std::string>& fields() const noexcept { return fields_; }
  /// The line of the file of the row last read (1-based; the header is line 1).
  [[nodiscard]] long line() const noexcept { return line_; }

 private:
  std::istringstream in_;
  std::vector<std::string> header_;
  std::vector<std::string> fields_;
  long line_ = 0;
};

}  // namespace exoleg::io
