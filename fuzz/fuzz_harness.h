// libFuzzer glue shared by the fuzz_* targets: PLUMB_FUZZ_HARNESS(fn) defines
// LLVMFuzzerInitialize (one thread for TBB and OpenImageIO, the work folder) and
// LLVMFuzzerTestOneInput, which runs `fn` (fuzz_targets.h) and treats an InputError
// with a message as the expected outcome of bad input; any other exception aborts, so
// libFuzzer reports it as a crash, as it does sanitizer reports and PLUMB_CHECK aborts.
#pragma once

#include <cstddef>
#include <cstdint>

#include "fuzz_targets.h"

namespace plumb::fuzz {

void harnessInit();
int harnessRun(Outcome (*fn)(const uint8_t *, size_t), const uint8_t *data, size_t size);

}  // namespace plumb::fuzz

#define PLUMB_FUZZ_HARNESS(fn)                                                \
    extern "C" int LLVMFuzzerInitialize(int *, char ***) {                    \
        ::plumb::fuzz::harnessInit();                                         \
        return 0;                                                             \
    }                                                                         \
    extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) { \
        return ::plumb::fuzz::harnessRun(fn, data, size);                     \
    }
