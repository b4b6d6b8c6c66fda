# The command-line programs: two faces over the same library call.
add_executable(raycaster_cli raycaster_main.cpp default_scene.cpp numbers.cpp)
set_target_properties(raycaster_cli PROPERTIES OUTPUT_NAME raycaster)
target_include_directories(raycaster_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(raycaster_cli PRIVATE ${RAYCASTER_WARNINGS})
target_link_libraries(raycaster_cli PRIVATE raycaster CLI11::CLI11)
install(TARGETS raycaster_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The timing harness. Its testable pieces (option parsing, the CSV writer, the
# scene generator, the sum lab, the peers, the accuracy study) form a small
# library that the tests in tests/timing/ and tests/hard_cases/ link too.
add_library(raycaster_timing_support STATIC
  timing_options.cpp numbers.cpp timing_csv.cpp scene_generator.cpp timing_sum.cpp timing_peers.cpp accuracy.cpp)
target_include_directories(raycaster_timing_support PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_options(raycaster_timing_support PRIVATE ${RAYCASTER_WARNINGS})
target_link_libraries(raycaster_timing_support PUBLIC raycaster CLI11::CLI11 Threads::Threads)
# The context lines of every CSV: compiler and build type as CMake saw them, and
# the source folder, where `git rev-parse` finds the commit at run time.
target_compile_definitions(raycaster_timing_support PRIVATE
  RAYCASTER_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  RAYCASTER_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  RAYCASTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The libtcod peer (timing --peer libtcod), only where libtcod-dev is installed.
pkg_check_modules(LIBTCOD QUIET IMPORTED_TARGET libtcod)
if(LIBTCOD_FOUND)
  target_compile_definitions(raycaster_timing_support PRIVATE RAYCASTER_HAVE_LIBTCOD)
  target_link_libraries(raycaster_timing_support PRIVATE PkgConfig::LIBTCOD)
  set(RAYCASTER_TIMING_LIBTCOD ON CACHE INTERNAL "timing --peer libtcod is built")
else()
  set(RAYCASTER_TIMING_LIBTCOD OFF CACHE INTERNAL "timing --peer libtcod is built")
  message(STATUS "libtcod not found (Debian package libtcod-dev): timing --peer libtcod is not built")
endif()

add_executable(timing timing_main.cpp)
target_compile_options(timing PRIVATE ${RAYCASTER_WARNINGS})
target_link_libraries(timing PRIVATE raycaster_timing_support)
