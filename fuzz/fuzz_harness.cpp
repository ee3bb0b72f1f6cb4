#include "fuzz_harness.h"

#include <unistd.h>

#include <OpenImageIO/imageio.h>
#include <tbb/global_control.h>

#include <cstdlib>
#include <exception>
#include <memory>
#include <typeinfo>

#include "core/error.h"
#include "core/memory_budget.h"

namespace plumb::fuzz {

void harnessInit() {
    // Runs before libFuzzer reads its flags: a copy of the real stderr, kept for the
    // harness's messages. tools/fuzz.sh passes -close_fd_mask=2, so libFuzzer and the
    // sanitizers report on their own copy and plumb's QuietStderr (which points
    // descriptor 2 at /dev/null while images decode) cannot swallow a report.
    const int fd = dup(2);
    if (fd >= 0) messageFd() = fd;
    // One core per fuzzer (docs/FUZZING.md): no TBB or OpenImageIO worker threads.
    static std::unique_ptr<tbb::global_control> oneThread =
        std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, 1);
    OIIO::attribute("threads", 1);
    OIIO::attribute("exr_threads", 1);
    setMemoryBudget(kMemoryBudget);
    workDir();
}

int harnessRun(Outcome (*fn)(const uint8_t *, size_t), const uint8_t *data, size_t size) {
    // PLUMB_FUZZ_VERBOSE=1 prints each input's outcome (for triage: ./fuzz_x input ...).
    static const bool verbose = std::getenv("PLUMB_FUZZ_VERBOSE") != nullptr;
    try {
        const Outcome o = fn(data, size);
        if (verbose) message(o == Outcome::Loaded ? "loaded" : "skipped");
        // -1 keeps a declined input out of the corpus.
        return o == Outcome::Skipped ? -1 : 0;
    } catch (const InputError &e) {
        if (verbose) message(std::string("InputError: ") + e.what());
        if (e.message().empty()) {
            message("FINDING: InputError with an empty message");
            std::abort();
        }
        return 0;
    } catch (const std::exception &e) {
        message(std::string("FINDING: uncaught ") + typeid(e).name() + ": " + e.what());
        std::abort();
    } catch (...) {
        message("FINDING: uncaught non-std exception");
        std::abort();
    }
}

}  // namespace plumb::fuzz
