// exoleg benchmarks: the CVODE backend (exoleg::cvode, SUNDIALS 6.4) on the paper's 10 s
// release, BDF and Adams with the analytic Jacobian, rtol = atol = tol: work-precision and cost
// against simulated duration. Each run is one call of exoleg::simulate with a single output
// at the end time, so the timing includes CVODE's set-up, as a user of the API pays it.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "bench_common.hpp"
#include "bench_register.hpp"
#include "exoleg/sim/cvode.hpp"
#include "exoleg/sim/simulate.hpp"

namespace exoleg::bench {
namespace {

Simulation<double> cvode_release(const LegModel<double>& m, CvodeMethod method, double tol,
                                 double duration) {
  CvodeOptions o;
  o.method = method;
  o.rtol = tol;
  o.atol = tol;
  o.max_steps = 10000000;
  return simulate(m, release_problem(duration), o);
}

const char* method_name(CvodeMethod method) { return method == CvodeMethod::bdf ? "bdf" : "adams"; }

void check_cvode() {
  const LegModel<double> m = paper_model();
  for (CvodeMethod method : {CvodeMethod::bdf, CvodeMethod::adams}) {
    const Simulation<double> s = cvode_release(m, method, 1e-10, kReleaseEnd);
    if (!s.ok()) {
      check_failed(std::string("CVODE ") + method_name(method) + " failed: " + s.failure.flag_name +
                   " " + s.failure.message);
    }
    // CVODE's error at rtol 1e-10 stays well below 1e-6 on this problem; RK4 at 1e-5 agrees.
    check_close(std::string("CVODE ") + method_name(method) +
                    " (rtol 1e-10) vs the RK4 h=1e-5 reference at t=10 s",
                release_reference().data(), s.trajectory.state.back().data(), 4, 1e-6);
  }
}

void bm_cvode_release(benchmark::State& st, CvodeMethod method, double tol, double duration) {
  const std::optional<Simulation<double>> s =
      time_release(st, duration, "CVODE failed: ", [&](const LegModel<double>& m) {
        return cvode_release(m, method, tol, duration);
      });
  if (s) st.counters["jac_evals"] = static_cast<double>(s->stats.jacobian_evals);
}

template <CvodeMethod Method>
void profile_cvode(long n) {
  profile_releases(n, [](const LegModel<double>& m) {
    return cvode_release(m, Method, 1e-8, kReleaseEnd);
  });
}

}  // namespace

void register_cvode_benchmarks() {
  register_check("exoleg CVODE BDF and Adams against the reference", check_cvode);
  register_profile("exoleg_cvode_bdf_1e-8_release", profile_cvode<CvodeMethod::bdf>);
  register_profile("exoleg_cvode_adams_1e-8_release", profile_cvode<CvodeMethod::adams>);
  const std::vector<double> tols =
      options().smoke
          ? std::vector<double>{1e-6}
          : std::vector<double>{1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12};
  for (CvodeMethod method : {CvodeMethod::bdf, CvodeMethod::adams}) {
    for (double tol : tols) {
      benchmark::RegisterBenchmark(
          (std::string("wp/exoleg_cvode_") + method_name(method) + "/rtol=" + format_number(tol))
              .c_str(),
          bm_cvode_release, method, tol, kReleaseEnd)
          ->Unit(benchmark::kMicrosecond);
    }
  }
  for (double duration : {1.0, 10.0, 100.0}) {
    if (options().smoke && duration > 10.0) continue;
    benchmark::RegisterBenchmark(
        ("scaling/exoleg_cvode_bdf_1e-8/T=" + format_number(duration)).c_str(), bm_cvode_release,
        CvodeMethod::bdf, 1e-8, duration)
        ->Unit(benchmark::kMicrosecond);
  }
}

}  // namespace exoleg::bench
