// exoleg control: umbrella header of the control and safety layer (docs/control.md).
#pragma once

#include "exoleg/control/care.hpp"         // IWYU pragma: export
#include "exoleg/control/closed_loop.hpp"  // IWYU pragma: export
#include "exoleg/control/controllers.hpp"  // IWYU pragma: export
#include "exoleg/control/lqr.hpp"          // IWYU pragma: export
#include "exoleg/control/reference.hpp"    // IWYU pragma: export
#include "exoleg/control/safety.hpp"       // IWYU pragma: export
#include "exoleg/control/session.hpp"      // IWYU pragma: export
#include "exoleg/control/types.hpp"        // IWYU pragma: export
#include "exoleg/model/clinical.hpp"       // IWYU pragma: export
