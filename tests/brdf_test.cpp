// The BRDF compositions of materials/brdf.h: the formulas of docs/CONVENTIONS.md "Shading
// models" written out literally, reciprocity, energy, the split-sum composition, the mirror's
// delta lobe, and Monte Carlo albedos (with sampling.h) against the known-answer tables that
// tools/albedo_quadrature and tools/brdf_lut_quadrature computed by independent quadrature
// (tests/data/*.csv).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "chi2.h"  // Pcg32
#include "materials/brdf.h"
#include "materials/sampling.h"
#include "test_util.h"

namespace plumb {
namespace {

using test::Pcg32;

constexpr double kPi = 3.14159265358979323846;

std::string describe(Profile profile, const SurfaceParams &p) {
    std::ostringstream s;
    s << profileName(profile) << " baseColor (" << p.baseColor.r << ", " << p.baseColor.g << ", "
      << p.baseColor.b << ") metallic " << p.metallic << " roughness " << p.perceptualRoughness
      << " s " << p.specularFactor;
    return s.str();
}

const char *kindName(LightKind k) {
    return k == LightKind::Punctual ? "punctual" : "environment";
}

glm::vec3 uniformHemisphere(Pcg32 &rng, float minCos) {
    const float z = minCos + (1 - minCos) * rng.uniform();
    const float phi = 6.2831853f * rng.uniform();
    const float r = std::sqrt(std::max(0.f, 1 - z * z));
    return glm::vec3(r * std::cos(phi), r * std::sin(phi), z);
}

SurfaceParams randomSurface(Pcg32 &rng, float minRoughness) {
    SurfaceParams p;
    p.baseColor = glm::vec3(rng.uniform(), rng.uniform(), rng.uniform());
    p.metallic = rng.uniform();
    p.perceptualRoughness = minRoughness + (1 - minRoughness) * rng.uniform();
    p.specularFactor = rng.uniform() < 0.3f ? 1.f : rng.uniform();
    return p;
}

// ---- docs/CONVENTIONS.md "Shading models", written out literally in double ---------------------

glm::dvec3 designF0(const SurfaceParams &p) {
    return glm::mix(glm::dvec3(0.04), glm::dvec3(p.baseColor), double(p.metallic));
}

double pow5d(double x) {
    return x * x * x * x * x;
}

double designD(double NoH, double alpha) {
    const double a2 = alpha * alpha;
    const double d = NoH * NoH * (a2 - 1) + 1;
    return a2 / (kPi * d * d);
}

glm::dvec3 designBrdf(Profile profile, const SurfaceParams &p, double NoV, double NoL, double NoH,
                      double VoH, LightKind kind) {
    const double r = p.perceptualRoughness, alpha = r * r, s = p.specularFactor, m = p.metallic;
    const glm::dvec3 c(p.baseColor);
    const double D = designD(NoH, alpha);
    if (profile == Profile::LearnOpenGL) {
        // f = (1 - sF)(1 - metallic) baseColor / pi + s D G F / (4 NoV NoL)
        const double k = kind == LightKind::Punctual ? (r + 1) * (r + 1) / 8 : alpha / 2;
        const double G = NoV / (NoV * (1 - k) + k) * NoL / (NoL * (1 - k) + k);
        const glm::dvec3 F0 = designF0(p);
        const glm::dvec3 F = F0 + (glm::dvec3(1) - F0) * pow5d(1 - VoH);
        return (glm::dvec3(1) - s * F) * (1 - m) * c / kPi + s * D * G * F / (4 * NoV * NoL);
    }
    // f = (1 - metallic) [(1 - Fd) baseColor / pi + Fd D V] + metallic Fm D V, with s on
    // Fm too (s multiplies every Fresnel term; docs/CONVENTIONS.md)
    const double Fd = s * (0.04 + 0.96 * pow5d(1 - VoH));
    const glm::dvec3 Fm = s * (c + (glm::dvec3(1) - c) * pow5d(1 - VoH));
    const double a2 = alpha * alpha;
    const double V = 0.5 / (NoL * std::sqrt(NoV * NoV * (1 - a2) + a2) +
                            NoV * std::sqrt(NoL * NoL * (1 - a2) + a2));
    return (1 - m) * ((1 - Fd) * c / kPi + Fd * D * V) + m * Fm * D * V;
}

glm::dvec3 designIbl(Profile profile, const SurfaceParams &p, double NoV, glm::dvec3 irradiance,
                     glm::dvec3 prefiltered, double A, double B, double ao) {
    const double r = p.perceptualRoughness, s = p.specularFactor, m = p.metallic;
    const glm::dvec3 c(p.baseColor);
    auto kS = [&](glm::dvec3 f0) {
        return f0 + (glm::max(glm::dvec3(1 - r), f0) - f0) * pow5d(1 - NoV);
    };
    if (profile == Profile::LearnOpenGL) {
        const glm::dvec3 Fr = kS(designF0(p));
        const glm::dvec3 kD = (glm::dvec3(1) - s * Fr) * (1 - m);
        return (kD * irradiance * c + s * prefiltered * (Fr * A + B)) * ao;
    }
    const double Ed = s * (kS(glm::dvec3(0.04)).x * A + B);
    const glm::dvec3 dielectric = (1 - Ed) * irradiance * c + Ed * prefiltered;
    const glm::dvec3 metal = s * (kS(c) * A + B) * prefiltered;
    return glm::mix(dielectric, metal, m) * ao;
}

void expectClose(glm::dvec3 expected, glm::vec3 seen, double rel, const std::string &what) {
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(seen[i], expected[i], rel * std::abs(expected[i]) + 1e-6)
            << what << ", channel " << i << ": expected " << expected[i] << ", seen " << seen[i];
    }
}

TEST(Brdf, MatchesDesignFormulas) {
    Pcg32 rng(1);
    const glm::vec3 n(0, 0, 1);
    for (int i = 0; i < 2000; ++i) {
        const SurfaceParams p = randomSurface(rng, 0.05f);
        const glm::vec3 v = uniformHemisphere(rng, 0.05f), l = uniformHemisphere(rng, 0.05f);
        const glm::vec3 h = glm::normalize(v + l);
        const float NoV = v.z, NoL = l.z, NoH = h.z, VoH = glm::dot(v, h);
        for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf}) {
            for (LightKind kind : {LightKind::Punctual, LightKind::Environment}) {
                std::ostringstream what;
                what << describe(profile, p) << ", " << kindName(kind) << ", NoV " << NoV << " NoL "
                     << NoL << " NoH " << NoH << " VoH " << VoH;
                expectClose(designBrdf(profile, p, NoV, NoL, NoH, VoH, kind),
                            evalBrdf(profile, p, NoV, NoL, NoH, VoH, kind), 2e-4, what.str());
                // The directions overload computes the same dot products.
                expectClose(designBrdf(profile, p, NoV, NoL, NoH, VoH, kind),
                            evalBrdf(profile, p, n, v, l, kind), 5e-4, what.str() + " (n, v, l)");
            }
        }
    }
}

