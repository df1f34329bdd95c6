// The batched dynamics (dynamics/batch.hpp) against the scalar functions, on every ISA this
// machine runs (each forced on with simd_force): forward and inverse dynamics and the energy,
// of one leg and of a leg a row, in double and float, for every tail length, in place, and at
// the angles that take sincos's cold lanes. Double: each output within 2 ulp of the scalar
// one or 1e-15 of its scale (the magnitude of the terms it is computed from: the fused
// multiply-adds of AVX2/AVX-512 round those differently). Float rows are evaluated in double
// lanes and rounded once: within half a float ulp of the scalar double result (plus 1e-15 of
// the scale). And one physics check per function: the inverse dynamics of the batch's forward
// dynamics gives the torques back.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "exoleg/core/isa.hpp"
#include "exoleg/dynamics/batch.hpp"
#include "exoleg/dynamics/dynamics.hpp"
#include "support/isa_support.hpp"
#include "support/test_support.hpp"

using namespace exoleg;
using exoleg::test::ForcedIsa;
using exoleg::test::Sampler;
using exoleg::test::supported_isas;

namespace {

/// The distance of a from b in ulps of b's scalar type.
template <class T>
double ulps(T a, T b) {
  if (a == b) return 0.0;
  return std::fabs(double(a) - double(b)) /
         double(std::nextafter(std::fabs(b), std::numeric_limits<T>::infinity()) - std::fabs(b));
}

/// The batch's double contract: within 2 ulp of the scalar result or 1e-15 of the scale.
bool close_double(double batch, double scalar, double scale) {
  return ulps(batch, scalar) <= 2.0 || std::fabs(batch - scalar) <= 1e-15 * scale;
}
/// The float contract: the scalar double result rounded (half an ulp of float) and 1e-15 of the
/// scale.
bool close_float(float batch, double scalar_double, double scale) {
  const double half_ulp = 0.5 * double(std::nextafter(std::fabs(float(scalar_double)),
                                                      std::numeric_limits<float>::infinity()) -
                                       std::fabs(float(scalar_double)));
  return std::fabs(double(batch) - scalar_double) <= half_ulp * (1.0 + 1e-9) + 1e-15 * scale;
}

/// n random rows of a leg's inputs (angles in a turn, speeds to 10 rad/s, torques to 15 N m)
/// and n random legs.
struct Rows {
  std::vector<double> q, qd, tau;
  std::vector<DynamicsCoefficients<double>> legs;
  explicit Rows(std::size_t n, unsigned seed = 7u) {
    Sampler<double> s;
    s.rng.seed(seed);
    for (std::size_t i = 0; i < n; ++i) {
      const Vector2<double> a = s.angles(), b = s.speeds(), c = s.torques();
      q.insert(q.end(), {a(0), a(1)});
      qd.insert(qd.end(), {b(0), b(1)});
      tau.insert(tau.end(), {c(0), c(1)});
      legs.push_back(coefficients(s.model()));
    }
  }
  [[nodiscard]] Vector2<double> at(const std::vector<double>& v, std::size_t i) const {
    return {v[2 * i], v[2 * i + 1]};
  }
};

/// The scale of M^-1 r: |M^-1| (|tau| + |c| + |G| + |B qd|), with the terms' magnitudes.
double forward_scale(const DynamicsCoefficients<double>& k, const Vector2<double>& q,
                     const Vector2<double>& qd, const Vector2<double>& tau) {
  const Matrix2<double> Minv = mass_matrix(k, q).inverse();
  const double terms = tau.cwiseAbs().sum() + coriolis(k, q, qd).cwiseAbs().sum() +
                       gravity(k, q).cwiseAbs().sum() + friction(k, qd).cwiseAbs().sum();
  return Minv.cwiseAbs().sum() * terms;
}
/// The scale of M qdd + c + G + B qd: the sum of the terms' magnitudes.
double inverse_scale(const DynamicsCoefficients<double>& k, const Vector2<double>& q,
                     const Vector2<double>& qd, const Vector2<double>& qdd) {
  return (mass_matrix(k, q).cwiseAbs() * qdd.cwiseAbs()).sum() +
         coriolis(k, q, qd).cwiseAbs().sum() + gravity(k, q).cwiseAbs().sum() +
         friction(k, qd).cwiseAbs().sum();
}
/// The scale of T + V: T and the potential's two amplitudes.
double energy_scale(const DynamicsCoefficients<double>& k, const Vector2<double>& q,
                    const Vector2<double>& qd) {
  return std::fabs(kinetic_energy(k, q, qd)) + std::fabs(k.g1) + std::fabs(k.g2);
}

}  // namespace

