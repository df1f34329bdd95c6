// exoleg eval: the model's terms at one state (M, c, G, friction, acceleration, energy).
#include <iomanip>
#include <memory>
#include <ostream>

#include "common/cli.hpp"
#include "io/json.hpp"

namespace exoleg::cli {
namespace {

/// eval --links 3: the 3-link leg's terms (dynamics/chain.hpp) at one state.
void run3(const ModelArgs& args, const std::string& state, const std::string& torque, bool json,
          std::ostream& out) {
  const LegChain<double, 3> c = args.chain3();
  const JointState<double, 3> x = parse_fixed_vector<6>(
      state, "--state", "theta1,omega1,theta2,omega2,theta3,omega3 with --links 3");
  const Eigen::Vector3d tau =
      torque.empty()
          ? Eigen::Vector3d::Zero().eval()
          : parse_fixed_vector<3>(torque, "--torque", "tau1,tau2,tau3 in N m with --links 3");
  const Eigen::Vector3d q = angles(x);
  const Eigen::Vector3d qd = velocities(x);
  const Eigen::Matrix3d M = mass_matrix(c, q);
  const Eigen::Vector3d cor = coriolis(c, q, qd);
  const Eigen::Vector3d G = gravity(c, q);
  const Eigen::Vector3d F = friction(c, qd);
  const Eigen::Vector3d qdd = forward_dynamics(c, q, qd, tau);
  const double T = kinetic_energy(c, q, qd);
  const double V = potential_energy(c, q);
  if (json) {
    const nlohmann::json j = {{"M", matrix_json(M)},
                              {"coriolis", vector_json(cor)},
                              {"gravity", vector_json(G)},
                              {"friction", vector_json(F)},
                              {"acceleration", vector_json(qdd)},
                              {"energy", {{"kinetic", T}, {"potential", V}}}};
    out << j.dump(2) << "\n";
    return;
  }
  const Eigen::IOFormat fmt(6, 0, ", ", "\n", "    [", "]");
  out << std::setprecision(6);
  out << "state  [t1 w1 t2 w2 t3 w3] = " << x.transpose() << "   [rad, rad/s]\n";
  out << "torque [tau1 tau2 tau3]    = " << tau.transpose() << "   [N m] (hip, knee, ankle)\n";
  out << "M(q) [kg m^2] =\n" << M.format(fmt) << "\n";
  out << "coriolis c(q, qd) [N m]  = " << cor.transpose() << "\n";
  out << "gravity G(q) [N m]       = " << G.transpose() << "\n";
  out << "friction B qd [N m]      = " << F.transpose() << "\n";
  out << "acceleration qdd [rad/s^2] = " << qdd.transpose() << "\n";
  out << "energy: kinetic " << T << " J, potential " << V << " J\n";
}

}  // namespace

void add_eval_command(CLI::App& app, Action& action) {
  auto* sub = app.add_subcommand(
      "eval", "The model at one state: M(q), c(q, qd), G(q), friction, forward dynamics, energy");
  auto args = std::make_shared<ModelArgs>();
  auto state = std::make_shared<std::string>();
  auto torque = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  args->add_to(*sub);
  args->add_links_to(*sub);
  // eval needs only the coefficients: a prior given beside them would be silently unused.
  sub->get_option("--coefficients")
      ->excludes(sub->get_option("--height"))
      ->excludes(sub->get_option("--mass"));
  sub->add_option("--state", *state,
                  "theta1,omega1,theta2,omega2 [rad, rad/s, rad, rad/s], e.g. -1.5708,0,0,0 "
                  "(with --links 3: theta1,omega1,theta2,omega2,theta3,omega3)")
      ->required();
  sub->add_option("--torque", *torque,
                  "tau1,tau2 knee and ankle torque [N m] (default 0,0; with --links 3: "
                  "tau1,tau2,tau3 hip, knee and ankle, default 0,0,0)");
  sub->add_flag("--json", *json, "One JSON object on stdout (SI units)");
  sub->callback([&action, args, state, torque, json] {
    action = [args, state, torque, json](std::ostream& out) {
      if (args->three_links()) {
        run3(*args, *state, *torque, *json, out);
        return;
      }
      // The coefficients of the subject's model, or identified ones (--coefficients FILE).
      const DynamicsCoefficients<double> m = args->coefficients();
      const Eigen::Vector4d x = parse_vector4(*state, "--state", "theta1,omega1,theta2,omega2");
      const Eigen::Vector2d tau = torque->empty()
                                      ? Eigen::Vector2d::Zero().eval()
                                      : parse_vector2(*torque, "--torque", "tau1,tau2 in N m");
      const Eigen::Vector2d q = angles<double>(x);
      const Eigen::Vector2d qd = velocities<double>(x);
      const Eigen::Matrix2d M = mass_matrix(m, q);
      const Eigen::Vector2d c = coriolis(m, q, qd);
      const Eigen::Vector2d G = gravity(m, q);
      const Eigen::Vector2d F = friction(m, qd);
      const Eigen::Vector2d qdd = forward_dynamics(m, q, qd, tau);
      const double T = kinetic_energy(m, q, qd);
      const double V = potential_energy(m, q);
      if (*json) {
        const nlohmann::json j = {{"M", matrix_json(M)},
                                  {"coriolis", vector_json(c)},
                                  {"gravity", vector_json(G)},
                                  {"friction", vector_json(F)},
                                  {"acceleration", vector_json(qdd)},
                                  {"energy", {{"kinetic", T}, {"potential", V}}}};
        out << j.dump(2) << "\n";
        return;
      }
      const Eigen::IOFormat fmt(6, 0, ", ", "\n", "    [", "]");
      out << std::setprecision(6);
      out << "state  [t1 w1 t2 w2] = " << x.transpose() << "   [rad, rad/s]\n";
      out << "torque [tau1 tau2]   = " << tau.transpose() << "   [N m]\n";
      out << "M(q) [kg m^2] =\n" << M.format(fmt) << "\n";
      out << "coriolis c(q, qd) [N m]  = " << c.transpose() << "\n";
      out << "gravity G(q) [N m]       = " << G.transpose() << "\n";
      out << "friction B qd [N m]      = " << F.transpose() << "\n";
      out << "acceleration qdd [rad/s^2] = " << qdd.transpose() << "\n";
      out << "energy: kinetic " << T << " J, potential " << V << " J\n";
    };
  });
}

}  // namespace exoleg::cli
