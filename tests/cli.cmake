# End-to-end tests of the plumb command line: exit codes, one-line errors, no half files.
plumb_test(cli_test SOURCES cli_test.cpp DEPS plumb_image nlohmann_json::nlohmann_json)
add_dependencies(cli_test plumb)
