find_package(Catch2 2.13 REQUIRED)
include(Catch)

# The unit suite, grouped as the library is (README, "Layout"): tests/<folder>/ tests
# include/exoleg/<folder>/, one Catch2 program per folder, so that the groups compile in
# parallel and a change rebuilds only its group.
#   core/ model/ dynamics/ linear/ sim/ export/ ident/ control/   the library, layer by layer
#                                            (paper/ is checked end to end by cli: reproduce)
#   batch/                                   sim/batch.hpp, a program of its own for ThreadSanitizer
#   cli/                                     the built `exoleg` tool, end to end
#   noalloc/  longrun/                       the no-allocation proofs (replaced operator new),
#                                            the hour-long sessions
#   noexceptions/  firmware/  package/       the firmware's flags, its loop's host tests, consumers
#   structure/                               the layout's dependency rules
# Tests tagged [slow] in Catch2 (the soaks, the one-hour sessions, the 10^7-argument accuracy
# scans, the longest simulations) get the ctest label `slow`: the quick suite of scripts/test
# (test preset test) leaves them out; scripts/test --sanitize (CI) runs them.
# exoleg_discover_tests(target prefix [ALL_SLOW]): ALL_SLOW for a program of slow tests alone
# (Catch2 warns about a test list that a spec leaves empty).
function(exoleg_discover_tests target prefix)
  get_target_property(sources ${target} SOURCES)
  set(has_slow OFF)
  foreach(source ${sources})
    get_filename_component(source "${source}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    file(STRINGS "${source}" tagged REGEX "\\[slow\\]")
    if(tagged)
      set(has_slow ON)
    endif()
  endforeach()
  if(NOT "ALL_SLOW" IN_LIST ARGN)
    catch_discover_tests(${target} TEST_SPEC "~[slow]" TEST_PREFIX "${prefix}")
  endif()
  if(has_slow)
    catch_discover_tests(${target} TEST_SPEC "[slow]" TEST_PREFIX "${prefix}"
                         PROPERTIES LABELS slow)
  endif()
endfunction()

function(exoleg_add_test_group group)
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${group}/test_*.cpp")
  set(target "exoleg_${group}_tests")
  set(extra ${ARGN})
  list(REMOVE_ITEM extra ALL_SLOW)
  set(all_slow "")
  if("ALL_SLOW" IN_LIST ARGN)
    set(all_slow ALL_SLOW)
  endif()
  add_executable(${target} ${sources} ${extra})
  target_include_directories(${target} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(${target} PRIVATE exoleg::exoleg exoleg::warnings Catch2::Catch2WithMain)
  if(TARGET exoleg::cvode)
    target_link_libraries(${target} PRIVATE exoleg::cvode)
    target_compile_definitions(${target} PRIVATE EXOLEG_TEST_WITH_CVODE=1)
  endif()
  exoleg_discover_tests(${target} "${group}: " ${all_slow})
  set(EXOLEG_LAST_TEST_TARGET ${target} PARENT_SCOPE)
endfunction()

# The library groups and the CLI tests link the analysis/CARE instantiations compiled once
# (cmake/instances.cmake) and share one precompiled header: Catch2, Eigen, the library's
# headers and the instantiations' extern declarations (support/pch.hpp). The instantiations
# are compiled with Eigen's run-time allocation check (EIGEN_RUNTIME_NO_MALLOC), so that the
# no-allocation proofs check them as well.
option(EXOLEG_TEST_PCH "Precompile Catch2, Eigen and exoleg's headers for the test programs" ON)
set(EXOLEG_TEST_PCH_DONOR "")
function(exoleg_test_speedups target)
  if(NOT EXOLEG_TEST_PCH)
    exoleg_use_instances(${target})
  else()
    exoleg_use_instances(${target} NO_FORCE_INCLUDE)
    if(EXOLEG_TEST_PCH_DONOR)
      target_precompile_headers(${target} REUSE_FROM ${EXOLEG_TEST_PCH_DONOR})
    else()
      target_precompile_headers(${target} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/support/pch.hpp")
      set(EXOLEG_TEST_PCH_DONOR ${target} PARENT_SCOPE)
    endif()
  endif()
endfunction()

foreach(group model dynamics linear sim export control)
  exoleg_add_test_group(${group})
  exoleg_test_speedups(exoleg_${group}_tests)
endforeach()
# The gait data's CSV, which tests/control/test_gait.cpp checks gait_data.hpp against.
target_compile_definitions(
  exoleg_control_tests PRIVATE EXOLEG_GAIT_CSV="${PROJECT_SOURCE_DIR}/data/gait/schwartz2008_free.csv")
# The trigonometry scans (FastTrig on 10^6 arguments, the kernel on exoleg::sincos and its
# anchored RK4 stages over 10^5 steps) are built with optimisation whatever the build type, as
# in their former programs, so that they take seconds, not minutes; hence without the shared
# precompiled header (built at -O0).
set_source_files_properties(dynamics/test_fast_trig.cpp dynamics/test_kernel_trig.cpp
                            sim/test_kernel_rk4.cpp
                            PROPERTIES COMPILE_OPTIONS -O2 SKIP_PRECOMPILE_HEADERS ON)
# The batches (dynamics/batch.hpp, sim/batch_step.hpp): their tests are built with -O2 whatever
# the build type, so that the ISA code tested is the code users run (the batch group,
# tests/batch, runs simulate_batch's RK4 lanes at the build's own -O0).
set_source_files_properties(dynamics/test_dynamics_batch.cpp sim/test_batch_step.cpp
                            noalloc/test_noalloc_batch.cpp ident/test_regressor_batch.cpp
                            PROPERTIES COMPILE_OPTIONS -O2 SKIP_PRECOMPILE_HEADERS ON)

# core/: exoleg::sincos against correctly rounded references (10^7 arguments per scalar): built
# with optimisation whatever the build type, so the group takes seconds, not minutes.
exoleg_add_test_group(core)
target_compile_options(exoleg_core_tests PRIVATE -O2)

# The batch (sim/batch.hpp): its own program without the precompiled header or the
# instantiations, so that scripts/ci/tsan.sh builds only it with ThreadSanitizer.
exoleg_add_test_group(batch)
find_package(Threads REQUIRED)
target_link_libraries(exoleg_batch_tests PRIVATE Threads::Threads)
# Identification (exoleg/ident/): the regressor, least squares, RLS, the log pipeline end to
# end. Its own flags: -O1, so that the end-to-end sessions (20 s logs, cross-validated
# filtering) run in seconds in the Debug preset; hence no shared precompiled header.
exoleg_add_test_group(ident)
target_compile_options(exoleg_ident_tests PRIVATE -O1)

# Every public header compiles on its own: first in its translation unit (no precompiled
# header, nothing included before it) and twice (its include guard), one object file per
# header, with the project's warnings. A header that leans on what another header included
# before it fails the build (sincos.hpp once included <emmintrin.h> inside namespace exoleg:
# it compiled only where Eigen came first, as in the precompiled header).
# The sanitizer build (preset dev) compiles them; the quick test build (preset test) does not.
option(EXOLEG_HEADER_CHECK "Compile every public header alone (exoleg_header_check)" ON)
if(EXOLEG_HEADER_CHECK)
  file(GLOB_RECURSE exoleg_public_headers CONFIGURE_DEPENDS RELATIVE "${PROJECT_SOURCE_DIR}/include"
       "${PROJECT_SOURCE_DIR}/include/exoleg/*.hpp")
  set(exoleg_header_check_sources "")
  foreach(header ${exoleg_public_headers})
    if(header STREQUAL "exoleg/sim/cvode.hpp" AND NOT TARGET exoleg::cvode)
      continue()  # needs SUNDIALS
    endif()
    string(MAKE_C_IDENTIFIER "${header}" id)
    set(source "${CMAKE_CURRENT_BINARY_DIR}/header_check/${id}.cpp")
    file(CONFIGURE OUTPUT "${source}" CONTENT "#include \"${header}\"\n#include \"${header}\"\n")
    list(APPEND exoleg_header_check_sources "${source}")
  endforeach()
  add_library(exoleg_header_check OBJECT ${exoleg_header_check_sources})
  target_link_libraries(exoleg_header_check PRIVATE exoleg::exoleg exoleg::warnings)
  if(TARGET exoleg::cvode)
    target_link_libraries(exoleg_header_check PRIVATE exoleg::cvode)
  endif()
endif()

# The no-allocation proofs: one program, with the counting operator new linked in once.
exoleg_add_test_group(noalloc support/counting_allocator.cpp)
exoleg_test_speedups(exoleg_noalloc_tests)

# Long and unattended runs: the session loop for one hour at 1 kHz with every controller
# (3.6e6 ticks each), with the counting operator new. At -O2 in every build type: unoptimized
# Eigen would take minutes for the hour (measured in docs/inputs.md, "Long runs").
# Not instrumented by the dev preset's sanitizers: under ASan + UBSan the five hours took 9 min
# of CI's 2 cores (85 s each, 12 times the plain build); the same loops' code is checked by the
# sanitizers in the control, noalloc and firmware groups' shorter sessions.
exoleg_add_test_group(longrun support/counting_allocator.cpp ALL_SLOW)
exoleg_use_instances(exoleg_longrun_tests)
target_compile_options(exoleg_longrun_tests PRIVATE -O2 -fno-sanitize=all)

if(TARGET exoleg_cli)
  find_package(nlohmann_json 3.10 CONFIG REQUIRED)
  exoleg_add_test_group(cli)
  exoleg_test_speedups(exoleg_cli_tests)
  # The tool's own functions (the error-field map, the atomic writer, ...) are tested directly.
  target_link_libraries(exoleg_cli_tests PRIVATE exoleg_cli_lib)
  target_compile_definitions(exoleg_cli_tests
                             PRIVATE "EXOLEG_CLI_PATH=\"$<TARGET_FILE:exoleg_cli>\"")
  add_dependencies(exoleg_cli_tests exoleg_cli)

  # `exoleg reproduce` end to end: data, figures 5-22 and report.md. About ten seconds (some
  # 400 simulations and matplotlib), so under its own label: `ctest -L reproduce`.
  set(name "cli: reproduce writes every data file, figure and report")
  add_test(NAME "${name}" COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/cli/check_reproduce.sh"
                                  "$<TARGET_FILE:exoleg_cli>" "${CMAKE_CURRENT_BINARY_DIR}/reproduce")
  set_tests_properties("${name}" PROPERTIES LABELS "reproduce;slow" TIMEOUT 600)

  # `exoleg export` and `exoleg animate` end to end, through Debian's Python (xml.etree; Pillow
  # for the GIFs). The loaders themselves (Pinocchio, MuJoCo) are checked in scripts/ci/export.sh.
  add_test(NAME "cli: export writes well-formed URDF and MJCF carrying the model, rejects bad input"
           COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/cli/check_export.py"
                   "$<TARGET_FILE:exoleg_cli>" "${CMAKE_CURRENT_BINARY_DIR}/export")
  add_test(NAME "cli: animate writes a GIF of one frame every 1/fps s, rejects bad input"
           COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/cli/check_animate.py"
                   "$<TARGET_FILE:exoleg_cli>" "${CMAKE_CURRENT_BINARY_DIR}/animate")
  set_tests_properties("cli: animate writes a GIF of one frame every 1/fps s, rejects bad input"
                       PROPERTIES TIMEOUT 300 LABELS slow)
endif()

add_subdirectory(noexceptions)
add_subdirectory(firmware)

# The dependency rules of the layout (README, "Layout"), from the #include lines, and a
# self-test that shows the check reports each broken rule.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME "structure: the layout's dependency rules hold"
         COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/structure/check_layout.py"
                 "${PROJECT_SOURCE_DIR}")
add_test(NAME "structure: the layout check reports every broken rule"
         COMMAND Python3::Interpreter "${CMAKE_CURRENT_SOURCE_DIR}/structure/check_layout.py"
                 --self-test)
