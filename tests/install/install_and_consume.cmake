# Run by ctest (see CMakeLists.txt beside this file) with -D BUILD_DIR, CONFIG,
# PREFIX, CONSUMER_SOURCE, CONSUMER_BUILD, GENERATOR and CXX_COMPILER.
# Fails (non-zero exit, with the step and its output) when any step fails.
cmake_minimum_required(VERSION 3.22)

foreach(var BUILD_DIR PREFIX CONSUMER_SOURCE CONSUMER_BUILD GENERATOR CXX_COMPILER)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "install_and_consume.cmake: -D${var}=... is required")
  endif()
endforeach()

# Runs one step; stops the test with the step's name and output when it fails.
function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install test: ${what} failed (exit ${rc})\n"
                        "command: ${ARGN}\n--- stdout\n${out}\n--- stderr\n${err}")
  endif()
  message(STATUS "install test: ${what}: ok")
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

# A fresh prefix and consumer build every time, so that nothing from an older
# install can make the test pass.
file(REMOVE_RECURSE "${PREFIX}" "${CONSUMER_BUILD}")

set(config_args)
if(NOT "${CONFIG}" STREQUAL "")
  set(config_args --config "${CONFIG}")
endif()

run_step("cmake --install into ${PREFIX}"
         "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${PREFIX}" ${config_args})

# What an installed copy must hold: the library, the headers, the CLI and the
# package files.
foreach(pattern "include/raycaster/raycaster.hpp" "include/raycaster/render.hpp" "bin/raycaster"
                "lib*/libraycaster.a" "lib*/cmake/raycaster/raycasterConfig.cmake"
                "lib*/cmake/raycaster/raycasterConfigVersion.cmake"
                "lib*/cmake/raycaster/raycasterTargets.cmake" "lib*/pkgconfig/raycaster.pc"
                "include/raycaster/version.hpp")
  file(GLOB found "${PREFIX}/${pattern}")
  if(NOT found)
    message(FATAL_ERROR "install test: ${PREFIX}/${pattern} was not installed")
  endif()
endforeach()

set(build_type Release)
if(NOT "${CONFIG}" STREQUAL "")
  set(build_type "${CONFIG}")
endif()
# Only the prefix is given: the consumer must find raycaster (and, through its
# package config, raycaster's dependencies) from there alone.
run_step("configure the consumer"
         "${CMAKE_COMMAND}" -S "${CONSUMER_SOURCE}" -B "${CONSUMER_BUILD}" -G "${GENERATOR}"
         "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DCMAKE_BUILD_TYPE=${build_type}"
         "-DCMAKE_PREFIX_PATH=${PREFIX}" -DCMAKE_FIND_PACKAGE_PREFER_CONFIG=ON)
run_step("build the consumer" "${CMAKE_COMMAND}" --build "${CONSUMER_BUILD}" ${config_args})

# Single-config generators put the program at the top of the build folder,
# multi-config ones in a folder named after the configuration.
set(program "${CONSUMER_BUILD}/raycaster_consumer")
if(NOT EXISTS "${program}" AND EXISTS "${CONSUMER_BUILD}/${build_type}/raycaster_consumer")
  set(program "${CONSUMER_BUILD}/${build_type}/raycaster_consumer")
endif()
run_step("run the consumer" "${program}")
message(STATUS "install test: consumer said: ${last_output}")

# The same consumer without CMake: consumer/Makefile runs
# c++ main.cpp $(pkg-config --cflags --libs raycaster), with PKG_CONFIG_PATH
# naming only the prefix's pkgconfig folder.
find_program(MAKE_PROGRAM NAMES make gmake REQUIRED)
file(GLOB pc_file "${PREFIX}/lib*/pkgconfig/raycaster.pc")
get_filename_component(pc_dir "${pc_file}" DIRECTORY)
set(pc_build "${CONSUMER_BUILD}-pkg-config")
file(REMOVE_RECURSE "${pc_build}")
file(MAKE_DIRECTORY "${pc_build}")
run_step("build the consumer with pkg-config and make"
         "${CMAKE_COMMAND}" -E env "PKG_CONFIG_PATH=${pc_dir}"
         "${MAKE_PROGRAM}" -C "${pc_build}" -f "${CONSUMER_SOURCE}/Makefile" "SRC=${CONSUMER_SOURCE}"
         "CXX=${CXX_COMPILER}")
run_step("run the pkg-config consumer" "${pc_build}/raycaster_consumer_pc")
message(STATUS "install test: pkg-config consumer said: ${last_output}")
