# The command-line programs: two faces over the same library call.
add_executable(raycaster_cli raycaster_main.cpp default_scene.cpp)
set_target_properties(raycaster_cli PROPERTIES OUTPUT_NAME raycaster)
target_include_directories(raycaster_cli PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(raycaster_cli PRIVATE ${RAYCASTER_WARNINGS})
target_link_libraries(raycaster_cli PRIVATE raycaster CLI11::CLI11)
install(TARGETS raycaster_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
