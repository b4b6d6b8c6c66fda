# The timing harness's tests. The unit tests link the harness's own pieces
# (raycaster_timing_support), which the automatic *_test.cpp rule in
# tests/CMakeLists.txt cannot do, hence the *_tests.cpp names and this list.
add_executable(timing_support_tests options_tests.cpp csv_tests.cpp scenes_tests.cpp)
target_compile_options(timing_support_tests PRIVATE ${RAYCASTER_WARNINGS})
target_link_libraries(timing_support_tests PRIVATE raycaster_timing_support GTest::gtest GTest::gtest_main)
gtest_discover_tests(timing_support_tests PROPERTIES LABELS timing DISCOVERY_TIMEOUT 120)

# Smoke runs of the real binary that check the CSV's shape (check_csv.cmake).
foreach(mode sweep sum peers usage)
  add_test(NAME timing_smoke_${mode}
           COMMAND ${CMAKE_COMMAND} -DTIMING=$<TARGET_FILE:timing> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke
                   -DMODE=${mode} -DLIBTCOD=${RAYCASTER_TIMING_LIBTCOD}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_csv.cmake)
  set_tests_properties(timing_smoke_${mode} PROPERTIES LABELS timing TIMEOUT 120)
endforeach()
if(NOT EXISTS ${PROJECT_SOURCE_DIR}/src/apps/accuracy.cpp)
  add_test(NAME timing_smoke_accuracy_absent
           COMMAND ${CMAKE_COMMAND} -DTIMING=$<TARGET_FILE:timing> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke
                   -DMODE=accuracy_absent -P ${CMAKE_CURRENT_SOURCE_DIR}/check_csv.cmake)
  set_tests_properties(timing_smoke_accuracy_absent PROPERTIES LABELS timing TIMEOUT 60)
endif()