TEST(Brdf, TermsComposeToBrdf) {
    // f = kD baseColor / pi + F D V and G = 4 NoV NoL V, for both profiles (the AOV layers).
    Pcg32 rng(2);
    for (int i = 0; i < 1000; ++i) {
        const SurfaceParams p = randomSurface(rng, 0.05f);
        const glm::vec3 v = uniformHemisphere(rng, 0.05f), l = uniformHemisphere(rng, 0.05f);
        const glm::vec3 h = glm::normalize(v + l);
        const float NoV = v.z, NoL = l.z, NoH = h.z, VoH = glm::dot(v, h);
        for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf}) {
            for (LightKind kind : {LightKind::Punctual, LightKind::Environment}) {
                const BrdfTerms t = evalBrdfTerms(profile, p, NoV, NoL, NoH, VoH, kind);
                const glm::vec3 composed = t.kD * p.baseColor / float(kPi) + t.F * t.D * t.V;
                const std::string what = describe(profile, p) + ", " + kindName(kind);
                expectClose(glm::dvec3(evalBrdf(profile, p, NoV, NoL, NoH, VoH, kind)), composed,
                            1e-5, what);
                EXPECT_NEAR(t.G, 4 * NoV * NoL * t.V, 1e-5 * t.G + 1e-7) << what;
            }
        }
    }
}

