// The cube map against GL 4.6 section 8.13 (Table 8.19) and seamless filtering
// (section 8.14.2 with GL_TEXTURE_CUBE_MAP_SEAMLESS). The table below is written out by
// hand from the spec, not derived from src/env.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/glm.hpp>
#include <random>

#include <OpenImageIO/imageio.h>

#include <filesystem>

#include "core/error.h"
#include "cube_util.h"
#include "env/cubemap.h"
#include "env/env_loader.h"
#include "image/color.h"
#include "image/image_io.h"
#include "test_util.h"

namespace plumb {
namespace {

std::string str(glm::vec3 v) {
    return "(" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " + std::to_string(v.z) +
           ")";
}

// A cube of `n` texels per side, every texel from f(face, x, y).
const auto makeCube = test::cubeFromTexels;

// Per face: its value in the constant-face tests (distinct sums for every pair and triple).
// +X +Y +Z are 1, 2, 6 as in docs/CONVENTIONS.md "Cubemaps".
constexpr float kFaceValue[6] = {1, 20, 2, 60, 6, 200};

TEST(Cubemap, MatchesGlSpecTable) {
    // GL 4.6 Table 8.19: +X (sc, tc, ma) = (-rz, -ry, rx), -X (+rz, -ry, rx),
    // +Y (+rx, +rz, ry), -Y (+rx, -rz, ry), +Z (+rx, -ry, rz), -Z (-rx, -ry, rz);
    // s = (sc/|ma| + 1)/2, t = (tc/|ma| + 1)/2. Each row worked out by hand.
    struct Row {
        glm::vec3 dir;
        int face;
        float s, t;
    };
    const Row table[] = {
        {{1, 0, 0}, PosX, 0.5f, 0.5f},
        {{1, 0.5f, 0.25f}, PosX, 0.375f, 0.25f},      // sc = -0.25, tc = -0.5
        {{-1, 0.5f, 0.25f}, NegX, 0.625f, 0.25f},     // sc = +0.25, tc = -0.5
        {{0.25f, 1, 0.5f}, PosY, 0.625f, 0.75f},      // sc = +0.25, tc = +0.5
        {{0.25f, -1, 0.5f}, NegY, 0.625f, 0.25f},     // sc = +0.25, tc = -0.5
        {{0.25f, 0.5f, 1}, PosZ, 0.625f, 0.25f},      // sc = +0.25, tc = -0.5
        {{0.25f, 0.5f, -1}, NegZ, 0.375f, 0.25f},     // sc = -0.25, tc = -0.5
        {{4, 2, 1}, PosX, 0.375f, 0.25f},             // |ma| = 4 divides
        {{-2, -1, -0.5f}, NegX, 0.375f, 0.75f},       // sc = -0.25, tc = +0.5
        {{0.5f, -0.25f, -2}, NegZ, 0.375f, 0.5625f},  // sc = -0.25, tc = +0.125
        {{0, 0, -2}, NegZ, 0.5f, 0.5f},
        {{0, -3, 0}, NegY, 0.5f, 0.5f},
        // Near edges: t = (1 - 0.999)/2 etc.
        {{1, 0.999f, 0}, PosX, 0.5f, 0.0005f},
        {{0.999f, 1, 0}, PosY, 0.9995f, 0.5f},
        {{1, -0.999f, 0.5f}, PosX, 0.25f, 0.9995f},
        {{-0.999f, 0, -1}, NegZ, 0.9995f, 0.5f},
        {{0, 1, -0.999f}, PosY, 0.5f, 0.0005f},
        {{0, -1, -0.999f}, NegY, 0.5f, 0.9995f},
        // Ties resolve X, then Y, then Z.
        {{1, 1, 0}, PosX, 0.5f, 0.f},
        {{0, 1, 1}, PosY, 0.5f, 1.f},
        {{1, 1, 1}, PosX, 0.f, 0.f},
        {{-1, -1, -1}, NegX, 0.f, 1.f},
        {{0, -1, 1}, NegY, 0.5f, 0.f},
    };
    for (const Row &row : table) {
        const CubeCoord c = cubeFaceSelect(row.dir);
        EXPECT_EQ(c.face, row.face) << "dir " << str(row.dir);
        EXPECT_NEAR(c.s, row.s, 1e-6f) << "dir " << str(row.dir) << " face " << row.face;
        EXPECT_NEAR(c.t, row.t, 1e-6f) << "dir " << str(row.dir) << " face " << row.face;
        // cubeDirection inverts it, with the major axis at +-1.
        const glm::vec3 back = cubeDirection(row.face, row.s, row.t);
        const glm::vec3 expected =
            row.dir / std::max({std::abs(row.dir.x), std::abs(row.dir.y), std::abs(row.dir.z)});
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(back[k], expected[k], 1e-5f)
                << "cubeDirection(" << row.face << ", " << row.s << ", " << row.t
                << ") = " << str(back) << ", expected " << str(expected);
    }

    // Row 0 of each face image is t = 0: the +-X and +-Z faces' top rows look up (+Y); the
    // +Y face's top row looks towards -Z and the -Y face's towards +Z (tc = +rz / -rz).
    const int n = 8;
    const glm::vec3 topRowTowards[6] = {{0, 1, 0}, {0, 1, 0}, {0, 0, -1},
                                        {0, 0, 1}, {0, 1, 0}, {0, 1, 0}};
    for (int face = 0; face < 6; ++face) {
        const glm::vec3 d = cubeTexelDirection(face, n / 2, 0, n);
        EXPECT_GT(glm::dot(d, topRowTowards[face]), 0.6f)
            << "face " << face << " row 0 centre " << str(d) << " should lean towards "
            << str(topRowTowards[face]);
        EXPECT_NEAR(cubeFaceSelect(d).t, 0.5f / n, 1e-6f) << "face " << face;
    }

    // A direction-coded cube (each texel stores its own centre direction): sampling at a
    // texel centre returns that texel, exactly through the unnormalised centre direction
    // (s, t and the bilinear weights are then exact), to float rounding through the unit one.
    const Cubemap coded =
        makeCube(n, [&](int f, int x, int y) { return cubeTexelDirection(f, x, y, n); });
    for (int face = 0; face < 6; ++face)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const glm::vec3 want = cubeTexelDirection(face, x, y, n);
                const glm::vec3 exact =
                    coded.sampleBilinear(cubeDirection(face, (x + 0.5f) / n, (y + 0.5f) / n));
                EXPECT_EQ(exact, want) << "face " << face << " texel (" << x << ", " << y
                                       << "): sampled " << str(exact) << ", stored " << str(want);
                const glm::vec3 unit = coded.sampleBilinear(want);
                EXPECT_LT(glm::length(unit - want), 1e-6f)
                    << "face " << face << " texel (" << x << ", " << y << "): sampled " << str(unit)
                    << ", stored " << str(want);
                EXPECT_EQ(coded.texel(face, 0, x, y),
                          glm::vec3(coded.face(face).at(x, y)[0], coded.face(face).at(x, y)[1],
                                    coded.face(face).at(x, y)[2]));
            }
}

// Every texel index one step outside a face is the neighbour's edge texel whose centre is
// nearest to it: checked against brute force over all texel centres of the cube.
TEST(Cubemap, SeamlessTexelIsNearestNeighbourTexel) {
    for (int n : {1, 2, 3, 8}) {
        const Cubemap coded =
            makeCube(n, [&](int f, int x, int y) { return cubeTexelDirection(f, x, y, n); });
        for (int face = 0; face < 6; ++face)
            for (int i = 0; i < n; ++i)
                for (glm::ivec2 xy :
                     {glm::ivec2(-1, i), glm::ivec2(n, i), glm::ivec2(i, -1), glm::ivec2(i, n)}) {
                    // The outside texel's centre on the face's extended plane.
                    const glm::vec3 p =
                        glm::normalize(cubeDirection(face, (xy.x + 0.5f) / n, (xy.y + 0.5f) / n));
                    glm::vec3 best(0.f);
                    float bestDot = -2.f;
                    for (int f = 0; f < 6; ++f) {
                        if (f == face) continue;
                        for (int y = 0; y < n; ++y)
                            for (int x = 0; x < n; ++x) {
                                const glm::vec3 d = cubeTexelDirection(f, x, y, n);
                                if (glm::dot(d, p) > bestDot) bestDot = glm::dot(d, p), best = d;
                            }
                    }
                    const glm::vec3 seen = coded.seamlessTexel(face, 0, xy.x, xy.y);
                    EXPECT_LT(glm::length(seen - best), 1e-6f)
                        << "n " << n << " face " << face << " texel (" << xy.x << ", " << xy.y
                        << "): got " << str(seen) << ", nearest neighbour texel " << str(best);
                }
    }
}

// Faces filled with distinct constants: a lookup exactly on an edge averages the two faces.
TEST(Cubemap, SeamlessEdgeAverages) {
    for (int n : {2, 8, 16}) {
        const Cubemap cube = makeCube(n, [](int f, int, int) { return glm::vec3(kFaceValue[f]); });
        for (int a = 0; a < 3; ++a)
            for (int b = a + 1; b < 3; ++b)
                for (float sa : {-1.f, 1.f})
                    for (float sb : {-1.f, 1.f}) {
                        const int c = 3 - a - b;
                        const int fa = 2 * a + (sa < 0), fb = 2 * b + (sb < 0);
                        const float want = (kFaceValue[fa] + kFaceValue[fb]) / 2;
                        // Points along the edge, away from the corners' last half texel.
                        for (float along : {-0.5f, 0.f, 0.3f, 0.5f}) {
                            glm::vec3 d(0.f);
                            d[a] = sa, d[b] = sb, d[c] = along;
                            const glm::vec3 seen = cube.sampleBilinear(d);
                            EXPECT_FLOAT_EQ(seen.x, want)
                                << "n " << n << " edge between faces " << fa << " and " << fb
                                << " at " << str(d) << ": expected the average " << want;
                        }
                    }
    }
}

// A lookup exactly on a corner averages the three faces (llvmpipe: 2.9996 for 1, 2, 6).
TEST(Cubemap, CornerAverages) {
    for (int n : {1, 2, 8}) {
        const Cubemap cube = makeCube(n, [](int f, int, int) { return glm::vec3(kFaceValue[f]); });
        for (float sx : {-1.f, 1.f})
            for (float sy : {-1.f, 1.f})
                for (float sz : {-1.f, 1.f}) {
                    const int fx = sx > 0 ? PosX : NegX, fy = sy > 0 ? PosY : NegY,
                              fz = sz > 0 ? PosZ : NegZ;
                    const float want = (kFaceValue[fx] + kFaceValue[fy] + kFaceValue[fz]) / 3;
                    const glm::vec3 d(sx, sy, sz);
                    EXPECT_NEAR(cube.sampleBilinear(d).x, want, 1e-5f * want)
                        << "n " << n << " corner " << str(d) << ": expected the average " << want
                        << " of faces " << fx << ", " << fy << ", " << fz;
                }
        if (n == 8) {
            EXPECT_FLOAT_EQ(cube.sampleBilinear({1, 1, 1}).x, 3.f)
                << "docs/CONVENTIONS.md \"Cubemaps\": faces 1, 2, 6";
        }
    }
}

// A smooth function stored in the cube is sampled continuously across every edge: the two
// sides of a seam, a hair apart, agree to far better than one texel's change.
TEST(Cubemap, BilinearContinuousAcrossEdges) {
    const int n = 16;
    auto f = [](glm::vec3 d) {
        return glm::vec3(0.5f + 0.3f * d.x + 0.2f * d.y * d.z, d.y * d.y, 1 + d.z);
    };
    const Cubemap cube =
        makeCube(n, [&](int face, int x, int y) { return f(cubeTexelDirection(face, x, y, n)); });
    const float eps = 1e-4f;
    int checked = 0;
    for (int a = 0; a < 3; ++a)
        for (int b = a + 1; b < 3; ++b)
            for (float sa : {-1.f, 1.f})
                for (float sb : {-1.f, 1.f})
                    for (float along = -0.99f; along <= 0.99f; along += 0.0625f) {
                        const int c = 3 - a - b;
                        glm::vec3 onA(0.f), onB(0.f);  // just inside face a, just inside face b
                        onA[a] = sa, onA[b] = sb * (1 - eps), onA[c] = along;
                        onB[a] = sa * (1 - eps), onB[b] = sb, onB[c] = along;
                        const glm::vec3 va = cube.sampleBilinear(onA),
                                        vb = cube.sampleBilinear(onB);
                        EXPECT_LT(glm::length(va - vb), 1e-3f)
                            << "seam between axes " << a << " and " << b << " at along " << along
                            << ": " << str(va) << " vs " << str(vb);
                        // And it is close to the function itself (bilinear error only).
                        EXPECT_LT(glm::length(va - f(glm::normalize(onA))), 0.02f) << str(onA);
                        ++checked;
                    }
    EXPECT_GT(checked, 300);
}

TEST(Cubemap, MipChainBoxAverages) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    Cubemap cube = makeCube(8, [&](int, int, int) { return glm::vec3(u(rng), u(rng), u(rng)); });
    cube.buildMipChain();
    ASSERT_EQ(cube.levels(), 4);  // 8, 4, 2, 1
    for (int level = 1; level < cube.levels(); ++level) {
        const int m = cube.levelSize(level);
        ASSERT_EQ(cube.face(0, level).width, m);
        for (int face = 0; face < 6; ++face)
            for (int y = 0; y < m; ++y)
                for (int x = 0; x < m; ++x) {
                    const glm::vec3 want = (cube.texel(face, level - 1, 2 * x, 2 * y) +
                                            cube.texel(face, level - 1, 2 * x + 1, 2 * y) +
                                            cube.texel(face, level - 1, 2 * x, 2 * y + 1) +
                                            cube.texel(face, level - 1, 2 * x + 1, 2 * y + 1)) /
                                           4.f;
                    const glm::vec3 seen = cube.texel(face, level, x, y);
                    EXPECT_LT(glm::length(seen - want), 1e-6f)
                        << "level " << level << " face " << face << " texel (" << x << ", " << y
                        << "): " << str(seen) << ", the 2x2 box is " << str(want);
                }
    }
    // Odd sizes (not GL's power-of-two case): area-weighted boxes keep each face's mean.
    for (int n : {5, 6, 7}) {
        Cubemap odd = makeCube(n, [&](int, int, int) { return glm::vec3(u(rng)); });
        odd.buildMipChain();
        EXPECT_EQ(odd.levels(), int(std::floor(std::log2(n))) + 1) << "n " << n;
        for (int face = 0; face < 6; ++face) {
            double mean = 0;
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) mean += odd.texel(face, 0, x, y).x;
            mean /= n * n;
            const float last = odd.texel(face, odd.levels() - 1, 0, 0).x;
            EXPECT_NEAR(last, mean, 1e-5) << "n " << n << " face " << face;
        }
    }
}

