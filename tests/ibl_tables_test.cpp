// The split-sum IBL tables (src/env/ibl_tables.h) against closed forms, an independent
// brute-force integration written here, and the independent LUT quadrature of
// tools/brdf_lut_quadrature.cpp (tests/data/brdf_lut_<profile>.csv).
//
// The brute force (bruteForce below) shares nothing with ibl_tables.cpp but the definition
// of L: Cubemap::sampleBilinear at level 0. It sums over every texel of the source cube,
// each split into 8 x 8 sub-cells (texel centres on sub-cell edges, so every sub-cell lies in
// one bilinear piece) integrated by 2x2 Gauss-Legendre with d omega = 4 ds dt / r^3; the
// kernels are the textbook forms (h = normalize(v + l) with v = n, D_GGX from NoH). The
// prefilter's ratio takes numerator and denominator from the same sum.
//
// Accuracy measured with these tests (Release; each test prints its figures as
// "[ measured ]" lines; the values at the time of writing in brackets):
//  - white environment: every texel of every table within 1e-4 of 1 [irradiance 3.3e-6,
//    prefilter 3.2e-5];
//  - L = a + b d.y (128^2 cube): irradiance vs a + (2/3) b n.y and prefilter vs
//    a + b m1(alpha) n.y within 2e-4 relative (the bilinear interpolation of a linear
//    function of the normalised direction is itself not linear: ~3e-5 at 128^2)
//    [1.2e-5, 3.9e-5];
//  - the 32^2 smooth environment with a bright 2x2 patch (and a bright corner texel):
//    relative error < 0.1% at the probed texels of the irradiance and of every prefilter
//    level: the texel nearest the patch, two on the lobe's shoulder, the texel whose horizon
//    passes closest to the patch, a face-corner texel, a generic one [2.2e-6, 1.9e-5]; no
//    exceptions;
//  - brdfLUT within 1e-4 of the CSV at its 34 x 34 texels, both profiles [7.7e-6, 4.8e-6].
#include "env/ibl_tables.h"

#include <gtest/gtest.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "core/warnings.h"
#include "cube_util.h"
#include "image/image_io.h"
#include "test_util.h"

namespace plumb {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

using test::cubeEnvironment;
Cubemap makeCube(int size, const std::function<glm::vec3(glm::vec3)> &radiance) {
    return test::cubeFromDirections(size, radiance);
}

// The synthetic test environment: smooth and different per channel, plus a bright 2x2
// patch on +Z, plus a texel of moderate brightness at a cube corner of face +X (seams).
constexpr int kPatchFace = PosZ, kPatchX = 20, kPatchY = 11;
constexpr float kPatchRadiance = 200.f;
Cubemap syntheticCube() {
    Cubemap cube = makeCube(32, [](glm::vec3 d) {
        return glm::vec3(0.6f + 0.3f * d.x + 0.2f * d.y * d.y,
                         0.5f + 0.25f * std::sin(2.f * d.z + 0.5f * d.x),
                         0.4f + 0.3f * d.y * d.z + 0.1f * d.x);
    });
    for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
            float *p = cube.face(kPatchFace, 0).at(kPatchX + dx, kPatchY + dy);
            p[0] = kPatchRadiance, p[1] = 0.8f * kPatchRadiance, p[2] = 0.6f * kPatchRadiance;
        }
    float *c = cube.face(PosX, 0).at(0, 0);
    c[0] = 20.f, c[1] = 10.f, c[2] = 5.f;
    return cube;
}
glm::dvec3 patchDirection() {
    return glm::normalize(
        glm::dvec3(cubeDirection(kPatchFace, (kPatchX + 1.f) / 32, (kPatchY + 1.f) / 32)));
}

