# The install test: `cmake --install` this build into a prefix inside the build
# tree, then configure, build and run a small project that only knows that prefix
# (find_package(raycaster) and raycaster::raycaster), as another project would;
# then the same program built by consumer/Makefile with plain c++ and
# $(pkg-config --cflags --libs raycaster), as a course's Makefile would.
# The work is done by install_and_consume.cmake, run with `cmake -P` so that it
# behaves the same from any build folder and generator.
add_test(NAME install_and_consume
         COMMAND ${CMAKE_COMMAND}
                 -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DCONFIG=$<CONFIG>
                 -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/prefix
                 -DCONSUMER_SOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DCONSUMER_BUILD=${CMAKE_CURRENT_BINARY_DIR}/consumer-build
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
# The consumer build compiles one file; allow for a busy machine.
set_tests_properties(install_and_consume PROPERTIES LABELS install TIMEOUT 600)