TEST_CASE("The ISA is chosen by the CPU, forced only where it runs, and named", "[batch]") {
  CHECK(simd_supported(SimdIsa::baseline));
  CHECK(simd_supported(simd_best()));
  for (SimdIsa isa : kSimdIsas) {
    const Error e = simd_force(isa);
    if (simd_supported(isa)) {
      CHECK_FALSE(e);
      CHECK(simd_isa() == isa);
    } else {
      CHECK(e.code == Errc::unsupported);
      CHECK(std::string(e.field) == "isa");
    }
    const Result<SimdIsa> named = simd_isa_from_name(to_string(isa));
    REQUIRE(named.ok());
    CHECK(named.value() == isa);
  }
  simd_unforce();
  CHECK(simd_isa() == simd_best());
  CHECK(simd_isa_from_name("sse2").value() == SimdIsa::baseline);
  CHECK(simd_isa_from_name("avx3").error().code == Errc::unknown_name);
  CHECK(simd_lanes(SimdIsa::avx512) == 8);
}

TEST_CASE("Batched forward and inverse dynamics and energy agree with the scalar functions",
          "[batch]") {
  // Every tail length up to two blocks of the widest ISA, and a long batch.
  const std::vector<std::size_t> sizes = {0, 1, 2, 3, 5, 7, 8, 9, 15, 16, 17, 1003};
  const Rows rows(1003);
  for (SimdIsa isa : supported_isas()) {
    ForcedIsa forced(isa);
    for (std::size_t n : sizes) {
      for (bool per_leg : {false, true}) {
        INFO(to_string(isa) << ", n = " << n << (per_leg ? ", a leg a row" : ", one leg"));
        const DynamicsCoefficients<double>& one = rows.legs[0];
        std::vector<double> qdd(2 * n + 1, -7.0), tau(2 * n + 1, -7.0), e(n + 1, -7.0);
        if (per_leg) {
          forward_dynamics_batch(rows.legs.data(), n, rows.q.data(), rows.qd.data(),
                                 rows.tau.data(), qdd.data());
          inverse_dynamics_batch(rows.legs.data(), n, rows.q.data(), rows.qd.data(), qdd.data(),
                                 tau.data());
          total_energy_batch(rows.legs.data(), n, rows.q.data(), rows.qd.data(), e.data());
        } else {
          forward_dynamics_batch(one, n, rows.q.data(), rows.qd.data(), rows.tau.data(),
                                 qdd.data());
          inverse_dynamics_batch(one, n, rows.q.data(), rows.qd.data(), qdd.data(), tau.data());
          total_energy_batch(one, n, rows.q.data(), rows.qd.data(), e.data());
        }
        // Nothing past the n rows is written.
        CHECK(qdd[2 * n] == -7.0);
        CHECK(tau[2 * n] == -7.0);
        CHECK(e[n] == -7.0);
        int bad_fd = 0, bad_id = 0, bad_e = 0, bad_inverse = 0;
        for (std::size_t i = 0; i < n; ++i) {
          const DynamicsCoefficients<double>& k = per_leg ? rows.legs[i] : one;
          const Vector2<double> q = rows.at(rows.q, i), qd = rows.at(rows.qd, i);
          const Vector2<double> u = rows.at(rows.tau, i), a = rows.at(qdd, i);
          const Vector2<double> a_ref = forward_dynamics(k, q, qd, u);
          const Vector2<double> t_ref = inverse_dynamics(k, q, qd, a);
          const double fs = forward_scale(k, q, qd, u), is = inverse_scale(k, q, qd, a);
          for (int j = 0; j < 2; ++j) {
            bad_fd += !close_double(a(j), a_ref(j), fs);
            bad_id += !close_double(tau[2 * i + static_cast<std::size_t>(j)], t_ref(j), is);
            // Physics: the torques come back from the batch's own accelerations.
            bad_inverse +=
                !(std::fabs(tau[2 * i + static_cast<std::size_t>(j)] - u(j)) <= 1e-12 * is);
          }
          bad_e += !close_double(e[i], total_energy(k, q, qd), energy_scale(k, q, qd));
        }
        CHECK(bad_fd == 0);
        CHECK(bad_id == 0);
        CHECK(bad_e == 0);
        CHECK(bad_inverse == 0);
      }
    }
  }
}