// int L(l) weight(l) dl by the brute-force sum of the file comment, per channel, plus
// int weight(l) dl in .w (the same points with L = 1).
glm::dvec4 bruteForce(const Cubemap &env, const std::function<double(const glm::dvec3 &)> &weight) {
    const int N = env.size(), k = 8;
    const double g = 0.5 / std::sqrt(3.0);
    struct Sum {
        glm::dvec4 v{0.0};
    };
    const Sum total = tbb::parallel_reduce(
        tbb::blocked_range<int>(0, 6 * N * k), Sum{},
        [&](const tbb::blocked_range<int> &r, Sum acc) {
            for (int row = r.begin(); row < r.end(); ++row) {
                const int face = row / (N * k), sy = row % (N * k);
                for (int sx = 0; sx < N * k; ++sx)
                    for (int b = 0; b < 2; ++b)
                        for (int a = 0; a < 2; ++a) {
                            const double s = (sx + 0.5 + (a ? g : -g)) / (N * k);
                            const double t = (sy + 0.5 + (b ? g : -g)) / (N * k);
                            const glm::dvec3 p(cubeDirection(face, float(s), float(t)));
                            const double r2 = glm::dot(p, p), rr = std::sqrt(r2);
                            const double dw = 4.0 / (double(N * k) * (N * k) * 4) / (r2 * rr);
                            const double w = weight(p / rr) * dw;
                            if (w == 0) continue;
                            const glm::dvec3 L(env.sampleBilinear(glm::vec3(p), 0));
                            acc.v += glm::dvec4(L * w, w);
                        }
            }
            return acc;
        },
        [](Sum a, const Sum &b) {
            a.v += b.v;
            return a;
        });
    return total.v;
}

double irradianceWeight(const glm::dvec3 &n, const glm::dvec3 &l) {
    return std::max(glm::dot(n, l), 0.0) / kPi;
}
// D(h) NoL with v = n, h = normalize(v + l), textbook D_GGX.
double prefilterWeight(const glm::dvec3 &n, const glm::dvec3 &l, double alpha) {
    const double NoL = glm::dot(n, l);
    if (NoL <= 0) return 0;
    const glm::dvec3 h = glm::normalize(n + l);
    const double NoH = glm::dot(n, h), a2 = alpha * alpha;
    const double d = NoH * NoH * (a2 - 1) + 1;
    return a2 / (kPi * d * d) * NoL;
}

double relError(const glm::dvec3 &seen, const glm::dvec3 &expected) {
    double e = 0;
    for (int c = 0; c < 3; ++c)
        e = std::max(e, std::abs(seen[c] - expected[c]) / std::abs(expected[c]));
    return e;
}

std::string str(const glm::dvec3 &v) {
    std::ostringstream s;
    s.precision(7);
    s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
    return s.str();
}

IblOptions testOptions(int lutSize = 16) {
    IblOptions opt;
    opt.useCache = false;
    opt.quiet = true;
    opt.brdfLutSize = lutSize;
    return opt;
}

void dumpTables(const IblTables &t, const std::string &name) {
    const std::string dir = test::outputDir("ibl_tables/" + name);
    writeIblTables(t, dir);
    std::cerr << "  tables written to " << dir << "\n";
}

// ---- White environment ---------------------------------------------------------------------

TEST(IblTables, WhiteEnvironmentGivesOne) {
    const Environment white =
        cubeEnvironment(makeCube(32, [](glm::vec3) { return glm::vec3(1.f); }));
    const IblTables t = buildIblTables(white, Profile::LearnOpenGL, testOptions());
    double worstIrr = 0, worstPre = 0;
    for (int f = 0; f < 6; ++f) {
        for (float v : t.irradiance.face(f, 0).pixels)
            worstIrr = std::max(worstIrr, std::abs(v - 1.0));
        for (int l = 0; l < t.prefilter.levels(); ++l)
            for (float v : t.prefilter.face(f, l).pixels)
                worstPre = std::max(worstPre, std::abs(v - 1.0));
    }
    std::cout << "[ measured ] white 32^2 cube: max |irradiance - 1| = " << worstIrr
              << ", max |prefilter - 1| over " << t.prefilter.levels() << " levels = " << worstPre
              << "\n";
    EXPECT_LT(worstIrr, 1e-4)
        << "irradiance of a white environment: expected 1, worst texel off by " << worstIrr;
    EXPECT_LT(worstPre, 1e-4) << "prefilter of a white environment: expected 1, worst texel off by "
                              << worstPre;
    EXPECT_EQ(t.irradiance.size(), 32);
    EXPECT_EQ(t.prefilter.size(), 32);  // min(256, the environment's 32)
    EXPECT_EQ(t.prefilter.levels(), 5);
    if (HasFailure()) dumpTables(t, "WhiteEnvironmentGivesOne");

    // A Kind::Constant environment: the constant, exactly, without intensity.
    Environment constant;
    constant.kind = Environment::Kind::Constant;
    constant.constant = glm::vec3(0.25f, 0.5f, 2.f);
    constant.intensity = 3.f;
    const IblTables c = buildIblTables(constant, Profile::LearnOpenGL, testOptions());
    EXPECT_EQ(sampleIrradiance(c, glm::vec3(0.3f, -1.f, 0.2f)), constant.constant);
    EXPECT_EQ(samplePrefilter(c, glm::vec3(0.f, 0.f, -1.f), 0.6f), constant.constant);
    EXPECT_EQ(c.prefilter.levels(), 5);

    // The LUT depends on the profile only.
    const IblTables other =
        buildIblTables(cubeEnvironment(syntheticCube()), Profile::LearnOpenGL, testOptions());
    EXPECT_EQ(t.brdfLut.pixels, other.brdfLut.pixels) << "the brdfLUT changed with the environment";
    EXPECT_EQ(t.brdfLut.pixels, c.brdfLut.pixels) << "the brdfLUT changed with the environment";
}

