# `exoleg reproduce` end to end: data, figures 5-22 and report.md. About ten seconds (some 400
# simulations and matplotlib), so under its own label: `ctest -L reproduce` / `ctest -LE reproduce`.
if(TARGET exoleg_cli)
  add_test(NAME "reproduce: writes every data file, figure and report"
           COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/check_reproduce.sh" "$<TARGET_FILE:exoleg_cli>"
                   "${CMAKE_CURRENT_BINARY_DIR}/out")
  set_tests_properties("reproduce: writes every data file, figure and report"
                       PROPERTIES LABELS "reproduce;slow" TIMEOUT 600)
endif()
