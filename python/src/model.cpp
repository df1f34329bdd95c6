// exoleg._core: the model of a subject (model/, dynamics/), its parameters as typed objects,
// and the dynamics over rows of states with the GIL released.
#include <nanobind/eigen/dense.h>
#include <nanobind/stl/array.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "binding.hpp"
#include "exoleg/control/reference.hpp"

namespace exoleg::python {
namespace {

/// The model of a subject: the library's checks (validate(Subject), validate(ModelOptions)),
/// every rejected value a ValueError naming the argument.
Model make_model(double height, double mass, double exo_mass_shank, double exo_mass_foot,
                 const std::array<double, 2>& friction, double gravity,
                 const std::array<double, 2>& torque_limit) {
  Model m;
  m.subject = Subject<double>{height, mass};
  m.options.hardware.shank_mass = exo_mass_shank;
  m.options.hardware.foot_mass = exo_mass_foot;
  m.options.friction_knee = friction[0];
  m.options.friction_ankle = friction[1];
  m.options.gravity = gravity;
  m.options.torque_limit_knee = torque_limit[0];
  m.options.torque_limit_ankle = torque_limit[1];
  const Result<LegModeld> leg = try_make_leg_model(m.subject, m.options);
  if (!leg.ok()) raise_value_error(leg.error());
  m.leg = leg.value();
  m.anthropometry = anthropometry(m.subject, m.options.hardware);
  m.k = coefficients(m.leg);
  return m;
}

Eigen::Vector2d row2(const Rows& a, std::size_t i) {
  const double* p = a.data() + 2 * i;
  return {p[0], p[1]};
}

/// out[i] = f(i) for the n rows of the inputs (checked equal by the Python layer), GIL released.
template <int Width, class F>
Array map_rows(std::initializer_list<std::size_t> shape, std::size_t n, F f) {
  double* out = nullptr;
  Array result = new_array(shape, out);
  {
    nb::gil_scoped_release release;
    for (std::size_t i = 0; i < n; ++i) f(i, out + Width * i);
  }
  return result;
}

void check_rows(std::initializer_list<const Rows*> in, std::size_t n) {
  for (const Rows* a : in) {
    if (a->shape(0) != n) throw nb::value_error("internal: inputs of mismatched lengths");
  }
}

template <class F>
Array vector_rows(const Rows& a, const Rows& b, const Rows& c, F f) {
  const std::size_t n = a.shape(0);
  check_rows({&b, &c}, n);
  return map_rows<2>({n, 2}, n, [&](std::size_t i, double* o) {
    const Eigen::Vector2d r = f(row2(a, i), row2(b, i), row2(c, i));
    o[0] = r(0);
    o[1] = r(1);
  });
}

Array forward_dynamics_rows(const Model& m, const Rows& q, const Rows& qd, const Rows& tau) {
  return vector_rows(q, qd, tau, [&](const auto& a, const auto& b, const auto& c) {
    return forward_dynamics(m.k, a, b, c);
  });
}

Array inverse_dynamics_rows(const Model& m, const Rows& q, const Rows& qd, const Rows& qdd) {
  return vector_rows(q, qd, qdd, [&](const auto& a, const auto& b, const auto& c) {
    return inverse_dynamics(m.k, a, b, c);
  });
}

Array coriolis_rows(const Model& m, const Rows& q, const Rows& qd) {
  return vector_rows(q, qd, qd, [&](const auto& a, const auto& b, const auto&) {
    return coriolis(m.k, a, b);
  });
}

Array gravity_rows(const Model& m, const Rows& q) {
  return vector_rows(q, q, q, [&](const auto& a, const auto&, const auto&) {
    return gravity(m.k, a);
  });
}

Array friction_rows(const Model& m, const Rows& qd) {
  return vector_rows(qd, qd, qd, [&](const auto& a, const auto&, const auto&) {
    return friction(m.k, a);
  });
}

Array mass_matrix_rows(const Model& m, const Rows& q) {
  const std::size_t n = q.shape(0);
  return map_rows<4>({n, 2, 2}, n, [&](std::size_t i, double* o) {
    const Eigen::Matrix2d M = mass_matrix(m.k, row2(q, i));
    o[0] = M(0, 0);
    o[1] = M(0, 1);
    o[2] = M(1, 0);
    o[3] = M(1, 1);
  });
}

/// Which energy (paper eq. 12-15): kinetic T, potential V or total T + V [J].
enum class Energy { kinetic, potential, total };

template <Energy Which>
Array energy_rows(const Model& m, const Rows& q, const Rows& qd) {
  const std::size_t n = q.shape(0);
  check_rows({&qd}, n);
  return map_rows<1>({n}, n, [&](std::size_t i, double* o) {
    const Eigen::Vector2d qi = row2(q, i);
    const Eigen::Vector2d wi = row2(qd, i);
    if constexpr (Which == Energy::kinetic) *o = kinetic_energy(m.k, qi, wi);
    if constexpr (Which == Energy::potential) *o = potential_energy(m.k, qi);
    if constexpr (Which == Energy::total) *o = total_energy(m.k, qi, wi);
  });
}

Array state_derivative_rows(const Model& m, const Rows& x, const Rows& tau) {
  const std::size_t n = x.shape(0);
  check_rows({&tau}, n);
  return map_rows<4>({n, 4}, n, [&](std::size_t i, double* o) {
    const double* p = x.data() + 4 * i;
    const State<double> r = state_derivative(m.k, State<double>(p[0], p[1], p[2], p[3]),
                                             row2(tau, i));
    for (int j = 0; j < 4; ++j) o[j] = r(j);
  });
}

/// Peak |tau| per joint over one motion q(t), qd(t), qdd(t) (rows: samples) for each subject
/// (height[i], mass[i]) with the model options of `like` (its hardware, friction, gravity,
/// limits): inverse dynamics of every subject at every sample (paper eq. 18-19), GIL released.
Array peak_torques(const Model& like, const Column& height, const Column& mass, const Rows& q,
                   const Rows& qd, const Rows& qdd) {
  const std::size_t n = height.shape(0);
  const std::size_t t = q.shape(0);
  if (mass.shape(0) != n) throw nb::value_error("internal: height and mass of unequal lengths");
  check_rows({&qd, &qdd}, t);
  double* out = nullptr;
  Array result = new_array({n, 2}, out);
  Error error;
  std::size_t bad = 0;
  {
    nb::gil_scoped_release release;
    std::vector<JointTrig<double>> trig(t);
    for (std::size_t j = 0; j < t; ++j) trig[j] = joint_trig(row2(q, j));
    for (std::size_t i = 0; i < n; ++i) {
      const Result<LegModeld> leg =
          try_make_leg_model(Subject<double>{height.data()[i], mass.data()[i]}, like.options);
      if (!leg.ok()) {
        error = leg.error();
        bad = i;
        break;
      }
      const DynamicsCoefficients<double> k = coefficients(leg.value());
      double p1 = 0;
      double p2 = 0;
      for (std::size_t j = 0; j < t; ++j) {
        const Eigen::Vector2d tau =
            mass_matrix_cos(k, trig[j].c2) * row2(qdd, j) + bias_torque(k, trig[j], row2(qd, j));
        p1 = std::fmax(p1, std::fabs(tau(0)));
        p2 = std::fmax(p2, std::fabs(tau(1)));
      }
      out[2 * i] = p1;
      out[2 * i + 1] = p2;
    }
  }
  if (error) raise_value_error(error, "subjects[" + std::to_string(bad) + "]");
  return result;
}

/// The library's minimum-jerk move (control/reference.hpp, Flash & Hogan 1985) sampled at the
/// times t [s]: q [rad], qd [rad/s], qdd [rad/s^2], each (n, 2).
std::vector<Array> min_jerk(const std::array<double, 2>& from, const std::array<double, 2>& to,
                            double start, double duration, const Column& t) {
  control::MinimumJerk<double> move;
  move.from = Eigen::Vector2d(from[0], from[1]);
  move.to = Eigen::Vector2d(to[0], to[1]);
  move.start = start;
  move.duration = duration;
  const std::size_t n = t.shape(0);
  double* q = nullptr;
  double* qd = nullptr;
  double* qdd = nullptr;
  std::vector<Array> out{new_array({n, 2}, q), new_array({n, 2}, qd), new_array({n, 2}, qdd)};
  for (std::size_t i = 0; i < n; ++i) {
    const control::Reference<double> r = move.sample(t.data()[i]);
    for (Eigen::Index j = 0; j < 2; ++j) {
      q[2 * i + static_cast<std::size_t>(j)] = r.q(j);
      qd[2 * i + static_cast<std::size_t>(j)] = r.qd(j);
      qdd[2 * i + static_cast<std::size_t>(j)] = r.qdd(j);
    }
  }
  return out;
}

}  // namespace

void bind_model(nb::module_& mod) {
  nb::class_<Subject<double>>(mod, "Subject", "The patient (exoleg::Subject)")
      .def_ro("height", &Subject<double>::height, "body height H [m]")
      .def_ro("mass", &Subject<double>::mass, "body mass MT [kg]");
  nb::class_<ExoHardware<double>>(mod, "ExoHardware", "Exoskeleton hardware per link")
      .def_ro("shank_mass", &ExoHardware<double>::shank_mass, "on the shank (link 1) [kg]")
      .def_ro("foot_mass", &ExoHardware<double>::foot_mass, "on the foot (link 2) [kg]");
  using Seg = LinkSegment<double>;
  nb::class_<Seg>(mod, "LinkSegment", "One link: a truncated cone (paper Table 1, eq. 3-5)")
      .def_ro("length", &Seg::length, "link length L [m]")
      .def_ro("segment_mass", &Seg::segment_mass, "the body segment alone [kg]")
      .def_ro("mass", &Seg::mass, "segment plus hardware [kg]")
      .def_ro("com", &Seg::com, "centre of mass from the proximal joint [m]")
      .def_ro("inertia", &Seg::inertia, "about the centre of mass (eq. 5) [kg m^2]")
      .def_ro("radius_proximal", &Seg::radius_proximal, "R [m]")
      .def_ro("radius_distal", &Seg::radius_distal, "r [m]");
  using Thigh = ThighSegment<double>;
  nb::class_<Thigh>(mod, "ThighSegment", "The thigh (Table 1; not a link of the 2-DOF model)")
      .def_ro("length", &Thigh::length, "Lt [m]")
      .def_ro("mass", &Thigh::mass, "segment mass [kg]")
      .def_ro("radius_proximal", &Thigh::radius_proximal, "Rt [m]")
      .def_ro("radius_distal", &Thigh::radius_distal, "rt [m]");
  using K = DynamicsCoefficients<double>;
  nb::class_<K>(mod, "Coefficients", "The model's coefficients (paper, after eq. 25)")
      .def_ro("k1", &K::k1, "[kg m^2]")
      .def_ro("k2", &K::k2, "[kg m^2]")
      .def_ro("k3", &K::k3, "[kg m^2]")
      .def_ro("k4", &K::k4, "[kg m^2]")
      .def_ro("k5", &K::k5, "[kg m^2]")
      .def_ro("h", &K::h, "[kg m^2]")
      .def_ro("g1", &K::g1, "[N m]")
      .def_ro("g2", &K::g2, "[N m]")
      .def_ro("b1", &K::b1, "[N m s/rad]")
      .def_ro("b2", &K::b2, "[N m s/rad]");

  nb::class_<Model>(mod, "Model", "A validated model (exoleg::LegModeld) and what it is made of")
      .def_prop_ro("subject", [](const Model& m) { return m.subject; })
      .def_prop_ro("hardware", [](const Model& m) { return m.options.hardware; })
      .def_prop_ro("density", [](const Model& m) { return m.anthropometry.density; },
                   "body density rho (eq. 4) [kg/m^3]")
      .def_prop_ro("shank", [](const Model& m) { return m.anthropometry.shank; })
      .def_prop_ro("foot", [](const Model& m) { return m.anthropometry.foot; })
      .def_prop_ro("thigh", [](const Model& m) { return m.anthropometry.thigh; })
      .def_prop_ro("friction", [](const Model& m) { return Eigen::Vector2d(m.leg.friction); },
                   "viscous friction b1, b2 [N m s/rad]")
      .def_prop_ro("gravity", [](const Model& m) { return m.leg.gravity; }, "g [m/s^2]")
      .def_prop_ro("torque_limit",
                   [](const Model& m) { return Eigen::Vector2d(m.leg.torque_limit); },
                   "motor peak torque knee, ankle [N m]")
      .def_prop_ro("coefficients", [](const Model& m) { return m.k; });

  mod.def("make_model", &make_model, nb::arg("height"), nb::arg("mass"), nb::arg("exo_mass_shank"),
          nb::arg("exo_mass_foot"), nb::arg("friction"), nb::arg("gravity"),
          nb::arg("torque_limit"),
          "The model of a subject (exoleg::try_make_leg_model); ValueError names the argument, "
          "its value and the allowed range.");
  mod.def("model_defaults", [] {
    const ModelOptions<double> o;
    return std::vector<double>{o.hardware.shank_mass, o.hardware.foot_mass, o.friction_knee,
                               o.friction_ankle,      o.gravity,          o.torque_limit_knee,
                               o.torque_limit_ankle};
  }, "The library's ModelOptions defaults: exo_mass_shank, exo_mass_foot [kg], b1, b2 "
     "[N m s/rad], g [m/s^2], torque limit knee, ankle [N m]");

  mod.def("forward_dynamics", &forward_dynamics_rows, nb::arg("model"), nb::arg("q"), nb::arg("qd"),
          nb::arg("tau"), "qdd [rad/s^2] (n, 2) from q [rad], qd [rad/s], tau [N m] (eq. 26-27)");
  mod.def("inverse_dynamics", &inverse_dynamics_rows, nb::arg("model"), nb::arg("q"), nb::arg("qd"),
          nb::arg("qdd"), "tau [N m] (n, 2) from q, qd, qdd (eq. 18-19)");
  mod.def("mass_matrix", &mass_matrix_rows, nb::arg("model"), nb::arg("q"),
          "M(q) [kg m^2] (n, 2, 2) (eq. 20)");
  mod.def("coriolis", &coriolis_rows, nb::arg("model"), nb::arg("q"), nb::arg("qd"),
          "c(q, qd) = C(q, qd) qd [N m] (n, 2)");
  mod.def("gravity", &gravity_rows, nb::arg("model"), nb::arg("q"), "G(q) [N m] (n, 2)");
  mod.def("friction", &friction_rows, nb::arg("model"), nb::arg("qd"), "B qd [N m] (n, 2)");
  mod.def("kinetic_energy", &energy_rows<Energy::kinetic>, nb::arg("model"), nb::arg("q"),
          nb::arg("qd"), "T [J] (n,) (eq. 12-13)");
  mod.def("potential_energy", &energy_rows<Energy::potential>, nb::arg("model"), nb::arg("q"),
          nb::arg("qd"), "V [J] (n,) (eq. 14-15; qd unused)");
  mod.def("total_energy", &energy_rows<Energy::total>, nb::arg("model"), nb::arg("q"),
          nb::arg("qd"), "T + V [J] (n,)");
  mod.def("state_derivative", &state_derivative_rows, nb::arg("model"), nb::arg("x"),
          nb::arg("tau"), "xdot (n, 4) from x (n, 4) and tau (n, 2) (eq. 21/27)");
  mod.def("peak_torques", &peak_torques, nb::arg("like"), nb::arg("height"), nb::arg("mass"),
          nb::arg("q"), nb::arg("qd"), nb::arg("qdd"),
          "Peak |tau1|, |tau2| [N m] (n, 2) of each subject over one motion (rows: samples)");
  mod.def("min_jerk", &min_jerk, nb::arg("start_angles"), nb::arg("end_angles"), nb::arg("start"),
          nb::arg("duration"), nb::arg("t"),
          "The library's minimum-jerk move (Flash & Hogan 1985) at times t [s]: q [rad], "
          "qd [rad/s], qdd [rad/s^2], each (n, 2)");
  mod.def(
      "subject_range",
      [] { return std::vector<double>{kMinHeight, kMaxHeight, kMinMass, kMaxMass}; },
      "[min height, max height] [m], [min mass, max mass] [kg] of the model");
}

}  // namespace exoleg::python
