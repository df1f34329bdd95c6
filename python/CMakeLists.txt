# The Python extension exoleg._core (nanobind), built only when scikit-build-core drives the
# build (pip install . / pip wheel .: pyproject.toml). It links the CLI's code, so that the
# package validates its arguments, writes its CSV and gives the JSON of `exoleg params`,
# `linearize`, `equilibria`, `control`, `export`, `identify` and `excite` through the very code
# the CLI runs (one source).
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(nanobind CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.10 CONFIG REQUIRED)
if(NOT TARGET exoleg_warnings)
  include("${PROJECT_SOURCE_DIR}/cmake/warnings.cmake")
endif()

# The heavy analysis/CARE templates compiled once (cmake/instances.cmake), the double ones
# alone, as for the tool: the package never instantiates them for float.
if(NOT COMMAND exoleg_use_instances)
  include("${PROJECT_SOURCE_DIR}/cmake/instances.cmake")
endif()
set(inst "${PROJECT_SOURCE_DIR}/cmake/instances")

# The part of the CLI's library (src/) that the package uses: its parsers and error messages,
# JSON and CSV, the integrator by name, and the subcommands it runs in process. Not the CLI's
# `reproduce` or `eval`/`simulate` front ends (a third of the compile time); of reproduce/ only
# plot.cpp, whose run_python draws `identify --plot`. A subcommand that the package exposes
# later adds its file here.
set(src "${PROJECT_SOURCE_DIR}/src")
add_library(
  exoleg_py_cli STATIC
  "${src}/common/cli.cpp"
  "${src}/commands/integrator.cpp"
  "${src}/commands/params.cpp"
  "${src}/commands/linearize.cpp"
  "${src}/commands/equilibria.cpp"
  "${src}/commands/control.cpp"
  "${src}/commands/control_reference.cpp"
  "${src}/commands/control_patient.cpp"
  "${src}/commands/control_summary.cpp"
  "${src}/commands/export.cpp"
  "${src}/commands/animate.cpp"
  "${src}/commands/animate_run.cpp"
  "${src}/commands/identify.cpp"
  "${src}/commands/identify_log.cpp"
  "${src}/commands/excite.cpp"
  "${src}/reproduce/plot.cpp")
target_include_directories(exoleg_py_cli PUBLIC "${src}")
target_link_libraries(exoleg_py_cli PUBLIC exoleg::exoleg CLI11::CLI11 nlohmann_json::nlohmann_json
                      PRIVATE exoleg::warnings)
target_link_libraries(exoleg_py_cli PUBLIC exoleg::io PRIVATE exoleg_instances_double)
if(TARGET exoleg::cvode)
  target_link_libraries(exoleg_py_cli PUBLIC exoleg::cvode)
  target_compile_definitions(exoleg_py_cli PUBLIC EXOLEG_CLI_WITH_CVODE=1)
endif()

nanobind_add_module(_core NB_STATIC src/core.cpp)
target_link_libraries(_core PRIVATE exoleg_py_cli exoleg::warnings)
# Every translation unit sees the instances' extern declarations (and Eigen configured as they
# are: exoleg_instances.hpp): the CLI's sources through their precompiled header (the CLI's,
# src/common/pch.hpp, which includes it first), the module's own source force-included.
foreach(t exoleg_py_cli _core)
  target_compile_definitions(${t} PRIVATE EXOLEG_USE_INSTANCES=1)
  target_include_directories(${t} PRIVATE "${inst}")
endforeach()
target_precompile_headers(exoleg_py_cli PRIVATE "${src}/common/pch.hpp")
target_compile_options(_core PRIVATE "SHELL:-include ${inst}/exoleg_instances.hpp")
# nanobind's own sources are not exoleg's: its headers as system headers for our warnings.
get_target_property(nb_inc nanobind-static INTERFACE_INCLUDE_DIRECTORIES)
if(nb_inc)
  target_include_directories(_core SYSTEM PRIVATE ${nb_inc})
endif()
install(TARGETS _core LIBRARY DESTINATION exoleg COMPONENT python)
# exoleg.animate() runs the CLI's animate, which draws with this script (the one copy: scripts/).
install(FILES "${PROJECT_SOURCE_DIR}/scripts/animate_leg.py" DESTINATION exoleg COMPONENT python)

# Type stubs (.pyi) from nanobind's stub generator, and the PEP 561 marker.
nanobind_add_stub(
  _core_stub
  MODULE _core
  OUTPUT _core.pyi
  PYTHON_PATH $<TARGET_FILE_DIR:_core>
  DEPENDS _core MARKER_FILE py.typed)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/_core.pyi" "${CMAKE_CURRENT_BINARY_DIR}/py.typed"
        DESTINATION exoleg COMPONENT python)
