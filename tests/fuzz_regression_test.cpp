// The fuzzers' regression inputs (tests/data/fuzz/<target>/, docs/FUZZING.md), each run
// through the entry point of its harness (fuzz/fuzz_targets.h): plumb must not crash, and
// must either load the input or throw an InputError that says what is wrong. The seed
// corpora (fuzz/corpus/<target>/) are run too, so that a harness or a fixture that rots is
// noticed in the normal build.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/memory_budget.h"
#include "fuzz_targets.h"
#include "test_util.h"

namespace plumb {
namespace {

namespace fs = std::filesystem;

std::vector<uint8_t> readBytes(const fs::path &p) {
    std::ifstream in(p, std::ios::binary);
    return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
}

std::vector<fs::path> filesIn(const fs::path &dir) {
    std::vector<fs::path> files;
    std::error_code ec;
    for (const auto &e : fs::directory_iterator(dir, ec))
        if (e.is_regular_file()) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    return files;
}

// Runs every file of `dir` through `target`, under the harness's memory budget; returns
// how many it ran.
size_t replay(const fuzz::Target &target, const fs::path &dir) {
    struct Budget {
        Budget() { setMemoryBudget(fuzz::kMemoryBudget); }
        ~Budget() { setMemoryBudget(0); }
    } budget;
    size_t n = 0;
    for (const fs::path &file : filesIn(dir)) {
        SCOPED_TRACE(file.string());
        const std::vector<uint8_t> bytes = readBytes(file);
        try {
            target.run(bytes.data(), bytes.size());
        } catch (const InputError &e) {
            EXPECT_FALSE(e.message().empty()) << "an InputError without a message";
        } catch (const std::exception &e) {
            ADD_FAILURE() << "not an InputError: " << e.what();
        }
        ++n;
    }
    return n;
}

class FuzzRegression : public ::testing::TestWithParam<fuzz::Target> {};

TEST_P(FuzzRegression, CrashInputsLoadOrFailWithAMessage) {
    replay(GetParam(), fs::path(PLUMB_TEST_DATA_DIR) / "fuzz" / GetParam().name);
}

TEST_P(FuzzRegression, SeedCorpusLoadsOrFailsWithAMessage) {
    EXPECT_GT(replay(GetParam(), fs::path(PLUMB_FUZZ_CORPUS_DIR) / GetParam().name), 0u)
        << "no seeds in fuzz/corpus/" << GetParam().name;
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzRegression, ::testing::ValuesIn(fuzz::targets()),
                         [](const auto &info) { return std::string(info.param.name); });

// Every folder of tests/data/fuzz names a harness (a typo would silently replay nothing).
TEST(FuzzRegressionData, EveryFolderIsATarget) {
    std::set<std::string> names;
    for (const fuzz::Target &t : fuzz::targets()) names.insert(t.name);
    std::error_code ec;
    for (const auto &e : fs::directory_iterator(fs::path(PLUMB_TEST_DATA_DIR) / "fuzz", ec)) {
        if (!e.is_directory()) continue;
        EXPECT_TRUE(names.count(e.path().filename().string()))
            << e.path() << " is not a fuzz target (fuzz/fuzz_targets.h)";
    }
}

}  // namespace
}  // namespace plumb