TEST(Brdf, IblComposeMatchesDesign) {
    Pcg32 rng(3);
    for (int i = 0; i < 2000; ++i) {
        const SurfaceParams p = randomSurface(rng, 0.f);
        const float NoV = rng.uniform();
        const glm::vec3 irr(rng.uniform(), rng.uniform(), rng.uniform()),
            pre(2 * rng.uniform(), rng.uniform(), rng.uniform());
        const float A = rng.uniform(), B = 0.2f * rng.uniform(), ao = rng.uniform();
        for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf}) {
            std::ostringstream what;
            what << describe(profile, p) << ", NoV " << NoV << ", A " << A << ", B " << B;
            expectClose(designIbl(profile, p, NoV, irr, pre, A, B, ao),
                        iblCompose(profile, p, NoV, irr, pre, A, B, ao), 1e-5, what.str());
        }
    }
}

TEST(Brdf, Reciprocity) {
    // f(v, l) = f(l, v): both profiles, both light kinds (Helmholtz; both compositions are
    // symmetric in NoV and NoL, and VoH = LoH).
    Pcg32 rng(4);
    for (int i = 0; i < 4000; ++i) {
        const SurfaceParams p = randomSurface(rng, 0.01f);
        const glm::vec3 n = glm::normalize(glm::vec3(0.2f, -0.1f, 1.f));
        const Frame f = Frame::fromNormal(n);
        const glm::vec3 v = f.toWorld(uniformHemisphere(rng, 0.f));
        const glm::vec3 l = f.toWorld(uniformHemisphere(rng, 0.f));
        for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf}) {
            for (LightKind kind : {LightKind::Punctual, LightKind::Environment}) {
                const glm::vec3 a = evalBrdf(profile, p, n, v, l, kind);
                const glm::vec3 b = evalBrdf(profile, p, n, l, v, kind);
                expectClose(glm::dvec3(a), b, 1e-5,
                            describe(profile, p) + ", " + kindName(kind) + ", f(v, l) vs f(l, v)");
            }
        }
    }
}

// ---- Monte Carlo albedo with sampleBrdf -------------------------------------------------------

struct Estimate {
    double mean = 0, sigma = 0;
};

// E = int g(VoH) f NoL dl by sampleBrdf: one channel of f (all channels equal for the white
// materials used), with the delta lobe's weight for a mirror. VoH of h = normalize(v + l).
template <class Weight>
Estimate albedoMC(Profile profile, const SurfaceParams &p, float mu, LightKind kind, int N,
                  uint64_t seed, Weight &&g) {
    const glm::vec3 n(0, 0, 1);
    const glm::vec3 v(std::sqrt(std::max(0.f, 1 - mu * mu)), 0, mu);
    Pcg32 rng(seed);
    double sum = 0, sum2 = 0;
    for (int i = 0; i < N; ++i) {
        const float uLobe = rng.uniform();
        const BrdfSample s = sampleBrdf(profile, p, n, v, uLobe, rng.uniform2());
        double w = 0;
        if (s.isDelta) {
            w = g(mu) * deltaLobeWeight(profile, p, mu).r / s.pdf;
        } else if (s.valid()) {
            const float VoH = glm::dot(v, glm::normalize(v + s.l));
            w = g(VoH) * evalBrdf(profile, p, n, v, s.l, kind).r * s.l.z / s.pdf;
        }
        sum += w;
        sum2 += w * w;
    }
    Estimate e;
    e.mean = sum / N;
    e.sigma = std::sqrt(std::max(0.0, sum2 / N - e.mean * e.mean) / N);
    return e;
}

Estimate albedoMC(Profile profile, const SurfaceParams &p, float mu, LightKind kind, int N,
                  uint64_t seed) {
    return albedoMC(profile, p, mu, kind, N, seed, [](float) { return 1.0; });
}

