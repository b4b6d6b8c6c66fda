find_package(GTest QUIET)
raycaster_require(GTest_FOUND libgtest-dev "GoogleTest")
include(GoogleTest)

# ../shared holds the course's ground truth; tests skip (saying so) without it,
# or fail when CI=true (tests/test_support.hpp, shared_subdir).
set(RAYCASTER_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "Folder with course/ and conformance/")

# Test binaries stay out of the top of the build folder.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# Every tests/<label>/<name>_test.cpp is one GoogleTest executable whose tests carry
# the ctest label <label> (unit, references, conformance, hard_cases, cli, ...).
function(raycaster_test name label)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(${name} PRIVATE
    RAYCASTER_DEFAULT_SHARED_DIR="${RAYCASTER_SHARED_DIR}"
    RAYCASTER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    RAYCASTER_BINARY_DIR="${PROJECT_BINARY_DIR}")
  target_link_libraries(${name} PRIVATE raycaster GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 120)
endfunction()

foreach(label unit references conformance hard_cases cli timing)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${label}/*_test.cpp)
  foreach(source ${sources})
    get_filename_component(name ${source} NAME_WE)
    raycaster_test(${name} ${label} ${source})
  endforeach()
endforeach()

# The reference manifest's SHA-256 comes from nettle.
pkg_check_modules(NETTLE QUIET IMPORTED_TARGET nettle)
raycaster_require(NETTLE_FOUND nettle-dev "nettle (SHA-256 for the reference manifest)")
target_link_libraries(references_test PRIVATE PkgConfig::NETTLE)

# Extra test targets that are not plain GoogleTest files live in their own lists.
file(GLOB extra_lists CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
foreach(list ${extra_lists})
  get_filename_component(dir ${list} DIRECTORY)
  add_subdirectory(${dir})
endforeach()