TEST(Cubemap, TrilinearBlendsLevels) {
    Cubemap cube = makeCube(8, [](int, int, int) { return glm::vec3(0.f); });
    cube.buildMipChain();
    // Level i holds the constant 10^i, so the blend weights can be read off.
    for (int level = 0; level < cube.levels(); ++level)
        for (int face = 0; face < 6; ++face)
            for (float &v : cube.face(face, level).pixels) v = std::pow(10.f, float(level));
    const glm::vec3 d = glm::normalize(glm::vec3(0.3f, -0.7f, 0.2f));
    struct Case {
        float lod, want;
    };
    const Case cases[] = {{0.f, 1.f},
                          {0.25f, 0.75f * 1 + 0.25f * 10},
                          {1.f, 10.f},
                          {1.5f, 55.f},
                          {2.9f, 0.1f * 100 + 0.9f * 1000},
                          {3.f, 1000.f},
                          {7.f, 1000.f},
                          {-2.f, 1.f}};
    for (const Case &c : cases)
        EXPECT_NEAR(cube.sampleTrilinear(d, c.lod).x, c.want, 1e-4f * c.want) << "lod " << c.lod;
}

TEST(Cubemap, SolidAnglesSumToFourPi) {
    for (int n : {1, 2, 7, 64}) {
        double sum = 0;
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) sum += cubeTexelSolidAngle(x, y, n);
        EXPECT_NEAR(6 * sum, 4 * M_PI, 1e-12) << "n " << n;
    }
    // One face is 4 pi / 6; a small central texel is nearly its area (2/n)^2 on the unit
    // plane; a corner texel sees less (by (1 + 2)^(-3/2) at the cube corner).
    EXPECT_NEAR(cubeTexelSolidAngle(0, 0, 1), 4 * M_PI / 6, 1e-12);
    const int n = 1024;
    EXPECT_NEAR(cubeTexelSolidAngle(n / 2, n / 2, n) / std::pow(2.0 / n, 2), 1.0, 1e-5);
    EXPECT_NEAR(cubeTexelSolidAngle(0, 0, n) / std::pow(2.0 / n, 2), std::pow(3.0, -1.5), 1e-2);
    // Symmetric under the face's mirror images.
    EXPECT_DOUBLE_EQ(cubeTexelSolidAngle(3, 5, 16), cubeTexelSolidAngle(12, 5, 16));
    EXPECT_DOUBLE_EQ(cubeTexelSolidAngle(3, 5, 16), cubeTexelSolidAngle(5, 3, 16));
}