// The F0 = 1 metal of the tables: F = 1 in both profiles (learnopengl F0 = baseColor = 1; gltf
// Fm = 1), no diffuse lobe.
SurfaceParams whiteMetal(float roughness) {
    return SurfaceParams{glm::vec3(1.f), 1.f, roughness, 1.f};
}

// A CSV of tests/data: '#' comments, one header line of names, then numbers.
struct Table {
    std::vector<std::string> names;
    std::vector<std::vector<double>> rows;
    int column(const std::string &name) const {
        for (size_t i = 0; i < names.size(); ++i)
            if (names[i] == name) return int(i);
        return -1;
    }
};

Table readTable(const std::string &path) {
    Table t;
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        std::stringstream ss(line);
        std::string cell;
        std::vector<std::string> cells;
        while (std::getline(ss, cell, ',')) cells.push_back(cell);
        if (t.names.empty()) {
            t.names = cells;
            continue;
        }
        std::vector<double> row;
        for (const std::string &c : cells) row.push_back(std::stod(c));
        t.rows.push_back(row);
    }
    return t;
}

// E(mu, r) from tests/data/albedo_<profile>.csv, keyed by (mu, r) rounded to 1e-4.
std::map<std::pair<int, int>, double> albedoTable(Profile profile) {
    const std::string path = test::testData(std::string("albedo_") + profileName(profile) + ".csv");
    const Table t = readTable(path);
    std::map<std::pair<int, int>, double> m;
    const int cm = t.column("mu"), cr = t.column("perceptualRoughness"), ce = t.column("E");
    EXPECT_TRUE(cm >= 0 && cr >= 0 && ce >= 0) << path << " lacks mu, perceptualRoughness, E";
    if (cm < 0 || cr < 0 || ce < 0) return m;
    for (const auto &row : t.rows)
        m[{int(std::lround(row[cm] * 1e4)), int(std::lround(row[cr] * 1e4))}] = row[ce];
    EXPECT_FALSE(m.empty()) << path << " is empty or missing (run tools/albedo_quadrature)";
    return m;
}

double lookup(const std::map<std::pair<int, int>, double> &table, double mu, double r) {
    const auto it = table.find({int(std::lround(mu * 1e4)), int(std::lround(r * 1e4))});
    return it == table.end() ? std::nan("") : it->second;
}

TEST(Brdf, AlbedoMatchesQuadrature) {
    // Monte Carlo with sampleBrdf (VNDF sampling, evalBrdf, the delta lobe at r = 0) against
    // the tool's quadrature, for the F0 = 1 metal under environment light (learnopengl:
    // k = alpha / 2). Within 5 sigma of the estimate plus float rounding.
    uint64_t seed = 1000;
    for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf}) {
        const auto table = albedoTable(profile);
        int checked = 0;
        for (const auto &[key, expected] : table) {
            const double mu = key.first * 1e-4, r = key.second * 1e-4;
            const int i = int(std::lround(mu * 32));
            if (i != 1 && i != 2 && i != 4 && i != 8 && i != 16 && i != 24 && i != 32) continue;
            ++checked;
            const Estimate e = albedoMC(profile, whiteMetal(float(r)), float(mu),
                                        LightKind::Environment, 40000, ++seed);
            EXPECT_NEAR(e.mean, expected, 5 * e.sigma + 3e-4)
                << profileName(profile) << " F0 = 1 metal, mu = " << mu << ", roughness = " << r
                << ": quadrature " << expected << ", Monte Carlo " << e.mean << " +- " << e.sigma;
        }
        // The table's mu grid must still hold the sampled rows (k / 32), or nothing is checked.
        EXPECT_GE(checked, 7) << profileName(profile) << ": rows of the albedo table checked";
    }
}

