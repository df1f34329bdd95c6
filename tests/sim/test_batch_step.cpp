// The batched RK4 step (sim/batch_step.hpp) against the scalar kernel step (sim/kernel_rk4.hpp)
// on every ISA this machine runs, each forced: one leg and a leg a row, every tail length, in
// place, in double and float; and the physics of many steps: a frictionless, unforced leg keeps
// its energy (RK4's error, not the batch's), and a batch of legs stepped together follows each
// leg stepped alone. The same for the 3-link leg (hip, knee, ankle).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include "exoleg/core/isa.hpp"
#include "exoleg/dynamics/batch.hpp"
#include "exoleg/dynamics/chain.hpp"
#include "exoleg/model/chain.hpp"
#include "exoleg/sim/batch_step.hpp"
#include "exoleg/sim/kernel_rk4.hpp"
#include "support/isa_support.hpp"
#include "support/test_support.hpp"

using namespace exoleg;
using exoleg::test::ForcedIsa;
using exoleg::test::Sampler;
using exoleg::test::supported_isas;

namespace {

/// The scale of component j of a step from x: |x_j| + h |xdot_j|, with the acceleration's
/// own scale |M^-1| (|tau| + |c| + |G| + |B qd|) for a velocity.
double step_scale(const DynamicsCoefficients<double>& k, const State<double>& x,
                  const Vector2<double>& u, double h, int j) {
  if (j % 2 == 0) return std::fabs(x(j)) + h * std::fabs(x(j + 1)) + h * h;
  const Vector2<double> q = angles(x), qd = velocities(x);
  const double terms = u.cwiseAbs().sum() + coriolis(k, q, qd).cwiseAbs().sum() +
                       gravity(k, q).cwiseAbs().sum() + friction(k, qd).cwiseAbs().sum();
  return std::fabs(x(j)) + h * mass_matrix(k, q).inverse().cwiseAbs().sum() * terms;
}

struct StepRows {
  std::vector<double> x, u;
  std::vector<DynamicsCoefficients<double>> legs;
  explicit StepRows(std::size_t n, unsigned seed) {
    Sampler<double> s;
    s.rng.seed(seed);
    for (std::size_t i = 0; i < n; ++i) {
      const Vector2<double> a = s.angles(), b = s.speeds(), c = s.torques();
      x.insert(x.end(), {a(0), b(0), a(1), b(1)});
      u.insert(u.end(), {c(0), c(1)});
      legs.push_back(coefficients(s.model()));
    }
  }
  [[nodiscard]] State<double> state(std::size_t i) const {
    return {x[4 * i], x[4 * i + 1], x[4 * i + 2], x[4 * i + 3]};
  }
  [[nodiscard]] Vector2<double> input(std::size_t i) const { return {u[2 * i], u[2 * i + 1]}; }
};

}  // namespace

TEST_CASE("The batched RK4 step is the kernel's step of each row", "[batch]") {
  const double h = 1e-3;
  StepRows rows(1003, 5u);
  // Every fifth row spins its knee at 80 rad/s: its later stages shift the angle by more than
  // kAnchorMaxShift, so its block takes the full sincos (and the scalar step for that row too).
  for (std::size_t i = 0; i < 1003; i += 5) rows.x[4 * i + 1] = 80.0;
  for (SimdIsa isa : supported_isas()) {
    ForcedIsa forced(isa);
    for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{3}, std::size_t{7},
                          std::size_t{9}, std::size_t{17}, std::size_t{1003}}) {
      for (bool per_leg : {false, true}) {
        INFO(to_string(isa) << ", n = " << n << (per_leg ? ", a leg a row" : ", one leg"));
        std::vector<double> next(4 * n + 1, -7.0);
        if (per_leg) {
          rk4_step_batch(rows.legs.data(), n, rows.x.data(), rows.u.data(), h, next.data());
        } else {
          rk4_step_batch(rows.legs[0], n, rows.x.data(), rows.u.data(), h, next.data());
        }
        CHECK(next[4 * n] == -7.0);
        int bad = 0;
        for (std::size_t i = 0; i < n; ++i) {
          const DynamicsCoefficients<double>& k = per_leg ? rows.legs[i] : rows.legs[0];
          const State<double> ref =
              rk4_step(DynamicsKernel<double>::make(k), rows.state(i), rows.input(i), h);
          for (int j = 0; j < 4; ++j) {
            const double b = next[4 * i + static_cast<std::size_t>(j)];
            bad += !(std::fabs(b - ref(j)) <=
                     1e-15 * step_scale(k, rows.state(i), rows.input(i), h, j));
          }
        }
        CHECK(bad == 0);
      }
    }
  }
}

