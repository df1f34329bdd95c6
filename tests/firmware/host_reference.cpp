// The SIL therapy session (firmware/apps/session_setup.hpp) computed on the host in double by the
// library: the same loop core instantiated in double with std::sin/std::cos, and the virtual
// leg integrated by exoleg::rk4_step over exoleg::state_derivative. Prints the trace and
// summary in the SIL image's format; exit code as the SIL image's.
// Usage: exoleg_fw_host_reference [injection 0..3]
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "exoleg/dynamics/dynamics.hpp"
#include "exoleg/sim/rk4.hpp"
#include "apps/session_setup.hpp"

int main(int argc, char** argv) {
  using namespace exoleg;
  using namespace exoleg::fw;
  int injection = 0;
  if (argc > 1) {
    if (std::strlen(argv[1]) != 1 || argv[1][0] < '0' || argv[1][0] > '3') {
      std::fprintf(stderr, "usage: exoleg_fw_host_reference [injection 0..3]\n");
      return 2;
    }
    injection = argv[1][0] - '0';
  }
  sil::Setup<double, StdTrig> setup;
  if (!sil::make_setup(setup)) return sil::kExitLimitsNotMet;
  const LegModel<double> model = setup.model;
  std::printf("# exoleg host reference (double): injection %d\n", injection);
  const sil::Summary<double> sum = sil::run<double, StdTrig>(
      setup, static_cast<sil::Injection>(injection),
      [&model](const State<double>& x, const Vector2<double>& tau, double dt) {
        auto f = [&model](double, const State<double>& xs, const Vector2<double>& us) {
          return state_derivative(model, xs, us);
        };
        return rk4_step(f, 0.0, x, tau, dt);
      },
      [](const sil::Sample<double>& s) {
        std::printf("T %u %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f %u\n", s.tick, s.q(0),
                    s.q(1), s.q_ref(0), s.q_ref(1), s.torque(0), s.torque(1), s.effort(0),
                    s.effort(1), s.patient(0), s.patient(1), static_cast<unsigned>(s.fault));
      },
      [](sil::SessionLoop<double, StdTrig>& loop) { loop.ISR_tick(); });
  std::printf("S rms_error_knee_rad %.6f\nS rms_error_ankle_rad %.6f\n", sum.rms_error[0],
              sum.rms_error[1]);
  std::printf("S peak_torque_knee_Nm %.6f\nS peak_torque_ankle_Nm %.6f\n", sum.peak_torque[0],
              sum.peak_torque[1]);
  std::printf("S rms_effort_error_knee_Nm %.6f\nS rms_effort_error_ankle_Nm %.6f\n",
              sum.rms_effort_error[0], sum.rms_effort_error[1]);
  std::printf("S fault %u\nS fault_tick %u\nS zero_torque_after_fault %d\nS running_ticks %u\n",
              static_cast<unsigned>(sum.fault), sum.fault_tick, sum.zero_torque_after_fault ? 1 : 0,
              sum.ticks);
  std::printf("S exit_code %d\n", sum.exit_code);
  return sum.exit_code;
}
