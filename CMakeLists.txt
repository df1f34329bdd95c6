cmake_minimum_required(VERSION 3.21)

project(
  exoleg
  VERSION 0.1.0
  DESCRIPTION "Knee/ankle dynamics of a 2-DOF lower-limb rehabilitation exoskeleton"
  LANGUAGES CXX)

include(cmake/prelude.cmake)
include(cmake/ccache.cmake)

# ---- Options ----
# Tests, benchmarks and tools only when developing exoleg itself (cmake-init's pattern): a parent
# project that adds exoleg with add_subdirectory or FetchContent builds none of them.
option(EXOLEG_DEVELOPER_MODE "Build exoleg's tests, benchmarks and tools" OFF)
# The test and dev presets turn the benchmarks off: the bench preset builds them, in Release.
option(EXOLEG_BUILD_BENCHMARKS "With EXOLEG_DEVELOPER_MODE: build the benchmarks" ON)
option(EXOLEG_BUILD_TOOLS "Build the exoleg command-line tool" ${PROJECT_IS_TOP_LEVEL})
# The CVODE backend is on when SUNDIALS 6.4 is found (a plain `cmake -S . -B build` gets the
# whole tool), off otherwise; -DEXOLEG_WITH_SUNDIALS=ON/OFF decides explicitly.
if(NOT DEFINED EXOLEG_WITH_SUNDIALS)
  find_package(SUNDIALS 6.4 CONFIG QUIET)
  set(EXOLEG_SUNDIALS_DEFAULT "${SUNDIALS_FOUND}")
else()
  set(EXOLEG_SUNDIALS_DEFAULT OFF)
endif()
option(EXOLEG_WITH_SUNDIALS "Provide the exoleg::cvode component (SUNDIALS CVODE backend)"
       ${EXOLEG_SUNDIALS_DEFAULT})
option(EXOLEG_INSTALL "Generate install rules" ${PROJECT_IS_TOP_LEVEL})
option(EXOLEG_BUILD_FIRMWARE "Build the STM32F405 firmware images (cross toolchain only)" OFF)
option(EXOLEG_BUILD_FUZZERS "Build the libFuzzer harnesses (clang; preset fuzz, fuzz/)" OFF)

# ---- The header-only library ----
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_library(exoleg INTERFACE)
add_library(exoleg::exoleg ALIAS exoleg)
target_include_directories(
  exoleg INTERFACE "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>"
                   "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_compile_features(exoleg INTERFACE cxx_std_17)
target_link_libraries(exoleg INTERFACE Eigen3::Eigen)
# The batches' wide vectors (core/lanes.hpp) live only inside functions compiled for their ISA;
# GCC still notes, at the end of a translation unit, that such a vector passed by value would
# have another ABI without AVX. The note is about calls that never happen (dynamics/batch.hpp).
target_compile_options(exoleg INTERFACE $<$<CXX_COMPILER_ID:GNU>:-Wno-psabi>)

include(cmake/components.cmake OPTIONAL)

if(EXOLEG_INSTALL)
  include(cmake/install-rules.cmake)
endif()

# ---- Developer targets ----
if(EXOLEG_DEVELOPER_MODE OR EXOLEG_BUILD_TOOLS)
  include(cmake/warnings.cmake)
  include(cmake/instances.cmake)
endif()

# The file readers and writers (io/, exoleg::io) of every face that reads or writes a file: the
# tool, the fuzzers and the Python extension.
if(EXOLEG_BUILD_TOOLS OR EXOLEG_BUILD_FUZZERS OR SKBUILD)
  add_subdirectory(io)
endif()

# The tool; the fuzz build configures only its parsers (src/CMakeLists.txt: exoleg_cli_inputs).
if(EXOLEG_BUILD_TOOLS OR EXOLEG_BUILD_FUZZERS)
  add_subdirectory(src)
endif()

# The Python package's extension (pyproject.toml, docs/python.md): only under scikit-build-core.
if(SKBUILD)
  add_subdirectory(python)
endif()

if(EXOLEG_BUILD_FIRMWARE)
  add_subdirectory(firmware)
endif()

if(EXOLEG_DEVELOPER_MODE)
  enable_testing()
  add_subdirectory(tests)
  if(EXOLEG_BUILD_BENCHMARKS AND EXISTS "${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt")
    add_subdirectory(bench)
  endif()
endif()

# The fuzzing harnesses (libFuzzer, preset fuzz), or their corpus replay tests (dev).
if(EXOLEG_BUILD_FUZZERS OR (EXOLEG_DEVELOPER_MODE AND EXOLEG_BUILD_TOOLS))
  add_subdirectory(fuzz)
endif()
