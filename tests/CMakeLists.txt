find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Unit tests: every test_*.cpp in this folder goes into one Catch2 executable.
file(GLOB EXOLEG_TEST_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
add_executable(exoleg_tests ${EXOLEG_TEST_SOURCES})
target_link_libraries(exoleg_tests PRIVATE exoleg::exoleg exoleg::warnings Catch2::Catch2WithMain)
if(TARGET exoleg::cvode)
  target_link_libraries(exoleg_tests PRIVATE exoleg::cvode)
  target_compile_definitions(exoleg_tests PRIVATE EXOLEG_TEST_WITH_CVODE=1)
endif()
if(TARGET exoleg_cli)
  target_compile_definitions(exoleg_tests PRIVATE "EXOLEG_CLI_PATH=\"$<TARGET_FILE:exoleg_cli>\"")
  add_dependencies(exoleg_tests exoleg_cli)
endif()
catch_discover_tests(exoleg_tests)

# No-allocation proof in its own executable: it replaces the global operator new.
add_executable(exoleg_noalloc_tests noalloc/test_noalloc.cpp)
target_link_libraries(exoleg_noalloc_tests PRIVATE exoleg::exoleg exoleg::warnings
                                                   Catch2::Catch2WithMain)
catch_discover_tests(exoleg_noalloc_tests TEST_PREFIX "noalloc: ")