// ---- Loading six face files -------------------------------------------------------------

const char *const kFaceNames[6] = {"right", "left", "top", "bottom", "front", "back"};

// Six small faces written as files: face f, texel (x, y) holds the 8-bit value
// 16 f + 2 x + 3 y + 1 (distinct per face and texel, so orientation errors show).
std::array<std::string, 6> writeFaces(const std::string &name, int n,
                                      const std::string &ext = ".png", int oddFace = -1,
                                      int oddW = 0, int oddH = 0) {
    const std::string dir = test::outputDir(name);
    std::array<std::string, 6> files;
    for (int f = 0; f < 6; ++f) {
        const int w = f == oddFace ? oddW : n, h = f == oddFace ? oddH : n;
        Image img(w, h, 3);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                for (int k = 0; k < 3; ++k)
                    img.at(x, y)[k] = float(16 * f + 2 * x + 3 * y + 1 + k) / 255.f;
        files[f] = dir + "/" + kFaceNames[f] + ext;
        if (ext == ".exr")
            writeImageFloat(files[f], img);
        else
            writeImage8(files[f], img);
    }
    return files;
}

TEST(Env, CubeFacesSrgbDecoded) {
    const int n = 8;
    const std::array<std::string, 6> files = writeFaces("env_faces_png", n);
    const Environment env = loadCubemapEnvironment(files, 0);
    EXPECT_EQ(env.kind, Environment::Kind::Cubemap);
    EXPECT_TRUE(env.sourceIsSrgb);
    EXPECT_EQ(env.sourceWidth, n);
    EXPECT_EQ(env.sourceHeight, n);
    EXPECT_EQ(env.sources, std::vector<std::string>(files.begin(), files.end()));
    ASSERT_EQ(env.cubemap->size(), n);
    EXPECT_EQ(env.cubemap->levels(), 4);
    for (int f = 0; f < 6; ++f) {
        const Image raw = readImage(files[f]);  // stored values, no decoding
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x)
                for (int k = 0; k < 3; ++k)
                    ASSERT_EQ(env.cubemap->face(f).at(x, y)[k], srgbToLinear(raw.at(x, y)[k]))
                        << kFaceNames[f] << " texel (" << x << ", " << y << ") channel " << k;
    }
    // Float faces are linear, as stored.
    const std::array<std::string, 6> exr = writeFaces("env_faces_exr", n, ".exr");
    const Environment lin = loadCubemapEnvironment(exr, 0);
    EXPECT_FALSE(lin.sourceIsSrgb);
    EXPECT_EQ(lin.cubemap->face(PosY).at(3, 5)[1], float(16 * PosY + 2 * 3 + 3 * 5 + 2) / 255.f);
}