// ---- Closed form: L = a + b d.y --------------------------------------------------------------
//
// Irradiance: (1/pi) int (a + b l.y) max(n.l, 0) dl = a + (b/pi) n.y int_{n.l>0} (n.l)^2 dl
// (by symmetry int l (n.l) dl over the hemisphere is along n), and int cos^2 over the
// hemisphere = 2 pi / 3, so E/pi = a + (2/3) b n.y.
// Prefilter: likewise int L w(n.l) / int w = a + b n.y m1, m1 = int w mu / int w, with
// w(mu) = D(NoH) mu, NoH = cos(theta / 2) (v = n): a 1D integral over theta, computed here by
// composite Gauss-Legendre (graded towards theta = 0, where D peaks).
double prefilterMoment(double alpha) {
    // int_0^{pi/2} f(theta) sin(theta) dtheta for f = D mu and D mu^2.
    const int panels = 40, order = 8;
    static const double gx[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                 -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                 0.7966664774136267,  0.9602898564975363};
    static const double gw[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                 0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                 0.2223810344533745, 0.1012285362903763};
    double num = 0, den = 0;
    for (int p = 0; p < panels; ++p) {
        // Panel edges at (pi/2) (p / panels)^2: finer near 0.
        const double t0 = kPi / 2 * std::pow(double(p) / panels, 2);
        const double t1 = kPi / 2 * std::pow(double(p + 1) / panels, 2);
        for (int i = 0; i < order; ++i) {
            const double th = 0.5 * (t0 + t1) + 0.5 * (t1 - t0) * gx[i];
            const double wq = 0.5 * (t1 - t0) * gw[i];
            const double mu = std::cos(th), NoH = std::cos(th / 2), a2 = alpha * alpha;
            const double d = NoH * NoH * (a2 - 1) + 1;
            const double D = a2 / (kPi * d * d);
            num += wq * D * mu * mu * std::sin(th);
            den += wq * D * mu * std::sin(th);
        }
    }
    return num / den;
}

TEST(IblTables, LinearEnvironmentMatchesClosedForm) {
    const double a = 1.0, b = 0.5;
    const Cubemap cube = makeCube(128, [&](glm::vec3 d) { return glm::vec3(float(a + b * d.y)); });
    const Cubemap irr = computeIrradianceMap(cube, 32);
    const Cubemap pre = computePrefilterMap(cube, 128, 5);
    double worstIrr = 0, worstPre = 0;
    std::string where;
    for (int f = 0; f < 6; ++f)
        for (int y = 0; y < 32; ++y)
            for (int x = 0; x < 32; ++x) {
                const glm::vec3 n = cubeTexelDirection(f, x, y, 32);
                const double expected = a + 2.0 / 3.0 * b * n.y;
                worstIrr =
                    std::max(worstIrr, std::abs(irr.texel(f, 0, x, y).x - expected) / expected);
            }
    for (int l = 1; l < 5; ++l) {
        const double r = l / 4.0, m1 = prefilterMoment(r * r);
        const int n = pre.levelSize(l);
        for (int f = 0; f < 6; ++f)
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    const glm::vec3 dir = cubeTexelDirection(f, x, y, n);
                    const double expected = a + b * m1 * dir.y;
                    const double e = std::abs(pre.texel(f, l, x, y).x - expected) / expected;
                    if (e > worstPre) {
                        worstPre = e;
                        std::ostringstream s;
                        s << "level " << l << " face " << f << " texel (" << x << ", " << y
                          << "): expected " << expected << " (m1 = " << m1 << "), seen "
                          << pre.texel(f, l, x, y).x;
                        where = s.str();
                    }
                }
    }
    std::cout << "[ measured ] L = 1 + 0.5 d.y, 128^2: max rel error irradiance " << worstIrr
              << ", prefilter " << worstPre << " (" << where << ")\n";
    EXPECT_LT(worstIrr, 2e-4) << "irradiance vs a + (2/3) b n.y";
    EXPECT_LT(worstPre, 2e-4) << "prefilter vs a + b m1 n.y, worst at " << where;
}

