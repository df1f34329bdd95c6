// Peer: Pinocchio 4.1 (C++, from the `pin` wheel) on the identical 2-link model, built in code
// with the same masses, centres of mass and inertias as exoleg's LegModel (and the 3-link leg,
// LegChain<double, 3>, the same way: pinocchio/aba3_*). The motion is in
// the x-y plane, both joints revolute about z (JointModelRZ), gravity (0, -g, 0): the same
// angles as exoleg (theta1 absolute from +x, theta2 relative). Pinocchio's algorithms have no
// viscous friction, so the benchmark passes tau - B qd, which is part of the timed work.
//
// This file is compiled without -march=native (the wheel's Eigen alignment differs) and in its
// own translation unit with Pinocchio's Boost, away from the Debian Boost of the odeint peer.
#include <benchmark/benchmark.h>

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody/data.hpp>
#include <pinocchio/multibody/model.hpp>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "bench_register.hpp"

namespace exoleg::bench {
namespace {

namespace pin = pinocchio;

pin::Model pinocchio_model(const LegModel<double>& m) {
  pin::Model model;
  model.gravity.linear(Eigen::Vector3d(0.0, -m.gravity, 0.0));
  auto inertia = [](const Link<double>& l) {
    // Rotational inertia about the centre of mass; only Izz acts in planar motion about z.
    const Eigen::Matrix3d I = Eigen::Vector3d(l.inertia, l.inertia, l.inertia).asDiagonal();
    return pin::Inertia(l.mass, Eigen::Vector3d(l.com, 0.0, 0.0), I);
  };
  const pin::JointIndex knee = model.addJoint(0, pin::JointModelRZ(), pin::SE3::Identity(), "knee");
  model.appendBodyToJoint(knee, inertia(m.shank), pin::SE3::Identity());
  const pin::JointIndex ankle = model.addJoint(
      knee, pin::JointModelRZ(),
      pin::SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(m.shank.length, 0, 0)), "ankle");
  model.appendBodyToJoint(ankle, inertia(m.foot), pin::SE3::Identity());
  return model;
}

/// The 3-link leg (hip, knee, ankle) in the same convention: three RZ joints, each at the end
/// of the previous link.
pin::Model pinocchio_model3(const LegChain<double, 3>& c) {
  pin::Model model;
  model.gravity.linear(Eigen::Vector3d(0.0, -c.gravity, 0.0));
  pin::JointIndex parent = 0;
  double offset = 0.0;
  const char* names[3] = {"hip", "knee", "ankle"};
  for (std::size_t i = 0; i < 3; ++i) {
    const Link<double>& l = c.links[i];
    const pin::JointIndex j = model.addJoint(
        parent, pin::JointModelRZ(),
        pin::SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(offset, 0, 0)), names[i]);
    const Eigen::Matrix3d I = Eigen::Vector3d(l.inertia, l.inertia, l.inertia).asDiagonal();
    model.appendBodyToJoint(j, pin::Inertia(l.mass, Eigen::Vector3d(l.com, 0.0, 0.0), I),
                            pin::SE3::Identity());
    parent = j;
    offset = l.length;
  }
  return model;
}

struct Peer3 {
  static const std::vector<Sample3>& cases() { return samples3(); }
  LegChain<double, 3> leg = paper_leg3();
  pin::Model model = pinocchio_model3(leg);
  pin::Data data{model};
  Eigen::VectorXd q = Eigen::VectorXd::Zero(3), v = Eigen::VectorXd::Zero(3),
                  tau = Eigen::VectorXd::Zero(3);

  void load(const Sample3& s) {
    q = s.q;
    v = s.qd;
    tau = s.tau - leg.friction.cwiseProduct(s.qd);
  }
  Eigen::Vector3d aba(pin::Convention c) { return pin::aba(model, data, q, v, tau, c); }
};

void check_pinocchio3() {
  Peer3 p;
  for (const Sample3& s : samples3()) {
    p.load(s);
    const JointVector<double, 3> ours = forward_dynamics(p.leg, s.q, s.qd, s.tau);
    const Eigen::Vector3d local = p.aba(pin::Convention::LOCAL);
    const Eigen::Vector3d world = p.aba(pin::Convention::WORLD);
    check_close("Pinocchio aba (LOCAL) vs exoleg's 3-link forward_dynamics", ours.data(),
                local.data(), 3, 1e-10);
    check_close("Pinocchio aba (WORLD) vs exoleg's 3-link forward_dynamics", ours.data(),
                world.data(), 3, 1e-10);
    const JointVector<double, 3> closed =
        forward_dynamics(coefficients(p.leg), s.q, s.qd, s.tau);
    check_close("Pinocchio aba (WORLD) vs exoleg's 3-link closed form (the timed call)",
                closed.data(), world.data(), 3, 1e-10);
  }
}


struct Peer {
  static const std::vector<Sample>& cases() { return samples(); }
  LegModel<double> leg = paper_model();
  pin::Model model = pinocchio_model(leg);
  pin::Data data{model};
  Eigen::VectorXd q = Eigen::VectorXd::Zero(2), v = Eigen::VectorXd::Zero(2),
                  tau = Eigen::VectorXd::Zero(2);

