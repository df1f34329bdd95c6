// The precompiled header of the test programs (tests/CMakeLists.txt): Catch2, Eigen and every
// library header, parsed once instead of in each test file, and the extern declarations of the
// instantiations compiled once in exoleg_instances (cmake/instances/exoleg_instances.hpp).
// Build support only: a test file still includes what it uses.
#pragma once

// Eigen's run-time allocation check, as the no-allocation proofs (tests/noalloc) define it.
#ifndef EIGEN_RUNTIME_NO_MALLOC
#define EIGEN_RUNTIME_NO_MALLOC
#endif

#if defined(EXOLEG_USE_INSTANCES)
#include "exoleg_instances.hpp"
#endif

#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include "exoleg/control/control.hpp"
#include "exoleg/exoleg.hpp"
#include "exoleg/sim/simulate.hpp"
