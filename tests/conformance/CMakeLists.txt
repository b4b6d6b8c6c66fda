# Missing ground truth: conformance_test pointed at a folder that does not exist
# must fail under CI=true and skip elsewhere, naming the folder either way
# (missing_shared.cmake).
foreach(ci true false)
  add_test(NAME conformance_missing_shared_ci_${ci}
           COMMAND ${CMAKE_COMMAND} -DTEST=$<TARGET_FILE:conformance_test> -DCI=${ci}
                   -DMISSING=${CMAKE_CURRENT_BINARY_DIR}/no_such_shared_folder
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/missing_shared.cmake)
  set_tests_properties(conformance_missing_shared_ci_${ci} PROPERTIES LABELS conformance TIMEOUT 120)
endforeach()
