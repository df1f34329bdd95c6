// Harness: every --reference specification (io/session_reference.hpp:
// parse_reference: sine, minjerk, mirror:FILE with its keys; and the same input as a 3-link
// leg's, parse_reference3: gait, mirror:FILE of three joints). Input: the specification, a NUL,
// then the text of the mirror's file (read from memory: no file system). Contract: accepted ->
// a source that gives finite angles (and, for sine, minjerk and gait, finite rates) at every
// time of a session, 0 to 3600 s; rejected -> io::InputError starting with "--reference".
#include <cmath>

#include "io/session_reference.hpp"
#include "harness.hpp"

namespace {

/// The contract of one parser on the input: parse(spec) gives a ReferenceSource (2 links) or a
/// ReferenceSource3 (3 links), reading the mirror's recording from the input's CSV.
template <class Source, class Parse>
void check_reference(const std::string& spec, Parse&& parse) {
  Source src;
  try {
    src = parse(spec);
  } catch (const exoleg::io::InputError& e) {
    EXOLEG_FUZZ_CHECK(std::string(e.what()).rfind("--reference", 0) == 0, e.what());
    return;
  }
  const auto& ref = src.reference;
  const bool mirrored = ref.kind == exoleg::control::ReferenceKind::mirror;
  EXOLEG_FUZZ_CHECK(mirrored == !ref.recording.t.empty(), spec);
  if (mirrored) {
    EXOLEG_FUZZ_CHECK(std::isfinite(ref.mirror.cutoff) && ref.mirror.cutoff > 0, spec);
    EXOLEG_FUZZ_CHECK(ref.mirror.scale.allFinite(), spec);
    EXOLEG_FUZZ_CHECK(!exoleg::control::validate(ref.recording), spec);
  }
  for (const double t : {0.0, 1e-3, 0.5, 1.0, 3.999, 10.0, 123.456, 3600.0}) {
    EXOLEG_FUZZ_CHECK(ref.angles_at(t).allFinite(), spec);
    if (!mirrored) {
      const auto r = ref.sample(t);
      EXOLEG_FUZZ_CHECK(r.q.allFinite() && r.qd.allFinite() && r.qdd.allFinite(), spec);
    }
  }
}

}  // namespace

EXOLEG_FUZZ_TARGET(reference) {
  namespace io = exoleg::io;
  exoleg::fuzz::Input in(data, size);
  const std::string spec = in.until('\0');
  const std::string csv = in.rest();
  check_reference<io::ReferenceSource>(spec, [&csv](const std::string& s) {
    return io::parse_reference(
        s, [&csv](const std::string& file) { return io::parse_recording(csv, file); });
  });
  check_reference<io::ReferenceSource3>(spec, [&csv](const std::string& s) {
    return io::parse_reference3(
        s, [&csv](const std::string& file) { return io::parse_recording3(csv, file); });
  });
  return 0;
}