TEST(Brdf, AlbedoAnchors) {
    // E(1, 1) = 1 - ln 2 for every Smith form (at alpha = 1, D = 1/pi and both G reduce to
    // 2 NoL / (1 + NoL) at NoV = 1: E = int_0^1 mu / (1 + mu) dmu). E(0.5, 0.75): 0.663
    // height-correlated vs 0.580 separable Schlick-GGX k = alpha / 2.
    const auto lo = albedoTable(Profile::LearnOpenGL), gl = albedoTable(Profile::Gltf);
    EXPECT_NEAR(lookup(lo, 1.0, 1.0), 1 - std::log(2.0), 1e-6);
    EXPECT_NEAR(lookup(gl, 1.0, 1.0), 1 - std::log(2.0), 1e-6);
    EXPECT_NEAR(lookup(gl, 0.5, 0.75), 0.663, 5e-4);
    EXPECT_NEAR(lookup(lo, 0.5, 0.75), 0.580, 5e-4);
    for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf}) {
        const Estimate e =
            albedoMC(profile, whiteMetal(1.f), 1.f, LightKind::Environment, 200000, 5);
        EXPECT_NEAR(e.mean, 1 - std::log(2.0), 5 * e.sigma + 3e-4)
            << profileName(profile) << ": Monte Carlo " << e.mean << " +- " << e.sigma;
    }
    // The two profiles' tables are told apart by the estimate (the test has the power to see
    // a wrong G): gltf's Monte Carlo is far from learnopengl's table and vice versa.
    const Estimate g =
        albedoMC(Profile::Gltf, whiteMetal(0.75f), 0.5f, LightKind::Environment, 200000, 6);
    const Estimate l =
        albedoMC(Profile::LearnOpenGL, whiteMetal(0.75f), 0.5f, LightKind::Environment, 200000, 7);
    EXPECT_NEAR(g.mean, lookup(gl, 0.5, 0.75), 5 * g.sigma + 3e-4);
    EXPECT_NEAR(l.mean, lookup(lo, 0.5, 0.75), 5 * l.sigma + 3e-4);
    EXPECT_GT(std::abs(g.mean - lookup(lo, 0.5, 0.75)), 20 * g.sigma);
    EXPECT_GT(std::abs(l.mean - lookup(gl, 0.5, 0.75)), 20 * l.sigma);
}

TEST(Brdf, LutMatchesMonteCarlo) {
    // The split-sum DFG table of tools/brdf_lut_quadrature (tests/data/brdf_lut_<profile>.csv)
    // against Monte Carlo with sampleBrdf: A = E[(1 - (1 - VoH)^5) f/F NoL / pdf],
    // B = E[(1 - VoH)^5 f/F NoL / pdf] for F = 1. Row j = 0 has roughness 0.5/512 < 1e-3,
    // the renderer's delta lobe: its A, B are the mirror limit 1 - (1 - NoV)^5, (1 - NoV)^5.
    const std::vector<std::pair<int, int>> texels = {{8, 8},     {40, 200}, {264, 264}, {504, 504},
                                                     {511, 511}, {136, 0},  {511, 0},   {0, 504},
                                                     {24, 40},   {392, 104}};
    uint64_t seed = 2000;
    for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf}) {
        const std::string path =
            test::testData(std::string("brdf_lut_") + profileName(profile) + ".csv");
        const Table t = readTable(path);
        const int ci = t.column("i"), cj = t.column("j"), ca = t.column("A"), cb = t.column("B");
        ASSERT_TRUE(ci >= 0 && cj >= 0 && ca >= 0 && cb >= 0 && !t.rows.empty())
            << path << " is missing or lacks i, j, A, B (run tools/brdf_lut_quadrature)";
        ASSERT_EQ(t.rows.size(), 34u * 34u) << path;
        for (const auto &[i, j] : texels) {
            const std::vector<double> *row = nullptr;
            for (const auto &rw : t.rows)
                if (int(rw[ci]) == i && int(rw[cj]) == j) row = &rw;
            ASSERT_NE(row, nullptr) << path << " has no texel (" << i << ", " << j << ")";
            const float mu = (i + 0.5f) / 512, r = (j + 0.5f) / 512;
            const Estimate a = albedoMC(profile, whiteMetal(r), mu, LightKind::Environment, 40000,
                                        ++seed, [](float VoH) { return 1 - pow5(1 - VoH); });
            const Estimate b = albedoMC(profile, whiteMetal(r), mu, LightKind::Environment, 40000,
                                        ++seed, [](float VoH) { return double(pow5(1 - VoH)); });
            const std::string what = std::string(profileName(profile)) + " texel (" +
                                     std::to_string(i) + ", " + std::to_string(j) + ")";
            EXPECT_NEAR(a.mean, (*row)[ca], 5 * a.sigma + 5e-4)
                << what << " A: table " << (*row)[ca] << ", Monte Carlo " << a.mean << " +- "
                << a.sigma;
            EXPECT_NEAR(b.mean, (*row)[cb], 5 * b.sigma + 5e-4)
                << what << " B: table " << (*row)[cb] << ", Monte Carlo " << b.mean << " +- "
                << b.sigma;
        }
    }
}

