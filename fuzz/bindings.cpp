// fuzz_bindings: see plumb::fuzz::bindings in fuzz_targets.h and docs/FUZZING.md.
#include "fuzz_harness.h"

PLUMB_FUZZ_HARNESS(::plumb::fuzz::bindings)
