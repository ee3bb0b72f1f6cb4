// Environment importance sampling (src/env/env_sampling.h): the sampler against its own
// density (chi-square, tests/chi2.h), the density's normalisation over the sphere, and its
// support: every direction where the seamless bilinear radiance is nonzero has density.
#include "env/env_sampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <optional>
#include <sstream>

#include "chi2.h"
#include "cube_util.h"
#include "test_util.h"

namespace plumb {
namespace {

constexpr double kPi = 3.14159265358979323846;

const auto makeCube = test::cubeFromTexels;

// Smooth radiance plus a bright texel inside a face, one on an edge and one at a corner.
Cubemap testCube(int n) {
    return makeCube(n, [n](int f, int x, int y) {
        const glm::vec3 d = cubeTexelDirection(f, x, y, n);
        glm::vec3 v(0.2f + 0.1f * d.x, 0.3f + 0.2f * d.y * d.y, 0.1f + 0.05f * d.z);
        if (f == PosZ && x == n / 2 && y == n / 3) v = glm::vec3(30.f, 20.f, 10.f);
        if (f == NegY && x == 0 && y == n / 2) v = glm::vec3(5.f, 15.f, 5.f);
        if (f == PosX && x == 0 && y == 0) v = glm::vec3(0.f, 0.f, 40.f);
        return v;
    });
}

test::Chi2Options chi2Options(int numTests) {
    test::Chi2Options opt;
    opt.samples = 1000000;
    // The pdf is piecewise smooth; the distribution's cell edges cross the bins, where the
    // adaptive Simpson refines (a few levels suffice against 1e6 samples).
    opt.simpsonIntervals = 4;
    opt.quadratureTolerance = 1e-7;
    opt.maxRefinement = 4;
    opt.numTests = numTests;
    return opt;
}

TEST(EnvSampling, ChiSquare) {
    const int numTests = 4;
    // Small cubes, so that the distribution's cells are large against the chi-square bins.
    for (int n : {2, 5}) {
        const EnvSampler sampler(testCube(n));
        ASSERT_FALSE(sampler.isBlack());
        const test::Chi2Result r = test::chi2Test(
            "environment sampler, " + std::to_string(n) + "^2 faces",
            [&](test::Pcg32 &rng) -> std::optional<glm::vec3> {
                const EnvSample s = sampler.sample(rng.uniform2());
                if (!s.valid()) return std::nullopt;
                return s.dir;
            },
            [&](const glm::vec3 &d) { return double(sampler.pdf(d)); }, chi2Options(numTests));
        EXPECT_TRUE(r.passed) << r.message;
    }
    // The two constant-environment strategies.
    const test::Chi2Result u = test::chi2Test(
        "uniform sphere",
        [](test::Pcg32 &rng) -> std::optional<glm::vec3> {
            return EnvSampler::sampleUniformSphere(rng.uniform2()).dir;
        },
        [](const glm::vec3 &) { return double(EnvSampler::pdfUniformSphere()); },
        chi2Options(numTests));
    EXPECT_TRUE(u.passed) << u.message;
    const glm::vec3 n = glm::normalize(glm::vec3(0.3f, -0.5f, 0.8f));
    const test::Chi2Result c = test::chi2Test(
        "cosine about n",
        [&](test::Pcg32 &rng) -> std::optional<glm::vec3> {
            const EnvSample s = EnvSampler::sampleCosine(n, rng.uniform2());
            if (!s.valid()) return std::nullopt;
            return s.dir;
        },
        [&](const glm::vec3 &d) { return double(EnvSampler::pdfCosine(n, d)); },
        chi2Options(numTests));
    EXPECT_TRUE(c.passed) << c.message;
}

TEST(EnvSampling, PdfIntegratesToOne) {
    for (int n : {3, 16}) {
        const EnvSampler sampler(testCube(n));
        test::Chi2Options opt;
        opt.cosThetaBins = 64;
        opt.phiBins = 128;
        opt.simpsonIntervals = 4;
        opt.quadratureTolerance = 1e-8;
        opt.maxRefinement = 4;
        const double integral = test::integratePdfOverSphere(
            [&](const glm::vec3 &d) { return double(sampler.pdf(d)); }, opt);
        std::cout << "[ measured ] " << n << "^2 faces: int pdf dw = " << integral << "\n";
        EXPECT_NEAR(integral, 1.0, 1e-3)
            << n << "^2 faces: int pdf over the sphere (in (cos theta, "
            << "phi), independent of the cube's parametrisation)";
    }
}

TEST(EnvSampling, SamplePdfEqualsPdfOfDirection) {
    const EnvSampler sampler(testCube(16));
    test::Pcg32 rng(7);
    for (int i = 0; i < 20000; ++i) {
        const glm::vec2 u = rng.uniform2();
        const EnvSample s = sampler.sample(u);
        ASSERT_TRUE(s.valid()) << "u = (" << u.x << ", " << u.y << ")";
        ASSERT_NEAR(glm::length(s.dir), 1.f, 1e-5f);
        ASSERT_EQ(s.pdf, sampler.pdf(s.dir));
        // Deterministic given u.
        const EnvSample again = sampler.sample(u);
        ASSERT_EQ(again.dir, s.dir);
    }
    // Extreme uniforms stay valid.
    for (glm::vec2 u : {glm::vec2(0.f), glm::vec2(0.99999994f), glm::vec2(0.f, 0.99999994f)})
        EXPECT_TRUE(sampler.sample(u).valid());
}

// Directions near texel (x, y) of `face` of a cube of n texels: a grid over the texel's 3x3
// neighbourhood on the face's extended plane (it spills onto the neighbouring faces), plus
// points at and just beside the face's edges and corners.
std::vector<glm::vec3> directionsNear(int face, int x, int y, int n) {
    std::vector<glm::vec3> dirs;
    for (int b = -40; b <= 40; ++b)
        for (int a = -40; a <= 40; ++a) {
            const float s = (x + 0.5f + a / 20.f) / n, t = (y + 0.5f + b / 20.f) / n;
            dirs.push_back(glm::normalize(cubeDirection(face, s, t)));
        }
    for (float e : {0.f, 1e-6f, 1e-3f, 1.f - 1e-3f, 1.f - 1e-6f, 1.f})
        for (int k = 0; k <= 200; ++k) {
            dirs.push_back(glm::normalize(cubeDirection(face, e, k / 200.f)));
            dirs.push_back(glm::normalize(cubeDirection(face, k / 200.f, e)));
        }
    return dirs;
}

TEST(EnvSampling, SupportCoversBilinearRadiance) {
    const int n = 8;
    struct Lit {
        int face, x, y;
    };
    // One lit texel at a time: inside, on an edge, at each corner of a face, for a few faces.
    std::vector<Lit> lits = {{PosZ, 3, 4}, {PosY, 0, 5}, {NegX, 7, 2}, {PosX, 0, 0},
                             {NegZ, 7, 7}, {PosY, 7, 0}, {NegY, 0, 7}, {PosZ, 7, 7}};
    for (const Lit &lit : lits) {
        const Cubemap cube = makeCube(n, [&](int f, int x, int y) {
            return (f == lit.face && x == lit.x && y == lit.y) ? glm::vec3(0.f, 1.f, 0.f)
                                                               : glm::vec3(0.f);
        });
        const EnvSampler sampler(cube);
        int lit_dirs = 0, failures = 0;
        for (const glm::vec3 &d : directionsNear(lit.face, lit.x, lit.y, n)) {
            const glm::vec3 L = cube.sampleBilinear(d, 0);
            if (!(L.x > 0 || L.y > 0 || L.z > 0)) continue;
            ++lit_dirs;
            const float p = sampler.pdf(d);
            if (!(p > 0) && failures++ < 5) {
                const CubeCoord c = cubeFaceSelect(d);
                ADD_FAILURE() << "lit texel face " << lit.face << " (" << lit.x << ", " << lit.y
                              << "): direction (" << d.x << ", " << d.y << ", " << d.z
                              << ") = face " << c.face << " (s, t) = (" << c.s << ", " << c.t
                              << ") has bilinear radiance " << L.y << " but pdf " << p;
            }
        }
        EXPECT_GT(lit_dirs, 100) << "the probe found too few lit directions";
    }
    // Every sample of a single lit texel lands where the radiance is nonzero or on the
    // boundary of its support (the weights are a bound: the bilinear hat is smaller).
    const Cubemap one = makeCube(n, [](int f, int x, int y) {
        return (f == PosX && x == 0 && y == 0) ? glm::vec3(1.f) : glm::vec3(0.f);
    });
    const EnvSampler sampler(one);
    test::Pcg32 rng(3);
    int inSupportNeighbourhood = 0;
    for (int i = 0; i < 2000; ++i) {
        const EnvSample s = sampler.sample(rng.uniform2());
        ASSERT_TRUE(s.valid());
        // The sample is within about one texel of the lit texel's centre.
        if (glm::dot(s.dir, cubeTexelDirection(PosX, 0, 0, n)) > std::cos(2.5 * kPi / 2 / n))
            ++inSupportNeighbourhood;
    }
    EXPECT_EQ(inSupportNeighbourhood, 2000);
}

TEST(EnvSampling, BlackAndConstantEnvironments) {
    const EnvSampler black(makeCube(4, [](int, int, int) { return glm::vec3(0.f); }));
    EXPECT_TRUE(black.isBlack());
    EXPECT_FALSE(black.sample(glm::vec2(0.3f, 0.6f)).valid());
    EXPECT_EQ(black.pdf(glm::vec3(0.f, 1.f, 0.f)), 0.f);

    Environment constant;
    constant.kind = Environment::Kind::Constant;
    constant.constant = glm::vec3(0.5f);
    const EnvSampler uniform(constant);
    EXPECT_FALSE(uniform.isBlack());
    const EnvSample s = uniform.sample(glm::vec2(0.25f, 0.75f));
    EXPECT_NEAR(s.pdf, 1.0 / (4 * kPi), 1e-7);
    EXPECT_NEAR(glm::length(s.dir), 1.f, 1e-6f);
    EXPECT_NEAR(uniform.pdf(glm::vec3(1.f, 2.f, 3.f)), 1.0 / (4 * kPi), 1e-7);

    constant.constant = glm::vec3(0.f);
    const EnvSampler none(constant);
    EXPECT_TRUE(none.isBlack());
    EXPECT_FALSE(none.sample(glm::vec2(0.5f)).valid());
}

TEST(EnvSampling, DensityFollowsRadiance) {
    // On a smooth environment the density is proportional to the luminance bound: the ratio
    // of radiance luminance to pdf varies only by the footprint's spread.
    const int n = 32;
    const Cubemap cube = makeCube(n, [n](int f, int x, int y) {
        const glm::vec3 d = cubeTexelDirection(f, x, y, n);
        return glm::vec3(1.f + 0.5f * d.y);
    });
    const EnvSampler sampler(cube);
    test::Pcg32 rng(11);
    double lo = 1e30, hi = 0;
    for (int i = 0; i < 5000; ++i) {
        const glm::vec3 d = EnvSampler::sampleUniformSphere(rng.uniform2()).dir;
        const double ratio = cube.sampleBilinear(d, 0).x / sampler.pdf(d);
        lo = std::min(lo, ratio), hi = std::max(hi, ratio);
    }
    // int L dw = 4 pi for 1 + 0.5 d.y, and L / pdf = (L / bound) (A_st / (Omega_cell J)) W:
    // the bound (the footprint's maximum) exceeds L by up to a texel's slope (~5% where
    // L ~ 0.5), and the Jacobian J varies across a cell by up to ~3% at the face corners;
    // W = int bound dw ~ 4 pi. Without the Jacobian the ratio would vary 5.2x (r^3 from the
    // face centre to its corner).
    EXPECT_GT(lo, 0.85 * 4 * kPi);
    EXPECT_LT(hi, 1.15 * 4 * kPi);
    EXPECT_LT(hi / lo, 1.25) << "L / pdf ranges over [" << lo << ", " << hi << "]";
}

}  // namespace
}  // namespace plumb