// ---- Brute force on a non-constant environment -----------------------------------------------

// The probed texels of a table level of face size n: the texel nearest the patch, two on the
// lobe's shoulder (offset by `shoulder` radians), the texel whose horizon passes closest to
// the patch, a face-corner texel and a generic one.
struct Probe {
    int face, x, y;
    std::string what;
};
std::vector<Probe> probes(int n, double shoulder) {
    const glm::dvec3 p = patchDirection();
    std::vector<Probe> out;
    auto nearest = [&](const glm::dvec3 &d, const std::string &what) {
        const CubeCoord c = cubeFaceSelect(glm::vec3(d));
        out.push_back(
            {c.face, std::clamp(int(c.s * n), 0, n - 1), std::clamp(int(c.t * n), 0, n - 1), what});
    };
    nearest(p, "nearest the patch");
    const glm::dvec3 t1 = glm::normalize(glm::cross(p, glm::dvec3(0, 1, 0)));
    const glm::dvec3 t2 = glm::cross(p, t1);
    nearest(glm::normalize(p + shoulder * t1), "on the lobe's shoulder (1)");
    nearest(glm::normalize(p + 1.7 * shoulder * t2), "on the lobe's shoulder (2)");
    // The horizon through the patch: the texel minimising |n.p| among those with n.p > 0.
    Probe best{0, 0, 0, "the horizon through the patch"};
    double bestDot = 1;
    for (int f = 0; f < 6; ++f)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const double d = glm::dot(glm::dvec3(cubeTexelDirection(f, x, y, n)), p);
                if (d > 0 && d < bestDot) bestDot = d, best = {f, x, y, best.what};
            }
    out.push_back(best);
    out.push_back({PosX, 0, 0, "a face corner (the bright corner texel)"});
    out.push_back({NegY, n / 2, n / 3, "generic"});
    return out;
}

TEST(IblTables, IrradianceMatchesBruteForce) {
    const Cubemap cube = syntheticCube();
    const Cubemap irr = computeIrradianceMap(cube, 32);
    double worst = 0;
    for (const Probe &pr : probes(32, 0.1)) {
        const glm::dvec3 n(cubeTexelDirection(pr.face, pr.x, pr.y, 32));
        const glm::dvec4 ref =
            bruteForce(cube, [&](const glm::dvec3 &l) { return irradianceWeight(n, l); });
        const glm::dvec3 seen(irr.texel(pr.face, 0, pr.x, pr.y));
        const double e = relError(seen, glm::dvec3(ref));
        worst = std::max(worst, e);
        EXPECT_LT(e, 1e-3) << "irradiance texel face " << pr.face << " (" << pr.x << ", " << pr.y
                           << "), " << pr.what << ": expected " << str(glm::dvec3(ref)) << ", seen "
                           << str(seen) << ", relative error " << e;
    }
    std::cout << "[ measured ] irradiance vs brute force: max relative error " << worst << "\n";
    if (HasFailure()) {
        IblTables t;
        t.irradiance = irr;
        dumpTables(t, "IrradianceMatchesBruteForce");
    }
}

TEST(IblTables, PrefilterMatchesBruteForce) {
    const Cubemap cube = syntheticCube();
    const Cubemap pre = computePrefilterMap(cube, 32, 5);
    ASSERT_EQ(pre.levels(), 5);
    // Level 0 is the environment itself.
    for (int f = 0; f < 6; ++f) EXPECT_EQ(pre.face(f, 0).pixels, cube.face(f, 0).pixels);
    double worst = 0;
    for (int l = 1; l < 5; ++l) {
        const double r = l / 4.0, alpha = r * r;
        const int n = pre.levelSize(l);
        for (const Probe &pr : probes(n, 2.0 * alpha)) {
            const glm::dvec3 dir(cubeTexelDirection(pr.face, pr.x, pr.y, n));
            const glm::dvec4 ref = bruteForce(
                cube, [&](const glm::dvec3 &li) { return prefilterWeight(dir, li, alpha); });
            const glm::dvec3 expected = glm::dvec3(ref) / ref.w;
            const glm::dvec3 seen(pre.texel(pr.face, l, pr.x, pr.y));
            const double e = relError(seen, expected);
            worst = std::max(worst, e);
            EXPECT_LT(e, 1e-3) << "prefilter level " << l << " (roughness " << r << ") texel face "
                               << pr.face << " (" << pr.x << ", " << pr.y << "), " << pr.what
                               << ": expected " << str(expected) << ", seen " << str(seen)
                               << ", relative error " << e;
        }
    }
    std::cout << "[ measured ] prefilter vs brute force: max relative error " << worst << "\n";
    if (HasFailure()) {
        IblTables t;
        t.prefilter = pre;
        dumpTables(t, "PrefilterMatchesBruteForce");
    }
}

