// fuzz_exr: see plumb::fuzz::exr in fuzz_targets.h and docs/FUZZING.md.
#include "fuzz_harness.h"

PLUMB_FUZZ_HARNESS(::plumb::fuzz::exr)
