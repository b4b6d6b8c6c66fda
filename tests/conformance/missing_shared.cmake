# Runs conformance_test with RAYCASTER_SHARED_DIR set to a folder that does not
# exist. With -DCI=true it must exit non-zero, both tests failing with a message
# naming <folder>/course and <folder>/conformance; with -DCI=false it must exit 0
# with both tests skipped, naming the folders too.
# Usage: cmake -DTEST=<conformance_test> -DCI=true|false -DMISSING=<folder> -P missing_shared.cmake
cmake_minimum_required(VERSION 3.22)
if(EXISTS "${MISSING}")
  message(FATAL_ERROR "${MISSING} exists; this test needs a folder that does not")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env RAYCASTER_SHARED_DIR=${MISSING} CI=${CI} ${TEST} --gtest_color=no
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(out "${out}${err}")
foreach(sub course conformance)
  if(NOT out MATCHES "shared folder ${MISSING}/${sub} ")
    message(FATAL_ERROR "CI=${CI}: the output does not name ${MISSING}/${sub}:\n${out}")
  endif()
endforeach()
if(CI STREQUAL "true")
  if(rc EQUAL 0)
    message(FATAL_ERROR "CI=true: conformance_test passed without its data:\n${out}")
  endif()
  if(NOT out MATCHES "2 FAILED TESTS" OR NOT out MATCHES "CI=true and the shared folder")
    message(FATAL_ERROR "CI=true: expected both tests to fail on the missing folder:\n${out}")
  endif()
else()
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "CI=${CI}: conformance_test failed instead of skipping:\n${out}")
  endif()
  if(NOT out MATCHES "\\[  SKIPPED \\] 2 tests")
    message(FATAL_ERROR "CI=${CI}: expected both tests skipped:\n${out}")
  endif()
endif()
message(STATUS "CI=${CI}: handled as expected, naming ${MISSING}")