  void load(const Sample& s) {
    q << s.q(0), s.q(1);
    v << s.qd(0), s.qd(1);
    tau << s.tau(0) - leg.friction(0) * s.qd(0), s.tau(1) - leg.friction(1) * s.qd(1);
  }
  Eigen::Vector2d aba(pin::Convention c) { return pin::aba(model, data, q, v, tau, c); }
  Eigen::Vector2d crba_nle_solve() {
    pin::crba(model, data, q);
    pin::nonLinearEffects(model, data, q, v);
    // crba fills the upper triangle only; a fixed-size 2x2 Cholesky solves it.
    Eigen::Matrix2d M = data.M.topLeftCorner<2, 2>().selfadjointView<Eigen::Upper>();
    return M.llt().solve(Eigen::Vector2d(tau - data.nle));
  }
};

void check_pinocchio() {
  Peer p;
  for (const Sample& s : samples()) {
    p.load(s);
    const Vector2<double> ours = forward_dynamics(p.leg, s.q, s.qd, s.tau);
    const Eigen::Vector2d local = p.aba(pin::Convention::LOCAL);
    const Eigen::Vector2d world = p.aba(pin::Convention::WORLD);
    const Eigen::Vector2d crba = p.crba_nle_solve();
    check_close("Pinocchio aba (LOCAL) vs exoleg forward_dynamics", ours.data(), local.data(), 2,
                1e-10);
    check_close("Pinocchio aba (WORLD) vs exoleg forward_dynamics", ours.data(), world.data(), 2,
                1e-10);
    check_close("Pinocchio crba+nonLinearEffects+solve vs exoleg forward_dynamics", ours.data(),
                crba.data(), 2, 1e-10);
    // The call that is timed: forward_dynamics from the coefficients built once.
    const Vector2<double> timed = forward_dynamics(coefficients(p.leg), s.q, s.qd, s.tau);
    check_close("Pinocchio aba (WORLD) vs exoleg forward_dynamics(coefficients)", timed.data(),
                world.data(), 2, 1e-10);
    const Eigen::Matrix2d M = p.data.M.topLeftCorner<2, 2>().selfadjointView<Eigen::Upper>();
    const Matrix2<double> Mo = mass_matrix(p.leg, s.q);
    check_close("Pinocchio crba vs exoleg mass_matrix", Mo.data(), M.data(), 4, 1e-12);
  }
}

/// Times op(peer) over the peer's samples (Peer: the 2-link leg's, Peer3: the 3-link leg's).
template <class P, class Op>
void run_pinocchio(benchmark::State& st, Op op) {
  P p;
  const auto& s = P::cases();
  std::size_t i = 0;
  for (auto _ : st) {
    p.load(s[i]);
    auto a = op(p);
    benchmark::DoNotOptimize(a);
    benchmark::ClobberMemory();
    i = next_sample(i, s.size());
  }
}

void bm_aba3_local(benchmark::State& st) {
  run_pinocchio<Peer3>(st, [](Peer3& p) { return p.aba(pin::Convention::LOCAL); });
}
void bm_aba3_world(benchmark::State& st) {
  run_pinocchio<Peer3>(st, [](Peer3& p) { return p.aba(pin::Convention::WORLD); });
}

void bm_aba_local(benchmark::State& st) {
  run_pinocchio<Peer>(st, [](Peer& p) { return p.aba(pin::Convention::LOCAL); });
}
void bm_aba_world(benchmark::State& st) {
  run_pinocchio<Peer>(st, [](Peer& p) { return p.aba(pin::Convention::WORLD); });
}
void bm_crba_nle_solve(benchmark::State& st) {
  run_pinocchio<Peer>(st, [](Peer& p) { return p.crba_nle_solve(); });
}
void bm_crba(benchmark::State& st) {
  run_pinocchio<Peer>(st, [](Peer& p) {
    pin::crba(p.model, p.data, p.q);
    return Eigen::Vector2d(p.data.M(0, 0), p.data.M(0, 1));
  });
}

template <class Op>
void profile_pinocchio(long n, Op op) {
  Peer p;
  const std::vector<Sample>& s = samples();
  for (long k = 0; k < n; ++k) {
    p.load(s[static_cast<std::size_t>(k) % s.size()]);
    Eigen::Vector2d a = op(p);
    benchmark::DoNotOptimize(a);
    benchmark::ClobberMemory();
  }
}
void profile_aba_local(long n) {
  profile_pinocchio(n, [](Peer& p) { return p.aba(pin::Convention::LOCAL); });
}
void profile_aba_world(long n) {
  profile_pinocchio(n, [](Peer& p) { return p.aba(pin::Convention::WORLD); });
}

}  // namespace

void register_pinocchio_benchmarks() {
  register_profile("pinocchio_aba_local", profile_aba_local);
  register_profile("pinocchio_aba_world", profile_aba_world);
  register_check("Pinocchio 4.1 aba, crba, nonLinearEffects", check_pinocchio);
  register_check("Pinocchio 4.1 aba on the 3-link leg", check_pinocchio3);
  benchmark::RegisterBenchmark("pinocchio/aba3_local/double", bm_aba3_local);
  benchmark::RegisterBenchmark("pinocchio/aba3_world/double", bm_aba3_world);
  benchmark::RegisterBenchmark("pinocchio/aba_local/double", bm_aba_local);
  benchmark::RegisterBenchmark("pinocchio/aba_world/double", bm_aba_world);
  benchmark::RegisterBenchmark("pinocchio/crba_nle_solve/double", bm_crba_nle_solve);
  benchmark::RegisterBenchmark("pinocchio/crba/double", bm_crba);
}

}  // namespace exoleg::bench
