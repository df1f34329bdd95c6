// exoleg firmware: the plain types the portable loop core shares with its boards and tests.
#pragma once

#include <cstdint>

#include "exoleg/control/safety.hpp"
#include "exoleg/control/types.hpp"

namespace exoleg::fw {

/// A fault code as the firmware reports it (SIL exit code, telemetry): 1..11 are the control
/// layer's exoleg::control::Fault (control/safety.hpp, same numbers); from 32 on, the firmware's own faults.
using FaultCode = std::uint8_t;
using control::Fault;
using control::SafetyLimits;

/// Faults only the firmware can see (sensor and CPU level).
enum class FirmwareFault : std::uint8_t {
  encoder_stuck = 32,  ///< a reading did not change although the leg must have moved
  cpu_fault = 33,      ///< HardFault / MemManage / BusFault / UsageFault handler ran
};

constexpr FaultCode code(Fault f) noexcept { return static_cast<FaultCode>(f); }
constexpr FaultCode code(FirmwareFault f) noexcept { return static_cast<FaultCode>(f); }

enum class Mode : std::uint8_t { starting, running, fault };

/// Everything one tick computed, for telemetry and tests; N joints (2: knee, ankle; 3: hip,
/// knee, ankle).
template <class Scalar, int N = 2>
struct TickStatus {
  using VectorN = JointVector<Scalar, N>;
  Mode mode = Mode::starting;
  FaultCode fault = 0;                     ///< latched fault (0 = none)
  std::uint32_t tick = 0;                  ///< ticks since start/reset
  std::uint32_t fault_tick = 0;            ///< tick at which `fault` latched
  VectorN q = VectorN::Zero();             ///< measured angles [rad]
  VectorN qd = VectorN::Zero();            ///< estimated velocities [rad/s]
  control::Reference<Scalar, N> reference{};  ///< the limited therapy reference
  std::uint8_t clipped = 0;                ///< reference clip bits (soft limits)
  VectorN torque = VectorN::Zero();        ///< commanded, after saturation [N m]
  VectorN effort = VectorN::Zero();        ///< estimated patient torque [N m]
};

}  // namespace exoleg::fw
