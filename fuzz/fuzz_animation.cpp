// Harness: the run `exoleg animate` draws (io/animation_run.hpp: parse_animation_run,
// the text read_animation_run gets from io/bounded_read.hpp; scripts/animate_leg.py is handed
// only what it accepts). Input: the CSV text. Contract: accepted -> t, theta1, theta2, then
// the pairs tau1,tau2 and ref_theta1,ref_theta2 only as pairs; one row per non-blank data
// line, every value finite, t strictly increasing; rejected -> one line (UsageError) starting
// with "--input: ".
#include <cmath>

#include "io/animation_run.hpp"
#include "common/cli.hpp"
#include "harness.hpp"

namespace {

/// The data lines with something other than spaces, tabs and '\r' (counted independently of
/// the reader's splitter).
std::size_t non_blank_data_lines(const std::string& text) {
  std::size_t count = 0;
  std::size_t line = 0;
  bool seen = false;
  for (const char c : text) {
    if (c == '\n') {
      if (line > 0 && seen) ++count;
      ++line;
      seen = false;
    } else if (c != ' ' && c != '\t' && c != '\r') {
      seen = true;
    }
  }
  if (line > 0 && seen) ++count;
  return count;
}

}  // namespace

EXOLEG_FUZZ_TARGET(animation) {
  exoleg::fuzz::Input in(data, size);
  const std::string text = in.rest();
  exoleg::io::AnimationRun run;
  try {
    run = exoleg::io::parse_animation_run(text, "run.csv");
  } catch (const exoleg::cli::UsageError& e) {
    const std::string what = e.what();
    EXOLEG_FUZZ_CHECK(what.rfind("--input: ", 0) == 0, what);
    EXOLEG_FUZZ_CHECK(what.find('\n') == std::string::npos, what);
    return 0;
  }
  const std::vector<std::string>& c = run.columns;
  EXOLEG_FUZZ_CHECK(c.size() == 3 || c.size() == 5 || c.size() == 7, text);
  EXOLEG_FUZZ_CHECK(c[0] == "t" && c[1] == "theta1" && c[2] == "theta2", text);
  for (std::size_t i = 3; i < c.size(); i += 2) {
    EXOLEG_FUZZ_CHECK((c[i] == "tau1" && c[i + 1] == "tau2") ||
                          (c[i] == "ref_theta1" && c[i + 1] == "ref_theta2" && i + 2 == c.size()),
                      text);
  }
  const std::size_t rows = run.rows();
  EXOLEG_FUZZ_CHECK(rows >= 1 && rows <= exoleg::io::kMaxAnimationRows, text);
  EXOLEG_FUZZ_CHECK(run.values.size() == rows * c.size(), text);
  EXOLEG_FUZZ_CHECK(rows == non_blank_data_lines(text), text);
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t k = 0; k < c.size(); ++k) {
      EXOLEG_FUZZ_CHECK(std::isfinite(run.values[r * c.size() + k]), text);
    }
    EXOLEG_FUZZ_CHECK(r == 0 || run.values[r * c.size()] > run.values[(r - 1) * c.size()], text);
  }
  return 0;
}
