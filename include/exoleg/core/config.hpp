// exoleg: configuration: the compiler attributes of hot code and whether exceptions exist.
//
// The library must build with -fno-exceptions (the motor-controller firmware); the throwing
// desktop API (core/error.hpp) is compiled only when EXOLEG_HAS_EXCEPTIONS is 1.
#pragma once

#if defined(__GNUC__)
/// Inline everything a function calls (GCC/Clang): a hot function becomes one straight-line
/// body whatever the inliner's budget for its translation unit (in a large one, GCC stops
/// inlining Eigen's fixed-size assignments and the dynamics, and each becomes a call).
#define EXOLEG_FLATTEN __attribute__((flatten))
/// An evaluation called from many places of one hot function (the Dormand-Prince stages):
/// one flattened body, called, instead of a copy inlined at every call site.
#define EXOLEG_HOT_CALL __attribute__((noinline, flatten))
/// A private helper that two public entry points share (a controller's law, with and without
/// the caller's trigonometry): inlined into each, so neither pays a call for the sharing.
#define EXOLEG_INLINE __attribute__((always_inline)) inline
#else
#define EXOLEG_FLATTEN
#define EXOLEG_HOT_CALL
#define EXOLEG_INLINE inline
#endif

#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
#define EXOLEG_HAS_EXCEPTIONS 1
#else
#define EXOLEG_HAS_EXCEPTIONS 0
#endif
