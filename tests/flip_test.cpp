// FLIP (src/compare/flip.h): LDR-FLIP against an independent pure-Python implementation
// of the paper (tests/data/flip_reference.py: full 2D kernels where plumb filters
// separably) on small hand-made images, the properties the papers state (0 for identical
// images, values in [0, 1], symmetry of LDR-FLIP, green against blue is the maximum
// colour difference), and HDR-FLIP: its exposures against the 2021 paper's formula
// derived here, and its map against the maximum of LDR-FLIP over the exposures it
// reports.
#include "compare/flip.h"

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

#include "test_util.h"

namespace plumb {
namespace {

constexpr double kPi = 3.14159265358979323846;

Image constant(int w, int h, float r, float g, float b) {
    Image im(w, h, 3);
    for (size_t p = 0; p < size_t(w) * h; ++p) {
        im.pixels[p * 3 + 0] = r;
        im.pixels[p * 3 + 1] = g;
        im.pixels[p * 3 + 2] = b;
    }
    return im;
}

Image randomImage(int w, int h, uint32_t seed, float lo = 0.f, float hi = 1.f) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(lo, hi);
    Image im(w, h, 3);
    for (float &v : im.pixels) v = u(rng);
    return im;
}

// ---- LDR-FLIP properties -------------------------------------------------------------

TEST(Flip, DefaultPixelsPerDegreeIsThePapers) {
    // 0.7 m from a 0.7 m wide monitor of 3840 pixels: 3840 pi / 180 = 67.02.
    EXPECT_NEAR(flipDefaultPpd(), 3840 * kPi / 180, 1e-9);
    EXPECT_NEAR(flipDefaultPpd(), 67.02, 0.01);
}

TEST(Flip, IdenticalImagesGiveExactlyZero) {
    const Image a = randomImage(32, 20, 1);
    const Image m = flipLdrSrgb(a, a, flipDefaultPpd());
    ASSERT_EQ(m.channels, 1);
    for (float v : m.pixels) ASSERT_EQ(v, 0.f);
    const Image hdr = randomImage(32, 20, 2, 0.f, 40.f);
    const HdrFlip h = flipHdr(hdr, hdr, flipDefaultPpd());
    for (float v : h.map.pixels) ASSERT_EQ(v, 0.f);
}

TEST(Flip, ValuesLieInTheUnitInterval) {
    // Extremes: black against white, a checkerboard against its inverse, noise.
    const int w = 24, h = 24;
    Image checker(w, h, 3), inverse(w, h, 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) {
                checker.at(x, y)[c] = float((x + y) % 2);
                inverse.at(x, y)[c] = 1.f - float((x + y) % 2);
            }
    const std::pair<Image, Image> pairs[] = {{constant(w, h, 0, 0, 0), constant(w, h, 1, 1, 1)},
                                             {checker, inverse},
                                             {randomImage(w, h, 3), randomImage(w, h, 4)},
                                             {constant(w, h, 1, 0, 0), constant(w, h, 0, 1, 1)}};
    for (const auto &[t, r] : pairs) {
        const Image m = flipLdrSrgb(t, r, flipDefaultPpd());
        for (float v : m.pixels) {
            EXPECT_GE(v, 0.f);
            EXPECT_LE(v, 1.f);
        }
    }
}

TEST(Flip, LdrIsSymmetric) {
    // Every step of LDR-FLIP treats the two images alike (HyAB and the feature
    // differences are symmetric), so swapping them changes nothing.
    const Image a = randomImage(28, 24, 5), b = randomImage(28, 24, 6);
    const Image ab = flipLdrSrgb(a, b, flipDefaultPpd()), ba = flipLdrSrgb(b, a, flipDefaultPpd());
    for (size_t p = 0; p < ab.pixels.size(); ++p)
        ASSERT_NEAR(ab.pixels[p], ba.pixels[p], 1e-7) << "pixel " << p;
}

TEST(Flip, GreenAgainstBlueIsTheMaximum) {
    // The paper normalises by the HyAB distance of Hunt-adjusted green and blue: two
    // constant images of those colours (no features) give exactly 1 everywhere, and the
    // remap's knee sits at 0.95: a colour difference at pc = 0.4 of the maximum (after
    // the qc power) gives pt.
    const Image m =
        flipLdrLinear(constant(16, 16, 0, 1, 0), constant(16, 16, 0, 0, 1), flipDefaultPpd());
    for (float v : m.pixels) ASSERT_NEAR(v, 1.0, 1e-6);
}

// ---- LDR-FLIP against the independent Python implementation --------------------------

void writeText(const std::string &path, const Image &srgb) {
    std::ofstream f(path);
    f << srgb.width << " " << srgb.height << "\n";
    char buf[96];
    for (size_t p = 0; p < size_t(srgb.width) * srgb.height; ++p) {
        std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g\n", srgb.pixels[p * 3],
                      srgb.pixels[p * 3 + 1], srgb.pixels[p * 3 + 2]);
        f << buf;
    }
}

