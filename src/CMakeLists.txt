# The `exoleg` command-line tool (desktop, double precision): a thin layer over the library.
#   common/     errors and exit codes, strict number parsing (and its CLI11 validator), the one
#               map from library Error fields to options, the model options of every command
#   io/         the one atomic file writer, the bounded file reader, JSON helpers, trajectory CSV
#   commands/   one file per subcommand (params, eval, simulate, linearize, equilibria,
#               control + its --reference parser, export, animate, batch, identify,
#               excite) and the integrator chosen by name
#   reproduce/  `exoleg reproduce`: runs exoleg/paper/experiments.hpp, writes the data,
#               report.md (report_*.cpp: the prose) and the figures (plot.cpp: the one place
#               the tool starts a process: plot_figures.py, animate_leg.py)
#   main.cpp    registers the subcommands and turns errors into exit codes
# Everything but main.cpp is the static library exoleg_cli_lib, which the tool and the CLI
# tests (tests/cli) link.
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.10 CONFIG REQUIRED)

file(GLOB_RECURSE EXOLEG_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp" "${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp"
     "${CMAKE_CURRENT_SOURCE_DIR}/reproduce/*.cpp")
add_library(exoleg_cli_lib STATIC ${EXOLEG_CLI_SOURCES})
target_include_directories(exoleg_cli_lib PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(exoleg_cli_lib PUBLIC exoleg::exoleg CLI11::CLI11 nlohmann_json::nlohmann_json
                      PRIVATE exoleg::warnings)
# The analysis/CARE instantiations compiled once (cmake/instances.cmake), declared through the
# precompiled header (common/pch.hpp), which must be the first file a source sees.
exoleg_use_instances(exoleg_cli_lib NO_FORCE_INCLUDE DOUBLE_ONLY)
target_precompile_headers(exoleg_cli_lib PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/common/pch.hpp")
if(TARGET exoleg::cvode)
  target_link_libraries(exoleg_cli_lib PUBLIC exoleg::cvode)
  target_compile_definitions(exoleg_cli_lib PUBLIC EXOLEG_CLI_WITH_CVODE=1)
endif()
# `exoleg reproduce` draws its figures with scripts/plot_figures.py, `exoleg animate` (and
# reproduce's GIF) with scripts/animate_leg.py: the source tree's copies for a build-tree tool,
# the installed ones (share/exoleg) otherwise.
set_property(
  SOURCE "${CMAKE_CURRENT_SOURCE_DIR}/reproduce/plot.cpp" APPEND
  PROPERTY COMPILE_DEFINITIONS "EXOLEG_SCRIPTS_DIR=\"${PROJECT_SOURCE_DIR}/scripts\"")

# identify and excite run the identification's numerics (cross-validation over cut-offs, the
# excitation optimiser) over whole logs: optimised even in the Debug preset (-O1: most of -O2's
# speed here for half its compile time, which under the dev preset's sanitizers was minutes).
# A precompiled header is only valid at the optimisation level it was made at: these two see
# the instances' declarations force-included instead.
set(optimised "${CMAKE_CURRENT_SOURCE_DIR}/commands/identify.cpp"
              "${CMAKE_CURRENT_SOURCE_DIR}/commands/excite.cpp")
set_property(SOURCE ${optimised} APPEND PROPERTY COMPILE_OPTIONS -O1)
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
