# Linearization area: the allocation-free proof of the analysis code (own executable: it replaces
# the global operator new) and the tests of `exoleg linearize` / `exoleg equilibria`.
add_executable(exoleg_lin_noalloc_tests test_lin_noalloc.cpp)
target_link_libraries(exoleg_lin_noalloc_tests PRIVATE exoleg::exoleg exoleg::warnings
                                                       Catch2::Catch2WithMain)
catch_discover_tests(exoleg_lin_noalloc_tests TEST_PREFIX "lin noalloc: ")

if(TARGET exoleg_cli)
  find_package(nlohmann_json 3.10 CONFIG REQUIRED)
  add_executable(exoleg_lin_cli_tests test_lin_cli.cpp)
  target_link_libraries(exoleg_lin_cli_tests PRIVATE exoleg::exoleg exoleg::warnings
                                                     Catch2::Catch2WithMain nlohmann_json::nlohmann_json)
  target_compile_definitions(exoleg_lin_cli_tests
                             PRIVATE "EXOLEG_CLI_PATH=\"$<TARGET_FILE:exoleg_cli>\"")
  add_dependencies(exoleg_lin_cli_tests exoleg_cli)
  catch_discover_tests(exoleg_lin_cli_tests TEST_PREFIX "lin cli: ")
endif()
