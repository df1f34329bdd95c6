// exoleg: umbrella header (everything but the optional CVODE backend).
#pragma once

#include "exoleg/analysis.hpp"         // IWYU pragma: export
#include "exoleg/anthropometry.hpp"    // IWYU pragma: export
#include "exoleg/config.hpp"           // IWYU pragma: export
#include "exoleg/dynamics.hpp"         // IWYU pragma: export
#include "exoleg/equilibria.hpp"       // IWYU pragma: export
#include "exoleg/integrators/rk4.hpp"  // IWYU pragma: export
#include "exoleg/leg_model.hpp"        // IWYU pragma: export
#include "exoleg/linearize.hpp"        // IWYU pragma: export
