// The regressor batches (ident/batch.hpp) against the scalar regressor (regressor.hpp), on
// every ISA this machine runs (each forced): every entry of Y within 2 ulp of the scalar one
// or 1e-15 of its terms' size, for every P of the knee and ankle (7 to 10) and of three links
// (12, 15), every tail length and a decimation stride; the normal equations and the residual
// sum against the scalar sample-by-sample sums, within the rounding of another summation
// order. And the physics: torques from the inverse dynamics of a leg have a zero residual at
// its parameter vector, and the residual sum equals the one the normal equations give.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <vector>

#include "exoleg/core/isa.hpp"
#include "exoleg/dynamics/chain.hpp"
#include "exoleg/dynamics/dynamics.hpp"
#include "exoleg/ident/batch.hpp"
#include "exoleg/ident/least_squares.hpp"
#include "exoleg/ident/regressor.hpp"
#include "exoleg/model/chain.hpp"
#include "exoleg/model/leg_model.hpp"
#include "support/isa_support.hpp"
#include "support/test_support.hpp"

using namespace exoleg;
using namespace exoleg::ident;
using exoleg::test::ForcedIsa;
using exoleg::test::supported_isas;

namespace {

/// Random samples of N joints, rows of N numbers (angles over several turns, speeds, rates and
/// torques of a session's size and beyond).
template <int N>
struct Samples {
  std::vector<double> q, qd, qdd, tau;
  explicit Samples(std::size_t n) {
    test::Sampler<double> rnd;
    for (std::size_t i = 0; i < n * static_cast<std::size_t>(N); ++i) {
      q.push_back(rnd.uniform_double(-7, 7));
      qd.push_back(rnd.uniform_double(-12, 12));
      qdd.push_back(rnd.uniform_double(-200, 200));
      tau.push_back(rnd.uniform_double(-40, 40));
    }
    // Rests and near-rests, where the Coulomb sign turns.
    qd[0] = 0;
    if (qd.size() > 3) qd[3] = 1e-4;
  }
  [[nodiscard]] JointVector<double, N> at(const std::vector<double>& a, std::size_t i) const {
    return Eigen::Map<const JointVector<double, N>>(a.data() + i * static_cast<std::size_t>(N));
  }
};

/// The size of the terms that an entry of sample i's regressor is made of: 1 (a cosine), the
/// rates (2 a1 + a2 + a3 ...) and the velocities' products (w2 (2 w1 + w2) + S ...).
template <int N>
double entry_scale(const Samples<N>& s, std::size_t i) {
  const JointVector<double, N> w = s.at(s.qd, i), a = s.at(s.qdd, i);
  const double sw = w.template lpNorm<1>();
  return 1 + 2 * a.template lpNorm<1>() + 2 * sw * sw;
}

/// Within 2 ulp of b or 1e-15 of the scale.
bool close(double a, double b, double scale) {
  const double ulp = std::nextafter(std::fabs(b), INFINITY) - std::fabs(b);
  return std::fabs(a - b) <= 2 * ulp || std::fabs(a - b) <= 1e-15 * scale;
}

/// The batch's Y against the scalar regressor for P parameters on every ISA and tail length.
template <int P>
void check_regressors() {
  constexpr int N = kJointsOfParameters<P>;
  constexpr std::size_t kSize = static_cast<std::size_t>(N * P);
  const Samples<N> s(1003);
  for (SimdIsa isa : supported_isas()) {
    ForcedIsa forced(isa);
    for (std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{3}, std::size_t{7},
                          std::size_t{8}, std::size_t{9}, std::size_t{17}, std::size_t{1003}}) {
      INFO(to_string(isa) << ", P = " << P << ", n = " << n);
      std::vector<double> Y(kSize * n + 1, -7.0);
      regressor_batch<P>(n, s.q.data(), s.qd.data(), s.qdd.data(), Y.data());
      CHECK(Y[kSize * n] == -7.0);  // nothing past the n samples is written
      int bad = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const Regressor<double, P> ref = joint_regressor<double, P>(
            s.at(s.q, i), s.at(s.qd, i), s.at(s.qdd, i), kCoulombVelocityScale);
        const Eigen::Map<const Regressor<double, P>> y(Y.data() + i * kSize);
        const double scale = entry_scale(s, i);
        for (int r = 0; r < N; ++r) {
          for (int c = 0; c < P; ++c) bad += !close(y(r, c), ref(r, c), scale);
        }
      }
      CHECK(bad == 0);
    }
  }
}

/// The relative distance of two matrices, in the larger norm.
template <class A, class B>
double relative(const A& a, const B& b) {
  return (a - b).norm() / std::max(1e-300, std::max(a.norm(), b.norm()));
}

