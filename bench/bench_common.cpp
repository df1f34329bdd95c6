// exoleg benchmarks: shared model, samples, reference and the cross-check registry.
#include "bench_common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

namespace exoleg::bench {

LegModel<double> paper_model() { return make_leg_model<double>(Subject<double>{1.90, 90.0}); }

const std::vector<Sample>& samples() {
  static const std::vector<Sample> s = [] {
    std::vector<Sample> out;
    std::mt19937 rng(20170620u);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    std::uniform_real_distribution<double> speed(-10.0, 10.0);
    std::uniform_real_distribution<double> torque(-15.0, 15.0);
    for (int i = 0; i < 64; ++i) {
      Sample x;
      x.q = {angle(rng), angle(rng)};
      x.qd = {speed(rng), speed(rng)};
      x.tau = {torque(rng), torque(rng)};
      out.push_back(x);
    }
    return out;
  }();
  return s;
}

LegChain<double, 3> paper_leg3() {
  return try_make_leg_chain3(Subject<double>{1.90, 90.0}).value();
}

const std::vector<Sample3>& samples3() {
  static const std::vector<Sample3> s = [] {
    std::vector<Sample3> out;
    std::mt19937 rng(20171231u);
    std::uniform_real_distribution<double> angle(-kPi, kPi);
    std::uniform_real_distribution<double> speed(-10.0, 10.0);
    std::uniform_real_distribution<double> torque(-15.0, 15.0);
    for (int i = 0; i < 64; ++i) {
      Sample3 x;
      for (Eigen::Index j = 0; j < 3; ++j) {
        x.q(j) = angle(rng);
        x.qd(j) = speed(rng);
        x.tau(j) = torque(rng);
      }
      out.push_back(x);
    }
    return out;
  }();
  return s;
}

State<double> rk4_release(const LegModel<double>& m, double duration, double h) {
  const auto f = [&m](double /*t*/, const State<double>& x, const Vector2<double>& u) noexcept {
    return state_derivative(m, x, u);
  };
  const int steps = static_cast<int>(std::lround(duration / h));
  return rk4_integrate(f, 0.0, release_state(), Vector2<double>::Zero().eval(), h, steps);
}

// The smoke run (CI, ctest in Debug) takes h = 1e-4 s: 10^5 steps, still below 1e-13 from the
// h = 1e-5 reference (RK4's error scales as h^4), which the full run uses.
const State<double>& release_reference() {
  static const State<double> ref =
      rk4_release(paper_model(), kReleaseEnd, options().smoke ? 1e-4 : 1e-5);
  return ref;
}

double release_error(const State<double>& x) {
  return (x - release_reference()).cwiseAbs().maxCoeff();
}

Options& options() {
  static Options o;
  return o;
}

void check_failed(const std::string& what) {
  std::fprintf(stderr, "exoleg_bench: cross-check FAILED: %s\n", what.c_str());
  std::fflush(stderr);
  std::exit(4);
}

void check_close(const std::string& what, const double* a, const double* b, int n, double tol) {
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    const double scale = std::max({1.0, std::abs(a[i]), std::abs(b[i])});
    const double d = std::abs(a[i] - b[i]) / scale;
    if (!(d <= tol)) {  // also catches NaN
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "%s: component %d: exoleg %.17g vs peer %.17g (rel %.3g > %.3g)", what.c_str(),
                    i, a[i], b[i], d, tol);
      check_failed(buf);
    }
    worst = std::max(worst, d);
  }
  (void)worst;
}

namespace {
struct Check {
  const char* name;
  CheckFn fn;
};
std::vector<Check>& checks() {
  static std::vector<Check> c;
  return c;
}
}  // namespace

int register_check(const char* name, CheckFn fn) {
  checks().push_back({name, fn});
  return static_cast<int>(checks().size());
}

void run_checks() {
  for (const Check& c : checks()) {
    c.fn();
    std::fprintf(stderr, "exoleg_bench: cross-check passed: %s\n", c.name);
  }
}

namespace {
struct Profile {
  const char* name;
  ProfileFn fn;
};
std::vector<Profile>& profiles() {
  static std::vector<Profile> p;
  return p;
}
}  // namespace

int register_profile(const char* name, ProfileFn fn) {
  profiles().push_back({name, fn});
  return static_cast<int>(profiles().size());
}

bool run_profile(const std::string& name, long n) {
  for (const Profile& p : profiles()) {
    if (name == p.name) {
      p.fn(n);
      return true;
    }
  }
  std::fprintf(stderr, "exoleg_bench: no profile named %s; known:", name.c_str());
  for (const Profile& p : profiles()) std::fprintf(stderr, " %s", p.name);
  std::fprintf(stderr, "\n");
  return false;
}

}  // namespace exoleg::bench
