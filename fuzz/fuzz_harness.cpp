#include "fuzz_harness.h"

#include <OpenImageIO/imageio.h>
#include <tbb/global_control.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <typeinfo>

#include "core/error.h"
#include "core/memory_budget.h"

namespace plumb::fuzz {

void harnessInit() {
    // One core per fuzzer (docs/FUZZING.md): no TBB or OpenImageIO worker threads.
    static std::unique_ptr<tbb::global_control> oneThread =
        std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, 1);
    OIIO::attribute("threads", 1);
    OIIO::attribute("exr_threads", 1);
    // plumb's per-input memory budget (core/memory_budget.h; `--memory-limit`) well under
    // libFuzzer's -malloc_limit_mb (tools/fuzz.sh: 2048): an input that plumb accepts as
    // within budget must not be an out-of-memory report, and one it should have refused
    // then is (a budget check missing or wrong).
    setMemoryBudget(uint64_t(512) << 20);
    workDir();
}

int harnessRun(Outcome (*fn)(const uint8_t *, size_t), const uint8_t *data, size_t size) {
    // PLUMB_FUZZ_VERBOSE=1 prints each input's outcome (for triage: ./fuzz_x input ...).
    static const bool verbose = std::getenv("PLUMB_FUZZ_VERBOSE") != nullptr;
    try {
        const Outcome o = fn(data, size);
        if (verbose) std::fprintf(stderr, "plumb fuzz: %s\n", o == Outcome::Loaded ? "loaded" : "skipped");
        // -1 keeps a declined input out of the corpus.
        return o == Outcome::Skipped ? -1 : 0;
    } catch (const InputError &e) {
        if (verbose) std::fprintf(stderr, "plumb fuzz: InputError: %s\n", e.what());
        if (e.message().empty()) {
            std::fprintf(stderr, "plumb fuzz: FINDING: InputError with an empty message\n");
            std::abort();
        }
        return 0;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "plumb fuzz: FINDING: uncaught %s: %s\n", typeid(e).name(),
                     e.what());
        std::abort();
    } catch (...) {
        std::fprintf(stderr, "plumb fuzz: FINDING: uncaught non-std exception\n");
        std::abort();
    }
}

}  // namespace plumb::fuzz
