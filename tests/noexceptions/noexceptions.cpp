// Without exceptions the library offers Result/Error: check that the path works and reports
// the field, value and range of a rejected input.
#include <cstdio>
#include <cstring>

#include "exoleg/exoleg.hpp"

static_assert(EXOLEG_HAS_EXCEPTIONS == 0, "this test must be built with -fno-exceptions");

int main() {
  int failures = 0;
  int checks = 0;
  auto check = [&failures, &checks](bool ok, const char* what) {
    ++checks;
    if (!ok) {
      std::printf("FAILED: %s\n", what);
      ++failures;
    }
  };
  using exoleg::Subject;
  const auto good = exoleg::try_make_leg_model(Subject<float>{1.9f, 90.0f});
  check(good.ok(), "a valid subject gives a model");
  const auto k = exoleg::coefficients(good.value());
  check(k.g1 > 19.066f && k.g1 < 19.067f, "g1 = 19.0664 (paper, after eq. 25)");

  const auto bad = exoleg::try_make_leg_model(Subject<float>{1.9f, 400.0f});
  check(!bad.ok(), "a mass of 400 kg is rejected");
  check(std::strcmp(bad.error().field, "mass") == 0, "the error names the field");
  check(bad.error().code == exoleg::Errc::out_of_range, "the error says out of range");
  check(bad.error().value == 400.0 && bad.error().min == 5.0 && bad.error().max == 300.0,
        "the error carries the value and the allowed range");

  exoleg::ModelOptions<float> o;
  o.gravity = -1.0f;
  const auto bad_g = exoleg::try_make_leg_model(Subject<float>{1.7f, 65.0f}, o);
  check(!bad_g.ok() && std::strcmp(bad_g.error().field, "gravity") == 0, "bad gravity rejected");

  // The coefficient object from base parameters: valid ones round-trip, inconsistent ones
  // are rejected with the parameter's name (a foot inertia k5 above the total k1).
  const auto back = exoleg::try_make_coefficients(exoleg::base_parameters(k));
  check(back.ok() && back.value().k2 == k.k2 && back.value().b1 == k.b1,
        "base parameters round-trip to the same coefficients");
  exoleg::BaseParameters<float> p = exoleg::base_parameters(k);
  p.k5 = p.k1 * 2.0f;
  const auto bad_k = exoleg::try_make_coefficients(p);
  check(!bad_k.ok() && std::strcmp(bad_k.error().field, "k1") == 0 &&
            bad_k.error().code == exoleg::Errc::out_of_range,
        "k1 <= k5 is rejected, naming k1");

  std::printf("%d passed, %d failed\n", checks - failures, failures);
  return failures == 0 ? 0 : 1;
}
