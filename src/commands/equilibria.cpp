// exoleg equilibria: every static equilibrium G(q) = tau for constant torques, its stability,
// and the ankle torque beyond which none exists (include/exoleg/linear/equilibria.hpp).
#include <cstdio>
#include <iomanip>
#include <memory>
#include <ostream>

#include "commands/lin_common.hpp"
#include "io/json.hpp"

namespace exoleg::cli {

namespace lin {

std::string complex_text(const std::complex<double>& z) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g %c %.6gi", z.real(), z.imag() < 0 ? '-' : '+',
                std::abs(z.imag()));
  return buf;
}

void throw_no_equilibrium(const Error& e, const std::string& option) {
  const std::string f = e.field;
  const std::string which = f == "ankle_torque" ? "ankle" : (f == "hip_torque" ? "hip" : "knee");
  Error named = e;
  const std::string field = option + " (" + which + ")";
  named.field = field.c_str();
  std::string why = which == "ankle"
                        ? "beyond it the foot turns over: no static equilibrium"
                        : (which == "hip" ? "beyond it the thigh turns over: no static equilibrium"
                                          : "beyond it the shank turns over: no static equilibrium");
  if (e.code == Errc::not_finite) why = "not a finite torque";
  throw UsageError(to_string(named) + " (" + why + ")");
}

}  // namespace lin

namespace {
/// The equilibria of N joints as JSON or text; the ankle torques with an equilibrium are
/// [ankle_min, ankle_max] [N m] (at this knee torque for two joints).
template <int N>
void report(const Equilibria<double, N>& eq, const Eigen::Matrix<double, N, 1>& tau, bool json,
            double ankle_min, double ankle_max, std::ostream& out) {
  if (json) {
    nlohmann::json list = nlohmann::json::array();
    for (int i = 0; i < eq.count; ++i) {
      const Equilibrium<double, N>& e = eq.branch[static_cast<std::size_t>(i)];
      list.push_back({{"angles", vector_json(e.angles)},
                      {"stable", e.stable},
                      {"eigenvalues", complex_json(e.eigenvalues)}});
    }
    const nlohmann::json j = {
        {"torque", vector_json(tau)}, {"equilibria", list}, {"max_ankle_torque", ankle_max}};
    out << j.dump(2) << "\n";
    return;
  }
  const double deg = kDegPerRad;
  out << std::setprecision(6);
  out << (N == 2 ? "torque [tau1 tau2] = " : "torque [tau1 tau2 tau3] = ") << tau.transpose()
      << " N m\n";
  out << eq.count << " static equilibria G(q) = tau (angles in (-180, 180] deg):\n";
  for (int i = 0; i < eq.count; ++i) {
    const Equilibrium<double, N>& e = eq.branch[static_cast<std::size_t>(i)];
    out << " ";
    for (int j = 0; j < N; ++j) {
      out << (j == 0 ? " " : ", ") << "theta" << j + 1 << " = " << std::setw(10) << e.angles(j)
          << " rad (" << std::setw(9) << e.angles(j) * deg << " deg)";
    }
    out << "  " << (e.stable ? "STABLE" : "unstable") << "\n    eigenvalues [1/s]:";
    for (int k = 0; k < 2 * N; ++k) out << "  " << lin::complex_text(e.eigenvalues(k));
    out << "\n";
  }
  out << "static equilibria exist for ankle torques in [" << ankle_min << ", " << ankle_max
      << "] N m " << (N == 2 ? "at this knee torque" : "(the foot's m3 d3 g)")
      << " (max ankle torque " << ankle_max << " N m)\n";
}
}  // namespace

void add_equilibria_command(CLI::App& app, Action& action) {
  auto* sub = app.add_subcommand(
      "equilibria",
      "Static equilibria G(q) = tau for constant torques (all branches in one turn of each "
      "joint), their stability from eig(A), and the largest ankle torque with an equilibrium");
  auto args = std::make_shared<ModelArgs>();
  auto torque = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  args->add_to(*sub);
  args->add_links_to(*sub);
  sub->add_option("--torque", *torque,
                  "tau1,tau2 constant knee and ankle torque [N m] (with --links 3: "
                  "tau1,tau2,tau3, hip, knee and ankle)")
      ->required();
  sub->add_flag("--json", *json, "One JSON object on stdout (SI units, radians)");
  sub->callback([&action, args, torque, json] {
    action = [args, torque, json](std::ostream& out) {
      if (args->three_links()) {
        const LegChain<double, 3> c = args->chain3();
        const Eigen::Vector3d tau = parse_fixed_vector<3>(
            *torque, "--torque", "tau1,tau2,tau3 in N m with --links 3");
        const Result<Equilibria<double, 3>> r = try_equilibria(c, tau);
        if (!r.ok()) lin::throw_no_equilibrium(r.error(), "--torque");
        const double g3 = coefficients(c).g3;
        report<3>(r.value(), tau, *json, -g3, g3, out);
        return;
      }
      const LegModeld m = args->model();
      const Eigen::Vector2d tau = parse_vector2(*torque, "--torque", "tau1,tau2 in N m");
      const Result<Equilibria<double>> r = try_equilibria(m, tau);
      if (!r.ok()) lin::throw_no_equilibrium(r.error(), "--torque");
      const AnkleTorqueRange<double> range = ankle_torque_range(m, tau(0));
      report<2>(r.value(), tau, *json, range.min, range.max, out);
    };
  });
}

}  // namespace exoleg::cli