struct Case {
    std::string name;
    Image test, reference;  // sRGB-encoded, [0, 1]
    double ppd;
};

std::vector<Case> handMadeCases() {
    const int w = 24, h = 24;
    std::vector<Case> cases;
    const double ppd = 3840 * kPi / 180;
    {  // A colour gradient against the same with more green.
        Image r(w, h, 3), t(w, h, 3);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const float v[3] = {x / 23.f, y / 23.f, 0.5f};
                for (int c = 0; c < 3; ++c) r.at(x, y)[c] = v[c];
                t.at(x, y)[0] = v[0];
                t.at(x, y)[1] = std::min(1.f, v[1] + 0.08f);
                t.at(x, y)[2] = v[2];
            }
        cases.push_back({"gradient", t, r, ppd});
    }
    {  // A vertical edge, moved by one pixel, dark blue to light orange.
        Image r(w, h, 3), t(w, h, 3);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const float dark[3] = {0.1f, 0.15f, 0.4f}, light[3] = {0.95f, 0.6f, 0.2f};
                for (int c = 0; c < 3; ++c) {
                    r.at(x, y)[c] = x < 12 ? dark[c] : light[c];
                    t.at(x, y)[c] = x < 13 ? dark[c] : light[c];
                }
            }
        cases.push_back({"edge", t, r, ppd});
    }
    {  // Points: bright dots on grey in the reference, fewer and dimmer in the test; a
       // 3x3-pixel checker patch in the test.
        Image r = constant(w, h, 0.5f, 0.5f, 0.5f), t = r;
        for (int k = 0; k < 4; ++k) {
            const int x = 4 + 5 * k, y = 3 + 6 * k;
            for (int c = 0; c < 3; ++c) r.at(x, y)[c] = 1.f;
            if (k % 2)
                for (int c = 0; c < 3; ++c) t.at(x, y)[c] = 0.75f;
        }
        for (int y = 14; y < 20; ++y)
            for (int x = 2; x < 8; ++x)
                for (int c = 0; c < 3; ++c) t.at(x, y)[c] = ((x / 3 + y / 3) % 2) ? 0.2f : 0.8f;
        cases.push_back({"points", t, r, ppd});
    }
    {  // Noise against other noise around a colour (a Monte Carlo render against
       // another).
        Image r = randomImage(w, h, 21, 0.2f, 0.6f), t = randomImage(w, h, 22, 0.25f, 0.65f);
        cases.push_back({"noise", t, r, ppd});
    }
    {  // The gradient pair again, seen from further away (30 pixels per degree: smaller
       // kernels, radii 5 and 4).
        cases.push_back({"gradient-ppd30", cases[0].test, cases[0].reference, 30.0});
    }
    return cases;
}

std::vector<double> readValues(const std::string &path) {
    std::ifstream f(path);
    std::vector<double> v;
    double x;
    while (f >> x) v.push_back(x);
    return v;
}

