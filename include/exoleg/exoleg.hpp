// exoleg: umbrella header of the library's model layers — core types and errors, the subject
// model and LegModel, the N-link leg (LegChain), the dynamics, the linearization with its
// analysis and equilibria, and the fixed-step RK4. All of it builds with -fno-exceptions
// (firmware).
//
// The other layers have headers of their own (layout: README, "Layout"):
//   exoleg/sim/simulate.hpp          simulation API (desktop: std::vector trajectories)
//   exoleg/sim/cvode.hpp             SUNDIALS CVODE backend (CMake component exoleg::cvode)
//   exoleg/control/control.hpp       controllers, references, safety, sessions, closed loop
//   exoleg/dynamics/kernel.hpp       the firmware's dynamics kernel and trigonometry policies
#pragma once

#include "exoleg/core/config.hpp"            // IWYU pragma: export
#include "exoleg/core/error.hpp"             // IWYU pragma: export
#include "exoleg/core/constants.hpp"         // IWYU pragma: export
#include "exoleg/core/types.hpp"             // IWYU pragma: export
#include "exoleg/dynamics/chain.hpp"         // IWYU pragma: export
#include "exoleg/dynamics/coefficients.hpp"  // IWYU pragma: export
#include "exoleg/dynamics/dynamics.hpp"      // IWYU pragma: export
#include "exoleg/dynamics/realization.hpp"   // IWYU pragma: export
#include "exoleg/linear/analysis.hpp"        // IWYU pragma: export
#include "exoleg/linear/chain_jacobians.hpp" // IWYU pragma: export
#include "exoleg/linear/equilibria.hpp"      // IWYU pragma: export
#include "exoleg/linear/linearize.hpp"       // IWYU pragma: export
#include "exoleg/model/anthropometry.hpp"    // IWYU pragma: export
#include "exoleg/model/chain.hpp"            // IWYU pragma: export
#include "exoleg/model/clinical.hpp"         // IWYU pragma: export
#include "exoleg/model/leg_model.hpp"        // IWYU pragma: export
#include "exoleg/sim/rk4.hpp"                // IWYU pragma: export
