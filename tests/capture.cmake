# plumb capture (src/capture, src/cli/capture.cpp): apitrace's output read back, texture
# content and cube map seams judged on real images, and the command end to end on the
# course-style application of examples/capture (built when GLFW is installed; the tests skip,
# saying so, without GLFW, apitrace or Xvfb).
plumb_test(capture_test SOURCES capture_test.cpp
           DEPS plumb_capture nlohmann_json::nlohmann_json)
target_compile_definitions(capture_test PRIVATE PLUMB_EXAMPLES_DIR="${CMAKE_BINARY_DIR}/examples")
plumb_test_labels(capture_test TESTS NormalMapFit.* CubeSeams.* LABELS assets)
plumb_test_labels(capture_test TESTS CaptureCli.* Tp8/CapturePlanted.* Tp9/CapturePlanted.*
                  LABELS cli capture)
add_dependencies(capture_test plumb)
if(GLFW_FOUND)
  add_dependencies(capture_test tp8 tp9)
endif()
