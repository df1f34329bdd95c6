# exoleg fuzzing (docs/inputs.md, "Fuzzing"): one libFuzzer harness per input surface, fuzz_*.cpp.
#   EXOLEG_BUILD_FUZZERS=ON (preset fuzz, clang-14): exoleg_fuzz, every harness in one
#     libFuzzer program with ASan + UBSan (EXOLEG_FUZZ_HARNESS=NAME picks one), over the CLI's
#     parsers of its input surfaces (src/: exoleg_cli_inputs) and the io target (io/), not the
#     whole tool; run by scripts/fuzz and scripts/ci/fuzz.sh.
#   The dev build (tools and tests on): exoleg_fuzz_replay, every harness in one program, and
#     one ctest per harness that replays its seed corpus (corpus/NAME) and every input a
#     fuzzing run once broke (regressions/NAME): "fuzz: NAME ...".
set(EXOLEG_FUZZ_HARNESSES numbers reference mirror_csv leg_model leg_chain coefficients simulation
                           simulation3 ident_log subjects animation coefficients_file)

find_package(CLI11 CONFIG REQUIRED)

list(TRANSFORM EXOLEG_FUZZ_HARNESSES PREPEND "fuzz_" OUTPUT_VARIABLE EXOLEG_FUZZ_SOURCES)
list(TRANSFORM EXOLEG_FUZZ_SOURCES APPEND ".cpp")

if(EXOLEG_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "EXOLEG_BUILD_FUZZERS needs clang (libFuzzer): use the fuzz preset")
  endif()
  # The harnesses in two translation units, the parsers in one and the io target in one (unity
  # builds): the headers (Eigen, CLI11, exoleg) are compiled four times, not twenty times; the
  # build is most of the CI stage.
  add_executable(exoleg_fuzz fuzz_libfuzzer.cpp registry.cpp ${EXOLEG_FUZZ_SOURCES})
  set_target_properties(exoleg_fuzz PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
  set_target_properties(exoleg_cli_inputs exoleg_io PROPERTIES UNITY_BUILD ON
                                                               UNITY_BUILD_BATCH_SIZE 0)
  target_link_libraries(exoleg_fuzz PRIVATE exoleg_cli_inputs exoleg::warnings)
  set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  # The code under test is instrumented with the harnesses (coverage, ASan, UBSan).
  foreach(t exoleg_fuzz exoleg_cli_inputs exoleg_io)
    target_compile_options(${t} PRIVATE ${sanitizers} -fsanitize=fuzzer-no-link)
  endforeach()
  target_link_options(exoleg_fuzz PRIVATE ${sanitizers} -fsanitize=fuzzer)
elseif(TARGET exoleg_cli_lib AND EXOLEG_DEVELOPER_MODE)
  add_executable(exoleg_fuzz_replay fuzz_replay.cpp registry.cpp ${EXOLEG_FUZZ_SOURCES})
  # As exoleg_fuzz: the harnesses in two translation units (their headers compiled twice, not
  # twelve times).
  set_target_properties(exoleg_fuzz_replay PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
  target_link_libraries(exoleg_fuzz_replay PRIVATE exoleg_cli_lib exoleg::warnings)
  foreach(h IN LISTS EXOLEG_FUZZ_HARNESSES)
    add_test(NAME "fuzz: ${h} holds its contract on its seed corpus and every regression"
             COMMAND exoleg_fuzz_replay ${h} "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${h}"
                     "${CMAKE_CURRENT_SOURCE_DIR}/regressions/${h}")
  endforeach()
endif()
