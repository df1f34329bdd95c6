// exoleg._core: one simulation of the nonlinear model by an integrator chosen by name
// (sim/integrator.hpp: the one mapping of names and settings to the integrators), the
// integration without the GIL; the trajectory as arrays and its CSV through the io target.
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>
#include <nanobind/eigen/dense.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "binding.hpp"
#include "exoleg/sim/integrator.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"
#include "io/error.hpp"

namespace exoleg::python {
namespace {

/// The integrator's settings with the caller's overrides (nullopt: the library's default).
struct SettingsArgs {
  std::optional<double> rk4_step, rtol, atol, initial_step, min_step;
  std::optional<long> max_steps;
};

/// One run of the leg `m` (Model: 2 links; Model3: 3 links) of N joints.
template <int N, class M>
Simulation<double, N> simulate(const M& m, const JointState<double, N>& state,
                               const JointVector<double, N>& torque, double t_end, double dt_out,
                               const std::string& integrator, std::optional<double> rk4_step,
                               std::optional<double> rtol, std::optional<double> atol,
                               std::optional<long> max_steps, std::optional<double> initial_step,
                               std::optional<double> min_step) {
  const Result<IntegratorKind> kind = integrator_from_name(integrator);
  if (!kind.ok()) raise_value_error(kind.error());
  SimulationProblem<double, N> p;
  p.initial_state = state;
  p.torque.constant = torque;
  p.t_end = t_end;
  p.dt_out = dt_out;
  IntegratorSettings s;
  if (rk4_step) s.rk4_step = *rk4_step;
  if (rtol) s.rtol = *rtol;
  if (atol) s.atol = *atol;
  if (max_steps) s.max_steps = *max_steps;
  if (initial_step) s.initial_step = *initial_step;
  if (min_step) s.min_step = *min_step;
  Simulation<double, N> sim;
  {
    nb::gil_scoped_release release;
    sim = exoleg::simulate(m.leg, p, kind.value(), s);
  }
  if (sim.status == SimulationStatus::invalid_input) {
    const Error e = sim.error();
    if (e.code == Errc::unsupported && std::string(e.field) == "integrator") {
      throw nb::value_error(
          "integrator: 'taylor' takes the 2-link leg only (its series are of the 2-link closed "
          "form); with links=3 use rk4, dopri5, dop853, cvode-bdf or cvode-adams");
    }
    raise_value_error(e);
  }
  if (!sim.ok()) raise_runtime_error(sim.error());
  return sim;
}

template <int N, class Get>
Array column(const Trajectory<double, N>& tr, Get get) {
  double* out = nullptr;
  Array a = new_array({tr.size()}, out);
  for (std::size_t i = 0; i < tr.size(); ++i) out[i] = get(i);
  return a;
}

/// The rows of a trajectory's vectors (states or torques) as an (n, size) array.
template <class Vector>
Array rows(const std::vector<Vector>& v) {
  constexpr auto size = static_cast<std::size_t>(Vector::RowsAtCompileTime);
  double* out = nullptr;
  Array a = new_array({v.size(), size}, out);
  for (std::size_t i = 0; i < v.size(); ++i) {
    Eigen::Map<Vector>(out + size * i) = v[i];
  }
  return a;
}

/// The result class of a simulation of N joints (SimResult, SimResult3).
template <int N>
void bind_result(nb::module_& mod, const char* name, const char* doc) {
  using Sim = Simulation<double, N>;
  nb::class_<Sim>(mod, name, doc)
      .def_prop_ro("t", [](const Sim& r) {
        return column(r.trajectory, [&](std::size_t i) { return r.trajectory.time[i]; });
      }, kNew, "[s] (n,)")
      .def_prop_ro("x", [](const Sim& r) { return rows(r.trajectory.state); }, kNew,
                   "[rad, rad/s] (n, 2 N)")
      .def_prop_ro("tau", [](const Sim& r) { return rows(r.trajectory.torque); }, kNew,
                   "[N m] (n, N)")
      .def_prop_ro("energy", [](const Sim& r) {
        return column(r.trajectory, [&](std::size_t i) { return r.trajectory.energy[i]; });
      }, kNew, "T + V [J] (n,)")
      .def_ro("stats", &Sim::stats)
      .def(
          "to_csv",
          [](const Sim& r, const std::string& path) {
            try {
              io::write_file_atomically(path, io::trajectory_csv(r.trajectory), "path");
            } catch (const io::InputError& e) {
              throw nb::value_error(e.what());
            }
          },
          nb::arg("path"), "Writes the CSV of `exoleg simulate` (atomically)");
}

}  // namespace

void bind_simulation(nb::module_& mod) {
  using S = IntegratorStats;
  nb::class_<S>(mod, "IntegratorStats", "What the integrator did (sim/simulate.hpp)")
      .def_prop_ro("method", [](const S& s) { return std::string(s.method); })
      .def_ro("steps", &S::steps)
      .def_ro("rhs_evals", &S::rhs_evals)
      .def_ro("jacobian_evals", &S::jacobian_evals)
      .def_ro("fd_jacobian_rhs_evals", &S::fd_jacobian_rhs_evals)
      .def_ro("linear_setups", &S::linear_setups)
      .def_ro("error_test_failures", &S::error_test_failures)
      .def_ro("nonlinear_iterations", &S::nonlinear_iterations)
      .def_ro("nonlinear_failures", &S::nonlinear_failures)
      .def_ro("last_step", &S::last_step, "[s]")
      .def_ro("t_reached", &S::t_reached, "[s]");

  bind_result<2>(mod, "SimResult", "One simulation run (exoleg::Simulation<double>)");
  bind_result<3>(mod, "SimResult3", "One simulation run of the 3-link leg (Simulation<double, 3>)");
  const char* doc =
      "exoleg::simulate with the integrator of that name and the settings given (None: the "
      "library's defaults); ValueError for rejected input, RuntimeError when the integrator "
      "stops early";
  mod.def("simulate", &simulate<2, Model>, nb::arg("model"), nb::arg("state"), nb::arg("torque"),
          nb::arg("t_end"), nb::arg("dt_out"), nb::arg("integrator"), nb::arg("rk4_step").none(),
          nb::arg("rtol").none(), nb::arg("atol").none(), nb::arg("max_steps").none(),
          nb::arg("initial_step").none(), nb::arg("min_step").none(), doc);
  mod.def("simulate", &simulate<3, Model3>, nb::arg("model"), nb::arg("state"), nb::arg("torque"),
          nb::arg("t_end"), nb::arg("dt_out"), nb::arg("integrator"), nb::arg("rk4_step").none(),
          nb::arg("rtol").none(), nb::arg("atol").none(), nb::arg("max_steps").none(),
          nb::arg("initial_step").none(), nb::arg("min_step").none(), doc);
  std::vector<std::string> names;
  for (const IntegratorKind k : kIntegratorKinds) {
    if (integrator_available(k)) names.emplace_back(integrator_name(k));
  }
  mod.attr("integrators") = names;
  mod.attr("default_integrator") = integrator_name(kDefaultIntegrator);
}

}  // namespace exoleg::python
