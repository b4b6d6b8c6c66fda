# A project that uses an installed raycaster and nothing else of its source tree.
cmake_minimum_required(VERSION 3.22)
project(raycaster_consumer LANGUAGES CXX)

find_package(raycaster REQUIRED)

add_executable(raycaster_consumer main.cpp)
target_link_libraries(raycaster_consumer PRIVATE raycaster::raycaster)