// `resolution` resamples: a power-of-two factor is an exact box; other sizes are seamless
// bilinear lookups of the nearest box level at least that large.
TEST(Env, CubeResolutionResamples) {
    const std::array<std::string, 6> files = writeFaces("env_faces_resample", 8);
    const Environment full = loadCubemapEnvironment(files, 0);
    const Environment half = loadCubemapEnvironment(files, 4);
    ASSERT_EQ(half.cubemap->size(), 4);
    EXPECT_EQ(half.sourceWidth, 8);
    for (int f = 0; f < 6; ++f)
        for (int y = 0; y < 4; ++y)
            for (int x = 0; x < 4; ++x) {
                const glm::vec3 want = (full.cubemap->texel(f, 0, 2 * x, 2 * y) +
                                        full.cubemap->texel(f, 0, 2 * x + 1, 2 * y) +
                                        full.cubemap->texel(f, 0, 2 * x, 2 * y + 1) +
                                        full.cubemap->texel(f, 0, 2 * x + 1, 2 * y + 1)) /
                                       4.f;
                EXPECT_LT(glm::length(half.cubemap->texel(f, 0, x, y) - want), 1e-6f)
                    << kFaceNames[f] << " texel (" << x << ", " << y << ")";
            }
    for (int size : {3, 6, 16}) {
        const Environment r = loadCubemapEnvironment(files, size);
        ASSERT_EQ(r.cubemap->size(), size);
        // Each new texel is the source's seamless bilinear radiance at its centre, read from
        // the box level at least `size` large (8 for 6 and 16, 4 for 3).
        const int level = size == 3 ? 1 : 0;
        for (int f = 0; f < 6; ++f)
            for (int y = 0; y < size; ++y)
                for (int x = 0; x < size; ++x) {
                    const glm::vec3 d = cubeTexelDirection(f, x, y, size);
                    const glm::vec3 want = full.cubemap->sampleBilinear(d, level);
                    EXPECT_LT(glm::length(r.cubemap->texel(f, 0, x, y) - want), 1e-5f)
                        << "size " << size << " " << kFaceNames[f] << " texel (" << x << ", " << y
                        << ")";
                }
    }
}

