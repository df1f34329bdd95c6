// Shared helpers for exoleg's tests: random states and scalar-dependent tolerances.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <random>

#include "exoleg/exoleg.hpp"

namespace exoleg::test {

/// Tolerance for comparing a computed quantity with an independent computation of it
/// (manif's common_tester.h uses the same idea: float ? 5e-4 : 1e-6 ...).
template <class Scalar>
constexpr Scalar tol() {
  return std::is_same_v<Scalar, float> ? Scalar(2e-4) : Scalar(1e-9);
}

/// Step for central finite differences: cbrt(eps) balances truncation and rounding.
template <class Scalar>
Scalar fd_step() {
  return std::cbrt(std::numeric_limits<Scalar>::epsilon());
}

/// Tolerance for central finite differences (error ~ eps^(2/3)).
template <class Scalar>
constexpr Scalar fd_tol() {
  return std::is_same_v<Scalar, float> ? Scalar(2e-2) : Scalar(1e-6);
}

/// The paper's test-1 subject (1.90 m, 90 kg) with the paper's hardware and friction.
template <class Scalar>
LegModel<Scalar> paper_model() {
  return make_leg_model<double>(Subject<double>{1.90, 90.0}).template cast<Scalar>();
}

/// Random generator for states inside a physically meaningful box: angles in one turn,
/// speeds up to 10 rad/s, torques up to the 15 N m limit.
template <class Scalar>
struct Sampler {
  std::mt19937 rng{12345u};
  double uniform_double(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  Scalar uniform(double lo, double hi) { return static_cast<Scalar>(uniform_double(lo, hi)); }
  Vector2<Scalar> angles() { return {uniform(-kPi, kPi), uniform(-kPi, kPi)}; }
  Vector2<Scalar> speeds() { return {uniform(-10, 10), uniform(-10, 10)}; }
  Vector2<Scalar> torques() { return {uniform(-15, 15), uniform(-15, 15)}; }
  /// A random subject in the human range, with random hardware.
  LegModel<Scalar> model() {
    ModelOptions<double> o;
    // Drawn in double: the model is made in double, then cast.
    o.hardware.shank_mass = uniform_double(0, 2);
    o.hardware.foot_mass = uniform_double(0, 2);
    o.friction_knee = uniform_double(0, 1);
    o.friction_ankle = uniform_double(0, 1);
    const double height = uniform_double(0.5, 2.5);
    const double mass = uniform_double(5, 300);
    return make_leg_model<double>(Subject<double>{height, mass}, o).template cast<Scalar>();
  }
  /// A random 3-link leg of a subject in the human range with random hardware and friction.
  LegChain<Scalar, 3> chain3() {
    ThreeLinkOptions<double> o;
    o.exo_mass_thigh = uniform_double(0, 3);
    o.exo_mass_shank = uniform_double(0, 2);
    o.exo_mass_foot = uniform_double(0, 2);
    for (int i = 0; i < 3; ++i) o.friction(i) = uniform_double(0, 1);
    const Subject<double> s{uniform_double(0.5, 2.5), uniform_double(5, 300)};
    // In range by construction (validate(ThreeLinkOptions) and validate(Subject) accept it).
    return make_leg_chain3_unchecked(s, o).template cast<Scalar>();
  }
  /// Three values uniform in [lo, hi).
  JointVector<Scalar, 3> vector3(double lo, double hi) {
    return JointVector<Scalar, 3>(uniform(lo, hi), uniform(lo, hi), uniform(lo, hi));
  }
};

/// The set-up the property tests over random subjects share: `check(m, rnd)` for `count` models
/// m drawn by one Sampler (seeded as every Sampler), which the check draws the rest of its case
/// from (angles, speeds, torques ...). A check returns to go on with the next model.
template <class Scalar, class Check>
void for_random_models(int count, Check&& check) {
  Sampler<Scalar> rnd;
  for (int i = 0; i < count; ++i) check(rnd.model(), rnd);
}

/// |a - b| <= tol * max(1, |a|, |b|): relative for large numbers, absolute near zero.
template <class Scalar>
bool near(Scalar a, Scalar b, Scalar tolerance) {
  using std::abs;
  using std::max;
  return abs(a - b) <= tolerance * max(Scalar(1), max(abs(a), abs(b)));
}

}  // namespace exoleg::test
