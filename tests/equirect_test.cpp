// Equirect maps and their conversion to a cube (docs/CONVENTIONS.md "Cubemaps").
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/error.h"
#include "env/env_loader.h"
#include "env/equirect.h"
#include "image/image_io.h"
#include "test_util.h"

namespace plumb {
namespace {

std::string str(glm::vec3 v) {
    return "(" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " + std::to_string(v.z) +
           ")";
}

// u = 0.5 + atan2(d.x, -d.z) / (2 pi), v = acos(d.y) / pi, worked out by hand.
TEST(Equirect, UVOfAxes) {
    struct Row {
        glm::vec3 dir;
        float u, v;
    };
    const Row table[] = {
        {{0, 0, -1}, 0.5f, 0.5f},   // atan2(0, 1) = 0: -Z is the image centre
        {{1, 0, 0}, 0.75f, 0.5f},   // atan2(1, 0) = pi/2
        {{-1, 0, 0}, 0.25f, 0.5f},  // atan2(-1, 0) = -pi/2
        {{0, 1, 0}, -1.f, 0.f},     // acos(1) = 0: the top row is up (any u at a pole)
        {{0, -1, 0}, -1.f, 1.f},
        {{0.5f, std::sqrt(0.5f), -0.5f}, 0.625f, 0.25f},  // atan2(0.5, 0.5) = pi/4, acos(1/sqrt 2)
    };
    for (const Row &row : table) {
        const glm::vec2 uv = equirectUV(row.dir);
        if (row.u >= 0) {
            EXPECT_NEAR(uv.x, row.u, 1e-6f) << "dir " << str(row.dir);
        }
        EXPECT_NEAR(uv.y, row.v, 1e-6f) << "dir " << str(row.dir);
    }
    // +Z sits on the seam: u = 0 or 1.
    const float u = equirectUV({0, 0, 1}).x;
    EXPECT_TRUE(std::abs(u) < 1e-6f || std::abs(u - 1) < 1e-6f) << "u of +Z is " << u;
}

TEST(Equirect, DirectionRoundTrip) {
    for (float v = 0.01f; v < 1.f; v += 0.0437f)
        for (float u = 0.003f; u < 1.f; u += 0.0291f) {
            const glm::vec3 d = equirectDirection({u, v});
            EXPECT_NEAR(glm::length(d), 1.f, 1e-6f);
            const glm::vec2 back = equirectUV(d);
            EXPECT_NEAR(back.x, u, 2e-6f) << "uv (" << u << ", " << v << ")";
            EXPECT_NEAR(back.y, v, 2e-5f) << "uv (" << u << ", " << v << ")";
        }
    std::mt19937 rng(3);
    std::normal_distribution<float> g;
    for (int i = 0; i < 1000; ++i) {
        const glm::vec3 d = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
        const glm::vec3 back = equirectDirection(equirectUV(d));
        EXPECT_LT(glm::length(back - d), 1e-5f) << str(d) << " -> " << str(back);
    }
}

TEST(Equirect, FaceSizeIsQuarterWidthPowerOfTwo) {
    const int cases[][2] = {{1024, 256}, {4096, 1024}, {2048, 512}, {1000, 256},
                            {100, 32},   {4, 1},       {2, 1},      {1025, 512}};
    for (const auto &c : cases) EXPECT_EQ(equirectFaceSize(c[0]), c[1]) << "width " << c[0];
}

// One bright texel at a known (u, v): the brightest cube texel after conversion lies at
// equirectDirection(uv), within one cube texel.
TEST(Equirect, BrightTexelAtStatedDirection) {
    const int w = 256, h = 128;
    const int faceSize = equirectFaceSize(w);
    ASSERT_EQ(faceSize, 64);
    const int spots[][2] = {{10, 40},  {64, 64}, {128, 64}, {192, 50},
                            {230, 90}, {0, 64},  {255, 70}};
    for (const auto &spot : spots) {
        Image img(w, h, 3, 0.f);
        for (int k = 0; k < 3; ++k) img.at(spot[0], spot[1])[k] = 1000.f;
        const Cubemap cube = equirectToCubemap(img, faceSize);
        float best = -1;
        glm::vec3 bestDir(0.f);
        for (int face = 0; face < 6; ++face)
            for (int y = 0; y < faceSize; ++y)
                for (int x = 0; x < faceSize; ++x)
                    if (cube.texel(face, 0, x, y).x > best)
                        best = cube.texel(face, 0, x, y).x,
                        bestDir = cubeTexelDirection(face, x, y, faceSize);
        const glm::vec3 want = equirectDirection({(spot[0] + 0.5f) / w, (spot[1] + 0.5f) / h});
        const float angle = std::acos(std::min(1.f, glm::dot(bestDir, want)));
        // A cube texel spans at most 2 / faceSize radians (at a face centre).
        EXPECT_LT(angle, 2.f / faceSize)
            << "bright texel (" << spot[0] << ", " << spot[1] << "): brightest cube texel at "
            << str(bestDir) << ", expected " << str(want) << ", " << angle << " rad apart";
        EXPECT_GT(best, 100.f) << "bright texel (" << spot[0] << ", " << spot[1] << ") was missed";
    }
}

// Bilinear source lookups wrap in u (the seam behind -Z, at +Z) and clamp in v (the poles).
TEST(Equirect, WrapsInUClampsInV) {
    const int w = 16, h = 8;
    Image img(w, h, 3, 0.f);
    for (int y = 0; y < h; ++y) img.at(0, y)[0] = 1.f;      // first column, red
    for (int x = 0; x < w; ++x) img.at(x, 0)[1] = 7.f;      // top row, green
    for (int x = 0; x < w; ++x) img.at(x, h - 1)[2] = 3.f;  // bottom row, blue
    // Face size 3: the centre texel of each face is exactly its axis direction.
    const Cubemap cube = equirectToCubemap(img, 3);
    // +Z is at u = 0 (or 1): halfway between the last column and the first.
    EXPECT_FLOAT_EQ(cube.texel(PosZ, 0, 1, 1).x, 0.5f);
    // -Z is u = 0.5: far from the first column.
    EXPECT_FLOAT_EQ(cube.texel(NegZ, 0, 1, 1).x, 0.f);
    // +Y is v = 0: y' = -1/2 clamps to the top row; -Y the bottom row.
    EXPECT_FLOAT_EQ(cube.texel(PosY, 0, 1, 1).y, 7.f);
    EXPECT_FLOAT_EQ(cube.texel(NegY, 0, 1, 1).z, 3.f);
    EXPECT_FLOAT_EQ(cube.texel(PosX, 0, 1, 1).y, 0.f);

    // A constant map converts to the same constant everywhere.
    const Cubemap flat = equirectToCubemap(Image(32, 16, 3, 0.25f), 8);
    for (int face = 0; face < 6; ++face)
        for (float v : flat.face(face).pixels) ASSERT_FLOAT_EQ(v, 0.25f) << "face " << face;
}

// The real equirect HDR: converted at the default face size (1024 / 4 = 256), each texel
// the bilinear lookup (wrapping in u, clamped in v) of the file at its centre direction,
// written out again here.
TEST(Env, VeniceLoads) {
    PLUMB_REQUIRE_SHARED_ASSET(file, "env/venice_sunset_1k/venice_sunset_1k.hdr");
    const Environment env = loadEquirectEnvironment(file, 0);
    EXPECT_EQ(env.kind, Environment::Kind::Equirect);
    EXPECT_FALSE(env.sourceIsSrgb);
    EXPECT_EQ(env.sources, std::vector<std::string>{file});
    EXPECT_EQ(env.sourceWidth, 1024);
    EXPECT_EQ(env.sourceHeight, 512);
    ASSERT_EQ(env.cubemap->size(), 256);
    EXPECT_EQ(env.cubemap->levels(), 9);
    const Image src = readImage(file);
    for (int face = 0; face < 6; ++face)
        for (glm::ivec2 t : {glm::ivec2(0, 0), glm::ivec2(100, 37), glm::ivec2(255, 128)}) {
            const glm::vec3 d = cubeTexelDirection(face, t.x, t.y, 256);
            const float u = (0.5f + std::atan2(d.x, -d.z) / float(2 * M_PI)) * src.width - 0.5f;
            const float v = std::acos(d.y) / float(M_PI) * src.height - 0.5f;
            const int x0 = int(std::floor(u)), y0 = int(std::floor(v));
            const float a = u - x0, b = v - y0;
            glm::vec3 want(0.f);
            for (int j = 0; j < 2; ++j)
                for (int i = 0; i < 2; ++i) {
                    const int x = (x0 + i + src.width) % src.width;
                    const int y = std::min(std::max(y0 + j, 0), src.height - 1);
                    const float wgt = (i ? a : 1 - a) * (j ? b : 1 - b);
                    for (int k = 0; k < 3; ++k) want[k] += wgt * src.at(x, y)[k];
                }
            const glm::vec3 seen = env.cubemap->texel(face, 0, t.x, t.y);
            EXPECT_LT(glm::length(seen - want), 1e-4f * (1 + glm::length(want)))
                << "face " << face << " texel (" << t.x << ", " << t.y << "): " << str(seen)
                << ", expected " << str(want);
        }
    const Environment small = loadEquirectEnvironment(file, 32);
    EXPECT_EQ(small.cubemap->size(), 32);
    EXPECT_EQ(small.cubemap->levels(), 6);
}

TEST(Env, EquirectMustBeFloatAndTwoToOne) {
    const std::string dir = test::outputDir("env_equirect_bad");
    const std::string wide = dir + "/wide.exr";
    writeImageFloat(wide, Image(24, 8, 3, 1.f));
    try {
        loadEquirectEnvironment(wide, 0);
        ADD_FAILURE() << "a 3:1 equirect loaded";
    } catch (const InputError &e) {
        EXPECT_EQ(e.file(), wide);
        EXPECT_NE(std::string(e.what()).find("24x8"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("2:1"), std::string::npos) << e.what();
    }
    const std::string ldr = dir + "/ldr.png";
    writeImage8(ldr, Image(16, 8, 3, 0.5f));
    EXPECT_THROW(loadEquirectEnvironment(ldr, 0), InputError);
    const std::string missing = dir + "/missing.hdr";
    try {
        loadEquirectEnvironment(missing, 0);
        ADD_FAILURE() << "a missing equirect loaded";
    } catch (const InputError &e) {
        EXPECT_EQ(e.file(), missing) << e.what();
    }
    // A good small one loads, linear, at the default size 16 / 4 = 4.
    const std::string good = dir + "/good.exr";
    writeImageFloat(good, Image(16, 8, 3, 2.f));
    const Environment env = loadEquirectEnvironment(good, 0);
    EXPECT_EQ(env.cubemap->size(), 4);
    EXPECT_FLOAT_EQ(env.radiance({0.3f, 0.4f, -0.5f}).y, 2.f);
}

}  // namespace
}  // namespace plumb
