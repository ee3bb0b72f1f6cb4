// fuzz_gltf: see plumb::fuzz::gltf in fuzz_targets.h and docs/FUZZING.md.
#include "fuzz_harness.h"

PLUMB_FUZZ_HARNESS(::plumb::fuzz::gltf)
