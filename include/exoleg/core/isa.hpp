// exoleg: which SIMD instruction set the batched kernels run on, chosen at run time by the CPU
// the program runs on (desktop API).
//
//   simd_isa()            the one the batches use now: the forced one, else simd_best()
//   simd_best()           the widest this CPU (and its OS) can run: avx512 > avx2 > baseline
//   simd_supported(isa)   whether this CPU can run `isa`
//   simd_force(isa)       makes every batch use `isa` (tests, benchmarks, a user's choice);
//                         an Error (unsupported, field "isa") when the CPU cannot run it
//   simd_unforce()        back to simd_best()
//   simd_isa_from_name("avx2")  the ISA of a name (to_string's names), or an Error
//
// The shipped library is compiled for the baseline (x86-64: SSE2) and carries the wider code
// as functions with target attributes (dynamics/batch.hpp), so one build runs everywhere and
// uses what the machine has. The environment variable EXOLEG_SIMD (a name below) forces an ISA
// from the program's start when the CPU supports it (it is ignored otherwise), for the CLI and
// Python without a flag of their own.
#pragma once

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <string>

#include "exoleg/core/error.hpp"

namespace exoleg {

/// The instruction sets of the batched kernels (dynamics/batch.hpp), narrowest first.
enum class SimdIsa : int {
  baseline = 0,  ///< the build's own: x86-64's SSE2 (2 doubles a register), NEON elsewhere
  avx2 = 1,      ///< AVX2 + FMA: 4 doubles a register, fused multiply-adds
  avx512 = 2,    ///< AVX-512F (+ FMA): 8 doubles a register
};

/// The ISAs in the order of their values.
inline constexpr SimdIsa kSimdIsas[] = {SimdIsa::baseline, SimdIsa::avx2, SimdIsa::avx512};

/// The name of an ISA: "baseline", "avx2", "avx512".
constexpr const char* to_string(SimdIsa isa) noexcept {
  switch (isa) {
    case SimdIsa::avx2:
      return "avx2";
    case SimdIsa::avx512:
      return "avx512";
    case SimdIsa::baseline:
      break;
  }
  return "baseline";
}

/// Doubles per register of an ISA (the batch's lanes).
constexpr int simd_lanes(SimdIsa isa) noexcept {
  return isa == SimdIsa::avx512 ? 8 : isa == SimdIsa::avx2 ? 4 : 2;
}

/// Whether the CPU the program runs on can run `isa` (CPUID and the OS's saved registers, as
/// GCC's __builtin_cpu_supports reads them). The baseline always; the others on x86-64 only.
inline bool simd_supported(SimdIsa isa) noexcept {
#if defined(__x86_64__) && defined(__GNUC__)
  __builtin_cpu_init();
  switch (isa) {
    case SimdIsa::baseline:
      return true;
    case SimdIsa::avx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case SimdIsa::avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("fma");
  }
  return false;
#else
  return isa == SimdIsa::baseline;
#endif
}

/// The widest ISA this CPU can run.
inline SimdIsa simd_best() noexcept {
  if (simd_supported(SimdIsa::avx512)) return SimdIsa::avx512;
  if (simd_supported(SimdIsa::avx2)) return SimdIsa::avx2;
  return SimdIsa::baseline;
}

/// The ISA of a name ("baseline", "sse2" for the same on x86-64, "avx2", "avx512"), or an
/// Error (unknown_name, field "isa").
inline Result<SimdIsa> simd_isa_from_name(const std::string& name) noexcept {
  if (name == "baseline" || name == "sse2") return SimdIsa::baseline;
  if (name == "avx2") return SimdIsa::avx2;
  if (name == "avx512") return SimdIsa::avx512;
  return Error{Errc::unknown_name, "isa", 0.0, 0.0, 0.0, ""};
}

namespace detail {
/// The forced ISA (its value), or -1: none forced.
inline std::atomic<int>& simd_forced() noexcept {
  static std::atomic<int> forced{[]() noexcept {
    const char* env = std::getenv("EXOLEG_SIMD");
    if (env == nullptr) return -1;
    const Result<SimdIsa> r = simd_isa_from_name(env);
    return r.ok() && simd_supported(r.value()) ? static_cast<int>(r.value()) : -1;
  }()};
  return forced;
}
}  // namespace detail

/// Makes every batch run on `isa` from now on; an Error (unsupported, field "isa", value the
/// ISA's number) when this CPU cannot run it (nothing changes then).
inline Error simd_force(SimdIsa isa) noexcept {
  if (!simd_supported(isa)) {
    return Error{Errc::unsupported,
                 "isa",
                 static_cast<double>(isa),
                 0.0,
                 static_cast<double>(simd_best()),
                 ""};
  }
  detail::simd_forced().store(static_cast<int>(isa), std::memory_order_relaxed);
  return Error{};
}

/// Back to the widest ISA of the CPU (ignores EXOLEG_SIMD from now on).
inline void simd_unforce() noexcept { detail::simd_forced().store(-1, std::memory_order_relaxed); }

/// The ISA the batches use now: the forced one, else simd_best().
inline SimdIsa simd_isa() noexcept {
  const int f = detail::simd_forced().load(std::memory_order_relaxed);
  return f >= 0 ? static_cast<SimdIsa>(f) : simd_best();
}

}  // namespace exoleg