TEST_CASE("Batched RK4 steps in place and in float", "[batch]") {
  const std::size_t n = 101;
  const StepRows rows(n, 9u);
  std::vector<float> xf(rows.x.begin(), rows.x.end()), uf(rows.u.begin(), rows.u.end());
  const DynamicsCoefficients<float> kf = rows.legs[0].cast<float>();
  for (SimdIsa isa : supported_isas()) {
    ForcedIsa forced(isa);
    INFO(to_string(isa));
    std::vector<double> apart(4 * n), in_place = rows.x;
    rk4_step_batch(rows.legs[0], n, rows.x.data(), rows.u.data(), 1e-3, apart.data());
    rk4_step_batch(rows.legs[0], n, in_place.data(), rows.u.data(), 1e-3, in_place.data());
    CHECK(apart == in_place);
    std::vector<float> next(4 * n);
    rk4_step_batch(kf, n, xf.data(), uf.data(), 1e-3f, next.data());
    int bad = 0;
    for (std::size_t i = 0; i < n; ++i) {
      // The reference: the double step from the float inputs and coefficients, rounded.
      const State<double> x =
          State<float>(xf[4 * i], xf[4 * i + 1], xf[4 * i + 2], xf[4 * i + 3]).cast<double>();
      const Vector2<double> u = Vector2<float>(uf[2 * i], uf[2 * i + 1]).cast<double>();
      const DynamicsCoefficients<double> k = kf.cast<double>();
      const double h = double(1e-3f);  // the float step, exactly
      const State<double> ref = rk4_step(DynamicsKernel<double>::make(k), x, u, h);
      for (int j = 0; j < 4; ++j) {
        const double r = ref(j);
        const double half_ulp =
            0.5 *
            double(std::nextafter(std::fabs(float(r)), std::numeric_limits<float>::infinity()) -
                   std::fabs(float(r)));
        bad += !(std::fabs(double(next[4 * i + static_cast<std::size_t>(j)]) - r) <=
                 half_ulp * (1.0 + 1e-9) + 1e-15 * step_scale(k, x, u, h, j));
      }
    }
    CHECK(bad == 0);
  }
}

