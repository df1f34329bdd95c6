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
  const std::string which = std::string(e.field) == "ankle_torque" ? "ankle" : "knee";
  Error named = e;
  const std::string field = option + " (" + which + ")";
  named.field = field.c_str();
  std::string why = which == "ankle" ? "beyond m2 lc2 g the foot turns over: no static equilibrium"
                                     : "beyond it the shank turns over: no static equilibrium";
  if (e.code == Errc::not_finite) why = "not a finite torque";
  throw UsageError(to_string(named) + " (" + why + ")");
}

}  // namespace lin

void add_equilibria_command(CLI::App& app, Action& action) {
  auto* sub = app.add_subcommand(
      "equilibria",
      "Static equilibria G(q) = tau for constant torques (all branches in one turn of each "
      "joint), their stability from eig(A), and the largest ankle torque with an equilibrium");
  auto args = std::make_shared<ModelArgs>();
  auto torque = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  args->add_to(*sub);
  sub->add_option("--torque", *torque, "tau1,tau2 constant knee and ankle torque [N m]")
      ->required();
  sub->add_flag("--json", *json, "One JSON object on stdout (SI units, radians)");
  sub->callback([&action, args, torque, json] {
    action = [args, torque, json](std::ostream& out) {
      const LegModeld m = args->model();
      const Eigen::Vector2d tau = parse_vector2(*torque, "--torque", "tau1,tau2 in N m");
      const Result<Equilibria<double>> r = try_equilibria(m, tau);
      if (!r.ok()) lin::throw_no_equilibrium(r.error(), "--torque");
      const Equilibria<double>& eq = r.value();
      const AnkleTorqueRange<double> range = ankle_torque_range(m, tau(0));
      if (*json) {
        nlohmann::json list = nlohmann::json::array();
        for (int i = 0; i < eq.count; ++i) {
          const Equilibrium<double>& e = eq.branch[static_cast<std::size_t>(i)];
          list.push_back({{"angles", vector_json(e.angles)},
                          {"stable", e.stable},
                          {"eigenvalues", complex_json(e.eigenvalues)}});
        }
        const nlohmann::json j = {
            {"torque", vector_json(tau)}, {"equilibria", list}, {"max_ankle_torque", range.max}};
        out << j.dump(2) << "\n";
        return;
      }
      const double deg = kDegPerRad;
      out << std::setprecision(6);
      out << "torque [tau1 tau2] = " << tau.transpose() << " N m\n";
      out << eq.count << " static equilibria G(q) = tau (angles in (-180, 180] deg):\n";
      for (int i = 0; i < eq.count; ++i) {
        const Equilibrium<double>& e = eq.branch[static_cast<std::size_t>(i)];
        out << "  theta1 = " << std::setw(10) << e.angles(0) << " rad (" << std::setw(9)
            << e.angles(0) * deg << " deg), theta2 = " << std::setw(10) << e.angles(1) << " rad ("
            << std::setw(9) << e.angles(1) * deg << " deg)  " << (e.stable ? "STABLE" : "unstable")
            << "\n    eigenvalues [1/s]:";
        for (int k = 0; k < 4; ++k) out << "  " << lin::complex_text(e.eigenvalues(k));
        out << "\n";
      }
      out << "static equilibria exist for ankle torques in [" << range.min << ", " << range.max
          << "] N m at this knee torque (max ankle torque " << range.max << " N m)\n";
    };
  });
}

}  // namespace exoleg::cli
