# The `exoleg` command-line tool (desktop, double precision).
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.10 CONFIG REQUIRED)

# Each subcommand lives in its own cmd_<name>.cpp and registers itself in main.cpp.
file(GLOB EXOLEG_CLI_COMMANDS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp")
add_executable(exoleg_cli main.cpp cli_common.cpp ${EXOLEG_CLI_COMMANDS})
set_target_properties(exoleg_cli PROPERTIES OUTPUT_NAME exoleg)
target_link_libraries(exoleg_cli PRIVATE exoleg::exoleg exoleg::warnings CLI11::CLI11
                                         nlohmann_json::nlohmann_json)
# The analysis/CARE instantiations compiled once (cmake/instances.cmake).
exoleg_use_instances(exoleg_cli)
if(TARGET exoleg::cvode)
  target_link_libraries(exoleg_cli PRIVATE exoleg::cvode)
  target_compile_definitions(exoleg_cli PRIVATE EXOLEG_CLI_WITH_CVODE=1)
endif()
# `exoleg reproduce` draws its figures with scripts/plot_figures.py: the source tree's copy for
# a build-tree tool, the installed one (share/exoleg) otherwise.
target_compile_definitions(
  exoleg_cli PRIVATE "EXOLEG_PLOT_SCRIPT=\"${PROJECT_SOURCE_DIR}/scripts/plot_figures.py\"")
if(EXOLEG_INSTALL)
  install(PROGRAMS "${PROJECT_SOURCE_DIR}/scripts/plot_figures.py"
          DESTINATION "${CMAKE_INSTALL_DATADIR}/exoleg")
endif()

if(EXOLEG_INSTALL)
  install(TARGETS exoleg_cli RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
endif()
