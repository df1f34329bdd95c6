# The library compiled as the firmware compiles it: -fno-exceptions -fno-rtti. Catch2 needs
# exceptions, so this is a plain program whose exit status ctest checks.
add_executable(exoleg_noexceptions_test noexceptions.cpp)
target_link_libraries(exoleg_noexceptions_test PRIVATE exoleg::exoleg exoleg::warnings)
target_compile_options(exoleg_noexceptions_test PRIVATE -fno-exceptions -fno-rtti)
add_test(NAME "no-exceptions build: the non-throwing path" COMMAND exoleg_noexceptions_test)
