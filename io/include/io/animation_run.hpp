// exoleg io: the run `exoleg animate` and exoleg.animate draw (a CSV of exoleg simulate or
// exoleg control), read and checked once, here; scripts/animate_leg.py is handed only the checked numbers
// (reproduce/plot.hpp: run_animation; docs/inputs.md, "The animated run").
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace exoleg::io {

/// The most data rows an animated run may have (a 64 MB input holds about 500 000 rows of
/// exoleg control's CSV; the largest simulate output is 1e6 rows, kMaxOutputPoints).
inline constexpr std::size_t kMaxAnimationRows = 1000000;

/// A checked run: the columns the animation draws and their values, every one finite, `t`
/// strictly increasing.
struct AnimationRun {
  /// "t", "theta1" ... "thetaN" [s, rad], then "tau1" ... "tauN" [N m] when the file has all of
  /// them, then "ref_theta1" ... "ref_thetaN" [rad] when it has all of them (N: the joints).
  std::vector<std::string> columns;
  std::vector<double> values;  ///< row after row: rows() x columns.size()
  [[nodiscard]] std::size_t rows() const {
    return columns.empty() ? 0 : values.size() / columns.size();
  }
};

/// The run of a leg of `joints` joints (2 or 3) from the file's text: a header naming t,
/// theta1 ... thetaN (other columns and their order free), then at least one data row with as many fields as the header; blank lines
/// skipped; fields trimmed of spaces, tabs and '\r' (the CSV reader, io/csv_reader.hpp); every
/// field of a drawn column a finite number; t strictly increasing; at most kMaxAnimationRows
/// rows. Throws InputError, one line starting with "--input: " that names the file, and for a
/// defect of a row "--input: FILE:LINE: " and the column.
AnimationRun parse_animation_run(const std::string& text, const std::string& path,
                                 const std::string& option = "--input", int joints = 2);

/// parse_animation_run of the file (io/bounded_read.hpp: a regular file of at most 64 MB).
AnimationRun read_animation_run(const std::string& path, const std::string& option = "--input",
                                int joints = 2);

}  // namespace exoleg::io
