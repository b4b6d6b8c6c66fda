# Compiles positional_options.cpp with the project's compiler: it must compile as
# it is, and fail with each -DRAYCASTER_POSITIONAL=n, the error naming the guard
# (NamedFieldsOnly) or at least RenderOptions, so that an unrelated error cannot
# pass for the guard.
# Usage: cmake -DCXX=<compiler> -DINCLUDE=<include dir> -DSOURCE=<file> -P compile_check.cmake
cmake_minimum_required(VERSION 3.22)
set(command ${CXX} -std=c++20 -fsyntax-only -I${INCLUDE} ${SOURCE})
execute_process(COMMAND ${command} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "designated RenderOptions did not compile:\n${out}${err}")
endif()
foreach(variant_and_word 1:NamedFieldsOnly 2:NamedFieldsOnly 3:RenderOptions)
  string(REPLACE ":" ";" pair ${variant_and_word})
  list(GET pair 0 variant)
  list(GET pair 1 word)
  execute_process(COMMAND ${command} -DRAYCASTER_POSITIONAL=${variant}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0)
    message(FATAL_ERROR "positional RenderOptions (variant ${variant}) compiled: the guard is gone")
  endif()
  if(NOT err MATCHES "${word}")
    message(FATAL_ERROR "positional RenderOptions (variant ${variant}) failed, but not naming ${word}:\n${err}")
  endif()
  message(STATUS "variant ${variant}: rejected, naming ${word}")
endforeach()
