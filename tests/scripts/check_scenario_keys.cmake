# Fails when docs/scenario-keys.md is not the output of `formsim keys --markdown`.
#   cmake -DFORMSIM=<formsim binary> -DDOC=<docs/scenario-keys.md> -P check_scenario_keys.cmake
execute_process(COMMAND "${FORMSIM}" keys --markdown OUTPUT_VARIABLE generated RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "formsim keys --markdown failed (exit ${rc})")
endif()
file(READ "${DOC}" committed)
if(NOT generated STREQUAL committed)
  message(FATAL_ERROR "docs/scenario-keys.md differs from `formsim keys --markdown`: a parameter "
                      "table changed. Regenerate the page from the source tree:\n"
                      "  build/src/cli/formsim keys --markdown > docs/scenario-keys.md")
endif()