TEST(Brdf, AlbedoAtMostOne) {
    // Directional albedo of the whole BRDF (diffuse + specular) of white materials where the
    // models conserve energy, for either light kind's k (learnopengl's punctual
    // k = (r + 1)^2 / 8 >= alpha / 2 only darkens): every metal (the specular lobe alone:
    // single scattering only loses energy), the pure Lambertian (s = 0: exactly 1), and the
    // dielectric seen from near the normal (mu >= 0.7). Not the dielectric at grazing view:
    // see Brdf.DielectricGainsEnergyAtGrazing. The mirror (r = 0) has no punctual specular,
    // so its albedo is an environment-only notion.
    uint64_t seed = 3000;
    for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf}) {
        for (LightKind kind : {LightKind::Punctual, LightKind::Environment}) {
            for (float r : {0.f, 0.05f, 0.3f, 0.6f, 1.f}) {
                if (r == 0.f && kind == LightKind::Punctual) continue;
                for (float mu : {0.05f, 0.3f, 0.7f, 1.f}) {
                    std::vector<SurfaceParams> materials = {
                        {glm::vec3(1.f), 1.f, r, 1.f},   // metal
                        {glm::vec3(1.f), 0.f, r, 0.f}};  // Lambertian
                    if (mu >= 0.7f) materials.push_back({glm::vec3(1.f), 0.f, r, 1.f});
                    for (const SurfaceParams &p : materials) {
                        const Estimate e = albedoMC(profile, p, mu, kind, 20000, ++seed);
                        EXPECT_LE(e.mean, 1 + 4 * e.sigma + 1e-4)
                            << describe(profile, p) << ", " << kindName(kind) << ", mu = " << mu
                            << ": albedo " << e.mean << " +- " << e.sigma;
                    }
                }
            }
        }
    }
}

TEST(Brdf, DielectricGainsEnergyAtGrazing) {
    // Both profiles weight the diffuse lobe by 1 - F(VoH), with VoH at the half vector of each
    // light direction, not by 1 - (the specular lobe's albedo). At grazing view most light
    // directions have a large VoH (small F: the diffuse keeps ~95%) while the specular lobe
    // around the mirror direction has VoH ~ NoV (F near 1), so a white dielectric reflects
    // more than it receives: about 1.74 for a mirror at NoV = 0.05 (diffuse ~0.96 plus
    // F_Schlick(0.04, 0.05) = 0.78). That is the models as docs/CONVENTIONS.md writes them
    // (and the course and the Sample Viewer render them); plumb reproduces it, it does not
    // fix it. This test pins the fact down, so that nobody "corrects" one renderer only.
    for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf}) {
        const SurfaceParams mirror{glm::vec3(1.f), 0.f, 0.f, 1.f};
        const Estimate e = albedoMC(profile, mirror, 0.05f, LightKind::Environment, 40000, 17);
        // F_Schlick(0.04, 0.05) by hand, not through fresnel.h: 0.04 + 0.96 x 0.95^5.
        const double expectedSpecular = 0.04 + 0.96 * std::pow(0.95, 5);
        EXPECT_GT(e.mean, 1 + expectedSpecular * 0.8)
            << describe(profile, mirror) << ": albedo " << e.mean << " +- " << e.sigma;
        const SurfaceParams rough{glm::vec3(1.f), 0.f, 0.3f, 1.f};
        const Estimate g = albedoMC(profile, rough, 0.05f, LightKind::Environment, 40000, 18);
        EXPECT_GT(g.mean, 1.1) << describe(profile, rough) << ": albedo " << g.mean << " +- "
                               << g.sigma;
    }
}

