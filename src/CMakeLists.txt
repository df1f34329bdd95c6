# The `exoleg` command-line tool (desktop, double precision): a thin layer over the library, its
# files read and written by the io target (io/, exoleg::io).
#   common/     errors and exit codes, strict number parsing (and its CLI11 validator), the one
#               map from library Error fields to options, the model options of every command
#   commands/   one file per subcommand (params, eval, simulate, linearize, equilibria,
#               control + its --reference parser, export, animate, batch, identify,
#               excite) and the integrator chosen by name
#   reproduce/  `exoleg reproduce`: runs exoleg/paper/experiments.hpp, writes the data,
#               report.md (report_*.cpp: the prose) and the figures (plot.cpp: the one place
#               the tool starts a process: plot_figures.py, animate_leg.py)
#   main.cpp    registers the subcommands and turns errors into exit codes
# Everything but main.cpp is the static library exoleg_cli_lib, which the tool and the CLI
# tests (tests/cli) link; its parsers of the input surfaces are exoleg_cli_inputs, which the
# fuzzers (fuzz/) link alone (the fuzz build configures this folder without the tool).
find_package(CLI11 CONFIG REQUIRED)

# The parsers of what a user gives the tool that are the tool's own: the model options
# (common/cli.cpp), the subjects of batch, the messages about a log (the numbers, the log, the
# run, the reference and the recording are read by io/). Listed here, once; every other source
# is the rest of the tool.
set(EXOLEG_CLI_INPUT_SOURCES
    "${CMAKE_CURRENT_SOURCE_DIR}/common/cli.cpp"
    "${CMAKE_CURRENT_SOURCE_DIR}/commands/batch_subjects.cpp"
    "${CMAKE_CURRENT_SOURCE_DIR}/commands/identify_log.cpp")
add_library(exoleg_cli_inputs STATIC ${EXOLEG_CLI_INPUT_SOURCES})
target_include_directories(exoleg_cli_inputs PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(exoleg_cli_inputs PUBLIC exoleg::exoleg exoleg::io CLI11::CLI11
                      PRIVATE exoleg::warnings)
if(NOT EXOLEG_BUILD_TOOLS)
  return()  # the fuzz build: the parsers alone (fuzz/CMakeLists.txt instruments them)
endif()

file(GLOB_RECURSE EXOLEG_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/reproduce/*.cpp")
list(REMOVE_ITEM EXOLEG_CLI_SOURCES ${EXOLEG_CLI_INPUT_SOURCES})
add_library(exoleg_cli_lib STATIC ${EXOLEG_CLI_SOURCES})
target_link_libraries(exoleg_cli_lib PUBLIC exoleg_cli_inputs PRIVATE exoleg::warnings)
# The analysis/CARE instantiations compiled once (cmake/instances.cmake), declared through the
# precompiled header (common/pch.hpp), which must be the first file a source sees; the two
# libraries share one (same flags: the CVODE definition is the parsers' too).
foreach(t exoleg_cli_inputs exoleg_cli_lib)
  exoleg_use_instances(${t} NO_FORCE_INCLUDE DOUBLE_ONLY)
endforeach()
target_precompile_headers(exoleg_cli_inputs PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/common/pch.hpp")
target_precompile_headers(exoleg_cli_lib REUSE_FROM exoleg_cli_inputs)
if(TARGET exoleg::cvode)
  target_link_libraries(exoleg_cli_inputs PUBLIC exoleg::cvode)
  target_compile_definitions(exoleg_cli_inputs PUBLIC EXOLEG_CLI_WITH_CVODE=1)
endif()
# `exoleg reproduce` draws its figures with scripts/plot_figures.py, `exoleg animate` (and
# reproduce's GIF) with scripts/animate_leg.py: the source tree's copies for a build-tree tool,
# the installed ones (share/exoleg) otherwise.
set_property(
  SOURCE "${CMAKE_CURRENT_SOURCE_DIR}/reproduce/plot.cpp" APPEND
  PROPERTY COMPILE_DEFINITIONS "EXOLEG_SCRIPTS_DIR=\"${PROJECT_SOURCE_DIR}/scripts\"")

# identify and excite run the identification's numerics (cross-validation over cut-offs, the
# excitation optimiser) over whole logs: optimised even in the Debug preset (-O1: most of -O2's
# speed here for half its compile time, which under the dev preset's sanitizers was minutes);
# an optimised build type keeps its own level (-O1 after -O2 had left the release tool's
# regressor batch at a third of its speed).
# A precompiled header is only valid at the optimisation level it was made at: these two see
# the instances' declarations force-included instead.
set(optimised "${CMAKE_CURRENT_SOURCE_DIR}/commands/identify.cpp"
              "${CMAKE_CURRENT_SOURCE_DIR}/commands/excite.cpp")
set_property(SOURCE ${optimised} APPEND
             PROPERTY COMPILE_OPTIONS "$<$<NOT:$<CONFIG:Release,RelWithDebInfo,MinSizeRel>>:-O1>")
set_source_files_properties(${optimised} PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
if(EXOLEG_EXTERN_TEMPLATES)
  set_property(
    SOURCE ${optimised} APPEND
    PROPERTY COMPILE_OPTIONS -include "${PROJECT_SOURCE_DIR}/cmake/instances/exoleg_instances.hpp")
endif()

add_executable(exoleg_cli main.cpp)
set_target_properties(exoleg_cli PROPERTIES OUTPUT_NAME exoleg)
target_link_libraries(exoleg_cli PRIVATE exoleg_cli_lib exoleg::warnings)

if(EXOLEG_INSTALL)
  install(PROGRAMS "${PROJECT_SOURCE_DIR}/scripts/plot_figures.py"
                   "${PROJECT_SOURCE_DIR}/scripts/animate_leg.py"
                   "${PROJECT_SOURCE_DIR}/scripts/plot_identification.py"
          DESTINATION "${CMAKE_INSTALL_DATADIR}/exoleg")
  install(TARGETS exoleg_cli RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
endif()
