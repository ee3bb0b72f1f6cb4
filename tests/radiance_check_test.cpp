// Environments are radiance (src/env/radiance_check.h): NaN, Inf and negative texels are an
// error naming the file, the count and the first texel, or clamped with a warning when the
// scene asks (`environment.clamp`).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <limits>

#include "core/error.h"
#include "core/memory_budget.h"
#include "env/env_loader.h"
#include "env/radiance_check.h"
#include "image/image_io.h"
#include "test_util.h"

namespace plumb {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

TEST(RadianceCheck, FindsTheFirstBadTexelInRowMajorOrder) {
    Image img(4, 3, 3, 0.5f);
    EXPECT_FALSE(findBadTexels(img).any());
    img.at(3, 0)[2] = -1.f;  // row 0 comes first
    img.at(1, 2)[0] = kNan;
    img.at(2, 2)[1] = kInf;
    img.at(2, 2)[2] = kNan;  // the same texel again: counted once
    const BadTexels b = findBadTexels(img);
    EXPECT_EQ(b.count, 3u);
    EXPECT_EQ(b.x, 3);
    EXPECT_EQ(b.y, 0);
    EXPECT_EQ(b.channel, 2);
    EXPECT_EQ(b.value, -1.f);
    EXPECT_EQ(describeBadTexels(b),
              "3 texels are NaN, Inf or negative (the first at x 3, y 0, channel B: -1)");
}

TEST(RadianceCheck, ReadsTheChannelsAnEnvironmentReads) {
    // Alpha is dropped: a NaN there is no radiance.
    Image rgba(2, 1, 4, 1.f);
    rgba.at(0, 0)[3] = kNan;
    EXPECT_FALSE(findBadTexels(rgba).any());
    // Grey + alpha: grey (channel 0) is replicated, alpha dropped.
    Image ga(2, 1, 2, 1.f);
    ga.at(1, 0)[1] = -5.f;
    EXPECT_FALSE(findBadTexels(ga).any());
    ga.at(1, 0)[0] = -5.f;
    EXPECT_EQ(findBadTexels(ga).count, 1u);
}

TEST(RadianceCheck, ClampKeepsInfAsTheBrightestTexel) {
    Image img(3, 1, 3, 0.f);
    img.at(0, 0)[0] = 7.f;
    img.at(1, 0)[1] = kInf;
    img.at(2, 0)[2] = kNan;
    img.at(2, 0)[0] = -kInf;
    img.at(0, 0)[1] = -0.5f;
    const BadTexels b = clampBadTexels(img);
    EXPECT_EQ(b.count, 3u);
    EXPECT_FALSE(findBadTexels(img).any());
    EXPECT_EQ(img.at(1, 0)[1], 7.f);  // +Inf: the largest finite value
    EXPECT_EQ(img.at(2, 0)[2], 0.f);  // NaN: 0
    EXPECT_EQ(img.at(2, 0)[0], 0.f);  // -Inf: 0
    EXPECT_EQ(img.at(0, 0)[1], 0.f);  // negative: 0
}

TEST(RadianceCheck, LoadersRefuseOrClamp) {
    const std::string dir = test::outputDir("radiance_check");
    Image eq(8, 4, 3, 0.25f);
    eq.at(5, 1)[0] = kNan;
    const std::string file = dir + "/nan.exr";
    writeImageFloat(file, eq);
    try {
        loadEquirectEnvironment(file, 0);
        ADD_FAILURE() << "a NaN texel was loaded";
    } catch (const InputError &e) {
        EXPECT_EQ(e.file(), file);
        EXPECT_NE(e.message().find("1 texel is NaN, Inf or negative (the first at x 5, y 1, "
                                   "channel R: nan)"),
                  std::string::npos)
            << e.what();
    }
    Warnings warnings;
    const Environment env = loadEquirectEnvironment(file, 0, true, &warnings);
    ASSERT_EQ(warnings.list().size(), 1u);
    EXPECT_NE(warnings.list()[0].find("clamped"), std::string::npos) << warnings.list()[0];
    const glm::vec3 c = env.cubemap->sampleBilinear(glm::vec3(0, 0, -1), 0);
    EXPECT_TRUE(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z));

    // Cube faces: the message names the face that holds the texel.
    std::array<std::string, 6> faces;
    for (int f = 0; f < 6; ++f) {
        Image face(4, 4, 3, 1.f);
        if (f == 4) face.at(2, 3)[1] = -0.125f;
        faces[f] = dir + "/face" + std::to_string(f) + ".exr";
        writeImageFloat(faces[f], face);
    }
    try {
        loadCubemapEnvironment(faces, 0);
        ADD_FAILURE() << "a negative texel was loaded";
    } catch (const InputError &e) {
        EXPECT_EQ(e.file(), faces[4]);
        EXPECT_NE(e.message().find("channel G: -0.125"), std::string::npos) << e.what();
    }
    Warnings cubeWarnings;
    EXPECT_NO_THROW(loadCubemapEnvironment(faces, 0, true, &cubeWarnings));
    EXPECT_EQ(cubeWarnings.list().size(), 1u);
}

TEST(RadianceCheck, CubeResolutionIsHeldToTheBudget) {
    const std::string dir = test::outputDir("radiance_check");
    std::array<std::string, 6> faces;
    for (int f = 0; f < 6; ++f) {
        faces[f] = dir + "/budget" + std::to_string(f) + ".exr";
        writeImageFloat(faces[f], Image(4, 4, 3, 1.f));
    }
    EXPECT_EQ(cubemapBytes(512), uint64_t(6) * 512 * 512 * 12 * 4 / 3);
    setMemoryBudget(uint64_t(1) << 30);
    EXPECT_THROW(loadCubemapEnvironment(faces, 16384), InputError);
    EXPECT_NO_THROW(loadCubemapEnvironment(faces, 8));
    setMemoryBudget(0);
}

}  // namespace
}  // namespace plumb
