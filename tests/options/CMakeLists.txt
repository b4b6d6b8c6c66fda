# The compile-time guard against positional RenderOptions, checked with the real
# compiler (tests/unit/options_test.cpp checks the same through concepts).
add_test(NAME options_positional_init_rejected
         COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} -DINCLUDE=${PROJECT_SOURCE_DIR}/include
                 -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/positional_options.cpp
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/compile_check.cmake)
set_tests_properties(options_positional_init_rejected PROPERTIES LABELS unit TIMEOUT 120)
