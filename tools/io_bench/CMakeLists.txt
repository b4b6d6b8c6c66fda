# io_bench: the PNG measurements of docs/io.md (run by tools/io_benchmark; not
# built by default). It compares against stb_image and libpng, so it is defined
# only where libpng-dev is installed (libspng-dev the library needs).
pkg_check_modules(LIBPNG QUIET IMPORTED_TARGET libpng)
if(NOT LIBPNG_FOUND)
  message(STATUS "libspng-dev or libpng-dev not found: io_bench (tools/io_benchmark) is not defined")
  return()
endif()
add_executable(io_bench EXCLUDE_FROM_ALL io_bench.cpp stb_default.cpp)
target_include_directories(io_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(io_bench PRIVATE ${RAYCASTER_WARNINGS})
target_link_libraries(io_bench PRIVATE raycaster PkgConfig::STB PkgConfig::SPNG PkgConfig::LIBPNG)