void expectInputError(const std::array<std::string, 6> &files, const std::string &file,
                      const std::vector<std::string> &mentions) {
    try {
        loadCubemapEnvironment(files, 0);
        ADD_FAILURE() << "no InputError for " << file;
    } catch (const InputError &e) {
        const std::string what = e.what();
        EXPECT_EQ(e.file(), file) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << "not one line: " << what;
        for (const std::string &m : mentions)
            EXPECT_NE(what.find(m), std::string::npos) << "\"" << m << "\" missing in: " << what;
    }
}

TEST(Env, MismatchedFaceSizesNameTheFace) {
    const std::array<std::string, 6> files =
        writeFaces("env_faces_mismatch", 8, ".png", NegY, 16, 16);
    expectInputError(files, files[NegY], {"16x16", "8x8", files[0]});
}

TEST(Env, NonSquareFaceNamesTheFace) {
    const std::array<std::string, 6> files =
        writeFaces("env_faces_nonsquare", 8, ".png", PosZ, 8, 4);
    expectInputError(files, files[PosZ], {"8x4", "square"});
}

TEST(Env, MissingFaceNamesTheFile) {
    std::array<std::string, 6> files = writeFaces("env_faces_missing", 4);
    files[NegZ] = test::outputDir("env_faces_missing") + "/no_such_back.png";
    expectInputError(files, files[NegZ], {"not found"});
    // With a float face among sRGB ones, the odd one is named.
    const std::array<std::string, 6> exr = writeFaces("env_faces_mixed_exr", 4, ".exr");
    std::array<std::string, 6> mixed = writeFaces("env_faces_mixed", 4);
    mixed[PosY] = exr[PosY];
    expectInputError(mixed, mixed[PosY], {"float", "sRGB"});
}

