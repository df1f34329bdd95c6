// exoleg: umbrella header of the core — subject model, LegModel, dynamics, Jacobians, state
// space and its analysis, static equilibria and RK4. All of it builds with -fno-exceptions.
//
// The other parts have headers of their own:
//   exoleg/simulate.hpp               simulation API (desktop: std::vector trajectories)
//   exoleg/integrators/cvode.hpp      SUNDIALS CVODE backend (CMake component exoleg::cvode)
//   exoleg/control/control.hpp        controllers, references, clinical angles, safety
//   exoleg/fast_trig.hpp, exoleg/dynamics_kernel.hpp   opt-in fast float path of the firmware
#pragma once

#include "exoleg/analysis.hpp"         // IWYU pragma: export
#include "exoleg/anthropometry.hpp"    // IWYU pragma: export
#include "exoleg/config.hpp"           // IWYU pragma: export
#include "exoleg/dynamics.hpp"         // IWYU pragma: export
#include "exoleg/equilibria.hpp"       // IWYU pragma: export
#include "exoleg/integrators/rk4.hpp"  // IWYU pragma: export
#include "exoleg/leg_model.hpp"        // IWYU pragma: export
#include "exoleg/linearize.hpp"        // IWYU pragma: export
