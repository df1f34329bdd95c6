// exoleg._core: a closed-loop therapy session (control/simulate_session.hpp: the one session
// driver), the reference parsed by the io target (io/session_reference.hpp, the CLI's syntax),
// the rows kept as arrays and as the CSV of `exoleg control` (io/csv.hpp), the run without the
// GIL.
#include <nanobind/eigen/dense.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "binding.hpp"
#include "exoleg/control/simulate_session.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/error.hpp"
#include "io/session_reference.hpp"
#if EXOLEG_WITH_CVODE
#include "exoleg/sim/cvode.hpp"
#endif

namespace exoleg::python {
namespace {

/// The columns of a session's rows (io::session_csv_header without a patient; the 3-link
/// leg's: session_csv_header3).
const std::vector<std::string> kColumns = {"t",          "theta1",     "omega1", "theta2",
                                           "omega2",     "ref_theta1", "ref_theta2", "tau1",
                                           "tau2",       "clipped",    "fault"};
const std::vector<std::string> kColumns3 = {
    "t",          "theta1",     "omega1",     "theta2", "omega2", "theta3",  "omega3", "ref_theta1",
    "ref_theta2", "ref_theta3", "tau1",       "tau2",   "tau3",   "clipped", "fault"};

/// A session's summary for Python (control::SessionSummaryOf<N>, sized by its joints).
struct Summary {
  long rows = 0;
  Eigen::VectorXd rms_tracking_error;          ///< per joint, rows before a fault [rad]
  Eigen::VectorXd rms_tracking_error_settled;  ///< from the end of the first period [rad]
  Eigen::VectorXd peak_torque;                 ///< max |tau| [N m]
  Eigen::VectorXd rms_torque;                  ///< [N m]
  long saturated_ticks = 0;
  long clipped_ticks = 0;
  std::string fault;        ///< the latched fault's name ("none")
  double fault_time = 0;    ///< [s]
  std::optional<double> patient_work_share;  ///< the cooperative measure (0 without a patient)
};

template <int N>
Summary summary_of(const control::SessionSummaryOf<N>& s) {
  Summary p;
  p.rows = s.rows;
  p.rms_tracking_error = s.rms_tracking_error();
  p.rms_tracking_error_settled = s.rms_tracking_error_settled();
  p.peak_torque = s.peak_torque;
  p.rms_torque = s.rms_torque();
  p.saturated_ticks = s.saturated_ticks;
  p.clipped_ticks = s.clipped_ticks;
  p.fault = control::fault_name(s.fault);
  p.fault_time = s.fault_time;
  p.patient_work_share = s.measures.patient_work_share();
  return p;
}

/// One session: its rows (values, row after row, and the CSV text) and the summary.
struct ControlRun {
  std::vector<double> values;
  std::string csv;
  Summary summary;
  std::string reference;  ///< the specification as given ("sine" when empty)
  const std::vector<std::string>* columns = &kColumns;
};

/// ValueError unless `plant` is "rk4" or "cvode" (and cvode is built in).
void check_plant(const std::string& plant) {
#if !EXOLEG_WITH_CVODE
  if (plant == "cvode") {
    throw nb::value_error("plant: 'cvode': this exoleg is built without SUNDIALS");
  }
#endif
  if (plant != "cvode" && plant != "rk4") {
    throw nb::value_error(("plant: '" + plant + "' is not one of rk4, cvode").c_str());
  }
}

/// A subject of the believed leg's options: the real leg of the session (plant_height,
/// plant_mass), ValueError naming the plant_ argument.
LegModeld leg_of(const Model& like, const Subject<double>& s) {
  const Result<LegModeld> leg = try_make_leg_model(s, like.options);
  if (!leg.ok()) {
    const std::string field = leg.error().field == nullptr ? "" : leg.error().field;
    Error named = leg.error();
    const std::string argument = "plant_" + field;
    if (field == "height" || field == "mass") named.field = argument.c_str();
    raise_value_error(named);
  }
  return leg.value();
}

LegModeld patient_leg(const Subject<double>& s, const ModelOptions<double>& o) {
  const Result<LegModeld> leg = control::patient_leg_model(s, o);
  if (!leg.ok()) raise_value_error(leg.error());
  return leg.value();
}

ControlRun run_control(const Model& m, const std::string& controller,
                       const std::string& reference, double rate, double t_end,
                       std::optional<double> plant_height, std::optional<double> plant_mass,
                       const std::string& plant, int substeps,
                       std::optional<Eigen::Vector4d> initial,
                       std::optional<Eigen::Vector4d> rom_deg,
                       std::optional<Eigen::Vector2d> safe_damping) {
  const std::optional<control::ControllerKind> kind = control::controller_kind(controller);
  if (!kind) {
    throw nb::value_error(("controller: '" + controller +
                           "' is not one of gravity, pd-gravity, computed-torque, lqr, "
                           "transparent, impedance, assist-as-needed")
                              .c_str());
  }
  control::SessionOptions o;
  o.controller = *kind;
  o.rate = rate;
  o.t_end = t_end;
  o.substeps = substeps;
  if (initial) o.initial = State<double>(*initial);
  if (rom_deg) {
    o.rom = RangeOfMotion<double>{deg_to_rad((*rom_deg)(0)), deg_to_rad((*rom_deg)(1)),
                                  deg_to_rad((*rom_deg)(2)), deg_to_rad((*rom_deg)(3))};
  }
  if (safe_damping) o.safe_damping = *safe_damping;
  const Subject<double> real{plant_height.value_or(m.subject.height),
                             plant_mass.value_or(m.subject.mass)};
  control::SessionLegs legs;
  legs.believed = m.leg;
  legs.real = (plant_height || plant_mass) ? leg_of(m, real) : m.leg;
  legs.believed_patient = patient_leg(m.subject, m.options);
  legs.real_patient = patient_leg(real, m.options);
  io::ReferenceSource src;
  try {
    src = io::parse_reference(reference, "reference");
  } catch (const io::InputError& e) {
    throw nb::value_error(e.what());
  }
  if (Error e = control::validate(o, src.reference)) raise_value_error(e);
  check_plant(plant);
  ControlRun run;
  run.reference = src.description;
  run.csv = io::session_csv_header(false);
  const std::size_t rows = static_cast<std::size_t>(o.ticks()) + 1;
  run.values.reserve(rows * kColumns.size());
  auto sink = [&run](const control::SessionRow& r) {
    const State<double>& x = r.x;
    const double row[] = {r.t,         x(0),         x(1),         x(2),
                          x(3),        r.tick.ref.q(0), r.tick.ref.q(1), r.tick.torque(0),
                          r.tick.torque(1), r.tick.clipped != 0 ? 1.0 : 0.0,
                          static_cast<double>(r.tick.fault)};
    run.values.insert(run.values.end(), std::begin(row), std::end(row));
    io::append_csv_row(r, false, run.csv);
  };
  Result<control::SessionSummary> s = Error{};
  {
    nb::gil_scoped_release release;
#if EXOLEG_WITH_CVODE
    if (plant == "cvode") {
      s = control::simulate_session(legs, src.reference, o, CvodePlant{legs.real, CvodeOptions{}},
                                    sink);
    } else {
      s = control::simulate_session(legs, src.reference, o, sink);
    }
#else
    s = control::simulate_session(legs, src.reference, o, sink);
#endif
  }
  if (!s.ok()) raise_runtime_error(s.error(), "LQR design failed");
  if (s.value().plant_failed) {
    throw std::runtime_error("the plant failed on the sample at t = " +
                             std::to_string(s.value().plant_failure_time) + " s");
  }
  run.summary = summary_of(s.value());
  return run;
}

/// A 3-link session (control::simulate_session of SessionLegs3) on the RK4 or CVODE plant: the leg
/// of `m` (the real leg of plant_height, plant_mass with its options), following
/// gait[:period=S].
ControlRun run_control3(const Model3& m, const std::string& controller,
                        const std::string& reference, double rate, double t_end,
                        std::optional<double> plant_height, std::optional<double> plant_mass,
                        int substeps, const std::string& plant) {
  check_plant(plant);
  const std::optional<control::ControllerKind> kind = control::controller_kind(controller);
  if (!kind) {
    throw nb::value_error(("controller: '" + controller +
                           "' is not one of gravity, pd-gravity, computed-torque, lqr, "
                           "transparent, impedance, assist-as-needed (3 links)")
                              .c_str());
  }
  control::SessionOptions o;
  o.controller = *kind;
  o.rate = rate;
  o.t_end = t_end;
  o.substeps = substeps;
  if (Error e = control::validate3(o)) raise_value_error(e);
  control::SessionLegs3 legs{m.leg, m.leg};
  if (plant_height || plant_mass) {
    const Subject<double> real{plant_height.value_or(m.subject.height),
                               plant_mass.value_or(m.subject.mass)};
    const Result<LegChain<double, 3>> leg = try_make_leg_chain3(real, m.options);
    if (!leg.ok()) {
      const std::string field = leg.error().field == nullptr ? "" : leg.error().field;
      Error named = leg.error();
      const std::string argument = "plant_" + field;
      if (field == "height" || field == "mass") named.field = argument.c_str();
      raise_value_error(named);
    }
    legs.real = leg.value();
  }
  // The patient's legs alone (no hardware, no friction), for the cooperative controllers: of
  // the model's subject (the controller's belief) and of the real one.
  const Subject<double> real_subject{plant_height.value_or(m.subject.height),
                                     plant_mass.value_or(m.subject.mass)};
  for (const auto& [leg, subject] : {std::pair{&legs.believed_patient, m.subject},
                                     std::pair{&legs.real_patient, real_subject}}) {
    const Result<LegChain<double, 3>> p = control::patient_leg_model(subject, m.options);
    if (!p.ok()) raise_value_error(p.error());
    *leg = p.value();
  }
  io::ReferenceSource3 src;
  try {
    src = io::parse_reference3(reference, "reference");
  } catch (const io::InputError& e) {
    throw nb::value_error(e.what());
  }
  ControlRun run;
  run.columns = &kColumns3;
  run.reference = src.description;
  run.csv = io::session_csv_header3();
  run.values.reserve((static_cast<std::size_t>(o.ticks()) + 1) * kColumns3.size());
  auto sink = [&run](const control::SessionRowOf<3>& r) {
    const JointState<double, 3>& x = r.x;
    const control::TickResult<double, 3>& k = r.tick;
    const double row[] = {r.t,         x(0),        x(1),        x(2),        x(3),
                          x(4),        x(5),        k.ref.q(0),  k.ref.q(1),  k.ref.q(2),
                          k.torque(0), k.torque(1), k.torque(2), k.clipped != 0 ? 1.0 : 0.0,
                          static_cast<double>(k.fault)};
    run.values.insert(run.values.end(), std::begin(row), std::end(row));
    io::append_csv_row(r, run.csv);
  };
  Result<control::SessionSummaryOf<3>> s = Error{};
  {
    nb::gil_scoped_release release;
#if EXOLEG_WITH_CVODE
    if (plant == "cvode") {
      s = control::simulate_session(legs, src.reference, o,
                                    CvodePlantOf<3>{legs.real, CvodeOptions{}}, sink);
    } else {
      s = control::simulate_session(legs, src.reference, o, sink);
    }
#else
    s = control::simulate_session(legs, src.reference, o, sink);
#endif
  }
  if (!s.ok()) raise_value_error(s.error());
  if (s.value().plant_failed) {
    throw std::runtime_error("the plant failed on the sample at t = " +
                             std::to_string(s.value().plant_failure_time) + " s");
  }
  run.summary = summary_of(s.value());
  return run;
}

}  // namespace

void bind_control(nb::module_& mod) {
  using S = Summary;
  nb::class_<S>(mod, "SessionSummary",
                "What a session gives back (control::SessionSummaryOf<N>: N joints)")
      .def_ro("rows", &S::rows)
      .def_ro("rms_tracking_error", &S::rms_tracking_error,
              "per joint, over the rows before a fault [rad]")
      .def_ro("rms_tracking_error_settled", &S::rms_tracking_error_settled,
              "per joint, from the end of the reference's first period [rad] (zero when not "
              "periodic)")
      .def_ro("peak_torque", &S::peak_torque, "max |tau| [N m]")
      .def_ro("rms_torque", &S::rms_torque, "[N m]")
      .def_ro("saturated_ticks", &S::saturated_ticks)
      .def_ro("clipped_ticks", &S::clipped_ticks)
      .def_ro("fault", &S::fault, "the latched fault's name (\"none\" when none latched)")
      .def_ro("fault_time", &S::fault_time, "[s] of the first faulted row")
      .def_ro("patient_work_share", &S::patient_work_share,
              "the patient's share of the positive work (0 without a patient)");

  nb::class_<ControlRun>(mod, "ControlRun", "One session's rows and summary")
      .def_ro("summary", &ControlRun::summary)
      .def_ro("reference", &ControlRun::reference)
      .def_prop_ro("columns", [](const ControlRun& r) { return *r.columns; })
      .def_prop_ro(
          "values",
          [](const ControlRun& r) {
            double* out = nullptr;
            const std::size_t n = r.values.size() / r.columns->size();
            Array a = new_array({n, r.columns->size()}, out);
            std::copy(r.values.begin(), r.values.end(), out);
            return a;
          },
          kNew, "(rows, columns)")
      .def(
          "to_csv",
          [](const ControlRun& r, const std::string& path) {
            try {
              io::write_file_atomically(path, r.csv, "path");
            } catch (const io::InputError& e) {
              throw nb::value_error(e.what());
            }
          },
          nb::arg("path"), "Writes the CSV of `exoleg control` (the io target's writer)");
  mod.def("control", &run_control, nb::arg("model"), nb::arg("controller"), nb::arg("reference"),
          nb::arg("rate"), nb::arg("t_end"), nb::arg("plant_height").none(),
          nb::arg("plant_mass").none(), nb::arg("plant"), nb::arg("substeps"),
          nb::arg("initial").none(), nb::arg("rom").none(), nb::arg("safe_damping").none(),
          "control::simulate_session of the model's leg (the real leg of plant_height, "
          "plant_mass with the model's options); ValueError for rejected input");
  mod.def("control3", &run_control3, nb::arg("model"), nb::arg("controller"),
          nb::arg("reference"), nb::arg("rate"), nb::arg("t_end"), nb::arg("plant_height").none(),
          nb::arg("plant_mass").none(), nb::arg("substeps"), nb::arg("plant"),
          "control::simulate_session of the 3-link leg (gait[:period=S], plant rk4 or cvode); "
          "ValueError for rejected input");
  const control::SessionOptions defaults;
  mod.attr("control_defaults") =
      std::vector<double>{defaults.rate, defaults.t_end, static_cast<double>(defaults.substeps)};
#if EXOLEG_WITH_CVODE
  mod.attr("default_plant") = "cvode";
#else
  mod.attr("default_plant") = "rk4";
#endif
}

}  // namespace exoleg::python
