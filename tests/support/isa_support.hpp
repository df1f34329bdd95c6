// The batches' tests on every ISA (core/isa.hpp): the ISAs this machine runs, and forcing one
// for a scope.
#pragma once

#include <catch2/catch.hpp>

#include <vector>

#include "exoleg/core/isa.hpp"

namespace exoleg::test {

/// Forces `isa` for the lifetime of the object (and restores the default after).
struct ForcedIsa {
  explicit ForcedIsa(SimdIsa isa) { REQUIRE_FALSE(simd_force(isa)); }
  ~ForcedIsa() { simd_unforce(); }
  ForcedIsa(const ForcedIsa&) = delete;
  ForcedIsa& operator=(const ForcedIsa&) = delete;
};

/// The ISAs this machine runs (the baseline at least).
inline std::vector<SimdIsa> supported_isas() {
  std::vector<SimdIsa> out;
  for (SimdIsa isa : kSimdIsas) {
    if (simd_supported(isa)) out.push_back(isa);
  }
  return out;
}

}  // namespace exoleg::test
