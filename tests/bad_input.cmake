# The data-driven bad-input test (DESIGN.md "Verdicts fail closed"):
# bad_inputs/make_bad_inputs.py writes the malformed inputs under the build's test-output
# folder, bad_input_test runs each through the real plumb binary. ctest -L bad-input.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  set(PLUMB_PYTHON ${Python3_EXECUTABLE})
else()
  set(PLUMB_PYTHON python3)
endif()
plumb_test(bad_input_test SOURCES bad_input_test.cpp LABEL bad-input
           DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(bad_input_test PRIVATE
  PLUMB_PYTHON="${PLUMB_PYTHON}"
  PLUMB_BAD_INPUTS_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/make_bad_inputs.py")
add_dependencies(bad_input_test plumb)
