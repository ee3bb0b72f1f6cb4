// The samplers of materials/sampling.h against their pdfs: chi-square tests (tests/chi2.h)
// of the cosine hemisphere, the GGX visible normals (the half vector and the reflected
// direction) and the BRDF lobe mixture; the frame; the delta lobe.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "chi2.h"
#include "materials/sampling.h"

namespace plumb {
namespace {

using test::Chi2Options;
using test::Pcg32;

// Every chi-square test in this file, for Sidak's correction: CosineSampling 2, GgxSampling
// 20 + 4, BrdfSampling 8.
constexpr int kChi2Tests = 34;

constexpr float kDegree = 3.14159265358979323846f / 180.f;

// v in the xz-plane at theta_v from n = +z.
glm::vec3 viewAt(float thetaVDeg) {
    const float t = thetaVDeg * kDegree;
    return glm::vec3(std::sin(t), 0.f, std::cos(t));
}

// A binning frame with its pole on +y: the xz-plane, where v, n and the specular peaks lie,
// is its equator (cells there are narrow in angle), and the horizon z = 0 is the meridian
// plane phi = 90 / 270 deg, a cell edge.
glm::dmat3 poleOnY() {
    return glm::dmat3(glm::dvec3(0, 0, 1), glm::dvec3(1, 0, 0), glm::dvec3(0, 1, 0));
}

Chi2Options options(glm::dmat3 frame, uint64_t seed) {
    Chi2Options o;
    o.numTests = kChi2Tests;
    o.frame = frame;
    o.seed = seed;
    return o;
}

TEST(CosineSampling, ChiSquare) {
    // In the standard frame (pole = n) and in a tilted one (the pdf's edge then cuts cells:
    // a check that chi2.h's adaptive quadrature copes).
    const auto sampler = [](Pcg32 &rng) -> std::optional<glm::vec3> {
        return sampleCosineHemisphere(rng.uniform2());
    };
    const auto pdf = [](const glm::vec3 &l) { return double(pdfCosineHemisphere(l)); };
    const test::Chi2Result standard = test::chi2Test("the cosine hemisphere (pole = n)", sampler,
                                                     pdf, options(glm::dmat3(1.0), 11));
    EXPECT_TRUE(standard.passed) << standard.message;
    EXPECT_NEAR(standard.pdfIntegral, 1.0, 1e-6) << standard.message;
    Chi2Options tilted = options(poleOnY(), 12);
    tilted.cosThetaBins = 32;
    tilted.phiBins = 66;  // not a multiple of 4: the horizon is inside cells
    const test::Chi2Result r = test::chi2Test(
        "the cosine hemisphere (pole = +y, horizon inside cells)", sampler, pdf, tilted);
    EXPECT_TRUE(r.passed) << r.message;
}

TEST(GgxSampling, ChiSquare) {
    // l = reflect(-v, h), h from the visible normals, against pdfGgxReflection over the whole
    // sphere (l below the horizon included: the lobe's full distribution).
    uint64_t seed = 100;
    for (float alpha : {0.05f, 0.1f, 0.3f, 0.6f, 1.0f}) {
        for (float thetaV : {0.f, 30.f, 60.f, 85.f}) {
            const glm::vec3 v = viewAt(thetaV);
            const auto sampler = [&](Pcg32 &rng) -> std::optional<glm::vec3> {
                const glm::vec3 h = sampleGgxVndf(v, alpha, rng.uniform2());
                return 2.f * glm::dot(v, h) * h - v;
            };
            const auto pdf = [&](const glm::vec3 &l) {
                return double(pdfGgxReflection(v, l, alpha));
            };
            std::ostringstream what;
            what << "GGX VNDF reflection, alpha = " << alpha << ", theta_v = " << thetaV << " deg";
            const test::Chi2Result r =
                test::chi2Test(what.str(), sampler, pdf, options(poleOnY(), ++seed));
            EXPECT_TRUE(r.passed) << r.message;
            EXPECT_NEAR(r.pdfIntegral, 1.0, 2e-3) << r.message;
        }
    }
}

TEST(GgxSampling, VisibleNormalsChiSquare) {
    // h itself against D_v(h) = G1(v) max(0, v.h) D(h) / NoV.
    uint64_t seed = 200;
    for (float alpha : {0.3f, 1.0f}) {
        for (float thetaV : {0.f, 70.f}) {
            const glm::vec3 v = viewAt(thetaV);
            const auto sampler = [&](Pcg32 &rng) -> std::optional<glm::vec3> {
                return sampleGgxVndf(v, alpha, rng.uniform2());
            };
            const auto pdf = [&](const glm::vec3 &h) { return double(pdfGgxVndf(v, h, alpha)); };
            std::ostringstream what;
            what << "GGX visible normals, alpha = " << alpha << ", theta_v = " << thetaV << " deg";
            const test::Chi2Result r =
                test::chi2Test(what.str(), sampler, pdf, options(poleOnY(), ++seed));
            EXPECT_TRUE(r.passed) << r.message;
            EXPECT_NEAR(r.pdfIntegral, 1.0, 2e-3) << r.message;
        }
    }
}

struct MixtureCase {
    Profile profile;
    SurfaceParams p;
    float thetaV;
};

std::string describe(const MixtureCase &c) {
    std::ostringstream s;
    s << profileName(c.profile) << " baseColor (" << c.p.baseColor.r << ", " << c.p.baseColor.g
      << ", " << c.p.baseColor.b << ") metallic " << c.p.metallic << " roughness "
      << c.p.perceptualRoughness << " s " << c.p.specularFactor << ", theta_v " << c.thetaV
      << " deg";
    return s.str();
}

std::vector<MixtureCase> mixtureCases() {
    return {
        {Profile::LearnOpenGL, {glm::vec3(1.f), 0.f, 0.5f, 1.f}, 45.f},
        {Profile::LearnOpenGL, {glm::vec3(1.f, 0.78f, 0.34f), 1.f, 0.2f, 1.f}, 60.f},
        {Profile::LearnOpenGL, {glm::vec3(0.2f), 0.f, 0.05f, 1.f}, 30.f},
        {Profile::LearnOpenGL, {glm::vec3(0.5f), 0.f, 0.f, 1.f}, 40.f},  // mirror + diffuse
        {Profile::Gltf, {glm::vec3(1.f), 0.f, 0.7f, 1.f}, 80.f},
        {Profile::Gltf, {glm::vec3(0.9f), 1.f, 0.3f, 1.f}, 10.f},
        {Profile::Gltf, {glm::vec3(0.6f, 0.3f, 0.9f), 0.5f, 0.4f, 0.5f}, 70.f},
        {Profile::Gltf, {glm::vec3(0.8f), 0.f, 1.f, 0.f}, 0.f},  // pure Lambertian
    };
}

TEST(BrdfSampling, ChiSquare) {
    // The lobe mixture of sampleBrdf against pdfBrdf. A delta sample (the mirror case) is in
    // no cell, and pdfBrdf holds only the continuous part: both count the delta as missing.
    const glm::vec3 n(0.f, 0.f, 1.f);
    uint64_t seed = 300;
    for (const MixtureCase &c : mixtureCases()) {
        const glm::vec3 v = viewAt(c.thetaV);
        const auto sampler = [&](Pcg32 &rng) -> std::optional<glm::vec3> {
            const float uLobe = rng.uniform();
            const BrdfSample s = sampleBrdf(c.profile, c.p, n, v, uLobe, rng.uniform2());
            if (!s.valid() || s.isDelta) return std::nullopt;
            return s.l;
        };
        const auto pdf = [&](const glm::vec3 &l) {
            return double(pdfBrdf(c.profile, c.p, n, v, l));
        };
        const test::Chi2Result r =
            test::chi2Test("sampleBrdf, " + describe(c), sampler, pdf, options(poleOnY(), ++seed));
        EXPECT_TRUE(r.passed) << r.message;
    }
}

TEST(Sampling, PdfMatchesSampleDensity) {
    // Each regular sample carries pdfBrdf(l), lies above the horizon, and the pdf integrates
    // to the fraction of regular samples (the rest is below the horizon, or the delta).
    Pcg32 rng(7);
    for (const MixtureCase &c : mixtureCases()) {
        // A tilted shading normal, to exercise Frame as well.
        const glm::vec3 n = glm::normalize(glm::vec3(0.3f, -0.5f, 0.8f));
        const Frame f = Frame::fromNormal(n);
        const glm::vec3 v = f.toWorld(viewAt(c.thetaV));
        const int N = 200000;
        int regular = 0;
        for (int i = 0; i < N; ++i) {
            const float uLobe = rng.uniform();
            const BrdfSample s = sampleBrdf(c.profile, c.p, n, v, uLobe, rng.uniform2());
            if (!s.valid() || s.isDelta) continue;
            ++regular;
            EXPECT_GT(glm::dot(s.l, n), 0.f) << describe(c);
            const float pdf = pdfBrdf(c.profile, c.p, n, v, s.l);
            ASSERT_FLOAT_EQ(s.pdf, pdf)
                << describe(c) << ", l = (" << s.l.x << ", " << s.l.y << ", " << s.l.z << ")";
        }
        // int pdf over the hemisphere of n, by the chi-square helper's Simpson rule.
        Chi2Options o;
        o.frame =
            glm::dmat3(glm::dvec3(f.b), glm::dvec3(f.n), glm::dvec3(f.t));  // n on the equator
        const double integral = test::integratePdfOverSphere(
            [&](const glm::vec3 &l) { return double(pdfBrdf(c.profile, c.p, n, v, l)); }, o);
        const double frac = double(regular) / N;
        const double sigma = std::sqrt(frac * (1 - frac) / N);
        EXPECT_NEAR(integral, frac, 5 * sigma + 2e-3)
            << describe(c) << ": int pdf = " << integral << ", regular fraction = " << frac;
    }
}

TEST(Sampling, FrameIsOrthonormal) {
    Pcg32 rng(3);
    std::vector<glm::vec3> normals = {
        {0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {0, -1, 0}, glm::normalize(glm::vec3(1e-7f, 0, -1))};
    for (int i = 0; i < 1000; ++i) {
        const float z = 2 * rng.uniform() - 1, phi = 6.2831853f * rng.uniform();
        const float r = std::sqrt(std::max(0.f, 1 - z * z));
        normals.push_back(glm::vec3(r * std::cos(phi), r * std::sin(phi), z));
    }
    for (const glm::vec3 &n : normals) {
        const Frame f = Frame::fromNormal(n);
        EXPECT_NEAR(glm::length(f.t), 1.f, 1e-5f);
        EXPECT_NEAR(glm::length(f.b), 1.f, 1e-5f);
        EXPECT_NEAR(glm::dot(f.t, f.b), 0.f, 1e-5f);
        EXPECT_NEAR(glm::dot(f.t, n), 0.f, 1e-5f);
        EXPECT_NEAR(glm::dot(f.b, n), 0.f, 1e-5f);
        EXPECT_NEAR(glm::distance(glm::cross(f.t, f.b), n), 0.f, 1e-5f)
            << "n = (" << n.x << ", " << n.y << ", " << n.z << ") must be t x b";
        const glm::vec3 w(0.2f, -0.7f, 0.3f);
        EXPECT_NEAR(glm::distance(f.toWorld(f.toLocal(w)), w), 0.f, 1e-5f);
    }
}

TEST(Sampling, DeltaLobeReflects) {
    // roughness < 1e-3: the specular choice is the mirror direction with its probability.
    const glm::vec3 n = glm::normalize(glm::vec3(0.1f, 0.2f, 1.f));
    const glm::vec3 v = glm::normalize(glm::vec3(-0.5f, 0.3f, 0.6f));
    for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf}) {
        const SurfaceParams p{glm::vec3(0.5f), 0.3f, 0.0005f, 1.f};
        const float pSpec = specularSamplingProbability(profile, p, glm::dot(n, v));
        ASSERT_GT(pSpec, 0.f);
        const BrdfSample s = sampleBrdf(profile, p, n, v, 0.5f * pSpec, glm::vec2(0.3f, 0.6f));
        EXPECT_TRUE(s.isDelta);
        EXPECT_FLOAT_EQ(s.pdf, pSpec);
        const glm::vec3 mirror = glm::reflect(-v, n);
        EXPECT_NEAR(glm::distance(s.l, mirror), 0.f, 1e-6f);
        // The other lobe: a regular diffuse sample.
        const BrdfSample d =
            sampleBrdf(profile, p, n, v, 0.5f + 0.5f * pSpec, glm::vec2(0.3f, 0.6f));
        EXPECT_FALSE(d.isDelta);
        EXPECT_NEAR(d.pdf, (1 - pSpec) * glm::dot(d.l, n) / 3.14159265f, 1e-5f);
    }
}

}  // namespace
}  // namespace plumb
