#define EXOLEG_INSTANCES_SCALAR float
#include "exoleg_instances.cpp"
