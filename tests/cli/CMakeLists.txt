# The CLI tests (cli_test.cpp, picked up by tests/CMakeLists.txt) run the built
# raycaster binary as a child process: build it first.
if(TARGET cli_test)
  add_dependencies(cli_test raycaster_cli)
endif()
