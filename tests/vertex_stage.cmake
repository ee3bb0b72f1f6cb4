# The vertex stage on its own (src/raster/vertex_capture.h, src/diagnose/vertex_stage.h,
# src/diagnose/glsl_edit.h): transform feedback of the user's vertex shader checked against
# glm, the reference programs with no finding, each wrong form of gl_Position and of the
# varyings named, the edit's assignment and calls found by tokens (constant exponents read),
# and the command's located, verified edits (a vertex-stage one, an output one) in JSON and
# SARIF, on llvmpipe.
plumb_test(vertex_stage_test SOURCES vertex_stage_test.cpp
           DEPS plumb_diagnose nlohmann_json::nlohmann_json LABELS gl)
plumb_test_labels(vertex_stage_test TESTS VertexEdit.* GlslEdit.* LABELS)
plumb_test_labels(vertex_stage_test TESTS VertexFixCli.* FragmentFixCli.* LABELS cli gl slow)
target_compile_definitions(vertex_stage_test PRIVATE PLUMB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(vertex_stage_test plumb)
