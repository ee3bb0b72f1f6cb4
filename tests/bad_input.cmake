# The data-driven bad-input test (docs/VERDICTS.md "Verdicts fail closed"):
# bad_inputs/make_bad_inputs.py writes the malformed inputs under the build's test-output
# folder, bad_input_test runs each through the real plumb binary. ctest -L bad-input.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  set(PLUMB_PYTHON ${Python3_EXECUTABLE})
else()
  set(PLUMB_PYTHON python3)
endif()
# Each category runs tens of inputs through the binary: slow; the GLSL ones need GL.
plumb_test(bad_input_test SOURCES bad_input_test.cpp LABELS bad-input cli slow
           DEPS nlohmann_json::nlohmann_json)
plumb_test_labels(bad_input_test TESTS BadInput.Glsl BadInput.Bindings
                  LABELS bad-input cli slow gl)
target_compile_definitions(bad_input_test PRIVATE
  PLUMB_PYTHON="${PLUMB_PYTHON}"
  PLUMB_BAD_INPUTS_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/make_bad_inputs.py")
add_dependencies(bad_input_test plumb)
