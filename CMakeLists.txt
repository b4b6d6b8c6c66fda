cmake_minimum_required(VERSION 3.22)
project(raycaster VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Executables at the top of the build folder: build/raycaster, build/timing.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

option(RAYCASTER_BUILD_TESTS "Build the test suite" ON)
option(RAYCASTER_NATIVE "Compile with -march=native" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
find_package(PkgConfig)
find_package(Threads REQUIRED)

# Dependencies come from Debian packages; say which one when something is missing.
macro(raycaster_require found package what)
  if(NOT ${found})
    message(FATAL_ERROR "${what} not found: install the Debian package ${package} "
                        "(apt-get install ${package})")
  endif()
endmacro()

find_package(nlohmann_json 3 QUIET)
raycaster_require(nlohmann_json_FOUND nlohmann-json3-dev "nlohmann-json")
find_package(CLI11 QUIET)
raycaster_require(CLI11_FOUND libcli11-dev "CLI11")
raycaster_require(PKG_CONFIG_FOUND pkg-config "pkg-config")
pkg_check_modules(STB QUIET IMPORTED_TARGET stb)
raycaster_require(STB_FOUND libstb-dev "stb (stb_image, stb_image_write)")
# PNG output's deflate (stb_image_write's STBIW_ZLIB_COMPRESS hook, src/image_encode.cpp).
pkg_check_modules(LIBDEFLATE QUIET IMPORTED_TARGET libdeflate)
raycaster_require(LIBDEFLATE_FOUND libdeflate-dev "libdeflate")
# PNG input's decoder (src/png.cpp): decodes into the caller's buffer (docs/io.md).
pkg_check_modules(SPNG QUIET IMPORTED_TARGET spng)
raycaster_require(SPNG_FOUND libspng-dev "libspng")

# Warnings, each for what it catches.
set(RAYCASTER_WARNINGS
    -Wall -Wextra            # the usual suspects
    -Wpedantic               # non-standard extensions
    -Wshadow                 # a local hiding another name
    -Wconversion -Wno-sign-conversion  # silent narrowing of numbers (the model casts explicitly)
    -Wnon-virtual-dtor)      # polymorphic deletion through a base
# The course model is defined by IEEE float and double arithmetic step by step: a
# fused multiply-add would change bits, so contraction is off everywhere.
set(RAYCASTER_FP -ffp-contract=off)

add_library(raycaster STATIC
  src/bits.cpp
  src/falloff_steps.cpp
  src/zeroed_array.cpp
  src/kernel.cpp
  src/light.cpp
  src/image_encode.cpp
  src/png.cpp
  src/render.cpp
  src/engines/parallel_columns.cpp
  src/engines/parallel_lights.cpp
  src/engines/sequential.cpp
  src/engines/threads.cpp
  src/modes.cpp
  src/obstacle_map.cpp
  src/quality.cpp
  src/visibility/exact.cpp
  src/visibility/sweep.cpp)
add_library(raycaster::raycaster ALIAS raycaster)
# raycaster/version.hpp: the project version, for --version and for users.
configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/include/raycaster/version.hpp @ONLY)
target_include_directories(raycaster
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(raycaster PRIVATE ${RAYCASTER_WARNINGS} PUBLIC ${RAYCASTER_FP})
if(RAYCASTER_NATIVE)
  target_compile_options(raycaster PUBLIC -march=native)
endif()
# stb_image_write is compiled into the library (src/image_encode.cpp): its header
# only, not Debian's libstb.
target_include_directories(raycaster PRIVATE ${STB_INCLUDE_DIRS})
target_link_libraries(raycaster PUBLIC Threads::Threads
                      PRIVATE nlohmann_json::nlohmann_json PkgConfig::LIBDEFLATE PkgConfig::SPNG)
set_target_properties(raycaster PROPERTIES EXPORT_NAME raycaster)
# Consumers of the installed package need C++20 for the public headers too.
target_compile_features(raycaster PUBLIC cxx_std_20)

# The CLI and the timing harness.
add_subdirectory(src/apps)
# The I/O measurements (tools/io_benchmark), not built by default.
add_subdirectory(tools/io_bench)

# Install: library, headers, CLI and a package config for find_package(raycaster).
install(TARGETS raycaster EXPORT raycasterTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/raycaster DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/raycaster/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/raycaster)
install(EXPORT raycasterTargets NAMESPACE raycaster:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/raycaster)
configure_package_config_file(cmake/raycasterConfig.cmake.in ${CMAKE_BINARY_DIR}/raycasterConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/raycaster)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/raycasterConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/raycasterConfig.cmake ${CMAKE_BINARY_DIR}/raycasterConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/raycaster)
# And a pkg-config file, for builds without CMake (a course's Makefile). Its
# prefix is found from where the file lies (${pcfiledir}), so it stays right
# under any `cmake --install --prefix`.
file(RELATIVE_PATH RAYCASTER_PC_UP "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
configure_file(cmake/raycaster.pc.in ${CMAKE_BINARY_DIR}/raycaster.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/raycaster.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

if(RAYCASTER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