TEST_CASE("Float batches are the double evaluation rounded once", "[batch]") {
  const std::size_t n = 257;
  const Rows rows(n, 11u);
  std::vector<float> q(rows.q.begin(), rows.q.end()), qd(rows.qd.begin(), rows.qd.end()),
      tau(rows.tau.begin(), rows.tau.end());
  std::vector<DynamicsCoefficients<float>> legs;
  for (const auto& k : rows.legs) legs.push_back(k.cast<float>());
  for (SimdIsa isa : supported_isas()) {
    ForcedIsa forced(isa);
    INFO(to_string(isa));
    std::vector<float> qdd(2 * n), back(2 * n), e(n);
    forward_dynamics_batch(legs.data(), n, q.data(), qd.data(), tau.data(), qdd.data());
    inverse_dynamics_batch(legs.data(), n, q.data(), qd.data(), qdd.data(), back.data());
    total_energy_batch(legs.data(), n, q.data(), qd.data(), e.data());
    int bad_fd = 0, bad_id = 0, bad_e = 0, worse_than_scalar_float = 0;
    for (std::size_t i = 0; i < n; ++i) {
      // The reference: the scalar double functions on the float inputs and coefficients.
      const DynamicsCoefficients<double> k = legs[i].cast<double>();
      const Vector2<double> qi(q[2 * i], q[2 * i + 1]), qdi(qd[2 * i], qd[2 * i + 1]);
      const Vector2<double> ui(tau[2 * i], tau[2 * i + 1]);
      const Vector2<double> ai(qdd[2 * i], qdd[2 * i + 1]);
      const Vector2<double> a_ref = forward_dynamics(k, qi, qdi, ui);
      const Vector2<double> t_ref = inverse_dynamics(k, qi, qdi, ai);
      const Vector2<float> a_float = forward_dynamics(
          legs[i], Vector2<float>(q[2 * i], q[2 * i + 1]), Vector2<float>(qd[2 * i], qd[2 * i + 1]),
          Vector2<float>(tau[2 * i], tau[2 * i + 1]));
      for (int j = 0; j < 2; ++j) {
        bad_fd += !close_float(qdd[2 * i + static_cast<std::size_t>(j)], a_ref(j),
                               forward_scale(k, qi, qdi, ui));
        bad_id += !close_float(back[2 * i + static_cast<std::size_t>(j)], t_ref(j),
                               inverse_scale(k, qi, qdi, ai));
        // Never further from the double result than the scalar float evaluation is (plus
        // the rounding both share).
        worse_than_scalar_float +=
            std::fabs(double(qdd[2 * i + static_cast<std::size_t>(j)]) - a_ref(j)) >
            std::fabs(double(a_float(j)) - a_ref(j)) +
                0.5 * double(std::numeric_limits<float>::epsilon()) * std::fabs(a_ref(j));
      }
      bad_e += !close_float(e[i], total_energy(k, qi, qdi), energy_scale(k, qi, qdi));
    }
    CHECK(bad_fd == 0);
    CHECK(bad_id == 0);
    CHECK(bad_e == 0);
    CHECK(worse_than_scalar_float == 0);
  }
}

TEST_CASE("Batches take their output in an input's array, and any angle", "[batch]") {
  // Angles that take sincos's cold lanes (tiny, zero, -0, beyond 2^20 rad, infinite, NaN) in
  // the middle of blocks whose other rows are ordinary.
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> odd = {1e-30, 0.0, -0.0, 3e6, -5e9, inf, nan, 1e300};
  const std::size_t n = 64;
  Rows rows(n, 3u);
  for (std::size_t i = 0; i < odd.size(); ++i) rows.q[2 * (3 + 7 * i) + (i % 2)] = odd[i];
  const DynamicsCoefficients<double>& k = rows.legs[0];
  for (SimdIsa isa : supported_isas()) {
    ForcedIsa forced(isa);
    INFO(to_string(isa));
    std::vector<double> apart(2 * n);
    forward_dynamics_batch(k, n, rows.q.data(), rows.qd.data(), rows.tau.data(), apart.data());
    std::vector<double> in_place = rows.tau;
    forward_dynamics_batch(k, n, rows.q.data(), rows.qd.data(), in_place.data(), in_place.data());
    int bad = 0, nan_mismatch = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Vector2<double> q = rows.at(rows.q, i), qd = rows.at(rows.qd, i);
      const Vector2<double> u = rows.at(rows.tau, i);
      const Vector2<double> ref = forward_dynamics(k, q, qd, u);
      for (int j = 0; j < 2; ++j) {
        const double b = apart[2 * i + static_cast<std::size_t>(j)];
        if (std::isnan(ref(j)) || std::isnan(b)) {
          nan_mismatch += std::isnan(ref(j)) != std::isnan(b);
          continue;
        }
        bad += !close_double(b, ref(j), forward_scale(k, q, qd, u));
        bad += in_place[2 * i + static_cast<std::size_t>(j)] != b;
      }
    }
    CHECK(bad == 0);
    CHECK(nan_mismatch == 0);
  }
}

