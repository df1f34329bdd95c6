// exoleg io: the one reader of a CSV text with a header line (the log of `identify --input`,
// the recording of `control --reference mirror:`, the run of `animate --input`, the subjects of
// `batch --subjects`): the header's names, then the rows one at a time with the line of the
// file each came from, and the one format of a defect in a file, "FILE:LINE: message". It
// splits and trims only: which columns a file needs and how a field is parsed belong to its
// caller. Beside it, the one splitter of comma lists (CSV lines, the CLI's option values).
#pragma once

#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

#include "io/error.hpp"

namespace exoleg::io {

/// The items of a comma-separated list, split at every comma and kept as they are (no
/// trimming, no quoting): "a,,b" -> "a", "", "b"; "a," -> "a", ""; "" -> "" (one empty item).
/// The one splitter of comma lists: CSV lines (split_csv_line) and the CLI's values
/// ("-1.5708,0,0,0", "effort=0.5,delay=0.1", "FILE.csv,cutoff=2").
std::vector<std::string> split_list(const std::string& text);

/// The fields of one CSV line: split_list, each field trimmed of spaces, tabs and '\r' (CRLF
/// files): "a, b\r" -> "a", "b"; "a,,b" has 3 fields, "a," 2, "" 1.
std::vector<std::string> split_csv_line(const std::string& line);

/// True for a line of nothing but spaces, tabs and '\r', which every reader skips.
bool is_blank_csv_line(const std::string& line);

/// The one format of a defect in a file, the beginning of its message: "OPTION: FILE:LINE: "
/// ("FILE:LINE: " without an option), e.g. "--input: log.csv:7: ". `line` is 1-based.
std::string where_in_file(const std::string& option, const std::string& file, long line);

/// A CSV text read as a header line and rows. Blank lines (only spaces, tabs, CR) after the
/// header are skipped but counted, so that line() is the line of the file (1: the header).
class CsvReader {
 public:
  /// `text`: the file's content. `file`: the file as the messages name it, `option`: what
  /// begins them ("--input": the option that named the file; empty: nothing), so that where()
  /// is "--input: log.csv:7: ". With `comments`, lines that start with '#' are skipped as blank
  /// lines are, and blank and comment lines before the header too (a subjects file).
  explicit CsvReader(const std::string& text, std::string file = "", std::string option = "",
                     bool comments = false);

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

  /// The beginning of every message about the line last read (the header after read_header()):
  /// where_in_file(option, file, line()).
  [[nodiscard]] std::string where() const { return where_in_file(option_, file_, line_); }
  /// Throws InputError(where() + message): one line that names the file and the line.
  [[noreturn]] void fail(const std::string& message) const;
  /// Fails with "expected N fields, got M" unless the row last read has as many fields as the
  /// header.
  void require_header_width() const;

 private:
  bool skipped(const std::string& line) const;

  std::istringstream in_;
  std::string file_;
  std::string option_;
  bool comments_ = false;
  std::vector<std::string> header_;
  std::vector<std::string> fields_;
  long line_ = 0;
};

}  // namespace exoleg::io
