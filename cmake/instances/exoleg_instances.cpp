// The explicit instantiation definitions declared in exoleg_instances.hpp, for the scalar
// EXOLEG_INSTANCES_SCALAR (float or double: one file each, compiled in parallel).
#define EXOLEG_INSTANCES_DEFINITION
#include "exoleg_instances.hpp"

EXOLEG_EIGEN_INSTANCES(, EXOLEG_INSTANCES_SCALAR)

namespace exoleg {
EXOLEG_ANALYSIS_INSTANCES(, EXOLEG_INSTANCES_SCALAR)
}  // namespace exoleg
namespace exoleg::control {
EXOLEG_CONTROL_INSTANCES(, EXOLEG_INSTANCES_SCALAR)
}  // namespace exoleg::control
