// Shared helpers of plumb's tests: where the assets are, where failing tests write files.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace plumb::test {

// ../shared/assets/<rel>, or "" when ../shared is absent (a user's clone).
inline std::string sharedAsset(const std::string &rel) {
    std::filesystem::path p = std::filesystem::path(PLUMB_SHARED_DIR) / "assets" / rel;
    return std::filesystem::exists(p) ? p.string() : std::string();
}

inline std::string testData(const std::string &rel) {
    return (std::filesystem::path(PLUMB_TEST_DATA_DIR) / rel).string();
}

// A fresh folder under the build tree for files a test writes (error maps, EXRs).
inline std::string outputDir(const std::string &name) {
    std::filesystem::path p = std::filesystem::path(PLUMB_TEST_OUTPUT_DIR) / name;
    std::filesystem::create_directories(p);
    return p.string();
}

}  // namespace plumb::test

// Skips the test when a ../shared asset is missing, saying which.
#define PLUMB_REQUIRE_SHARED_ASSET(var, rel)                 \
    const std::string var = ::plumb::test::sharedAsset(rel); \
    if (var.empty())                                         \
    GTEST_SKIP() << "../shared/assets/" << (rel) << " is absent (a user's clone); CI has it"
