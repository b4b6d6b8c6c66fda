# Fuzzing: libFuzzer targets for the two parsers of untrusted input, built only
# with -DRAYCASTER_FUZZ=ON and clang (libFuzzer is part of clang's compiler-rt;
# Debian: clang, libclang-rt-dev). The `fuzz` preset sets this up:
#   cmake --preset fuzz && cmake --build --preset fuzz
#   build-fuzz/tests/fuzz_png -max_total_time=60 <work dir> tests/fuzz/corpus_png
#   build-fuzz/tests/fuzz_lights -max_total_time=60 <work dir> tests/fuzz/corpus_lights
# Each target compiles its own copy of the code it exercises, instrumented for
# coverage and with AddressSanitizer + UndefinedBehaviorSanitizer. The PNG target
# links Debian's libspng, which is not instrumented: the fuzzer sees the structure
# checks, the limits and the encoder (src/image_encode.cpp, compiled in), and
# ASan still catches bad writes into the buffer decode_png hands the decoder.
option(RAYCASTER_FUZZ "Build the libFuzzer targets (needs clang)" OFF)

# The seed corpora's generator (not built by default: the corpora are committed).
add_executable(make_fuzz_seeds EXCLUDE_FROM_ALL make_seeds.cpp)
target_include_directories(make_fuzz_seeds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(make_fuzz_seeds PRIVATE raycaster)

if(NOT RAYCASTER_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "RAYCASTER_FUZZ needs clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++ "
                      "or use the fuzz preset")
endif()

set(RAYCASTER_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)

add_executable(fuzz_png fuzz_png.cpp ${PROJECT_SOURCE_DIR}/src/png.cpp ${PROJECT_SOURCE_DIR}/src/image_encode.cpp
               ${PROJECT_SOURCE_DIR}/src/zeroed_array.cpp)
target_include_directories(fuzz_png PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src ${STB_INCLUDE_DIRS})
target_link_libraries(fuzz_png PRIVATE PkgConfig::SPNG PkgConfig::LIBDEFLATE)

add_executable(fuzz_lights fuzz_lights.cpp ${PROJECT_SOURCE_DIR}/src/light.cpp ${PROJECT_SOURCE_DIR}/src/zeroed_array.cpp)
target_include_directories(fuzz_lights PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(fuzz_lights PRIVATE nlohmann_json::nlohmann_json)

foreach(target fuzz_png fuzz_lights)
  target_compile_options(${target} PRIVATE ${RAYCASTER_FUZZ_FLAGS} ${RAYCASTER_FP})
  target_link_options(${target} PRIVATE ${RAYCASTER_FUZZ_FLAGS})
  # The usual marker of a fuzzing build: src/png.cpp then skips comparing chunk
  # CRCs, which random mutations would almost never get right.
  target_compile_definitions(${target} PRIVATE FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
endforeach()

# Replaying the seed corpora (no fuzzing: each file once) is a quick test.
add_test(NAME fuzz_png_corpus COMMAND fuzz_png -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus_png)
add_test(NAME fuzz_lights_corpus COMMAND fuzz_lights -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus_lights)
set_tests_properties(fuzz_png_corpus fuzz_lights_corpus PROPERTIES LABELS fuzz)