/// The batch's normal equations and residual sum against the scalar sums, with and without a
/// decimation stride, on every ISA.
template <int P>
void check_sums(const ParameterVector<double, P>& theta) {
  constexpr int N = kJointsOfParameters<P>;
  const Samples<N> s(2011);
  for (std::size_t stride : {std::size_t{1}, std::size_t{3}}) {
    const std::size_t n = (2011 - 1) / stride + 1 - (stride == 1 ? 0 : 5);  // a ragged tail
    NormalEquations<double, P> ref;
    double ref_residual = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t i = j * stride;
      const Regressor<double, P> Y = joint_regressor<double, P>(
          s.at(s.q, i), s.at(s.qd, i), s.at(s.qdd, i), kCoulombVelocityScale);
      ref.add(Y, s.at(s.tau, i));
      ref_residual += (s.at(s.tau, i) - Y * theta).squaredNorm();
    }
    for (SimdIsa isa : supported_isas()) {
      ForcedIsa forced(isa);
      INFO(to_string(isa) << ", P = " << P << ", stride " << stride << ", n = " << n);
      NormalEquations<double, P> ne;
      add_samples_batch<P>(ne, n, stride, s.q.data(), s.qd.data(), s.qdd.data(), s.tau.data());
      CHECK(ne.samples == ref.samples);
      for (std::size_t k = 0; k < static_cast<std::size_t>(N); ++k) {
        CHECK(relative(ne.A[k], ref.A[k]) < 1e-13);
        CHECK((ne.A[k] - ne.A[k].transpose()).norm() == 0.0);
        CHECK(relative(ne.b[k], ref.b[k]) < 1e-13);
        CHECK(std::fabs(ne.c[k] - ref.c[k]) <= 1e-13 * ref.c[k]);
      }
      const double r = residual_sum_batch<P>(n, stride, s.q.data(), s.qd.data(), s.qdd.data(),
                                             s.tau.data(), theta);
      CHECK(std::fabs(r - ref_residual) <= 1e-13 * ref_residual);
      // Adding twice doubles (an accumulation, not an assignment).
      add_samples_batch<P>(ne, n, stride, s.q.data(), s.qd.data(), s.qdd.data(), s.tau.data());
      CHECK(relative(ne.A[0], 2 * ref.A[0]) < 1e-13);
      CHECK(ne.samples == 2 * ref.samples);
    }
  }
}

}  // namespace

TEST_CASE("The regressor batch is the scalar regressor, entry by entry, on every ISA",
          "[ident][batch]") {
  check_regressors<kBaseParameters>();
  check_regressors<kArmatureParameters>();
  check_regressors<kCoulombParameters>();
  check_regressors<kArmatureCoulombParameters>();
  check_regressors<kBaseParameters3>();
  check_regressors<kCoulombParameters3>();
}

TEST_CASE("The batch's normal equations and residuals are the scalar sums", "[ident][batch]") {
  const DynamicsCoefficients<double> k = coefficients(make_leg_model(Subject<double>{1.75, 75.0}));
  const ParameterVector<double, kBaseParameters> theta = parameter_vector(base_parameters(k));
  check_sums<kBaseParameters>(theta);
  ParameterVector<double, kArmatureCoulombParameters> t10;
  t10 << theta, 0.02, 0.4, -0.3;
  check_sums<kArmatureCoulombParameters>(t10);
  const ThreeLinkCoefficients<double> k3 =
      coefficients(try_make_leg_chain3(Subject<double>{1.75, 75.0}).value());
  const ParameterVector<double, kCoulombParameters3> t15 =
      parameter_vector<double, kCoulombParameters3>(k3);
  check_sums<kCoulombParameters3>(t15);
}

TEST_CASE(
    "Torques of the model have a zero residual at its parameters; the residual sum is the "
    "normal equations'",
    "[ident][batch]") {
  const DynamicsCoefficients<double> k = coefficients(make_leg_model(Subject<double>{1.62, 58.0}));
  const ParameterVector<double, kBaseParameters> theta = parameter_vector(base_parameters(k));
  Samples<2> s(517);
  double tau_norm = 0;
  for (std::size_t i = 0; i < 517; ++i) {
    const Vector2<double> tau = inverse_dynamics(k, s.at(s.q, i), s.at(s.qd, i), s.at(s.qdd, i));
    s.tau[2 * i] = tau(0);
    s.tau[2 * i + 1] = tau(1);
    tau_norm += tau.squaredNorm();
  }
  for (SimdIsa isa : supported_isas()) {
    ForcedIsa forced(isa);
    INFO(to_string(isa));
    const double r0 = residual_sum_batch<kBaseParameters>(517, 1, s.q.data(), s.qd.data(),
                                                          s.qdd.data(), s.tau.data(), theta);
    CHECK(r0 <= 1e-26 * tau_norm);  // rounding only: |r| ~ 1e-13 |tau|
    // A wrong parameter vector: its residual sum from the samples and from the normal
    // equations (c - 2 theta' b + theta' A theta) agree.
    ParameterVector<double, kBaseParameters> wrong = theta;
    wrong(0) *= 1.3;
    wrong(3) -= 2.0;
    NormalEquations<double, kBaseParameters> ne;
    add_samples_batch<kBaseParameters>(ne, 517, 1, s.q.data(), s.qd.data(), s.qdd.data(),
                                       s.tau.data());
    const double r = residual_sum_batch<kBaseParameters>(517, 1, s.q.data(), s.qd.data(),
                                                         s.qdd.data(), s.tau.data(), wrong);
    const double from_ne = ne.residual_sum(0, wrong) + ne.residual_sum(1, wrong);
    CHECK(r > 1e-3 * tau_norm);
    CHECK(std::fabs(r - from_ne) <= 1e-9 * r);
  }
}
