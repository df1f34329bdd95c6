// exoleg_bench: the desktop benchmark executable (Google Benchmark).
//
//   exoleg_bench [--smoke] [--write-model FILE] [--profile NAME N] [--benchmark_* options]
//
// --smoke        short grids (CI); --write-model writes the model's coefficients, the sample
//                states with exoleg's accelerations and the release reference as JSON for the
//                scipy peer (scripts/bench_scipy.py), then exits; --profile runs N calls of
//                one operation (for valgrind --tool=callgrind instruction counts) and exits.
// Every peer's cross-check runs before any timing; a mismatch exits with status 4.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "bench_control.hpp"
#include "bench_register.hpp"
#include "exoleg/core/isa.hpp"

namespace {

int write_model(const std::string& path) {
  using namespace exoleg;
  using exoleg::bench::paper_model;
  const LegModel<double> m = paper_model();
  const DynamicsCoefficients<double> k = coefficients(m);
  nlohmann::json j;
  j["subject"] = {{"height", 1.90}, {"mass", 90.0}};
  j["coefficients"] = {{"k1", k.k1}, {"k2", k.k2}, {"k3", k.k3}, {"k4", k.k4},
                       {"k5", k.k5}, {"h", k.h},   {"g1", k.g1}, {"g2", k.g2}};
  j["friction"] = {m.friction(0), m.friction(1)};
  nlohmann::json s = nlohmann::json::array();
  for (const bench::Sample& x : bench::samples()) {
    const Vector2<double> a = forward_dynamics(m, x.q, x.qd, x.tau);
    s.push_back({{"x", {x.q(0), x.qd(0), x.q(1), x.qd(1)}},
                 {"u", {x.tau(0), x.tau(1)}},
                 {"qdd", {a(0), a(1)}}});
  }
  j["samples"] = s;
  const State<double>& ref = bench::release_reference();
  j["release"] = {{"t_end", bench::kReleaseEnd},
                  {"x0", {0.0, 0.0, 0.0, 0.0}},
                  {"reference", {ref(0), ref(1), ref(2), ref(3)}},
                  {"reference_method",
                   bench::options().smoke ? "exoleg RK4, h = 1e-4 s" : "exoleg RK4, h = 1e-5 s"}};
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << j.dump(2) << '\n';
    if (!out) {
      std::fprintf(stderr, "exoleg_bench: cannot write %s\n", tmp.c_str());
      return 3;
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::fprintf(stderr, "exoleg_bench: cannot rename %s to %s\n", tmp.c_str(), path.c_str());
    return 3;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> rest;
  std::string model_out;
  std::string profile;
  long profile_n = 0;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--smoke") == 0) {
      exoleg::bench::options().smoke = true;
    } else if (std::strcmp(argv[i], "--write-model") == 0) {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "exoleg_bench: --write-model needs a file name\n");
        return 2;
      }
      model_out = argv[++i];
    } else if (std::strcmp(argv[i], "--profile") == 0) {
      if (i + 2 >= argc || (profile_n = std::atol(argv[i + 2])) <= 0) {
        std::fprintf(stderr, "exoleg_bench: --profile needs a name and a positive count\n");
        return 2;
      }
      profile = argv[i + 1];
      i += 2;
    } else {
      rest.push_back(argv[i]);
    }
  }
  if (!model_out.empty()) return write_model(model_out);

  exoleg::bench::register_core_benchmarks();
  exoleg::bench::register_control_benchmarks();
  exoleg::bench::register_dopri_benchmarks();
#ifdef EXOLEG_BENCH_WITH_ODEINT
  exoleg::bench::register_odeint_benchmarks();
#endif
#ifdef EXOLEG_BENCH_WITH_PINOCCHIO
  exoleg::bench::register_pinocchio_benchmarks();
#endif
#ifdef EXOLEG_BENCH_WITH_MUJOCO
  exoleg::bench::register_mujoco_benchmarks();
#endif
#ifdef EXOLEG_BENCH_WITH_CVODE
  exoleg::bench::register_cvode_benchmarks();
#endif
  if (!profile.empty()) return exoleg::bench::run_profile(profile, profile_n) ? 0 : 2;

  int rest_argc = static_cast<int>(rest.size());
  benchmark::Initialize(&rest_argc, rest.data());
  // The ISA the batches run on (core/isa.hpp), for the report's machine description.
  benchmark::AddCustomContext("exoleg_simd_isa", exoleg::to_string(exoleg::simd_isa()));
  if (benchmark::ReportUnrecognizedArguments(rest_argc, rest.data())) return 2;
  exoleg::bench::run_checks();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
