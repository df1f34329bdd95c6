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

# Further test programs, each in a sub-folder with its own CMakeLists.txt (noalloc/, ...).
file(GLOB EXOLEG_TEST_SUBDIRS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt")
foreach(list_file IN LISTS EXOLEG_TEST_SUBDIRS)
  get_filename_component(dir "${list_file}" DIRECTORY)
  add_subdirectory("${dir}")
endforeach()
