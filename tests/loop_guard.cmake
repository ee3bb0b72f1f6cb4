# The loop guard (src/raster/loop_guard.h) on llvmpipe: the rewriting on tricky GLSL, programs
# that do not finish (fragment, vertex, precompute; an endless loop and a loop budget the
# driver cut), bit-for-bit images of the programs it lets through, and the commands' exit 1.
plumb_test(loop_guard_test SOURCES loop_guard_test.cpp DEPS plumb_raster plumb_env LABELS gl)
plumb_test_labels(loop_guard_test TESTS LoopGuardText.* LABELS)
plumb_test_labels(loop_guard_test TESTS LoopGuardCli.* LABELS cli gl slow)
add_dependencies(loop_guard_test plumb)