// ---- The LUT --------------------------------------------------------------------------------

struct CsvTexel {
    int i, j;
    double A, B;
};
std::vector<CsvTexel> readLutCsv(const std::string &path) {
    std::vector<CsvTexel> rows;
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#' || line[0] == 'i') continue;
        std::istringstream s(line);
        CsvTexel t;
        double mu, r;
        char c;
        if (s >> t.i >> c >> t.j >> c >> mu >> c >> r >> c >> t.A >> c >> t.B) rows.push_back(t);
    }
    return rows;
}

TEST(IblTables, LutMatchesQuadrature) {
    for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf}) {
        const std::string csv =
            test::testData(std::string("brdf_lut_") + profileName(profile) + ".csv");
        const std::vector<CsvTexel> rows = readLutCsv(csv);
        ASSERT_GT(rows.size(), 1000u)
            << csv << " is missing or short (tools/brdf_lut_quadrature writes it)";
        const Image lut = computeBrdfLut(profile, 512);
        ASSERT_EQ(lut.width, 512);
        ASSERT_EQ(lut.height, 512);
        ASSERT_EQ(lut.channels, 2);
        double worst = 0;
        int failures = 0;
        for (const CsvTexel &t : rows) {
            // Image row j = roughness (j + 0.5) / 512, column i = NoV (i + 0.5) / 512.
            const float *p = lut.at(t.i, t.j);
            const double e = std::max(std::abs(p[0] - t.A), std::abs(p[1] - t.B));
            worst = std::max(worst, e);
            if (e > 1e-4 && failures++ < 10)
                ADD_FAILURE() << profileName(profile) << " LUT texel (i, j) = (" << t.i << ", "
                              << t.j << "): expected (A, B) = (" << t.A << ", " << t.B
                              << "), seen (" << p[0] << ", " << p[1] << ")";
        }
        std::cout << "[ measured ] brdfLUT " << profileName(profile) << " vs " << rows.size()
                  << " CSV texels: max |error| " << worst << "\n";
        // GL-style sampling at texel centres returns the texel; clamps outside.
        const glm::vec2 c = sampleBrdfLut(lut, (7 + 0.5f) / 512, (300 + 0.5f) / 512);
        EXPECT_FLOAT_EQ(c.x, lut.at(7, 300)[0]);
        EXPECT_FLOAT_EQ(c.y, lut.at(7, 300)[1]);
        const glm::vec2 corner = sampleBrdfLut(lut, 0.f, 1.f);
        EXPECT_FLOAT_EQ(corner.x, lut.at(0, 511)[0]);
        if (HasFailure()) {
            IblTables t;
            t.profile = profile;
            t.brdfLut = lut;
            dumpTables(t, std::string("LutMatchesQuadrature_") + profileName(profile));
        }
    }
}

TEST(IblTables, LutSamplerIsGlLinearClampToEdge) {
    Image lut(4, 2, 2);
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 4; ++i) lut.at(i, j)[0] = float(i), lut.at(i, j)[1] = float(10 * j);
    // u = NoV * 4 - 0.5: NoV = 0.25 is halfway between texels 0 and 1.
    EXPECT_FLOAT_EQ(sampleBrdfLut(lut, 0.25f, 0.25f).x, 0.5f);
    EXPECT_FLOAT_EQ(sampleBrdfLut(lut, 0.25f, 0.5f).y, 5.f);
    EXPECT_FLOAT_EQ(sampleBrdfLut(lut, 0.01f, 0.f).x, 0.f);  // clamped to texel 0
    EXPECT_FLOAT_EQ(sampleBrdfLut(lut, 1.f, 1.f).x, 3.f);    // clamped to the last texel
    EXPECT_FLOAT_EQ(sampleBrdfLut(lut, 1.f, 1.f).y, 10.f);
}

// ---- Cache -----------------------------------------------------------------------------------

