#define EXOLEG_INSTANCES_SCALAR double
#include "exoleg_instances.cpp"
