# No-allocation proof in its own executable: it replaces the global operator new.
add_executable(exoleg_noalloc_tests test_noalloc.cpp)
target_link_libraries(exoleg_noalloc_tests PRIVATE exoleg::exoleg exoleg::warnings
                                                   Catch2::Catch2WithMain)
catch_discover_tests(exoleg_noalloc_tests TEST_PREFIX "noalloc: ")
