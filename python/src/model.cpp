// exoleg._core: the model of a subject (model/, dynamics/), its parameters as typed objects,
// and the dynamics over rows of states with the GIL released.
#include <nanobind/eigen/dense.h>
#include <nanobind/stl/array.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <array>
#include <cmath>
#include <string>
#include <type_traits>
#include <vector>

#include "binding.hpp"
#include "exoleg/control/reference.hpp"
#include "exoleg/core/isa.hpp"
#include "exoleg/dynamics/batch.hpp"

namespace exoleg::python {
namespace {

/// The model of a subject: the library's checks (validate(Subject), validate(ModelOptions)),
/// every rejected value a ValueError naming the argument.
Model make_model(double height, double mass, double exo_mass_shank, double exo_mass_foot,
                 const std::array<double, 2>& friction, double gravity,
                 const std::array<double, 2>& torque_limit, const std::array<double, 2>& armature) {
  Model m;
  m.subject = Subject<double>{height, mass};
  m.options.hardware.shank_mass = exo_mass_shank;
  m.options.hardware.foot_mass = exo_mass_foot;
  m.options.friction_knee = friction[0];
  m.options.friction_ankle = friction[1];
  m.options.gravity = gravity;
  m.options.torque_limit_knee = torque_limit[0];
  m.options.torque_limit_ankle = torque_limit[1];
  m.options.armature_knee = armature[0];
  m.options.armature_ankle = armature[1];
  const Result<LegModeld> leg = try_make_leg_model(m.subject, m.options);
  if (!leg.ok()) raise_value_error(leg.error());
  m.leg = leg.value();
  m.anthropometry = anthropometry(m.subject, m.options.hardware);
  m.k = coefficients(m.leg);
  return m;
}

/// The 3-link model of a subject (model/chain.hpp: validate(Subject), validate(ThreeLinkOptions)),
/// every rejected value a ValueError naming the argument (a per-joint one by its entry).
Model3 make_model3(double height, double mass, double exo_mass_thigh, double exo_mass_shank,
                   double exo_mass_foot, const std::array<double, 3>& friction, double gravity,
                   const std::array<double, 3>& torque_limit) {
  Model3 m;
  m.subject = Subject<double>{height, mass};
  m.options.exo_mass_thigh = exo_mass_thigh;
  m.options.exo_mass_shank = exo_mass_shank;
  m.options.exo_mass_foot = exo_mass_foot;
  m.options.friction = Eigen::Vector3d(friction[0], friction[1], friction[2]);
  m.options.gravity = gravity;
  m.options.torque_limit = Eigen::Vector3d(torque_limit[0], torque_limit[1], torque_limit[2]);
  const Result<LegChain<double, 3>> leg = try_make_leg_chain3(m.subject, m.options);
  if (!leg.ok()) raise_value_error(leg.error());
  m.leg = leg.value();
  m.anthropometry = anthropometry_unchecked(
      m.subject, ExoHardware<double>{m.options.exo_mass_shank, m.options.exo_mass_foot});
  return m;
}

/// What the dynamics of a model are evaluated on, and its number of joints: the 2-link
/// model's coefficients (dynamics/dynamics.hpp) or the 3-link chain (dynamics/chain.hpp),
/// which have the same function names.
const DynamicsCoefficients<double>& dynamics_of(const Model& m) { return m.k; }
const LegChain<double, 3>& dynamics_of(const Model3& m) { return m.leg; }
template <class M>
constexpr int kJoints = std::is_same_v<M, Model3> ? 3 : 2;

/// Row i of (n, W) rows as a fixed-size vector.
template <int W>
Eigen::Matrix<double, W, 1> row(const Rows& a, std::size_t i) {
  return Eigen::Map<const Eigen::Matrix<double, W, 1>>(a.data() + static_cast<std::size_t>(W) * i);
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

/// (n, N) rows of f(a_i, b_i, c_i), each argument a row of N joints.
template <int N, class F>
Array vector_rows(const Rows& a, const Rows& b, const Rows& c, F f) {
  const std::size_t n = a.shape(0);
  check_rows({&b, &c}, n);
  return map_rows<N>({n, static_cast<std::size_t>(N)}, n, [&](std::size_t i, double* o) {
    Eigen::Map<Eigen::Matrix<double, N, 1>> out(o);
    out = f(row<N>(a, i), row<N>(b, i), row<N>(c, i));
  });
}

/// (n, N) rows of a batch (dynamics/batch.hpp: the rows in SIMD lanes, the ISA chosen at run
/// time), GIL released: one library call for the whole array.
template <int N, class Batch>
Array batch_rows(const Rows& a, const Rows& b, const Rows& c, Batch batch) {
  const std::size_t n = a.shape(0);
  check_rows({&b, &c}, n);
  double* out = nullptr;
  Array result = new_array({n, static_cast<std::size_t>(N)}, out);
  {
    nb::gil_scoped_release release;
    batch(n, a.data(), b.data(), c.data(), out);
  }
  return result;
}

/// The coefficients a batch takes: the 2-link model's, or the 3-link closed form's
/// (dynamics/chain.hpp, computed from the chain).
const DynamicsCoefficients<double>& batch_coefficients(const Model& m) { return m.k; }
ThreeLinkCoefficients<double> batch_coefficients(const Model3& m) { return coefficients(m.leg); }

template <class M>
Array forward_dynamics_rows(const M& m, const Rows& q, const Rows& qd, const Rows& tau) {
  const auto k = batch_coefficients(m);
  return batch_rows<kJoints<M>>(
      q, qd, tau,
      [&k](std::size_t n, const double* a, const double* b, const double* c, double* out) {
        forward_dynamics_batch(k, n, a, b, c, out);
      });
}

template <class M>
Array inverse_dynamics_rows(const M& m, const Rows& q, const Rows& qd, const Rows& qdd) {
  const auto k = batch_coefficients(m);
  return batch_rows<kJoints<M>>(
      q, qd, qdd,
      [&k](std::size_t n, const double* a, const double* b, const double* c, double* out) {
        inverse_dynamics_batch(k, n, a, b, c, out);
      });
}

template <class M>
Array coriolis_rows(const M& m, const Rows& q, const Rows& qd) {
  return vector_rows<kJoints<M>>(q, qd, qd, [&](const auto& a, const auto& b, const auto&) {
    return coriolis(dynamics_of(m), a, b);
  });
}

template <class M>
Array gravity_rows(const M& m, const Rows& q) {
  return vector_rows<kJoints<M>>(q, q, q, [&](const auto& a, const auto&, const auto&) {
    return gravity(dynamics_of(m), a);
  });
}

template <class M>
Array friction_rows(const M& m, const Rows& qd) {
  return vector_rows<kJoints<M>>(qd, qd, qd, [&](const auto& a, const auto&, const auto&) {
    return friction(dynamics_of(m), a);
  });
}

template <class M>
Array mass_matrix_rows(const M& m, const Rows& q) {
  constexpr int N = kJoints<M>;
  const std::size_t n = q.shape(0);
  const auto w = static_cast<std::size_t>(N);
  return map_rows<N * N>({n, w, w}, n, [&](std::size_t i, double* o) {
    // Row-major (n, N, N): the transpose of Eigen's column-major map (M is symmetric anyway).
    Eigen::Map<Eigen::Matrix<double, N, N, Eigen::RowMajor>> out(o);
    out = mass_matrix(dynamics_of(m), row<N>(q, i));
  });
}

/// Which energy (paper eq. 12-15): kinetic T, potential V or total T + V [J].
enum class Energy { kinetic, potential, total };

template <Energy Which, class M>
Array energy_rows(const M& m, const Rows& q, const Rows& qd) {
  constexpr int N = kJoints<M>;
  const std::size_t n = q.shape(0);
  check_rows({&qd}, n);
  if constexpr (Which == Energy::total) {
    const auto k = batch_coefficients(m);
    double* out = nullptr;
    Array result = new_array({n}, out);
    {
      nb::gil_scoped_release release;
      total_energy_batch(k, n, q.data(), qd.data(), out);  // dynamics/batch.hpp, 2 or 3 links
    }
    return result;
  }
  return map_rows<1>({n}, n, [&](std::size_t i, double* o) {
    const Eigen::Matrix<double, N, 1> qi = row<N>(q, i);
    const Eigen::Matrix<double, N, 1> wi = row<N>(qd, i);
    if constexpr (Which == Energy::kinetic) *o = kinetic_energy(dynamics_of(m), qi, wi);
    if constexpr (Which == Energy::potential) *o = potential_energy(dynamics_of(m), qi);
    if constexpr (Which == Energy::total) *o = total_energy(dynamics_of(m), qi, wi);
  });
}

template <class M>
Array state_derivative_rows(const M& m, const Rows& x, const Rows& tau) {
  constexpr int N = kJoints<M>;
  const std::size_t n = x.shape(0);
  check_rows({&tau}, n);
  return map_rows<2 * N>({n, static_cast<std::size_t>(2 * N)}, n, [&](std::size_t i, double* o) {
    Eigen::Map<Eigen::Matrix<double, 2 * N, 1>> out(o);
    out = state_derivative(dynamics_of(m), row<2 * N>(x, i), row<N>(tau, i));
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
    for (std::size_t j = 0; j < t; ++j) trig[j] = joint_trig(row<2>(q, j));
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
            mass_matrix_cos(k, trig[j].c2) * row<2>(qdd, j) + bias_torque(k, trig[j], row<2>(qd, j));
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

/// Peak |tau_i| [N m] (n, 3) of each 3-link subject of `like`'s options over one motion (the
/// rows of q, qd, qdd), by the closed-form inverse dynamics (ThreeLinkCoefficients): one
/// inverse_dynamics_batch a subject over the motion's samples (dynamics/batch.hpp, in SIMD
/// lanes).
Array peak_torques3(const Model3& like, const Column& height, const Column& mass, const Rows& q,
                    const Rows& qd, const Rows& qdd) {
  const std::size_t n = height.shape(0);
  const std::size_t t = q.shape(0);
  if (mass.shape(0) != n) throw nb::value_error("internal: height and mass of unequal lengths");
  check_rows({&qd, &qdd}, t);
  double* out = nullptr;
  Array result = new_array({n, 3}, out);
  Error error;
  std::size_t bad = 0;
  {
    nb::gil_scoped_release release;
    std::vector<double> tau(3 * t);
    for (std::size_t i = 0; i < n; ++i) {
      const Result<LegChain<double, 3>> leg =
          try_make_leg_chain3(Subject<double>{height.data()[i], mass.data()[i]}, like.options);
      if (!leg.ok()) {
        error = leg.error();
        bad = i;
        break;
      }
      const ThreeLinkCoefficients<double> k = coefficients(leg.value());
      inverse_dynamics_batch(k, t, q.data(), qd.data(), qdd.data(), tau.data());
      Eigen::Vector3d peak = Eigen::Vector3d::Zero();
      for (std::size_t j = 0; j < t; ++j) {
        peak = peak.cwiseMax(Eigen::Map<const Eigen::Vector3d>(tau.data() + 3 * j).cwiseAbs());
      }
      Eigen::Map<Eigen::Vector3d>(out + 3 * i) = peak;
    }
  }
  if (error) raise_value_error(error, "subjects[" + std::to_string(bad) + "]");
  return result;
}

/// The library's normal-gait reference (control::GaitReference, stride time `period` [s])
/// sampled at the times t [s]: q [rad], qd [rad/s], qdd [rad/s^2], each (n, 3).
std::vector<Array> gait_reference(double period, const Column& t) {
  if (!(period >= control::kGaitMinPeriod && period <= control::kGaitMaxPeriod)) {
    raise_value_error(Error{Errc::out_of_range, "period", period, control::kGaitMinPeriod,
                            control::kGaitMaxPeriod, "s"});
  }
  const control::GaitReference<double> gait(period);
  const std::size_t n = t.shape(0);
  double* q = nullptr;
  double* qd = nullptr;
  double* qdd = nullptr;
  std::vector<Array> out{new_array({n, 3}, q), new_array({n, 3}, qd), new_array({n, 3}, qdd)};
  for (std::size_t i = 0; i < n; ++i) {
    const control::Reference<double, 3> r = gait.sample(t.data()[i]);
    Eigen::Map<Eigen::Vector3d>(q + 3 * i) = r.q;
    Eigen::Map<Eigen::Vector3d>(qd + 3 * i) = r.qd;
    Eigen::Map<Eigen::Vector3d>(qdd + 3 * i) = r.qdd;
  }
  return out;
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

/// The ISA the batches run on ("baseline", "avx2", "avx512": core/isa.hpp), or, given a
/// name, forces it (ValueError for an unknown name or one this CPU cannot run) and returns it.
std::string simd_isa_binding(const std::string& name) {
  if (!name.empty()) {
    const Result<SimdIsa> isa = simd_isa_from_name(name);
    if (!isa.ok()) {
      throw nb::value_error(
          ("isa = '" + name + "' is unknown; allowed: baseline, avx2, avx512").c_str());
    }
    if (simd_force(isa.value())) {
      throw nb::value_error(("isa = '" + name + "' is not supported by this CPU; it runs up to " +
                             to_string(simd_best()))
                                .c_str());
    }
  }
  return to_string(simd_isa());
}

/// The batched dynamics of model type M (n rows of N = kJoints<M> joints).
template <class M>
void bind_rows(nb::module_& mod) {
  mod.def("forward_dynamics", &forward_dynamics_rows<M>, nb::arg("model"), nb::arg("q"),
          nb::arg("qd"), nb::arg("tau"),
          "qdd [rad/s^2] (n, N) from q [rad], qd [rad/s], tau [N m] (eq. 26-27)");
  mod.def("inverse_dynamics", &inverse_dynamics_rows<M>, nb::arg("model"), nb::arg("q"),
          nb::arg("qd"), nb::arg("qdd"), "tau [N m] (n, N) from q, qd, qdd (eq. 18-19)");
  mod.def("mass_matrix", &mass_matrix_rows<M>, nb::arg("model"), nb::arg("q"),
          "M(q) [kg m^2] (n, N, N) (eq. 20)");
  mod.def("coriolis", &coriolis_rows<M>, nb::arg("model"), nb::arg("q"), nb::arg("qd"),
          "c(q, qd) = C(q, qd) qd [N m] (n, N)");
  mod.def("gravity", &gravity_rows<M>, nb::arg("model"), nb::arg("q"), "G(q) [N m] (n, N)");
  mod.def("friction", &friction_rows<M>, nb::arg("model"), nb::arg("qd"), "B qd [N m] (n, N)");
  mod.def("kinetic_energy", &energy_rows<Energy::kinetic, M>, nb::arg("model"), nb::arg("q"),
          nb::arg("qd"), "T [J] (n,) (eq. 12-13)");
  mod.def("potential_energy", &energy_rows<Energy::potential, M>, nb::arg("model"), nb::arg("q"),
          nb::arg("qd"), "V [J] (n,) (eq. 14-15; qd unused)");
  mod.def("total_energy", &energy_rows<Energy::total, M>, nb::arg("model"), nb::arg("q"),
          nb::arg("qd"), "T + V [J] (n,)");
  mod.def("state_derivative", &state_derivative_rows<M>, nb::arg("model"), nb::arg("x"),
          nb::arg("tau"), "xdot (n, 2N) from x (n, 2N) and tau (n, N) (eq. 21/27)");
}

/// The thigh of the 3-link model as a link: Table 1's length, segment mass and radii with the
/// chain's link mass, centre of mass and inertia.
LinkSegment<double> thigh_link(const Model3& m) {
  const Link<double>& l = m.leg.links[0];
  const ThighSegment<double>& t = m.anthropometry.thigh;
  return LinkSegment<double>{l.length, t.mass, l.mass, l.com, l.inertia, t.radius_proximal,
                             t.radius_distal};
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
      .def_prop_ro(
          "density", [](const Model& m) { return m.anthropometry.density; },
          "body density rho (eq. 4) [kg/m^3]")
      .def_prop_ro("shank", [](const Model& m) { return m.anthropometry.shank; })
      .def_prop_ro("foot", [](const Model& m) { return m.anthropometry.foot; })
      .def_prop_ro("thigh", [](const Model& m) { return m.anthropometry.thigh; })
      .def_prop_ro(
          "friction", [](const Model& m) { return Eigen::Vector2d(m.leg.friction); },
          "viscous friction b1, b2 [N m s/rad]")
      .def_prop_ro(
          "gravity", [](const Model& m) { return m.leg.gravity; }, "g [m/s^2]")
      .def_prop_ro(
          "torque_limit", [](const Model& m) { return Eigen::Vector2d(m.leg.torque_limit); },
          "motor peak torque knee, ankle [N m]")
      .def_prop_ro(
          "armature", [](const Model& m) { return Eigen::Vector2d(m.leg.armature); },
          "motor rotor inertia through the gear, knee, ankle [kg m^2] (in M's diagonal)")
      .def_prop_ro("coefficients", [](const Model& m) { return m.k; });

  mod.def("make_model", &make_model, nb::arg("height"), nb::arg("mass"), nb::arg("exo_mass_shank"),
          nb::arg("exo_mass_foot"), nb::arg("friction"), nb::arg("gravity"),
          nb::arg("torque_limit"), nb::arg("armature"),
          "The model of a subject (exoleg::try_make_leg_model); ValueError names the argument, "
          "its value and the allowed range.");
  nb::class_<Model3>(mod, "Model3",
                     "A validated 3-link model (exoleg::LegChain<double, 3>: hip, knee, ankle)")
      .def_prop_ro("links", [](const Model3&) { return 3; })
      .def_prop_ro("subject", [](const Model3& m) { return m.subject; })
      .def_prop_ro("exo_mass", [](const Model3& m) {
        return Eigen::Vector3d(m.options.exo_mass_thigh, m.options.exo_mass_shank,
                               m.options.exo_mass_foot);
      }, "exoskeleton hardware on the thigh, shank, foot [kg]")
      .def_prop_ro("density", [](const Model3& m) { return m.anthropometry.density; },
                   "body density rho (eq. 4) [kg/m^3]")
      .def_prop_ro("thigh", &thigh_link, "link 1 (Table 1's thigh with its hardware)")
      .def_prop_ro("shank", [](const Model3& m) { return m.anthropometry.shank; })
      .def_prop_ro("foot", [](const Model3& m) { return m.anthropometry.foot; })
      .def_prop_ro("friction", [](const Model3& m) { return Eigen::Vector3d(m.leg.friction); },
                   "viscous friction b1, b2, b3 [N m s/rad]")
      .def_prop_ro("gravity", [](const Model3& m) { return m.leg.gravity; }, "g [m/s^2]")
      .def_prop_ro("torque_limit",
                   [](const Model3& m) { return Eigen::Vector3d(m.leg.torque_limit); },
                   "motor peak torque hip, knee, ankle [N m]");
  mod.def("make_model3", &make_model3, nb::arg("height"), nb::arg("mass"),
          nb::arg("exo_mass_thigh"), nb::arg("exo_mass_shank"), nb::arg("exo_mass_foot"),
          nb::arg("friction"), nb::arg("gravity"), nb::arg("torque_limit"),
          "The 3-link model of a subject (exoleg::try_make_leg_chain3); ValueError names the "
          "argument, its value and the allowed range.");
  mod.def("model3_defaults", [] {
    const ThreeLinkOptions<double> o;
    return std::vector<double>{o.exo_mass_thigh, o.exo_mass_shank, o.exo_mass_foot,
                               o.friction(0),    o.friction(1),    o.friction(2),
                               o.gravity,        o.torque_limit(0), o.torque_limit(1),
                               o.torque_limit(2)};
  }, "The library's ThreeLinkOptions defaults: exo_mass_thigh, exo_mass_shank, exo_mass_foot "
     "[kg], b1, b2, b3 [N m s/rad], g [m/s^2], torque limit hip, knee, ankle [N m]");
  mod.def(
      "model_defaults",
      [] {
        const ModelOptions<double> o;
        return std::vector<double>{o.hardware.shank_mass,
                                   o.hardware.foot_mass,
                                   o.friction_knee,
                                   o.friction_ankle,
                                   o.gravity,
                                   o.torque_limit_knee,
                                   o.torque_limit_ankle,
                                   o.armature_knee,
                                   o.armature_ankle};
      },
      "The library's ModelOptions defaults: exo_mass_shank, exo_mass_foot [kg], b1, b2 "
      "[N m s/rad], g [m/s^2], torque limit knee, ankle [N m], armature knee, ankle [kg m^2]");

  // The batched dynamics, for the 2-link model and the 3-link one (overloads on the model).
  bind_rows<Model>(mod);
  mod.def("simd_isa", &simd_isa_binding, nb::arg("name") = "",
          "The ISA of the batched dynamics (core/isa.hpp); a name forces it");
  bind_rows<Model3>(mod);
  mod.def("peak_torques", &peak_torques, nb::arg("like"), nb::arg("height"), nb::arg("mass"),
          nb::arg("q"), nb::arg("qd"), nb::arg("qdd"),
          "Peak |tau1|, |tau2| [N m] (n, 2) of each subject over one motion (rows: samples)");
  mod.def("peak_torques", &peak_torques3, nb::arg("like"), nb::arg("height"), nb::arg("mass"),
          nb::arg("q"), nb::arg("qd"), nb::arg("qdd"),
          "Peak |tau1|, |tau2|, |tau3| [N m] (n, 3) of each 3-link subject over one motion");
  mod.def("gait_reference", &gait_reference, nb::arg("period"), nb::arg("t"),
          "The library's normal-gait reference (control::GaitReference) at times t [s]: q "
          "[rad], qd [rad/s], qdd [rad/s^2], each (n, 3)");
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
