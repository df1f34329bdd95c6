// Harness: the `mirror:` recording reader (io/session_reference.hpp: parse_recording,
// the text read_recording gets from io/bounded_read.hpp). Input: the CSV text. Contract:
// accepted -> at least 2 rows, t strictly increasing, every time and angle finite, the
// interpolation exact at the rows and finite between them; rejected -> io::InputError starting
// with "--reference mirror: ".
#include <cmath>

#include "io/session_reference.hpp"
#include "harness.hpp"

EXOLEG_FUZZ_TARGET(mirror_csv) {
  exoleg::fuzz::Input in(data, size);
  const std::string text = in.rest();
  exoleg::io::Recording r;
  try {
    r = exoleg::io::parse_recording(text, "master.csv");
  } catch (const exoleg::io::InputError& e) {
    EXOLEG_FUZZ_CHECK(std::string(e.what()).rfind("--reference mirror: ", 0) == 0, e.what());
    return 0;
  }
  EXOLEG_FUZZ_CHECK(r.t.size() >= 2 && r.t.size() == r.q.size(), text);
  for (std::size_t i = 0; i < r.t.size(); ++i) {
    EXOLEG_FUZZ_CHECK(std::isfinite(r.t[i]) && r.q[i].allFinite(), text);
    EXOLEG_FUZZ_CHECK(i == 0 || r.t[i] > r.t[i - 1], text);
    EXOLEG_FUZZ_CHECK(r.at(r.t[i]) == r.q[i], text);
    if (i > 0) {
      const double mid = r.t[i - 1] + (r.t[i] - r.t[i - 1]) / 2;
      EXOLEG_FUZZ_CHECK(r.at(mid).allFinite(), text);
    }
  }
  return 0;
}
