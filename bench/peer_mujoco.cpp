// Peer: MuJoCo 4.0.1 (C API from the PyPI wheel: include/ and libmujoco.so) on the identical
// model in MJCF: two hinges, explicit inertials, no geoms, contacts off, RK4 at 1 ms, joint
// damping = exoleg's viscous friction. The motion is in the x-z plane with gravity along -z;
// the hinge axes are -y so that a positive angle turns +x towards +z, exoleg's convention
// (theta1 absolute from the horizontal, theta2 relative). Torques enter as qfrc_applied.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <cstdio>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "bench_register.hpp"
#include "exoleg/dynamics/kernel.hpp"
#include "exoleg/sim/kernel_rk4.hpp"

namespace exoleg::bench {
namespace {

std::string mjcf(const LegModel<double>& m) {
  auto inertial = [](const Link<double>& l) {
    char buf[256];
    // Only Iyy acts about the hinge axis; the other two keep the inertia physical.
    std::snprintf(buf, sizeof buf,
                  "<inertial pos=\"%.17g 0 0\" mass=\"%.17g\" diaginertia=\"%.17g %.17g %.17g\"/>",
                  l.com, l.mass, l.inertia, l.inertia, l.inertia);
    return std::string(buf);
  };
  char head[512];
  std::snprintf(head, sizeof head,
                "<mujoco model=\"exoleg\"><compiler angle=\"radian\" inertiafromgeom=\"false\"/>"
                "<option timestep=\"0.001\" integrator=\"RK4\" gravity=\"0 0 %.17g\">"
                "<flag contact=\"disable\"/></option><worldbody>",
                -m.gravity);
  char knee[160];
  std::snprintf(knee, sizeof knee,
                "<body name=\"shank\"><joint name=\"knee\" type=\"hinge\" axis=\"0 -1 0\" "
                "damping=\"%.17g\"/>",
                m.friction(0));
  char ankle[200];
  std::snprintf(ankle, sizeof ankle,
                "<body name=\"foot\" pos=\"%.17g 0 0\"><joint name=\"ankle\" type=\"hinge\" "
                "axis=\"0 -1 0\" damping=\"%.17g\"/>",
                m.shank.length, m.friction(1));
  return std::string(head) + knee + inertial(m.shank) + ankle + inertial(m.foot) +
         "</body></body></worldbody></mujoco>";
}

struct Peer {
  LegModel<double> leg = paper_model();
  mjModel* model = nullptr;
  mjData* data = nullptr;

  Peer() {
    char error[1000] = "";
    mjSpec* spec = mj_parseXMLString(mjcf(leg).c_str(), nullptr, error, sizeof error);
    if (spec == nullptr) check_failed(std::string("MuJoCo cannot parse the MJCF: ") + error);
    model = mj_compile(spec, nullptr);
    mj_deleteSpec(spec);
    if (model == nullptr) check_failed("MuJoCo cannot compile the MJCF model");
    if (model->nq != 2 || model->nv != 2) check_failed("MuJoCo model is not 2-DOF");
    data = mj_makeData(model);
  }
  ~Peer() {
    mj_deleteData(data);
    mj_deleteModel(model);
  }
  Peer(const Peer&) = delete;
  Peer& operator=(const Peer&) = delete;

  void load(const Sample& s) {
    data->time = 0.0;
    data->qpos[0] = s.q(0);
    data->qpos[1] = s.q(1);
    data->qvel[0] = s.qd(0);
    data->qvel[1] = s.qd(1);
    data->qfrc_applied[0] = s.tau(0);
    data->qfrc_applied[1] = s.tau(1);
  }
};

void check_mujoco() {
  Peer p;
  for (const Sample& s : samples()) {
    p.load(s);
    mj_forward(p.model, p.data);
    const Vector2<double> ours = forward_dynamics(p.leg, s.q, s.qd, s.tau);
    check_close("MuJoCo mj_forward qacc vs exoleg forward_dynamics", ours.data(), p.data->qacc, 2,
                1e-9);
    const auto f = [&p](double /*t*/, const State<double>& x, const Vector2<double>& u) noexcept {
      return state_derivative(p.leg, x, u);
    };
    const State<double> next = rk4_step(f, 0.0, make_state(s.q, s.qd), s.tau, 1e-3);
    p.load(s);
    mj_step(p.model, p.data);
    const double theirs[4] = {p.data->qpos[0], p.data->qvel[0], p.data->qpos[1], p.data->qvel[1]};
    check_close("MuJoCo mj_step (RK4, 1 ms) vs exoleg rk4_step", next.data(), theirs, 4, 1e-9);
    // The step that is timed: DynamicsKernel<double>::rk4_step (exoleg/rk4_step/double).
    const State<double> kern =
        exoleg::rk4_step(DynamicsKernel<double>::make(p.leg), make_state(s.q, s.qd), s.tau, 1e-3);
    check_close("MuJoCo mj_step (RK4, 1 ms) vs exoleg DynamicsKernel rk4_step", kern.data(), theirs,
                4, 1e-9);
  }
}

template <class Op>
void run_mujoco(benchmark::State& st, Op op) {
  Peer p;
  const std::vector<Sample>& s = samples();
  std::size_t i = 0;
  for (auto _ : st) {
    p.load(s[i]);
    op(p);
    benchmark::DoNotOptimize(p.data->qacc[0]);
    benchmark::ClobberMemory();
    i = next_sample(i, s.size());
  }
}

void bm_mj_forward(benchmark::State& st) {
  run_mujoco(st, [](Peer& p) { mj_forward(p.model, p.data); });
}
void bm_mj_step(benchmark::State& st) {
  run_mujoco(st, [](Peer& p) { mj_step(p.model, p.data); });
}

void profile_mj_step(long n) {
  Peer p;
  const std::vector<Sample>& s = samples();
  for (long k = 0; k < n; ++k) {
    p.load(s[static_cast<std::size_t>(k) % s.size()]);
    mj_step(p.model, p.data);
    benchmark::DoNotOptimize(p.data->qacc[0]);
    benchmark::ClobberMemory();
  }
}

}  // namespace

void register_mujoco_benchmarks() {
  register_profile("mujoco_mj_step", profile_mj_step);
  register_check("MuJoCo 4.0.1 mj_forward and mj_step (RK4)", check_mujoco);
  benchmark::RegisterBenchmark("mujoco/mj_forward/double", bm_mj_forward);
  benchmark::RegisterBenchmark("mujoco/mj_step_rk4/double", bm_mj_step);
}

}  // namespace exoleg::bench
