# io_bench: the PNG measurements of docs/io.md (run by tools/io_benchmark; not
# built by default). It compares the decoders against libpng where libpng-dev is
# installed (optional), and the encoder against Debian's libstb.
add_executable(io_bench EXCLUDE_FROM_ALL io_bench.cpp stb_default.cpp)
target_include_directories(io_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(io_bench PRIVATE ${RAYCASTER_WARNINGS})
target_link_libraries(io_bench PRIVATE raycaster PkgConfig::STB PkgConfig::SPNG)
pkg_check_modules(LIBPNG QUIET IMPORTED_TARGET libpng)
if(LIBPNG_FOUND)
  target_compile_definitions(io_bench PRIVATE RAYCASTER_HAVE_LIBPNG)
  target_link_libraries(io_bench PRIVATE PkgConfig::LIBPNG)
endif()