// ---- The mirror -----------------------------------------------------------------------------

TEST(Brdf, MirrorHasDiffuseOnly) {
    // roughness < 1e-3: evalBrdf holds no specular (a punctual light gets none), only the
    // diffuse lobe; the terms' D, G, V are 0.
    Pcg32 rng(5);
    for (int i = 0; i < 200; ++i) {
        SurfaceParams p = randomSurface(rng, 0.f);
        p.perceptualRoughness = 0.0009f * rng.uniform();
        const glm::vec3 v = uniformHemisphere(rng, 0.05f);
        const glm::vec3 l = glm::reflect(-v, glm::vec3(0, 0, 1));  // even at the mirror direction
        const glm::vec3 h = glm::normalize(v + l);
        const float NoV = v.z, NoL = l.z, NoH = h.z, VoH = glm::dot(v, h);
        for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf}) {
            const BrdfTerms t = evalBrdfTerms(profile, p, NoV, NoL, NoH, VoH, LightKind::Punctual);
            EXPECT_EQ(t.D, 0.f);
            EXPECT_EQ(t.V, 0.f);
            expectClose(glm::dvec3(t.kD * p.baseColor / float(kPi)),
                        evalBrdf(profile, p, NoV, NoL, NoH, VoH, LightKind::Punctual), 1e-6,
                        describe(profile, p));
        }
    }
}

TEST(Brdf, DeltaWeightIsMirrorLimit) {
    // deltaLobeWeight = lim_{alpha -> 0} int f_spec NoL dl (derived in brdf.h): checked by
    // Monte Carlo of the regular lobe at roughness 0.002 and 0.005 (alpha 4e-6, 2.5e-5), on
    // materials with no diffuse lobe.
    struct Case {
        Profile profile;
        SurfaceParams p;
    };
    const std::vector<Case> cases = {
        {Profile::LearnOpenGL, {glm::vec3(0.9f, 0.5f, 0.2f), 1.f, 0.f, 1.f}},
        {Profile::LearnOpenGL, {glm::vec3(0.7f), 1.f, 0.f, 0.5f}},
        {Profile::Gltf, {glm::vec3(0.9f, 0.5f, 0.2f), 1.f, 0.f, 1.f}},
        {Profile::Gltf, {glm::vec3(0.f), 0.f, 0.f, 1.f}},  // the dielectric's Fd alone
    };
    uint64_t seed = 4000;
    for (const Case &c : cases) {
        for (float mu : {0.1f, 0.5f, 0.9f}) {
            const glm::vec3 expected = deltaLobeWeight(c.profile, c.p, mu);
            for (float r : {0.002f, 0.005f}) {
                SurfaceParams p = c.p;
                p.perceptualRoughness = r;
                // Per channel: the weight's channels differ.
                const glm::vec3 n(0, 0, 1), v(std::sqrt(1 - mu * mu), 0, mu);
                Pcg32 rng(++seed);
                glm::dvec3 sum(0);
                const int N = 20000;
                for (int i = 0; i < N; ++i) {
                    const float uLobe = rng.uniform();
                    const BrdfSample s = sampleBrdf(c.profile, p, n, v, uLobe, rng.uniform2());
                    ASSERT_FALSE(s.isDelta);
                    if (!s.valid()) continue;
                    sum += glm::dvec3(evalBrdf(c.profile, p, n, v, s.l, LightKind::Environment)) *
                           double(s.l.z) / double(s.pdf);
                }
                expectClose(glm::dvec3(expected), glm::vec3(sum / double(N)), 2e-3,
                            describe(c.profile, p) + ", mu = " + std::to_string(mu) +
                                ": deltaLobeWeight (expected) vs Monte Carlo at this roughness");
            }
        }
    }
}

}  // namespace
}  // namespace plumb
