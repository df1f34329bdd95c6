// exoleg linearize: the state-space model A, B, C, D at an operating point (exact Jacobian, or
// the paper-style approximation of eq. 24/31), with its modes, controllability and
// observability (include/exoleg/linear/linearize.hpp, analysis.hpp).
#include <iomanip>
#include <memory>
#include <ostream>

#include "commands/lin_common.hpp"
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

template <int N>
void print_rank(std::ostream& out, const char* name, const RankInfo<double, N>& r) {
  out << name << ": rank " << r.rank << " of 4; singular values " << r.singular_values.transpose()
      << " (tolerance " << r.tolerance << ")\n";
}

template <int NY>
void report(const LinearizeArgs& a, const LegModeld& m, std::ostream& out) {
  std::string kind;
  const StateSpace<double, NY> ss = build<NY>(a, m, kind);
  const LinearAnalysis<double, NY> r = analyze(ss);
  if (a.json) {
    const nlohmann::json j = {
        {"state_order", {"theta1", "omega1", "theta2", "omega2"}},
        {"input_order", {"tau1", "tau2"}},
        {"operating_point",
         {{"state", vector_json(Eigen::Vector4d(ss.x0))}, {"torque", vector_json(ss.u0)}}},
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
  out << std::setprecision(6);
  out << kind << "\n";
  out << "state x = [theta1 omega1 theta2 omega2] [rad, rad/s], input u = [tau1 tau2] [N m], "
      << (NY == 2 ? "outputs y = [theta1 theta2]" : "outputs y = x") << "\n";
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
  for (int i = 0; i < 4; ++i) {
    out << "  lambda = " << std::setw(26) << std::left << lin::complex_text(r.modes.eigenvalues(i))
        << std::right << " 1/s   wn = " << std::setw(9) << r.modes.natural_frequency(i)
        << " rad/s   zeta = " << r.modes.damping_ratio(i) << "\n";
  }
  print_rank(out, "controllability [B AB A^2B A^3B]", r.controllability_rank);
  print_rank(out, "  knee torque alone (Co1)", r.input_rank[0]);
  print_rank(out, "  ankle torque alone (Co2)", r.input_rank[1]);
  print_rank(out, "observability [C; CA; CA^2; CA^3]", r.observability_rank);
  static const char* const output_names[4] = {"theta1", "omega1", "theta2", "omega2"};
  for (int i = 0; i < NY; ++i) {
    const std::string name = std::string("  ") +
                             (NY == 2 ? (i == 0 ? "theta1" : "theta2") : output_names[i]) +
                             " alone (O" + std::to_string(i + 1) + ")";
    print_rank(out, name.c_str(), r.output_rank[static_cast<std::size_t>(i)]);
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

/// The state-space model at the operating point, with the outputs --outputs asks for.
void run(const LinearizeArgs& a, std::ostream& out) {
  const LegModeld m = a.model.model();
  if (a.outputs == "full") {
    report<4>(a, m, out);
  } else {
    report<2>(a, m, out);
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
  auto* state = sub->add_option(
      "--state", a->state,
      "Operating state theta1,omega1,theta2,omega2 [rad, rad/s] (default -1.5708,0,0,0)");
  auto* torque =
      sub->add_option("--torque", a->torque, "Operating torque tau1,tau2 [N m] (default 0,0)");
  auto* eq = sub->add_option("--equilibrium-for", a->equilibrium_for,
                             "Linearize at the stable static equilibrium for torques tau1,tau2 "
                             "[N m]");
  auto* paper =
      sub->add_flag("--paper-style", a->paper_style,
                    "The paper's approximation (eq. 24/31) at the hanging rest instead of the "
                    "exact Jacobian; for reproducing the paper only");
  auto* m11 = sub->add_option("--paper-m11", a->paper_m11,
                              "M11(0) [kg m^2] of the paper-style model (default: the model's "
                              "own; the paper's 1.0839 reproduces eq. 31)");
  sub->add_option("--outputs", a->outputs, "Outputs: angles (the paper's C) or full (y = x)")
      ->check(CLI::IsMember({"angles", "full"}));
  sub->add_flag("--json", a->json, "One JSON object on stdout (SI units, radians)");
  eq->excludes(state)->excludes(torque);
  paper->excludes(state)->excludes(torque)->excludes(eq);
  m11->needs(paper);
}

}  // namespace exoleg::cli
