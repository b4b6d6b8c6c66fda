# tools/mutate's list against the code, without building anything: every mutant's
# original text must occur exactly once, so that a change to the code a mutant
# targets shows up in the suite, not only in .ci/run. And a stale entry must be
# refused, naming it (stale_mutants.json).
find_program(RAYCASTER_MUTATE_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(RAYCASTER_MUTATE_PYTHON)
  add_test(NAME mutants_match_the_code
           COMMAND ${RAYCASTER_MUTATE_PYTHON} ${PROJECT_SOURCE_DIR}/tools/mutate --check)
  add_test(NAME mutants_stale_entry_refused
           COMMAND ${RAYCASTER_MUTATE_PYTHON} ${PROJECT_SOURCE_DIR}/tools/mutate --check
                   --mutants ${CMAKE_CURRENT_SOURCE_DIR}/stale_mutants.json)
  set_tests_properties(mutants_match_the_code PROPERTIES LABELS unit TIMEOUT 60)
  set_tests_properties(mutants_stale_entry_refused PROPERTIES LABELS unit TIMEOUT 60 WILL_FAIL FALSE
                       PASS_REGULAR_EXPRESSION "stale mutants.*gone_rule: the original text occurs 0 times")
endif()
