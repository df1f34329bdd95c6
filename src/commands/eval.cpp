// exoleg eval: the model's terms at one state (M, c, G, friction, acceleration, energy).
#include <iomanip>
#include <memory>
#include <ostream>
#include <string>

#include "common/cli.hpp"
#include "io/json.hpp"

namespace exoleg::cli {
namespace {

/// The terms of the dynamics at one state, for N links (the 2-link model's or the chain's).
template <int N>
struct Terms {
  Eigen::Matrix<double, N, N> M;
  Eigen::Matrix<double, N, 1> coriolis, gravity, friction, acceleration;
  double kinetic = 0, potential = 0;
};

/// The terms of `leg` (coefficients or a chain: the same function names) at state x.
template <int N, class Leg>
Terms<N> terms(const Leg& leg, const Eigen::Matrix<double, 2 * N, 1>& x,
               const Eigen::Matrix<double, N, 1>& tau) {
  const Eigen::Matrix<double, N, 1> q = angles(x);
  const Eigen::Matrix<double, N, 1> qd = velocities(x);
  return Terms<N>{mass_matrix(leg, q),
                  coriolis(leg, q, qd),
                  gravity(leg, q),
                  friction(leg, qd),
                  forward_dynamics(leg, q, qd, tau),
                  kinetic_energy(leg, q, qd),
                  potential_energy(leg, q)};
}

/// The one output of eval: JSON, or the text with the state's and torque's labels.
template <int N>
void report(const Terms<N>& t, const Eigen::Matrix<double, 2 * N, 1>& x,
            const Eigen::Matrix<double, N, 1>& tau, bool json, const char* state_label,
            const char* torque_label, std::ostream& out) {
  if (json) {
    const nlohmann::json j = {{"M", matrix_json(t.M)},
                              {"coriolis", vector_json(t.coriolis)},
                              {"gravity", vector_json(t.gravity)},
                              {"friction", vector_json(t.friction)},
                              {"acceleration", vector_json(t.acceleration)},
                              {"energy", {{"kinetic", t.kinetic}, {"potential", t.potential}}}};
    out << j.dump(2) << "\n";
    return;
  }
  const Eigen::IOFormat fmt(6, 0, ", ", "\n", "    [", "]");
  out << std::setprecision(6);
  out << state_label << x.transpose() << "   [rad, rad/s]\n";
  out << torque_label << tau.transpose() << "   [N m]\n";
  out << "M(q) [kg m^2] =\n" << t.M.format(fmt) << "\n";
  out << "coriolis c(q, qd) [N m]  = " << t.coriolis.transpose() << "\n";
  out << "gravity G(q) [N m]       = " << t.gravity.transpose() << "\n";
  out << "friction B qd [N m]      = " << t.friction.transpose() << "\n";
  out << "acceleration qdd [rad/s^2] = " << t.acceleration.transpose() << "\n";
  out << "energy: kinetic " << t.kinetic << " J, potential " << t.potential << " J\n";
}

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
  report<3>(terms<3>(c, x, tau), x, tau, json, "state  [t1 w1 t2 w2 t3 w3] = ",
            "torque [tau1 tau2 tau3]    = ", out);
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
      // The 2-link eval needs only the coefficients: a prior given beside them would be
      // silently unused. The 3-link leg is realized on one (the file's "subject" or these).
      if (!args->three_links() && args->has_coefficients() &&
          (!args->height.empty() || !args->mass.empty())) {
        throw UsageError(std::string(args->height.empty() ? "--mass" : "--height") +
                         " excludes --coefficients (eval of a 2-link leg uses the coefficients "
                         "alone)");
      }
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
      report<2>(terms<2>(m, x, tau), x, tau, *json, "state  [t1 w1 t2 w2] = ",
                "torque [tau1 tau2]   = ", out);
    };
  });
}

}  // namespace exoleg::cli
