# No heap allocation in the control layer (its own executable: it replaces operator new).
add_executable(exoleg_control_noalloc_tests test_control_noalloc.cpp)
target_link_libraries(exoleg_control_noalloc_tests PRIVATE exoleg::exoleg exoleg::warnings
                                                           Catch2::Catch2WithMain)
catch_discover_tests(exoleg_control_noalloc_tests TEST_PREFIX "noalloc: ")