TEST_CASE("The 3-link batches agree with the closed form of dynamics/chain.hpp", "[batch]") {
  // Forward and inverse dynamics and the energy.
  Sampler<double> s;
  s.rng.seed(13u);
  const std::size_t n = 203;
  std::vector<double> q, qd, tau;
  std::vector<ThreeLinkCoefficients<double>> legs;
  for (std::size_t i = 0; i < n; ++i) {
    const JointVector<double, 3> a = s.vector3(-kPi, kPi), b = s.vector3(-10, 10),
                                 c = s.vector3(-15, 15);
    q.insert(q.end(), {a(0), a(1), a(2)});
    qd.insert(qd.end(), {b(0), b(1), b(2)});
    tau.insert(tau.end(), {c(0), c(1), c(2)});
    legs.push_back(coefficients(s.chain3()));
  }
  auto row = [](const std::vector<double>& v, std::size_t i) {
    return JointVector<double, 3>(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
  };
  for (SimdIsa isa : supported_isas()) {
    ForcedIsa forced(isa);
    for (bool per_leg : {false, true}) {
      INFO(to_string(isa) << (per_leg ? ", a leg a row" : ", one leg"));
      std::vector<double> qdd(3 * n), back(3 * n), e(n + 1, -7.0);
      if (per_leg) {
        forward_dynamics_batch(legs.data(), n, q.data(), qd.data(), tau.data(), qdd.data());
        inverse_dynamics_batch(legs.data(), n, q.data(), qd.data(), qdd.data(), back.data());
        total_energy_batch(legs.data(), n, q.data(), qd.data(), e.data());
      } else {
        forward_dynamics_batch(legs[0], n, q.data(), qd.data(), tau.data(), qdd.data());
        inverse_dynamics_batch(legs[0], n, q.data(), qd.data(), qdd.data(), back.data());
        total_energy_batch(legs[0], n, q.data(), qd.data(), e.data());
      }
      CHECK(e[n] == -7.0);
      int bad_fd = 0, bad_id = 0, bad_e = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const ThreeLinkCoefficients<double>& k = per_leg ? legs[i] : legs[0];
        const JointVector<double, 3> ref = forward_dynamics(k, row(q, i), row(qd, i), row(tau, i));
        const JointVector<double, 3> t_ref =
            inverse_dynamics(k, row(q, i), row(qd, i), row(qdd, i));
        // The scales: |qdd| and |tau| of the row with the terms' size (the friction, the
        // torques and the bias all enter; 1 keeps a tiny row's tolerance absolute).
        const double fs = 1.0 + ref.cwiseAbs().maxCoeff() + row(tau, i).cwiseAbs().maxCoeff();
        const double ts = 1.0 + t_ref.cwiseAbs().maxCoeff() + row(tau, i).cwiseAbs().maxCoeff();
        for (Eigen::Index j = 0; j < 3; ++j) {
          const std::size_t r = 3 * i + static_cast<std::size_t>(j);
          bad_fd += !(std::fabs(qdd[r] - ref(j)) <= 1e-12 * fs);
          bad_id += !(std::fabs(back[r] - t_ref(j)) <= 1e-12 * ts);
          // Physics: the torques come back from the batch's accelerations.
          bad_id += !(std::fabs(back[r] - tau[r]) <= 1e-9 * ts);
        }
        // The energy: within 2 ulp or 1e-15 of its terms (T, the g_i) of the scalar closed form.
        const double e_ref = total_energy(k, row(q, i), row(qd, i));
        const double es = 0.5 * row(qd, i).cwiseAbs().dot(mass_matrix(k, row(q, i)).cwiseAbs() *
                                                          row(qd, i).cwiseAbs()) +
                          k.g1 + k.g2 + k.g3;
        bad_e += !close_double(e[i], e_ref, es);
      }
      CHECK(bad_fd == 0);
      CHECK(bad_id == 0);
      CHECK(bad_e == 0);
    }
  }
}
