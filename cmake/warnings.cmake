# Warnings for exoleg's own targets (never forced on consumers of the INTERFACE target).
# EXOLEG_WARNINGS_AS_ERRORS is set by the dev and CI presets.
option(EXOLEG_WARNINGS_AS_ERRORS "Treat warnings as errors in exoleg's own targets" OFF)

add_library(exoleg_warnings INTERFACE)
add_library(exoleg::warnings ALIAS exoleg_warnings)
target_compile_options(
  exoleg_warnings
  INTERFACE -Wall
            -Wextra
            -Wpedantic
            -Wshadow
            -Wconversion
            -Wsign-conversion
            -Wdouble-promotion
            -Wnon-virtual-dtor
            -Wold-style-cast
            -Wcast-align
            -Wunused
            -Woverloaded-virtual
            -Wnull-dereference
            $<$<BOOL:${EXOLEG_WARNINGS_AS_ERRORS}>:-Werror>
            # GCC 12 at -O2/-O3 reports Eigen's fixed-size JacobiSVD (analysis.hpp) as "may be
            # used uninitialized" inside emmintrin.h: a known false positive of the inliner.
            # It stays a warning, not an error.
            $<$<CXX_COMPILER_ID:GNU>:-Wno-error=maybe-uninitialized>)
