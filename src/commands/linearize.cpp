// exoleg linearize: the state-space model A, B, C, D at an operating point (exact Jacobian, or
// the paper-style approximation of eq. 24/31), with its modes, controllability and
// observability (include/exoleg/linear/linearize.hpp, analysis.hpp).
#include <iomanip>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "commands/lin_common.hpp"
#include "exoleg/linear/chain_jacobians.hpp"
#include "exoleg/linear/operating_point.hpp"
#include "io/json.hpp"

namespace exoleg::cli {

namespace {

struct LinearizeArgs {
  ModelArgs model;
  std::string state;
  std::string torque;
  std::string equilibrium_for;
  std::string paper_m11;
  std::string outputs = "angles";
  bool paper_style = false;
  bool json = false;
};

template <int NY>
StateSpace<double, NY> build(const LinearizeArgs& a, const LegModeld& m, std::string& kind) {
  OperatingPoint<double> p;
  if (a.paper_style) {
    p.kind = OperatingPointKind::paper_style;
    if (!a.paper_m11.empty()) p.paper_m11 = parse_number(a.paper_m11, "--paper-m11");
  } else if (!a.equilibrium_for.empty()) {
    p.kind = OperatingPointKind::equilibrium;
    p.torque = parse_vector2(a.equilibrium_for, "--equilibrium-for", "tau1,tau2 in N m");
  } else {
    if (!a.state.empty()) {
      p.state = parse_vector4(a.state, "--state", "theta1,omega1,theta2,omega2");
    }
    if (!a.torque.empty()) p.torque = parse_vector2(a.torque, "--torque", "tau1,tau2 in N m");
  }
  const Result<StateSpace<double, NY>> ss = try_linearize<NY>(m, p);
  if (!ss.ok()) {
    const Error& e = ss.error();
    if (p.kind == OperatingPointKind::equilibrium) {
      lin::throw_no_equilibrium(e, "--equilibrium-for");
    }
    Error named = e;
    named.field = "--paper-m11";
    throw UsageError(to_string(named));
  }
  if (a.paper_style) {
    PaperStyleInertia<double> inertia = paper_style_inertia(m);
    if (!a.paper_m11.empty()) inertia.m11_at_zero = p.paper_m11;
    kind =
        "PAPER-STYLE approximation (eq. 24/31: no inertial coupling M12, M11 frozen at theta2 = "
        "0; M11(0) = " +
        std::to_string(inertia.m11_at_zero) + ", M22 = " + std::to_string(inertia.m22) +
        " kg m^2). For reproducing the paper only: design controllers on the exact model.";
  } else {
    kind = "exact linearization (analytic Jacobian of the full nonlinear model)";
    if (p.kind == OperatingPointKind::equilibrium) {
      kind += " at the stable static equilibrium for the given torque";
    }
  }
  return ss.value();
}

template <class Derived>
void print_matrix(std::ostream& out, const char* name, const Eigen::MatrixBase<Derived>& M) {
  const Eigen::IOFormat fmt(6, 0, "  ", "\n", "    [", "]");
  out << name << " =\n" << M.format(fmt) << "\n";
}

template <int S>
void print_rank(std::ostream& out, const std::string& name, const RankInfo<double, S>& r) {
  out << name << ": rank " << r.rank << " of " << S << "; singular values "
      << r.singular_values.transpose() << " (tolerance " << r.tolerance << ")\n";
}

/// "B AB A^2B A^3B" for S states (the blocks of the controllability matrix), or with
/// `observability` "C; CA; CA^2; CA^3".
std::string blocks_text(int states, bool observability) {
  std::string t;
  for (int k = 0; k < states; ++k) {
    const std::string power = k == 0 ? "" : (k == 1 ? "A" : "A^" + std::to_string(k));
    if (observability) {
      t += (k == 0 ? "C" : "; C" + power);
    } else {
      t += (k == 0 ? "B" : " " + power + "B");
    }
  }
  return t;
}

/// The names of a leg's states ([theta1, omega1, ...]) and inputs ([tau1, ...]).
std::vector<std::string> state_names(int joints) {
  std::vector<std::string> v;
  for (int i = 1; i <= joints; ++i) {
    v.push_back("theta" + std::to_string(i));
    v.push_back("omega" + std::to_string(i));
  }
  return v;
}
std::vector<std::string> input_names(int joints) {
  std::vector<std::string> v;
  for (int i = 1; i <= joints; ++i) v.push_back("tau" + std::to_string(i));
  return v;
}
std::string joined(const std::vector<std::string>& v) {
  std::string t;
  for (const std::string& s : v) t += (t.empty() ? "" : " ") + s;
  return t;
}

/// The report of a state-space model of N joints with NY outputs: text, or --json.
template <int NY, int N>
void report(const LinearizeArgs& a, const StateSpace<double, NY, N>& ss, const std::string& kind,
            std::ostream& out) {
  constexpr int S = 2 * N;
  const LinearAnalysis<double, NY, N> r = analyze(ss);
  const std::vector<std::string> states = state_names(N);
  if (a.json) {
    const nlohmann::json j = {
        {"state_order", states},
        {"input_order", input_names(N)},
        {"operating_point",
         {{"state", vector_json(Eigen::Matrix<double, S, 1>(ss.x0))},
          {"torque", vector_json(ss.u0)}}},
        {"A", matrix_json(ss.A)},
        {"B", matrix_json(ss.B)},
        {"C", matrix_json(ss.C)},
        {"D", matrix_json(ss.D)},
        {"eigenvalues", complex_json(r.modes.eigenvalues)},
        {"controllability",
         {{"rank", r.controllability_rank.rank},
          {"singular_values", vector_json(r.controllability_rank.singular_values)}}},
        {"observability",
         {{"rank", r.observability_rank.rank},
          {"singular_values", vector_json(r.observability_rank.singular_values)}}}};
    out << j.dump(2) << "\n";
    return;
  }
  std::vector<std::string> angles;
  for (int i = 0; i < N; ++i) angles.push_back(states[static_cast<std::size_t>(2 * i)]);
  out << std::setprecision(6);
  out << kind << "\n";
  out << "state x = [" << joined(states) << "] [rad, rad/s], input u = ["
      << joined(input_names(N)) << "] [N m], "
      << (NY == N ? "outputs y = [" + joined(angles) + "]" : std::string("outputs y = x")) << "\n";
  out << "operating point: x0 = " << ss.x0.transpose() << ", u0 = " << ss.u0.transpose() << "\n";
  if (ss.xdot0.norm() > 1e-9 * (1 + ss.A.norm())) {
    out << "NOT an equilibrium: f(x0, u0) = " << ss.xdot0.transpose()
        << " (the model is d(dx)/dt = f(x0,u0) + A dx + B du)\n";
  }
  print_matrix(out, "A", ss.A);
  print_matrix(out, "B", ss.B);
  print_matrix(out, "C", ss.C);
  print_matrix(out, "D", ss.D);
  out << "modes (" << (r.stable ? "asymptotically stable" : "NOT asymptotically stable") << "):\n";
  for (int i = 0; i < S; ++i) {
    out << "  lambda = " << std::setw(26) << std::left << lin::complex_text(r.modes.eigenvalues(i))
        << std::right << " 1/s   wn = " << std::setw(9) << r.modes.natural_frequency(i)
        << " rad/s   zeta = " << r.modes.damping_ratio(i) << "\n";
  }
  static const char* const joints2[] = {"knee", "ankle"};
  static const char* const joints3[] = {"hip", "knee", "ankle"};
  print_rank(out, "controllability [" + blocks_text(S, false) + "]", r.controllability_rank);
  for (int j = 0; j < N; ++j) {
    print_rank(out,
               std::string("  ") + (N == 2 ? joints2[j] : joints3[j]) + " torque alone (Co" +
                   std::to_string(j + 1) + ")",
               r.input_rank[static_cast<std::size_t>(j)]);
  }
  print_rank(out, "observability [" + blocks_text(S, true) + "]", r.observability_rank);
  for (int i = 0; i < NY; ++i) {
    const std::string& name =
        NY == N ? angles[static_cast<std::size_t>(i)] : states[static_cast<std::size_t>(i)];
    print_rank(out, "  " + name + " alone (O" + std::to_string(i + 1) + ")",
               r.output_rank[static_cast<std::size_t>(i)]);
  }
  out << "PBH test per eigenvalue (smallest singular value of [lambda I - A, B] / [lambda I - A; "
         "C]):\n";
  for (const PbhMode<double>& p : r.pbh) {
    out << "  " << std::setw(26) << std::left << lin::complex_text(p.eigenvalue) << std::right
        << (p.controllable ? " controllable" : " UNCONTROLLABLE") << " ("
        << p.controllability_sigma_min << "), " << (p.observable ? "observable" : "UNOBSERVABLE")
        << " (" << p.observability_sigma_min << ")\n";
  }
  if (r.has_gramians) {
    print_matrix(out, "controllability Gramian Wc (A Wc + Wc A' + B B' = 0)",
                 r.controllability_gramian);
    print_matrix(out, "observability Gramian Wo (A' Wo + Wo A + C' C = 0)",
                 r.observability_gramian);
  } else {
    out << "Gramians: none (A is not asymptotically stable)\n";
  }
}

/// --links 3: the exact linearization of the 3-link leg at --state and --torque (default: the
/// hanging rest, zero torque), or at the stable static equilibrium of --equilibrium-for.
template <int NY>
void report3(const LinearizeArgs& a, std::ostream& out) {
  if (a.paper_style) {
    throw UsageError("--paper-style takes the 2-link leg only (the paper's approximation; not "
                     "with --links 3); give the operating point with --state and --torque or "
                     "--equilibrium-for");
  }
  const LegChain<double, 3> c = a.model.chain3();
  OperatingPoint<double, 3> p;
  if (!a.equilibrium_for.empty()) {
    p.kind = OperatingPointKind::equilibrium;
    p.torque = parse_fixed_vector<3>(a.equilibrium_for, "--equilibrium-for",
                                     "tau1,tau2,tau3 in N m with --links 3");
  } else {
    if (!a.state.empty()) {
      p.state = parse_fixed_vector<6>(a.state, "--state",
                                      "theta1,omega1,theta2,omega2,theta3,omega3 with --links 3");
    }
    if (!a.torque.empty()) {
      p.torque =
          parse_fixed_vector<3>(a.torque, "--torque", "tau1,tau2,tau3 in N m with --links 3");
    }
  }
  const Result<StateSpace<double, NY, 3>> ss = try_linearize<NY>(c, p);
  if (!ss.ok()) {
    if (p.kind == OperatingPointKind::equilibrium) {
      lin::throw_no_equilibrium(ss.error(), "--equilibrium-for");
    }
    throw UsageError(describe(ss.error()));
  }
  std::string kind =
      "exact linearization of the 3-link leg (Jacobian of the full nonlinear model by automatic "
      "differentiation)";
  if (p.kind == OperatingPointKind::equilibrium) {
    kind += " at the stable static equilibrium for the given torque";
  }
  report<NY, 3>(a, ss.value(), kind, out);
}

/// The state-space model at the operating point, with the outputs --outputs asks for.
void run(const LinearizeArgs& a, std::ostream& out) {
  const bool full = a.outputs == "full";
  if (a.model.three_links()) {
    full ? report3<6>(a, out) : report3<3>(a, out);
    return;
  }
  const LegModeld m = a.model.model();
  std::string kind;
  if (full) {
    const StateSpace<double, 4> ss = build<4>(a, m, kind);
    report(a, ss, kind, out);
  } else {
    const StateSpace<double, 2> ss = build<2>(a, m, kind);
    report(a, ss, kind, out);
  }
}

}  // namespace

void add_linearize_command(CLI::App& app, Action& action) {
  const auto [sub, a] = add_command<LinearizeArgs>(
      app, action, "linearize",
      "State-space model A, B, C, D at an operating point (default: the hanging rest), with its "
      "modes, controllability and observability",
      run);
  a->model.add_to(*sub);
  a->model.add_links_to(*sub);
  auto* state = sub->add_option(
      "--state", a->state,
      "Operating state theta1,omega1,theta2,omega2 [rad, rad/s] (default -1.5708,0,0,0; with "
      "--links 3: theta1,omega1,theta2,omega2,theta3,omega3, default -1.5708,0,0,0,0,0)");
  auto* torque = sub->add_option(
      "--torque", a->torque,
      "Operating torque tau1,tau2 [N m] (default 0,0; with --links 3: tau1,tau2,tau3)");
  auto* eq = sub->add_option("--equilibrium-for", a->equilibrium_for,
                             "Linearize at the stable static equilibrium for torques tau1,tau2 "
                             "[N m] (tau1,tau2,tau3 with --links 3)");
  auto* paper =
      sub->add_flag("--paper-style", a->paper_style,
                    "The paper's approximation (eq. 24/31) at the hanging rest instead of the "
                    "exact Jacobian; for reproducing the paper only");
  auto* m11 = sub->add_option("--paper-m11", a->paper_m11,
                              "M11(0) [kg m^2] of the paper-style model (default: the model's "
                              "own; the paper's 1.0839 reproduces eq. 31)");
  sub->add_option("--outputs", a->outputs,
                  "Outputs: angles (the paper's C; the three angles with --links 3) or full "
                  "(y = x)")
      ->check(CLI::IsMember({"angles", "full"}));
  sub->add_flag("--json", a->json, "One JSON object on stdout (SI units, radians)");
  eq->excludes(state)->excludes(torque);
  paper->excludes(state)->excludes(torque)->excludes(eq);
  m11->needs(paper);
}

}  // namespace exoleg::cli
