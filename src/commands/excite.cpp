// exoleg excite: an optimal excitation trajectory for identification (exoleg/ident/
// excitation.hpp, Swevers et al. 1997) for the predicted leg, written in the `mirror:`
// reference format (t,theta1,theta2; with --links 3 t,theta1,theta2,theta3) so that `exoleg
// control [--links 3] --reference mirror:FILE` runs it.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <ostream>
#include <sstream>

#include "commands/identify.hpp"
#include "common/cli.hpp"
#include "exoleg/ident/excitation.hpp"
#include "io/atomic_file.hpp"
#include "io/csv.hpp"

namespace exoleg::cli {
namespace {

struct ExciteArgs {
  ModelArgs model;
  double duration = 20;
  int harmonics = 5;
  double base_frequency = 0.2;
  unsigned seed = 1;
  std::string output;
};

/// Designs and writes the excitation of the N-link leg `leg` (LegModel or LegChain<3>).
template <int N, class Leg>
void excite_joints(const ExciteArgs& a, const Leg& leg, std::ostream& out) {
  ident::JointExcitationOptions<N> o;
  o.harmonics = a.harmonics;
  o.base_frequency = a.base_frequency;
  o.max_torque = leg.torque_limit;
  o.seed = a.seed;
  if (const Error e = exoleg::detail::check_range("duration", a.duration, 1.0, 3600.0, "s")) {
    throw UsageError(describe(e));
  }
  if (const Error e = ident::validate(o)) throw UsageError(describe(e));
  if (a.output.empty()) throw UsageError("--output: required (the trajectory's CSV file)");
  const ident::JointExcitationDesign<N> d = ident::design_excitation<N>(coefficients(leg), o);
  if (d.violation > 0) {
    throw RunFailure("no trajectory inside the limits was found (largest violation " +
                     std::to_string(d.violation) + "); try fewer --harmonics or another --seed" +
                     (N == 3 ? ", or a --torque-limit that lets the hip carry the leg" : ""));
  }
  const std::string csv =
      excitation_csv(ident::try_sample_excitation(d.trajectory, a.duration).value());
  char buf[128];
  std::snprintf(buf, sizeof buf, "excitation: %d harmonics of %.3g Hz, condition number %.4g",
                a.harmonics, a.base_frequency, d.condition_number);
  if (a.output == "-") {  // the CSV on stdout, the summary on stderr
    out << csv;
    std::cerr << buf << "\n";
    return;
  }
  write_file_atomically(a.output, csv, "--output");
  out << buf << ", written to " << a.output << "\n";
}

void run_excite(const ExciteArgs& a, std::ostream& out) {
  if (a.model.three_links()) {
    excite_joints<3>(a, a.model.chain3(), out);
  } else {
    excite_joints<2>(a, a.model.model(), out);
  }
}

}  // namespace

void add_excite_command(CLI::App& app, Action& action) {
  const auto [sub, a] = add_command<ExciteArgs>(
      app, action, "excite",
      "Design a periodic Fourier-series excitation trajectory (inside the range of motion, speed "
      "and torque limits, minimal regressor condition number) as a mirror: reference CSV",
      run_excite);
  a->model.add_to(*sub);
  a->model.add_links_to(*sub);
  sub->add_option("--duration", a->duration, "Length of the trajectory [s]")
      ->check(finite_number())
      ->capture_default_str();
  sub->add_option("--harmonics", a->harmonics, "Harmonics of the Fourier series")
      ->capture_default_str();
  sub->add_option("--base-frequency", a->base_frequency, "Base frequency [Hz] (period 1/f)")
      ->check(finite_number())
      ->capture_default_str();
  sub->add_option("--seed", a->seed, "Seed of the random search (deterministic)")
      ->capture_default_str();
  sub->add_option("--output", a->output,
                  "The trajectory CSV t,theta1,theta2 [s, rad] (with --links 3 also theta3; "
                  "written atomically); - for stdout (then the summary goes to stderr)")
      ->required();
}

}  // namespace exoleg::cli