TEST_CASE("A batch of legs stepped together keeps each leg's energy and trajectory", "[batch]") {
  // 13 frictionless, unforced legs (one block and a tail on every ISA), 2000 steps of 0.5 ms.
  const std::size_t n = 13;
  StepRows rows(n, 21u);
  for (auto& k : rows.legs) k.b1 = k.b2 = 0.0;
  std::fill(rows.u.begin(), rows.u.end(), 0.0);
  for (std::size_t i = 0; i < n; ++i) rows.x[4 * i + 1] = rows.x[4 * i + 3] = 0.5;
  for (SimdIsa isa : supported_isas()) {
    ForcedIsa forced(isa);
    INFO(to_string(isa));
    std::vector<double> x = rows.x;
    std::vector<double> e0(n), e1(n), q(2 * n), qd(2 * n);
    auto split = [&]() {
      for (std::size_t i = 0; i < n; ++i) {
        q[2 * i] = x[4 * i];
        q[2 * i + 1] = x[4 * i + 2];
        qd[2 * i] = x[4 * i + 1];
        qd[2 * i + 1] = x[4 * i + 3];
      }
    };
    split();
    total_energy_batch(rows.legs.data(), n, q.data(), qd.data(), e0.data());
    for (int s = 0; s < 2000; ++s) {
      rk4_step_batch(rows.legs.data(), n, x.data(), rows.u.data(), 5e-4, x.data());
    }
    split();
    total_energy_batch(rows.legs.data(), n, q.data(), qd.data(), e1.data());
    int drift = 0, apart = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const DynamicsCoefficients<double>& k = rows.legs[i];
      drift += !(std::fabs(e1[i] - e0[i]) <= 1e-8 * (std::fabs(e0[i]) + k.g1 + k.g2));
      State<double> alone = rows.state(i);
      const DynamicsKernel<double> kernel = DynamicsKernel<double>::make(k);
      for (int s = 0; s < 2000; ++s) alone = rk4_step(kernel, alone, Vector2<double>::Zero(), 5e-4);
      for (int j = 0; j < 4; ++j) {
        apart += !(std::fabs(x[4 * i + static_cast<std::size_t>(j)] - alone(j)) <=
                   1e-9 * (1.0 + std::fabs(alone(j))));
      }
    }
    CHECK(drift == 0);
    CHECK(apart == 0);
    // The same 2000 steps in one call, each block in registers throughout.
    std::vector<double> together(4 * n);
    rk4_integrate_batch(rows.legs.data(), n, rows.x.data(), rows.u.data(), 5e-4, 2000L,
                        together.data());
    int off = 0;
    for (std::size_t i = 0; i < 4 * n; ++i) off += !(std::fabs(together[i] - x[i]) <= 1e-12);
    CHECK(off == 0);
    std::vector<double> none(4 * n);
    rk4_integrate_batch(rows.legs[0], n, rows.x.data(), rows.u.data(), 5e-4, 0L, none.data());
    CHECK(none == rows.x);
  }
}

namespace {
/// Rows of 3-link legs: states (6 a row), torques (3) and a leg a row (random subjects and
/// hardware, model/chain.hpp).
struct StepRows3 {
  std::vector<double> x, u;
  std::vector<LegChain<double, 3>> chains;
  std::vector<ThreeLinkCoefficients<double>> legs;
  explicit StepRows3(std::size_t n, unsigned seed) {
    Sampler<double> s;
    s.rng.seed(seed);
    for (std::size_t i = 0; i < n; ++i) {
      const JointVector<double, 3> a = s.vector3(-kPi, kPi), b = s.vector3(-10, 10),
                                   c = s.vector3(-15, 15);
      x.insert(x.end(), {a(0), b(0), a(1), b(1), a(2), b(2)});
      u.insert(u.end(), {c(0), c(1), c(2)});
      chains.push_back(s.chain3());
      legs.push_back(coefficients(chains.back()));
    }
  }
  [[nodiscard]] JointState<double, 3> state(const std::vector<double>& v, std::size_t i) const {
    return Eigen::Map<const JointState<double, 3>>(v.data() + 6 * i);
  }
  [[nodiscard]] JointVector<double, 3> input(std::size_t i) const {
    return Eigen::Map<const JointVector<double, 3>>(u.data() + 3 * i);
  }
};
}  // namespace