bool sameCube(const Cubemap &a, const Cubemap &b) {
    if (a.levels() != b.levels() || a.size() != b.size()) return false;
    for (int l = 0; l < a.levels(); ++l)
        for (int f = 0; f < 6; ++f)
            if (a.face(f, l).pixels != b.face(f, l).pixels) return false;
    return true;
}

TEST(IblTables, CacheHitsAndRecoversFromCorruption) {
    const std::string dir = test::outputDir("ibl_tables/cache");
    fs::remove_all(dir);
    const Environment env = cubeEnvironment(syntheticCube());
    Warnings warnings;
    IblOptions opt = testOptions(32);
    opt.useCache = true;
    opt.cacheDir = dir;
    opt.warnings = &warnings;
    const IblTables first = buildIblTables(env, Profile::Gltf, opt);
    EXPECT_FALSE(first.irradianceFromCache || first.prefilterFromCache || first.brdfLutFromCache);
    const IblTables second = buildIblTables(env, Profile::Gltf, opt);
    EXPECT_TRUE(second.irradianceFromCache && second.prefilterFromCache && second.brdfLutFromCache)
        << "second build should read all three tables from " << dir;
    EXPECT_TRUE(sameCube(first.irradiance, second.irradiance));
    EXPECT_TRUE(sameCube(first.prefilter, second.prefilter));
    EXPECT_EQ(first.brdfLut.pixels, second.brdfLut.pixels);
    EXPECT_TRUE(warnings.empty());

    // Another profile shares the cubes, not the LUT.
    const IblTables other = buildIblTables(env, Profile::LearnOpenGL, opt);
    EXPECT_TRUE(other.irradianceFromCache && other.prefilterFromCache);
    EXPECT_FALSE(other.brdfLutFromCache);

    // The environment's intensity is not part of the key (tables are built without it).
    Environment brighter = env;
    brighter.intensity = 4.f;
    EXPECT_TRUE(buildIblTables(brighter, Profile::Gltf, opt).irradianceFromCache);

    // Corrupt every cache file: garbage in some, a valid EXR of the wrong size in the others.
    int corrupted = 0;
    for (const auto &entry : fs::directory_iterator(dir)) {
        const std::string path = entry.path().string();
        if (corrupted % 2 == 0) {
            std::ofstream(path, std::ios::binary | std::ios::trunc) << "not an EXR file";
        } else {
            writeExr(path, {{"px", {"R", "G", "B"}, Image(3, 3, 3, 1.f)}}, {{"key", "stale"}});
        }
        ++corrupted;
    }
    ASSERT_GE(corrupted, 3);
    const IblTables third = buildIblTables(env, Profile::Gltf, opt);
    EXPECT_FALSE(third.irradianceFromCache || third.prefilterFromCache || third.brdfLutFromCache);
    EXPECT_TRUE(sameCube(first.irradiance, third.irradiance));
    EXPECT_TRUE(sameCube(first.prefilter, third.prefilter));
    EXPECT_EQ(first.brdfLut.pixels, third.brdfLut.pixels);
    EXPECT_GE(warnings.list().size(), 3u) << "each unusable cache file should warn";
    for (const std::string &w : warnings.list()) std::cout << "  (expected) warning: " << w << "\n";
    // ... and the recomputed tables were written back.
    EXPECT_TRUE(buildIblTables(env, Profile::Gltf, opt).prefilterFromCache);
}

TEST(IblTables, WriteTablesWritesEveryLevel) {
    const IblTables t =
        buildIblTables(cubeEnvironment(syntheticCube()), Profile::LearnOpenGL, testOptions(8));
    const std::string dir = test::outputDir("ibl_tables/write");
    writeIblTables(t, dir);
    std::vector<ExrLayer> irr = readExrLayers(dir + "/irradiance.exr");
    ASSERT_EQ(irr.size(), 6u);
    EXPECT_EQ(irr[0].image.width, 32);
    for (int l = 0; l < 5; ++l) {
        std::vector<ExrLayer> lev = readExrLayers(dir + "/prefilter_" + std::to_string(l) + ".exr");
        ASSERT_EQ(lev.size(), 6u);
        EXPECT_EQ(lev[0].image.width, std::max(1, 32 >> l));
    }
    std::vector<ExrLayer> lut = readExrLayers(dir + "/brdf_lut_learnopengl.exr");
    ASSERT_EQ(lut.size(), 1u);
    EXPECT_EQ(lut[0].image.pixels, t.brdfLut.pixels);
}

}  // namespace
}  // namespace plumb