// The real skybox: six 2048^2 JPEGs, box-filtered to 64 (a factor of 32), every texel the
// mean of the sRGB-decoded file values of its 32 x 32 block (read here with OIIO directly).
TEST(Env, YokohamaLoadsDecoded) {
    PLUMB_REQUIRE_SHARED_ASSET(dir, "env/Yokohama");
    std::array<std::string, 6> files;
    for (int f = 0; f < 6; ++f) files[f] = dir + "/" + kFaceNames[f] + ".jpg";
    const Environment env = loadCubemapEnvironment(files, 64);
    EXPECT_TRUE(env.sourceIsSrgb);
    EXPECT_EQ(env.sourceWidth, 2048);
    EXPECT_EQ(env.sourceHeight, 2048);
    ASSERT_EQ(env.cubemap->size(), 64);
    EXPECT_EQ(env.cubemap->levels(), 7);
    const int block = 2048 / 64;
    for (int f : {PosX, NegY, NegZ}) {
        auto in = OIIO::ImageInput::open(files[f]);
        ASSERT_TRUE(in) << files[f];
        const OIIO::ImageSpec spec = in->spec();
        ASSERT_EQ(spec.format, OIIO::TypeDesc::UINT8);
        std::vector<unsigned char> raw(size_t(spec.width) * spec.height * spec.nchannels);
        ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, raw.data()));
        for (glm::ivec2 t :
             {glm::ivec2(0, 0), glm::ivec2(10, 3), glm::ivec2(63, 40), glm::ivec2(31, 63)}) {
            glm::dvec3 sum(0.0);
            for (int y = t.y * block; y < (t.y + 1) * block; ++y)
                for (int x = t.x * block; x < (t.x + 1) * block; ++x)
                    for (int k = 0; k < 3; ++k)
                        sum[k] += srgbToLinear(
                            raw[(size_t(y) * spec.width + x) * spec.nchannels + k] / 255.f);
            const glm::dvec3 want = sum / double(block * block);
            const glm::vec3 seen = env.cubemap->texel(f, 0, t.x, t.y);
            for (int k = 0; k < 3; ++k)
                EXPECT_NEAR(seen[k], want[k], 1e-5 * std::max(want[k], 1e-2))
                    << kFaceNames[f] << " texel (" << t.x << ", " << t.y << ") channel " << k;
        }
    }
}

}  // namespace
}  // namespace plumb