TEST(Flip, LdrMatchesIndependentPythonImplementation) {
    if (std::system("python3 -c 'import math' >/dev/null 2>&1") != 0)
        GTEST_SKIP() << "python3 is absent: tests/data/flip_reference.py cannot run";
    const std::string dir = test::outputDir("flip");
    const std::string script = test::testData("flip_reference.py");
    for (const Case &c : handMadeCases()) {
        const std::string t = dir + "/" + c.name + "_test.txt",
                          r = dir + "/" + c.name + "_reference.txt",
                          o = dir + "/" + c.name + "_python.txt";
        writeText(t, c.test);
        writeText(r, c.reference);
        std::remove(o.c_str());
        char ppd[32];
        std::snprintf(ppd, sizeof ppd, "%.17g", c.ppd);
        const std::string cmd = "python3 " + script + " " + t + " " + r + " " + o + " " + ppd;
        const int status = std::system(cmd.c_str());
        ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd;
        const std::vector<double> expected = readValues(o);
        const Image m = flipLdrSrgb(c.test, c.reference, c.ppd);
        ASSERT_EQ(expected.size(), m.pixels.size()) << c.name;
        double worst = 0, mean = 0;
        for (size_t p = 0; p < expected.size(); ++p) {
            worst = std::max(worst, std::abs(m.pixels[p] - expected[p]));
            mean += expected[p] / double(expected.size());
            EXPECT_NEAR(m.pixels[p], expected[p], 1e-4)
                << c.name << ": pixel (" << p % c.test.width << ", " << p / c.test.width << ")";
        }
        // The cases are not trivial: every one has a clear error somewhere.
        EXPECT_GT(mean, 0.02) << c.name;
        std::printf("[ flip     ] %-15s mean %.4f, worst |plumb - python| %.2e\n", c.name.c_str(),
                    mean, worst);
    }
}

// ---- HDR-FLIP ------------------------------------------------------------------------

// ACES as Narkowicz 2015 writes it, on the 0.6-pre-exposed value (the FLIP papers' use).
double narkowicz(double x) {
    const double v = 0.6 * x;
    return v * (2.51 * v + 0.03) / (v * (2.43 * v + 0.59) + 0.14);
}

// The exposure where the tone mapper reaches 0.85, solved in Narkowicz's variable v = 0.6
// x: 0.85 (2.43 v^2 + 0.59 v + 0.14) = 2.51 v^2 + 0.03 v.
double xAtTarget() {
    const double a = 2.51 - 0.85 * 2.43, b = 0.03 - 0.85 * 0.59, c = -0.85 * 0.14;
    return (-b + std::sqrt(b * b - 4 * a * c)) / (2 * a) / 0.6;
}

TEST(HdrFlip, ToneMapperIsAces) {
    for (double x : {0.0, 0.01, 0.18, 1.0, 4.0, 100.0})
        EXPECT_NEAR(flipToneMap(x), narkowicz(x), 1e-12) << "x " << x;
    EXPECT_NEAR(narkowicz(xAtTarget()), 0.85, 1e-12);
}

TEST(HdrFlip, ExposureRangeFollowsThePapersFormula) {
    // 5x5 grey pixels (Y = the grey value: the Rec.709 weights sum to 1), luminances
    // 0.02 ... 8 with median (the 13th of 25) 0.3.
    Image ref(5, 5, 3);
    std::vector<double> ys;  // ascending: 12 below the median, 0.3, 11 above, then 8
    for (int i = 0; i < 12; ++i) ys.push_back(0.02 + 0.01 * i);
    ys.push_back(0.3);
    for (int i = 0; i < 11; ++i) ys.push_back(0.5 + 0.3 * i);
    ys.push_back(8.0);
    for (int i = 0; i < 25; ++i)
        for (int c = 0; c < 3; ++c) ref.pixels[size_t(i) * 3 + c] = float(ys[size_t(24 - i)]);
    const FlipExposures e = flipExposures(ref);
    const double x = xAtTarget();
    const double start = std::log2(x / 8.0), stop = std::log2(x / 0.3);
    EXPECT_NEAR(e.start, start, 1e-5);
    EXPECT_NEAR(e.stop, stop, 1e-5);
    const int n = std::max(2, int(std::ceil(stop - start)));  // ceil(log2(8 / 0.3)) = 5
    ASSERT_EQ(int(e.values.size()), n);
    EXPECT_EQ(n, 5);
    for (int i = 0; i < n; ++i)
        EXPECT_NEAR(e.values[size_t(i)], start + i * (stop - start) / (n - 1), 1e-5);

    // Masked: only the pixels of the mask count (here the brightest is left out).
    std::vector<uint8_t> valid(25, 1);
    valid[0] = 0;  // the pixel of 8
    const FlipExposures m = flipExposures(ref, &valid);
    EXPECT_NEAR(m.start, std::log2(x / ys[23]), 1e-5);
}

