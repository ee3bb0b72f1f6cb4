// fuzz_scene_file: see plumb::fuzz::sceneFile in fuzz_targets.h and docs/FUZZING.md.
#include "fuzz_harness.h"

PLUMB_FUZZ_HARNESS(::plumb::fuzz::sceneFile)
