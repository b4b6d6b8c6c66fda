# The supersampling convergence check runs on the accuracy study's own scenes, so it
# links the harness's library, which holds src/apps/accuracy.cpp. Its source is not
# named *_test.cpp, so the label glob in tests/CMakeLists.txt does not build it a
# second time.
add_executable(convergence_check convergence_check.cpp)
target_include_directories(convergence_check PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(convergence_check PRIVATE raycaster_timing_support GTest::gtest GTest::gtest_main)
gtest_discover_tests(convergence_check PROPERTIES LABELS hard_cases DISCOVERY_TIMEOUT 120)