TEST(HdrFlip, MedianGuards) {
    // More than half black: the median of the positive luminances (plumb's guard).
    Image ref(5, 1, 3, 0.f);
    const float v[5] = {0, 0, 0, 0.5f, 2.f};
    for (int i = 0; i < 5; ++i)
        for (int c = 0; c < 3; ++c) ref.pixels[size_t(i) * 3 + c] = v[i];
    const FlipExposures e = flipExposures(ref);
    EXPECT_NEAR(e.stop, std::log2(xAtTarget() / 0.5), 1e-5);  // nearest rank of {0.5, 2}
    // All black: one exposure range of width 0, two exposures at 0.
    const FlipExposures z = flipExposures(Image(4, 4, 3, 0.f));
    EXPECT_EQ(z.start, 0);
    EXPECT_EQ(z.stop, 0);
    EXPECT_EQ(z.values.size(), 2u);
}

TEST(HdrFlip, IsTheMaximumOfLdrFlipOverItsExposures) {
    const int w = 32, h = 24;
    Image ref(w, h, 3), test(w, h, 3);
    std::mt19937 rng(7);
    std::normal_distribution<float> noise(0.f, 0.05f);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const float base = 0.05f + 3.f * float(x) / w, hi = (x == 20 && y == 5) ? 60.f : 0.f;
            const float c[3] = {base + hi, 0.5f * base + hi, 0.2f + hi};
            for (int k = 0; k < 3; ++k) {
                ref.at(x, y)[k] = c[k];
                test.at(x, y)[k] = std::max(0.f, c[k] * (y < 12 ? 1.1f : 1.f) + noise(rng));
            }
        }
    const double ppd = flipDefaultPpd();
    const HdrFlip hdr = flipHdr(test, ref, ppd);
    ASSERT_GE(hdr.exposures.values.size(), 2u);
    std::vector<float> expected(size_t(w) * h, 0.f);
    std::vector<int> which(expected.size(), 0);
    for (size_t i = 0; i < hdr.exposures.values.size(); ++i) {
        const double c = hdr.exposures.values[i];
        const Image m = flipLdrLinear(flipExposed(test, c), flipExposed(ref, c), ppd);
        for (size_t p = 0; p < expected.size(); ++p)
            if (i == 0 || m.pixels[p] > expected[p]) {
                expected[p] = m.pixels[p];
                which[p] = int(i);
            }
    }
    double mean = 0;
    for (size_t p = 0; p < expected.size(); ++p) {
        ASSERT_EQ(hdr.map.pixels[p], expected[p]) << "pixel " << p;
        ASSERT_EQ(hdr.exposureMap.pixels[p], float(which[p])) << "pixel " << p;
        mean += expected[p];
    }
    EXPECT_GT(mean / double(expected.size()), 0.01);
    // flipExposed is t(2^c max(v, 0)) clamped to 1.
    const Image e = flipExposed(ref, 1.5);
    EXPECT_NEAR(e.at(3, 3)[0], std::min(1.0, narkowicz(std::exp2(1.5) * ref.at(3, 3)[0])), 1e-6);
}

TEST(Flip, MeanOverMask) {
    Image m(2, 2, 1);
    m.pixels = {0.f, 0.5f, 1.f, 0.25f};
    const std::vector<uint8_t> mask = {0, 1, 1, 0};
    EXPECT_NEAR(meanOver(m, &mask), 0.75, 1e-9);
    EXPECT_NEAR(meanOver(m), 0.4375, 1e-9);
    const std::vector<uint8_t> none(4, 0);
    EXPECT_TRUE(std::isnan(meanOver(m, &none)));
}

}  // namespace
}  // namespace plumb
