// exoleg._core: the linearization at an operating point with its analysis
// (linear/operating_point.hpp, linear/analysis.hpp) and the static equilibria
// (linear/equilibria.hpp), as typed results.
#include <nanobind/eigen/dense.h>
#include <nanobind/stl/complex.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <optional>
#include <string>
#include <vector>

#include "binding.hpp"
#include "exoleg/linear/chain_jacobians.hpp"
#include "exoleg/linear/operating_point.hpp"

namespace exoleg::python {
namespace {

/// The numerical rank of a matrix (linear/analysis.hpp RankInfo).
struct Rank {
  int rank = 0;
  Eigen::VectorXd singular_values;  ///< descending
  double tolerance = 0;             ///< singular values above it count
};

template <int N>
Rank rank_of(const RankInfo<double, N>& r) {
  return Rank{r.rank, r.singular_values, r.tolerance};
}

/// A linearization and its analysis: dx' = A dx + B du, y = C dx + D du about (state, torque),
/// of the 2-link leg (4 states) or the 3-link one (6): the sizes are the leg's.
struct Linearization {
  Eigen::VectorXd state;   ///< operating state [rad, rad/s, ...]
  Eigen::VectorXd torque;  ///< operating torque [N m]
  Eigen::VectorXd xdot0;   ///< f(state, torque): zero at an equilibrium
  Eigen::MatrixXd A;
  Eigen::MatrixXd B;
  Eigen::MatrixXd C;
  Eigen::MatrixXd D;
  Eigen::VectorXcd eigenvalues;       ///< [1/s], ascending |lambda|
  Eigen::VectorXd natural_frequency;  ///< [rad/s]
  Eigen::VectorXd damping_ratio;
  bool stable = false;
  Rank controllability;
  Rank observability;
  std::vector<Rank> input_rank;   ///< each joint's torque alone
  std::vector<Rank> output_rank;  ///< each output alone
  std::optional<Eigen::MatrixXd> controllability_gramian;  ///< when A is stable
  std::optional<Eigen::MatrixXd> observability_gramian;    ///< when A is stable
};

template <int NY, int N>
Linearization analysed(const StateSpace<double, NY, N>& ss) {
  const LinearAnalysis<double, NY, N> r = analyze(ss);
  Linearization l;
  l.state = ss.x0;
  l.torque = ss.u0;
  l.xdot0 = ss.xdot0;
  l.A = ss.A;
  l.B = ss.B;
  l.C = ss.C;
  l.D = ss.D;
  l.eigenvalues = r.modes.eigenvalues;
  l.natural_frequency = r.modes.natural_frequency;
  l.damping_ratio = r.modes.damping_ratio;
  l.stable = r.stable;
  l.controllability = rank_of(r.controllability_rank);
  l.observability = rank_of(r.observability_rank);
  for (const auto& i : r.input_rank) l.input_rank.push_back(rank_of(i));
  for (const auto& o : r.output_rank) l.output_rank.push_back(rank_of(o));
  if (r.has_gramians) {
    l.controllability_gramian = r.controllability_gramian;
    l.observability_gramian = r.observability_gramian;
  }
  return l;
}

/// The equilibrium torque's fields as the Python argument `argument` ("torque (ankle)").
[[noreturn]] void raise_equilibrium_error(const Error& e, const std::string& argument) {
  const std::string field = e.field == nullptr ? "" : e.field;
  if (field == "hip_torque" || field == "knee_torque" || field == "ankle_torque") {
    Error named = e;
    const std::string name =
        argument + (field == "ankle_torque" ? " (ankle)"
                                            : (field == "hip_torque" ? " (hip)" : " (knee)"));
    named.field = name.c_str();
    throw nb::value_error(to_string(named).c_str());
  }
  raise_value_error(e);
}

/// kind: 0 state, 1 equilibrium, 2 paper_style; full: y = x (else the angles).
Linearization linearize_at(const Model& m, int kind, const Eigen::Vector4d& state,
                           const Eigen::Vector2d& torque, double paper_m11, bool full) {
  OperatingPoint<double> p;
  p.kind = static_cast<OperatingPointKind>(kind);
  p.state = state;
  p.torque = torque;
  p.paper_m11 = paper_m11;
  if (full) {
    const Result<StateSpace<double, 4>> ss = try_linearize<4>(m.leg, p);
    if (!ss.ok()) raise_equilibrium_error(ss.error(), "equilibrium_for");
    return analysed(ss.value());
  }
  const Result<StateSpace<double, 2>> ss = try_linearize<2>(m.leg, p);
  if (!ss.ok()) raise_equilibrium_error(ss.error(), "equilibrium_for");
  return analysed(ss.value());
}

/// The exact linearization of the 3-link leg at an OperatingPoint (kind 0: state, 1: the
/// stable equilibrium of `torque`); full: y = x (else the angles).
Linearization linearize3_at(const Model3& m, int kind, const JointState<double, 3>& state,
                            const Eigen::Vector3d& torque, bool full) {
  if (Error e = validate(m.leg)) raise_value_error(e);
  OperatingPoint<double, 3> p;
  p.kind = static_cast<OperatingPointKind>(kind);
  p.state = state;
  p.torque = torque;
  if (full) {
    const Result<StateSpace<double, 6, 3>> ss = try_linearize<6>(m.leg, p);
    if (!ss.ok()) raise_equilibrium_error(ss.error(), kind == 1 ? "equilibrium_for" : "torque");
    return analysed(ss.value());
  }
  const Result<StateSpace<double, 3, 3>> ss = try_linearize<3>(m.leg, p);
  if (!ss.ok()) raise_equilibrium_error(ss.error(), kind == 1 ? "equilibrium_for" : "torque");
  return analysed(ss.value());
}

struct EquilibriumPoint {
  Eigen::VectorXd angles;  ///< theta1, theta2 (, theta3) [rad] in (-pi, pi]
  bool stable = false;
  Eigen::VectorXcd eigenvalues;  ///< of A there [1/s]
};

struct EquilibriumSet {
  Eigen::VectorXd torque;  ///< [N m]
  std::vector<EquilibriumPoint> equilibria;
  /// the smallest and largest ankle torque with an equilibrium at this knee torque [N m]
  double max_ankle_torque = 0;
  double min_ankle_torque = 0;
};

EquilibriumSet equilibria_for(const Model& m, const Eigen::Vector2d& torque) {
  const Result<Equilibria<double>> r = try_equilibria(m.leg, torque);
  if (!r.ok()) raise_equilibrium_error(r.error(), "torque");
  EquilibriumSet s;
  s.torque = torque;
  for (int i = 0; i < r.value().count; ++i) {
    const Equilibrium<double>& e = r.value().branch[static_cast<std::size_t>(i)];
    s.equilibria.push_back(EquilibriumPoint{e.angles, e.stable, e.eigenvalues});
  }
  const AnkleTorqueRange<double> range = ankle_torque_range(m.leg, torque(0));
  s.max_ankle_torque = range.max;
  s.min_ankle_torque = range.min;
  return s;
}

/// The 3-link leg's equilibria (try_equilibria of the LegChain); the ankle torques with an
/// equilibrium are [-g3, g3] (the foot's m3 d3 g), whatever the others.
EquilibriumSet equilibria3_for(const Model3& m, const Eigen::Vector3d& torque) {
  const Result<Equilibria<double, 3>> r = try_equilibria(m.leg, torque);
  if (!r.ok()) {
    const std::string field = r.error().field == nullptr ? "" : r.error().field;
    Error named = r.error();
    const std::string name =
        "torque (" + field.substr(0, field.find('_')) + ")";  // hip, knee or ankle
    named.field = name.c_str();
    throw nb::value_error(to_string(named).c_str());
  }
  EquilibriumSet s;
  s.torque = torque;
  for (int i = 0; i < r.value().count; ++i) {
    const Equilibrium<double, 3>& e = r.value().branch[static_cast<std::size_t>(i)];
    s.equilibria.push_back(EquilibriumPoint{e.angles, e.stable, e.eigenvalues});
  }
  const double g3 = coefficients(m.leg).g3;
  s.max_ankle_torque = g3;
  s.min_ankle_torque = -g3;
  return s;
}

}  // namespace

void bind_linear(nb::module_& mod) {
  nb::class_<Rank>(mod, "Rank", "Numerical rank: singular values above a tolerance")
      .def_ro("rank", &Rank::rank)
      .def_ro("singular_values", &Rank::singular_values, "descending")
      .def_ro("tolerance", &Rank::tolerance)
      .def("__repr__", [](const Rank& r) { return "Rank(" + std::to_string(r.rank) + ")"; });
  using L = Linearization;
  nb::class_<L>(mod, "Linearization",
                "dx' = A dx + B du, y = C dx + D du about (state, torque), with its modes, "
                "controllability, observability and Gramians (docs/control.md)")
      .def_ro("state", &L::state, "operating state [rad, rad/s, ...]")
      .def_ro("torque", &L::torque, "operating torque [N m]")
      .def_ro("xdot0", &L::xdot0, "f(state, torque): zero at an equilibrium")
      .def_ro("A", &L::A)
      .def_ro("B", &L::B)
      .def_ro("C", &L::C)
      .def_ro("D", &L::D)
      .def_ro("eigenvalues", &L::eigenvalues, "[1/s], ascending modulus")
      .def_ro("natural_frequency", &L::natural_frequency, "|lambda| [rad/s]")
      .def_ro("damping_ratio", &L::damping_ratio)
      .def_ro("stable", &L::stable)
      .def_ro("controllability", &L::controllability, "rank of [B AB ... A^(n-1)B]")
      .def_ro("observability", &L::observability, "rank of [C; CA; ...; CA^(n-1)]")
      .def_ro("input_rank", &L::input_rank, "controllability from each joint's torque alone")
      .def_ro("output_rank", &L::output_rank, "observability from each output alone")
      .def_ro("controllability_gramian", &L::controllability_gramian,
              "A Wc + Wc A' + B B' = 0 (None unless A is stable)")
      .def_ro("observability_gramian", &L::observability_gramian,
              "A' Wo + Wo A + C' C = 0 (None unless A is stable)");
  mod.def("linearize", &linearize_at, nb::arg("model"), nb::arg("kind"), nb::arg("state"),
          nb::arg("torque"), nb::arg("paper_m11"), nb::arg("full"),
          nb::call_guard<nb::gil_scoped_release>(),
          "exoleg::try_linearize at an OperatingPoint (kind 0: state, 1: equilibrium, 2: "
          "paper_style) and exoleg::analyze");
  mod.def("linearize3", &linearize3_at, nb::arg("model"), nb::arg("kind"), nb::arg("state"),
          nb::arg("torque"), nb::arg("full"), nb::call_guard<nb::gil_scoped_release>(),
          "exoleg::try_linearize of the 3-link leg (LegChain<double, 3>) at an OperatingPoint "
          "(kind 0: state, 1: equilibrium) and exoleg::analyze");

  nb::class_<EquilibriumPoint>(mod, "Equilibrium", "A static equilibrium G(q) = tau")
      .def_ro("angles", &EquilibriumPoint::angles, "theta1, theta2 (, theta3) [rad]")
      .def_ro("stable", &EquilibriumPoint::stable)
      .def_ro("eigenvalues", &EquilibriumPoint::eigenvalues, "[1/s]");
  nb::class_<EquilibriumSet>(mod, "Equilibria", "Every static equilibrium of a constant torque")
      .def_ro("torque", &EquilibriumSet::torque, "[N m]")
      .def_ro("equilibria", &EquilibriumSet::equilibria)
      .def_ro("max_ankle_torque", &EquilibriumSet::max_ankle_torque, "[N m]")
      .def_ro("min_ankle_torque", &EquilibriumSet::min_ankle_torque, "[N m]")
      .def("__len__", [](const EquilibriumSet& s) { return s.equilibria.size(); });
  mod.def("equilibria", &equilibria_for, nb::arg("model"), nb::arg("torque"),
          "exoleg::try_equilibria and exoleg::ankle_torque_range");
  mod.def("equilibria", &equilibria3_for, nb::arg("model"), nb::arg("torque"),
          "exoleg::try_equilibria of the 3-link leg");
}

}  // namespace exoleg::python