TEST_CASE("The batched 3-link RK4 step is the 3-link kernel's step of each row", "[batch]") {
  const double h = 1e-3;
  StepRows3 rows(1003, 7u);
  // Every fifth row spins its hip at 80 rad/s: beyond the anchored stages' shift, as above.
  for (std::size_t i = 0; i < 1003; i += 5) rows.x[6 * i + 1] = 80.0;
  for (SimdIsa isa : supported_isas()) {
    ForcedIsa forced(isa);
    for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{3}, std::size_t{7},
                          std::size_t{9}, std::size_t{17}, std::size_t{1003}}) {
      for (bool per_leg : {false, true}) {
        INFO(to_string(isa) << ", n = " << n << (per_leg ? ", a leg a row" : ", one leg"));
        std::vector<double> next(6 * n + 1, -7.0);
        if (per_leg) {
          rk4_step_batch(rows.legs.data(), n, rows.x.data(), rows.u.data(), h, next.data());
        } else {
          rk4_step_batch(rows.legs[0], n, rows.x.data(), rows.u.data(), h, next.data());
        }
        CHECK(next[6 * n] == -7.0);
        int bad = 0;
        for (std::size_t i = 0; i < n; ++i) {
          const ThreeLinkCoefficients<double>& k = per_leg ? rows.legs[i] : rows.legs[0];
          const JointState<double, 3> x = rows.state(rows.x, i);
          const JointVector<double, 3> u = rows.input(i);
          const JointState<double, 3> ref = rk4_step(ThreeLinkKernel<double>::make(k), x, u, h);
          // The scale of a component: its size and h times its rate's with the torques'
          // (the 3-link closed form's own tolerance in tests/dynamics: 1e-12 of it).
          const JointState<double, 3> rate = state_derivative(k, x, u);
          for (int j = 0; j < 6; ++j) {
            const double scale =
                1.0 + std::fabs(x(j)) + h * (std::fabs(rate(j)) + u.cwiseAbs().maxCoeff());
            bad +=
                !(std::fabs(next[6 * i + static_cast<std::size_t>(j)] - ref(j)) <= 1e-12 * scale);
          }
        }
        CHECK(bad == 0);
      }
    }
  }
}

TEST_CASE("3-link legs stepped together keep their energy and follow each leg alone", "[batch]") {
  // 13 frictionless, unforced legs, 4000 steps of 0.25 ms, in place and in one integrate call
  // (at 0.5 ms RK4's own drift reaches 1.4e-8 on the lightest foot: the step is halved).
  const std::size_t n = 13;
  StepRows3 rows(n, 23u);
  for (auto& k : rows.legs) k.b.setZero();
  std::fill(rows.u.begin(), rows.u.end(), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    rows.x[6 * i + 1] = rows.x[6 * i + 3] = rows.x[6 * i + 5] = 0.5;
  }
  for (SimdIsa isa : supported_isas()) {
    ForcedIsa forced(isa);
    INFO(to_string(isa));
    std::vector<double> x = rows.x;
    for (int s = 0; s < 4000; ++s) {
      rk4_step_batch(rows.legs.data(), n, x.data(), rows.u.data(), 2.5e-4, x.data());
    }
    int drift = 0, apart = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const LegChain<double, 3>& c = rows.chains[i];
      const JointState<double, 3> x0 = rows.state(rows.x, i), x1 = rows.state(x, i);
      const double e0 = total_energy(c, angles(x0), velocities(x0));
      const double e1 = total_energy(c, angles(x1), velocities(x1));
      const double weight = c.gravity * (c.links[0].mass + c.links[1].mass + c.links[2].mass);
      drift += !(std::fabs(e1 - e0) <= 1e-8 * (std::fabs(e0) + weight));
      JointState<double, 3> alone = x0;
      const ThreeLinkKernel<double> kernel = ThreeLinkKernel<double>::make(rows.legs[i]);
      for (int s = 0; s < 4000; ++s) {
        alone = rk4_step(kernel, alone, JointVector<double, 3>::Zero(), 2.5e-4);
      }
      for (int j = 0; j < 6; ++j) {
        apart += !(std::fabs(x1(j) - alone(j)) <= 1e-9 * (1.0 + std::fabs(alone(j))));
      }
    }
    CHECK(drift == 0);
    CHECK(apart == 0);
    std::vector<double> together(6 * n);
    rk4_integrate_batch(rows.legs.data(), n, rows.x.data(), rows.u.data(), 2.5e-4, 4000L,
                        together.data());
    int off = 0;
    for (std::size_t i = 0; i < 6 * n; ++i) off += !(std::fabs(together[i] - x[i]) <= 1e-12);
    CHECK(off == 0);
    std::vector<double> none(6 * n);
    rk4_integrate_batch(rows.legs[0], n, rows.x.data(), rows.u.data(), 2.5e-4, 0L, none.data());
    CHECK(none == rows.x);
  }
}
