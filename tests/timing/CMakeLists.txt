# The timing harness's tests. The unit tests link the harness's own pieces
# (raycaster_timing_support), which the automatic *_test.cpp rule in
# tests/CMakeLists.txt cannot do, hence the *_tests.cpp names and this list.
add_executable(timing_support_tests options_tests.cpp numbers_tests.cpp csv_tests.cpp scenes_tests.cpp)
target_compile_options(timing_support_tests PRIVATE ${RAYCASTER_WARNINGS})
target_link_libraries(timing_support_tests PRIVATE raycaster_timing_support GTest::gtest GTest::gtest_main)
gtest_discover_tests(timing_support_tests PROPERTIES LABELS timing DISCOVERY_TIMEOUT 120)

# Smoke runs of the real binary that check the CSV's shape (check_csv.cmake).
foreach(mode sweep sum peers budget usage)
  add_test(NAME timing_smoke_${mode}
           COMMAND ${CMAKE_COMMAND} -DTIMING=$<TARGET_FILE:timing> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke
                   -DMODE=${mode} -DLIBTCOD=${RAYCASTER_TIMING_LIBTCOD}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_csv.cmake)
  set_tests_properties(timing_smoke_${mode} PROPERTIES LABELS timing TIMEOUT 120)
endforeach()
# The plotting tool on tiny study CSVs, where Debian's python has matplotlib and
# reportlab (tools/ run under /usr/bin/python3: the python3 first on PATH may not
# see them).
find_program(RAYCASTER_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(RAYCASTER_DEBIAN_PYTHON)
  execute_process(COMMAND ${RAYCASTER_DEBIAN_PYTHON} -c "import matplotlib, reportlab" RESULT_VARIABLE no_matplotlib
                  OUTPUT_QUIET ERROR_QUIET)
endif()
if(RAYCASTER_DEBIAN_PYTHON AND no_matplotlib EQUAL 0)
  add_test(NAME timing_smoke_plots
           COMMAND ${CMAKE_COMMAND} -DTIMING=$<TARGET_FILE:timing> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke
                   -DMODE=plots -DPYTHON=${RAYCASTER_DEBIAN_PYTHON} -DTOOLS=${PROJECT_SOURCE_DIR}/tools
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_csv.cmake)
  set_tests_properties(timing_smoke_plots PROPERTIES LABELS timing TIMEOUT 300)
else()
  message(STATUS "python3-matplotlib or python3-reportlab not found for /usr/bin/python3: the plotting smoke test is skipped")
endif()
