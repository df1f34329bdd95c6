// exoleg benchmarks: shared model, samples, reference and the cross-check registry.
#include "bench_common.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

namespace exoleg::bench {

LegModel<double> paper_model() { return make_leg_model<double>(Subject<double>{1.90, 90.0}); }

namespace {
/// 64 random (q, qd, tau) of N joints (angles in one turn, speeds up to 10 rad/s, torques up to
/// 15 N m) from a fixed seed, as Sample (N = 2) or Sample3 (N = 3).
template <class SampleT, int N>
std::vector<SampleT> random_samples(unsigned seed) {
  std::vector<SampleT> out;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::uniform_real_distribution<double> speed(-10.0, 10.0);
  std::uniform_real_distribution<double> torque(-15.0, 15.0);
  for (int i = 0; i < 64; ++i) {
    SampleT x;
    // Drawn in this order (every angle, every speed, every torque), as the 2-link samples
    // always were: the same 64 states as before.
    for (Eigen::Index j = 0; j < N; ++j) x.q(j) = angle(rng);
    for (Eigen::Index j = 0; j < N; ++j) x.qd(j) = speed(rng);
    for (Eigen::Index j = 0; j < N; ++j) x.tau(j) = torque(rng);
    out.push_back(x);
  }
  return out;
}
}  // namespace

const std::vector<Sample>& samples() {
  static const std::vector<Sample> s = random_samples<Sample, 2>(20170620u);
  return s;
}

LegChain<double, 3> paper_leg3() {
  return try_make_leg_chain3(Subject<double>{1.90, 90.0}).value();
}

const std::vector<Sample3>& samples3() {
  static const std::vector<Sample3> s = random_samples<Sample3, 3>(20171231u);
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
