// plumb compare: each metric against values computed independently (by hand here, or by
// OpenImageIO's own ImageBufAlgo), SSIM closed forms, region masks on synthetic layers,
// the z-test on images with known Gaussian noise, the report in headless Chromium, and
// the command line's exit codes.
#include <unistd.h>

#include <OpenImageIO/imagebufalgo.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "compare/colormap.h"
#include "compare/comparison.h"
#include "compare/metrics.h"
#include "compare/noise.h"
#include "compare/regions.h"
#include "compare/report.h"
#include "compare/ssim.h"
#include "image/image_io.h"
#include "test_util.h"

namespace plumb {
namespace {

namespace fs = std::filesystem;

Image randomImage(int w, int h, int c, uint32_t seed, float lo = 0.f, float hi = 1.f) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(lo, hi);
    Image im(w, h, c);
    for (float &v : im.pixels) v = u(rng);
    return im;
}

OIIO::ImageBuf toBuf(const Image &im) {
    OIIO::ImageSpec spec(im.width, im.height, im.channels, OIIO::TypeDesc::FLOAT);
    OIIO::ImageBuf b(spec);
    b.set_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, im.pixels.data());
    return b;
}

// ---- metrics
// ---------------------------------------------------------------------------

TEST(Metrics, HandComputedValues) {
    // 2x2, one channel. r = {0, 0.5, 1, 2}, t - r = {0.1, 0, -0.3, 0.4}.
    Image r(2, 2, 1), t(2, 2, 1);
    r.pixels = {0.f, 0.5f, 1.f, 2.f};
    t.pixels = {0.1f, 0.5f, 0.7f, 2.4f};
    const ErrorStats s = errorStats(t, r, {0});
    EXPECT_EQ(s.count, 4u);
    EXPECT_NEAR(s.mae, 0.8 / 4, 1e-6);               // (0.1 + 0 + 0.3 + 0.4) / 4
    EXPECT_NEAR(s.rmse, std::sqrt(0.26 / 4), 1e-6);  // (0.01 + 0.09 + 0.16) / 4
    EXPECT_NEAR(s.relmse, (0.01 / 0.01 + 0.09 / 1.01 + 0.16 / 4.01) / 4, 1e-6);
    EXPECT_NEAR(s.peak, 2.0, 1e-9);  // max of the reference
    EXPECT_NEAR(s.psnr, 10 * std::log10(4.0 / 0.065), 1e-4);
    EXPECT_NEAR(s.maxAbs, 0.4, 1e-6);
    EXPECT_EQ(s.maxX, 1);
    EXPECT_EQ(s.maxY, 1);
    // |e| sorted {0, 0.1, 0.3, 0.4}; nearest rank ceil(p n): p50 -> 2nd, p90, p99 -> 4th.
    EXPECT_NEAR(s.p50, 0.1, 1e-6);
    EXPECT_NEAR(s.p90, 0.4, 1e-6);
    EXPECT_NEAR(s.p99, 0.4, 1e-6);
}

TEST(Metrics, MaskAndNonFiniteSamplesAreLeftOut) {
    Image r(3, 1, 1), t(3, 1, 1);
    r.pixels = {1.f, 1.f, 1.f};
    t.pixels = {1.5f, std::nanf(""), 3.f};
    std::vector<uint8_t> mask = {1, 1, 0};
    const ErrorStats s = errorStats(t, r, {0}, &mask);
    EXPECT_EQ(s.count, 1u);
    EXPECT_EQ(s.skipped, 1u);
    EXPECT_NEAR(s.mae, 0.5, 1e-6);
}

TEST(Metrics, IdenticalImagesHaveInfinitePsnr) {
    const Image a = randomImage(4, 4, 3, 1);
    const ErrorStats s = errorStats(a, a, {0, 1, 2});
    EXPECT_EQ(s.mae, 0);
    EXPECT_TRUE(std::isinf(s.psnr));
}

TEST(Metrics, MatchOpenImageIoCompareAndPixelStats) {
    Image r = randomImage(16, 12, 3, 7), t = randomImage(16, 12, 3, 8);
    r.at(3, 4)[1] = 1.f;  // peak exactly 1: OIIO's PSNR is 20 log10(1 / RMS)
    const ErrorStats s = errorStats(t, r, {0, 1, 2});
    const OIIO::ImageBuf tb = toBuf(t), rb = toBuf(r);
    const auto cr = OIIO::ImageBufAlgo::compare(tb, rb, 1e9f, 1e9f);
    EXPECT_NEAR(s.mae, cr.meanerror, 1e-6);
    EXPECT_NEAR(s.rmse, cr.rms_error, 1e-6);
    EXPECT_NEAR(s.psnr, cr.PSNR, 1e-4);
    EXPECT_NEAR(s.maxAbs, cr.maxerror, 1e-6);
    EXPECT_EQ(s.maxX, cr.maxx);
    EXPECT_EQ(s.maxY, cr.maxy);
    // Per channel: MAE and max |e| from computePixelStats of |t - r|.
    const OIIO::ImageBuf diff = OIIO::ImageBufAlgo::absdiff(tb, rb);
    const auto ps = OIIO::ImageBufAlgo::computePixelStats(diff);
    for (int c = 0; c < 3; ++c) {
        const ErrorStats sc = errorStats(t, r, {c});
        EXPECT_NEAR(sc.mae, ps.avg[c], 1e-6) << "channel " << c;
        EXPECT_NEAR(sc.maxAbs, ps.max[c], 1e-6) << "channel " << c;
    }
}

TEST(Metrics, LuminanceIsRec709) {
    Image rgb(1, 1, 3);
    rgb.pixels = {1.f, 2.f, 4.f};
    EXPECT_NEAR(luminance(rgb).pixels[0], 0.2126 + 2 * 0.7152 + 4 * 0.0722, 1e-6);
}

// ---- SSIM
// ------------------------------------------------------------------------------

TEST(Ssim, IdenticalImagesGiveOne) {
    const Image a = randomImage(24, 20, 1, 3);
    const SsimResult s = ssimMap(a, a);
    EXPECT_NEAR(meanSsim(s.map), 1.0, 1e-6);
    EXPECT_TRUE(std::isnan(s.map.pixels[0])) << "no full window at the corner";
}

TEST(Ssim, ConstantImagesClosedForm) {
    // Constant x = 0.25, y = 0.5: the structure term is C2 / C2 = 1, so
    // SSIM = (2 x y + C1) / (x^2 + y^2 + C1); L falls back to 1 (constant reference).
    Image t(11, 11, 1, 0.25f), r(11, 11, 1, 0.5f);
    const SsimResult s = ssimMap(t, r);
    const double C1 = 0.01 * 0.01;
    EXPECT_NEAR(s.dynamicRange, 1.0, 0);
    EXPECT_NEAR(s.map.at(5, 5)[0], (2 * 0.25 * 0.5 + C1) / (0.0625 + 0.25 + C1), 1e-6);
}

TEST(Ssim, SingleWindowMatchesDirectFormula) {
    // 11x11 images have exactly one window; compute eq. 13 directly with a 2D Gaussian.
    const Image t = randomImage(11, 11, 1, 11), r = randomImage(11, 11, 1, 12);
    double wsum = 0, mx = 0, my = 0, lo = 1e9, hi = -1e9;
    double w[11][11];
    for (int j = 0; j < 11; ++j)
        for (int i = 0; i < 11; ++i)
            wsum += w[j][i] = std::exp(-((i - 5) * (i - 5) + (j - 5) * (j - 5)) / 4.5);
    for (int j = 0; j < 11; ++j)
        for (int i = 0; i < 11; ++i) {
            w[j][i] /= wsum;
            mx += w[j][i] * t.at(i, j)[0];
            my += w[j][i] * r.at(i, j)[0];
            lo = std::min(lo, double(r.at(i, j)[0]));
            hi = std::max(hi, double(r.at(i, j)[0]));
        }
    double vx = 0, vy = 0, cxy = 0;
    for (int j = 0; j < 11; ++j)
        for (int i = 0; i < 11; ++i) {
            const double dx = t.at(i, j)[0] - mx, dy = r.at(i, j)[0] - my;
            vx += w[j][i] * dx * dx;
            vy += w[j][i] * dy * dy;
            cxy += w[j][i] * dx * dy;
        }
    const double L = hi - lo, C1 = (0.01 * L) * (0.01 * L), C2 = (0.03 * L) * (0.03 * L);
    const double expected =
        (2 * mx * my + C1) * (2 * cxy + C2) / ((mx * mx + my * my + C1) * (vx + vy + C2));
    const SsimResult s = ssimMap(t, r);
    EXPECT_NEAR(s.dynamicRange, L, 1e-6);
    EXPECT_NEAR(s.map.at(5, 5)[0], expected, 1e-5) << "expected " << expected;
    EXPECT_NEAR(meanSsim(s.map), expected, 1e-5);
}

// ---- regions
// ---------------------------------------------------------------------------

// 8x8: a 4x4 object square at x, y in [2, 5] (depth 1, objectId 3, column x = 5 objectId
// 4, materialId 0), background elsewhere (depth inf, ids -1, A 0) except A = 0.5 at (0,
// 7).
std::vector<ExrLayer> syntheticLayers() {
    const float inf = std::numeric_limits<float>::infinity();
    ExrLayer beauty{"", {"R", "G", "B", "A"}, Image(8, 8, 4, 0.5f)};
    ExrLayer depth{"depth", {"Z"}, Image(8, 8, 1, inf)};
    ExrLayer obj{"objectId", {"Y"}, Image(8, 8, 1, -1.f)};
    ExrLayer mat{"materialId", {"Y"}, Image(8, 8, 1, -1.f)};
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) {
            const bool in = x >= 2 && x <= 5 && y >= 2 && y <= 5;
            beauty.image.at(x, y)[3] = in ? 1.f : 0.f;
            if (!in) continue;
            depth.image.at(x, y)[0] = 1.f;
            obj.image.at(x, y)[0] = x == 5 ? 4.f : 3.f;
            mat.image.at(x, y)[0] = 0.f;
        }
    beauty.image.at(0, 7)[3] = 0.5f;
    return {beauty, depth, obj, mat};
}

TEST(Regions, MasksOfSyntheticLayers) {
    const auto ref = syntheticLayers();
    auto test = ref;
    test[0].image.at(0, 0)[1] = std::nanf("");  // a GL NaN pixel
    const Regions r = buildRegions(test, ref);
    EXPECT_EQ(r.nanTest, 1u);
    EXPECT_EQ(r.nanReference, 0u);
    // Fail closed: the test's NaN pixel stays in its regions, marked as failed outright.
    EXPECT_EQ(r.find("all")->count(), 64u);
    EXPECT_EQ(r.nonFinite[0], 1u);
    EXPECT_EQ(r.valid[0], 0u) << "its value is not compared";
    size_t nonFinite = 0;
    for (uint8_t v : r.nonFinite) nonFinite += v;
    EXPECT_EQ(nonFinite, 1u);
    EXPECT_EQ(r.find("geometry")->count(), 16u);
    EXPECT_EQ(r.find("background")->count(), 48u);
    // Silhouette: the square's inner ring (12) and the outer 4-neighbours (16), the id
    // step between columns 4 and 5 (adds (4,3) and (4,4)), and the fractional A at (0,7).
    EXPECT_EQ(r.find("silhouette")->count(), 31u);
    const Mask *interior = r.find("interior");
    ASSERT_TRUE(interior);
    EXPECT_EQ(interior->count(), 2u);
    EXPECT_TRUE(interior->in[3 * 8 + 3]);
    EXPECT_TRUE(interior->in[4 * 8 + 3]);
    // Object and material regions are interior pixels: object 4 is all silhouette.
    ASSERT_TRUE(r.find("object:3"));
    EXPECT_EQ(r.find("object:3")->count(), 2u);
    EXPECT_FALSE(r.find("object:4"));
    ASSERT_TRUE(r.find("material:0"));
    EXPECT_EQ(r.find("material:0")->count(), 2u);
    EXPECT_FALSE(r.find("object:-1"));
}

TEST(Regions, BackfaceRegionFromFrontFacingLayers) {
    // The square of syntheticLayers: the reference says its column x = 2 is back-facing,
    // the test says (3, 3) is as well; NaN is the background.
    auto ref = syntheticLayers();
    ExrLayer ff{"frontFacing", {"Y"}, Image(8, 8, 1, std::nanf(""))};
    for (int y = 2; y <= 5; ++y)
        for (int x = 2; x <= 5; ++x) ff.image.at(x, y)[0] = x == 2 ? 0.f : 1.f;
    ref.push_back(ff);
    auto test = ref;
    test.back().image.at(3, 3)[0] = 0.f;

    // Kept (the program reads gl_FrontFacing): reported, and still in the other regions.
    const Regions kept = buildRegions(test, ref, false);
    ASSERT_TRUE(kept.find("backface"));
    EXPECT_EQ(kept.find("backface")->count(), 5u);
    EXPECT_FALSE(kept.backfacesExcluded);
    EXPECT_EQ(kept.find("geometry")->count(), 16u);
    EXPECT_EQ(kept.find("all")->count(), 64u);

    // Excluded: the back faces are in `backface` only.
    const Regions out = buildRegions(test, ref, true);
    EXPECT_TRUE(out.backfacesExcluded);
    EXPECT_EQ(out.find("backface")->count(), 5u);
    EXPECT_EQ(out.find("all")->count(), 59u);
    EXPECT_EQ(out.find("geometry")->count(), 11u);
    EXPECT_EQ(out.find("interior")->count(), 1u) << "(3, 3) is a back face now";
    EXPECT_EQ(out.find("object:3")->count(), 1u);  // interior (3, 3), (3, 4) minus (3, 3)
    EXPECT_EQ(out.find("background")->count(), 48u);
    size_t valid = 0;
    for (uint8_t v : out.valid) valid += v;
    EXPECT_EQ(valid, 64u) << "maps, SSIM and FLIP still see every finite pixel";
    for (const Mask &m : out.masks) {
        if (m.name == "backface") continue;
        for (size_t p = 0; p < m.in.size(); ++p)
            ASSERT_FALSE(m.in[p] && out.find("backface")->in[p]) << m.name << " " << p;
    }

    // Without a frontFacing layer on either side there is no backface region.
    EXPECT_FALSE(buildRegions(syntheticLayers(), syntheticLayers(), true).find("backface"));
}

// ---- noise
// -----------------------------------------------------------------------------

Image smoothBase(int w, int h) {
    Image im(w, h, 3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c)
                im.at(x, y)[c] = 0.3f + 0.4f * float(x + y + c) / float(w + h);
    return im;
}

Image addNoise(const Image &base, float sigma, uint32_t seed, float gain = 1.f) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> n(0.f, sigma);
    Image out = base;
    for (float &v : out.pixels) v = v * gain + n(rng);
    return out;
}

TEST(Noise, NoFalseAlarmOnTwoRealisations) {
    const int w = 64, h = 64;
    const float sigma = 0.01f;
    const Image base = smoothBase(w, h), var(w, h, 3, sigma * sigma);
    const std::vector<uint8_t> valid(size_t(w) * h, 1);
    for (uint32_t seed = 1; seed <= 5; ++seed) {
        const Image r = addNoise(base, sigma, 2 * seed), t = addNoise(base, sigma, 2 * seed + 1);
        const NoiseTest nt = zTest(t, r, var, &var, valid);
        EXPECT_EQ(nt.tests, size_t(w) * h * 3);
        EXPECT_EQ(nt.rejected, 0u) << "seed " << seed << ": a false alarm at alpha 0.01";
        EXPECT_EQ(significantShare(nt, valid), 0.0);
    }
}

TEST(Noise, AlarmOnTwoPercentShift) {
    // z of the shift: 0.02 r / sqrt(2 sigma^2) ~ 0.02 * 0.5 / 0.0028 = 3.5 per channel.
    const int w = 64, h = 64;
    const float sigma = 0.002f;
    const Image base = smoothBase(w, h), var(w, h, 3, sigma * sigma);
    const std::vector<uint8_t> valid(size_t(w) * h, 1);
    const Image r = addNoise(base, sigma, 21), t = addNoise(base, sigma, 22, 1.02f);
    const NoiseTest nt = zTest(t, r, var, &var, valid);
    EXPECT_GT(significantShare(nt, valid), 0.5) << "rejected " << nt.rejected << " of " << nt.tests;
}

// ---- colour maps
// -----------------------------------------------------------------------

TEST(Colormap, ViridisMatchesPublishedEntries) {
    const Rgb a = viridis(0), b = viridis(1), m = viridis(128.0 / 255.0);
    EXPECT_NEAR(a[0], 0.267004, 1e-6);
    EXPECT_NEAR(a[2], 0.329415, 1e-6);
    EXPECT_NEAR(b[0], 0.993248, 1e-6);
    EXPECT_NEAR(b[1], 0.906157, 1e-6);
    EXPECT_NEAR(m[1], 0.566949, 1e-6);  // matplotlib entry 128
    // Entry 100 (not a control point): 0.166617, 0.463708, 0.558119, within
    // interpolation.
    const Rgb e = viridis(100.0 / 255.0);
    EXPECT_NEAR(e[0], 0.166617, 3e-3);
    EXPECT_NEAR(e[1], 0.463708, 3e-3);
}

TEST(Colormap, MagmaMatchesPublishedEntries) {
    // matplotlib _magma_data: entry 0, 128, 255 (control points) and 100 (interpolated).
    const Rgb a = magma(0), m = magma(128.0 / 255.0), b = magma(1), e = magma(100.0 / 255.0);
    EXPECT_NEAR(a[0], 0.001462, 1e-6);
    EXPECT_NEAR(a[2], 0.013866, 1e-6);
    EXPECT_NEAR(m[0], 0.716387, 1e-6);
    EXPECT_NEAR(m[1], 0.214982, 1e-6);
    EXPECT_NEAR(b[1], 0.991438, 1e-6);
    EXPECT_NEAR(b[2], 0.749504, 1e-6);
    EXPECT_NEAR(e[0], 0.537755, 3e-3);  // entry 100: 0.537755, 0.156894, 0.506551
    EXPECT_NEAR(e[1], 0.156894, 3e-3);
}

TEST(Colormap, DivergingIsWhiteAtZeroAndSymmetric) {
    const Rgb z = blueWhiteRed(0), lo = blueWhiteRed(-1), hi = blueWhiteRed(1);
    EXPECT_EQ(z[0], 1.f);
    EXPECT_EQ(z[2], 1.f);
    EXPECT_GT(lo[2], lo[0]);  // blue
    EXPECT_GT(hi[0], hi[2]);  // red
}

TEST(Colormap, MapHasBarAndScaleDigits) {
    Image err(40, 20, 1, 0.f);
    err.at(0, 0)[0] = -1.f;
    err.at(39, 19)[0] = 1.f;
    const std::vector<uint8_t> mask(40 * 20, 1);
    const Image im = signedErrorMap(err, mask, 1.0);
    ASSERT_GE(im.height, 20 + 20);
    ASSERT_GE(im.width, 40);
    // The band holds black digit pixels and bar ends of the two colours.
    size_t black = 0;
    for (int y = 20; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x)
            black += im.at(x, y)[0] == 0.f && im.at(x, y)[1] == 0.f && im.at(x, y)[2] == 0.f;
    EXPECT_GT(black, 20u);
    const float *left = im.at(7, 26), *right = im.at(im.width - 8, 26);
    EXPECT_GT(left[2], left[0]);
    EXPECT_GT(right[0], right[2]);
    EXPECT_EQ(formatScale(0.0123), "0.0123");
    EXPECT_EQ(formatScale(-2.5e-5), "-2.5e-05");
}

// ---- the command line and the report
// ---------------------------------------------------

struct CliRun {
    int code = -1;
    std::string out, err;
};

CliRun plumb(const std::string &args) {
    const std::string dir = test::outputDir("compare");
    // ctest runs tests in parallel processes: each call captures into files of its own.
    static int call = 0;
    const std::string tag = std::to_string(getpid()) + "-" + std::to_string(call++);
    const std::string out = dir + "/stdout-" + tag + ".txt", err = dir + "/stderr-" + tag + ".txt";
    const int status =
        std::system((std::string(PLUMB_EXE) + " " + args + " >" + out + " 2>" + err).c_str());
    auto slurp = [](const std::string &p) {
        std::ifstream in(p);
        std::stringstream s;
        s << in.rdbuf();
        return s.str();
    };
    return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), slurp(out),
            slurp(err)};
}

// A 32x24 scene-like EXR: a gradient object in the middle over a background, with the
// layers of regions.h; `gain` scales the beauty (the "bug").
std::string writeScene(const std::string &name, float gain, int w = 32, int h = 24) {
    const float inf = std::numeric_limits<float>::infinity();
    ExrLayer beauty{"", {"R", "G", "B", "A"}, Image(w, h, 4)};
    ExrLayer depth{"depth", {"Z"}, Image(w, h, 1, inf)};
    ExrLayer obj{"objectId", {"Y"}, Image(w, h, 1, -1.f)};
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const bool in = std::abs(x - w / 2) < w / 4 && std::abs(y - h / 2) < h / 4;
            float *p = beauty.image.at(x, y);
            p[0] = in ? gain * (0.2f + 0.6f * x / w) : 0.1f;
            p[1] = in ? gain * (0.3f + 0.5f * y / h) : 0.2f;
            p[2] = in ? gain * 0.5f : 0.4f;
            p[3] = in ? 1.f : 0.f;
            if (in) {
                depth.image.at(x, y)[0] = 2.f + 0.01f * x;
                obj.image.at(x, y)[0] = 0.f;
            }
        }
    const std::string path = test::outputDir("compare") + "/" + name;
    writeExr(path, {beauty, depth, obj}, {{"integrator", "test " + name}, {"spp", "1"}});
    return path;
}

// writeScene's object with a frontFacing layer: its left half is a back face (a
// double-sided plane's far side), whose beauty is scaled by `backGain` (a program that
// ignores gl_FrontFacing shades it wrong). `reads` is the file's plumb/readsFrontFacing
// ("" writes none).
std::string writeBackfaceScene(const std::string &name, float backGain, const std::string &reads) {
    const int w = 32, h = 24;
    const std::string plain = writeScene(name, 1.f, w, h);
    std::map<std::string, std::string> meta;
    auto layers = readExrLayers(plain, &meta);
    ExrLayer ff{"frontFacing", {"Y"}, Image(w, h, 1, std::nanf(""))};
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (!(layers[0].image.at(x, y)[3] > 0.f)) continue;  // background stays NaN
            const bool back = x < w / 2;
            ff.image.at(x, y)[0] = back ? 0.f : 1.f;
            if (back)
                for (int c = 0; c < 3; ++c) layers[0].image.at(x, y)[c] *= backGain;
        }
    layers.push_back(ff);
    if (!reads.empty()) meta["readsFrontFacing"] = reads;
    writeExr(plain, layers, meta);
    return plain;
}

size_t lines(const std::string &s) {
    return size_t(std::count(s.begin(), s.end(), '\n'));
}

TEST(CompareCli, IdenticalImagesPassWithJson) {
    const std::string a = writeScene("same_a.exr", 1.f), dir = test::outputDir("compare/same");
    const std::string json = dir + "/figures.json";
    const CliRun r = plumb("compare " + a + " " + a + " -o " + dir + " --json " + json);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("PASS"), std::string::npos) << r.out;
    std::ifstream in(json);
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j["pass"], true);
    for (const char *region : {"all", "geometry", "interior", "background", "silhouette"}) {
        ASSERT_TRUE(j["regions"].contains(region)) << region;
        for (const char *k : {"mae", "rmse", "relmse", "psnr", "ssim", "flip", "max"})
            EXPECT_TRUE(j["regions"][region].contains(k)) << region << "." << k;
    }
    EXPECT_EQ(j["regions"]["all"]["mae"], 0.0);
    EXPECT_NEAR(j["regions"]["all"]["ssim"].get<double>(), 1.0, 1e-6);
    EXPECT_TRUE(j["layers"].contains("depth"));
    EXPECT_EQ(j["settings"]["reference"]["integrator"], "test same_a.exr");
    for (const char *f :
         {"index.html", "test.png", "reference.png", "error_signed.png", "error_magnitude.png"})
        EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
}

TEST(CompareCli, FlipFiguresAndThresholds) {
    const std::string a = writeScene("flip_a.exr", 1.f), b = writeScene("flip_b.exr", 1.3f);
    const std::string dir = test::outputDir("compare/flip");
    const std::string json = dir + "/figures.json";
    CliRun r = plumb("compare " + a + " " + a + " -o " + dir + " --json " + json +
                     " --threshold all.flip=0");
    ASSERT_EQ(r.code, 0) << r.err;
    nlohmann::json j = nlohmann::json::parse(std::ifstream(json));
    EXPECT_EQ(j["regions"]["all"]["flip"], 0.0) << "identical images: exactly 0";
    EXPECT_EQ(j["regions"]["all"]["flipLdr"], 0.0);
    EXPECT_NEAR(j["flipSettings"]["ppd"].get<double>(), 67.02, 0.01);
    EXPECT_GE(j["flipSettings"]["exposures"].size(), 2u);
    EXPECT_NE(r.out.find("flipLdr"), std::string::npos) << "the table has FLIP columns";
    EXPECT_TRUE(fs::exists(dir + "/flip.png"));
    EXPECT_TRUE(fs::exists(dir + "/flip_ldr.png"));

    r = plumb("compare " + b + " " + a + " -o " + dir + " --json " + json +
              " --threshold all.flip=1 --threshold geometry.flipLdr=1 --quiet");
    EXPECT_EQ(r.code, 0) << r.err;
    j = nlohmann::json::parse(std::ifstream(json));
    const double flip = j["regions"]["geometry"]["flip"].get<double>(),
                 flipLdr = j["regions"]["geometry"]["flipLdr"].get<double>();
    EXPECT_GT(flip, 0.01);
    EXPECT_LT(flip, 1.0);
    EXPECT_GT(flipLdr, 0.01);
    EXPECT_EQ(j["regions"]["background"]["flipLdr"].get<double>() < flipLdr, true)
        << "the background did not change";
    r = plumb("compare " + b + " " + a + " -o " + dir +
              " --threshold geometry.flip=" + std::to_string(flip / 2) + " --quiet");
    EXPECT_EQ(r.code, 1) << r.err;
    const std::string page = [&] {
        std::ifstream in(dir + "/index.html");
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    }();
    EXPECT_NE(page.find("flip.png"), std::string::npos);
    EXPECT_EQ(page.find("n/a</td>"), std::string::npos) << "FLIP cells hold figures";
}

TEST(CompareCli, LayersHaveFiguresPerRegion) {
    const std::string a = writeScene("layers_a.exr", 1.f), dir = test::outputDir("compare/layers");
    const std::string json = dir + "/figures.json";
    const CliRun r =
        plumb("compare " + a + " " + a + " -o " + dir + " --json " + json + " --quiet");
    ASSERT_EQ(r.code, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(std::ifstream(json));
    const nlohmann::json &depth = j["layers"]["depth"];
    ASSERT_TRUE(depth.contains("regions"));
    for (const char *region :
         {"all", "background", "geometry", "interior", "silhouette", "object:0"}) {
        ASSERT_TRUE(depth["regions"].contains(region)) << region;
        EXPECT_TRUE(depth["regions"][region]["channels"].contains("Z")) << region;
    }
    // Over the geometry depth is finite (every sample counts); over the background +inf
    // on both sides (skipped, not an error), and "all" is the old top-level figure.
    EXPECT_EQ(depth["regions"]["geometry"]["channels"]["Z"]["skipped"], 0);
    EXPECT_GT(depth["regions"]["background"]["channels"]["Z"]["skipped"].get<int>(), 0);
    EXPECT_EQ(depth["regions"]["all"]["channels"], depth["channels"]);
}

TEST(CompareCli, BackFacesLeftOutForProgramsWithoutFrontFacing) {
    // The reference shades back faces right; the test's program shades them 2x too bright.
    const std::string ref = writeBackfaceScene("bf_ref.exr", 1.f, "");
    const std::string dir = test::outputDir("compare/backface");
    const std::string json = dir + "/figures.json";
    struct Case {
        std::string reads;
        int code;
        bool excluded;
    } cases[] = {{"false", 0, true}, {"true", 1, false}, {"", 1, false}};
    for (const Case &c : cases) {
        const std::string test = writeBackfaceScene("bf_test_" + c.reads + ".exr", 2.f, c.reads);
        const CliRun r = plumb("compare " + test + " " + ref + " -o " + dir + " --json " + json +
                               " --threshold geometry.relmse=0.01");
        EXPECT_EQ(r.code, c.code) << "readsFrontFacing '" << c.reads << "': " << r.out << r.err;
        const nlohmann::json j = nlohmann::json::parse(std::ifstream(json));
        EXPECT_EQ(j["backfaces"]["excluded"], c.excluded) << c.reads;
        EXPECT_EQ(j["backfaces"]["layer"], true);
        ASSERT_TRUE(j["regions"].contains("backface")) << c.reads;
        // The object is x 9-23, y 7-17; its back faces x 9-15: 7 x 11 pixels.
        EXPECT_EQ(j["regions"]["backface"]["pixels"], 77) << "the object's left half";
        EXPECT_GT(j["regions"]["backface"]["relmse"].get<double>(), 0.1) << "reported";
        if (c.excluded) {
            EXPECT_EQ(j["regions"]["geometry"]["relmse"], 0.0);
            EXPECT_NE(r.out.find("backface: left out"), std::string::npos) << r.out;
        }
    }
}

TEST(CompareCli, PastThresholdExitsOne) {
    const std::string a = writeScene("diff_a.exr", 1.f), b = writeScene("diff_b.exr", 1.5f);
    const std::string dir = test::outputDir("compare/diff");
    CliRun r = plumb("compare " + b + " " + a + " -o " + dir + " --quiet");
    EXPECT_EQ(r.code, 1) << r.out << r.err;
    EXPECT_EQ(r.out, "") << "--quiet prints no table";
    // A loose threshold makes it pass; a region-qualified one is honoured.
    r = plumb("compare " + b + " " + a + " -o " + dir + " --threshold interior.relmse=10 --quiet");
    EXPECT_EQ(r.code, 0) << r.err;
    r = plumb("compare " + b + " " + a + " -o " + dir + " --threshold all.ssim=0.9999 --quiet");
    EXPECT_EQ(r.code, 1) << r.err;
}

TEST(CompareCli, BadInputExitsTwoWithOneLine) {
    const std::string a = writeScene("bad_a.exr", 1.f),
                      small = writeScene("bad_small.exr", 1.f, 16, 12);
    const std::string dir = test::outputDir("compare/bad");
    ExrLayer onlyN{"N", {"X", "Y", "Z"}, Image(32, 24, 3, 0.f)};
    const std::string noBeauty = test::outputDir("compare") + "/nobeauty.exr";
    writeExr(noBeauty, {onlyN});
    struct Case {
        std::string what, args, needle;
    } cases[] = {
        {"mismatched sizes", "compare " + small + " " + a + " -o " + dir, small},
        {"missing file", "compare " + a + " /nonexistent/ref.exr -o " + dir,
         "/nonexistent/ref.exr"},
        {"missing beauty", "compare " + noBeauty + " " + a + " -o " + dir, noBeauty},
        {"bad threshold", "compare " + a + " " + a + " -o " + dir + " --threshold nope=1", "nope"},
    };
    for (const Case &c : cases) {
        const CliRun r = plumb(c.args);
        EXPECT_EQ(r.code, 2) << c.what << ": " << r.err;
        EXPECT_EQ(lines(r.err), 1u) << c.what << ": " << r.err;
        EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.what << ": " << r.err;
    }
}

// ---- fail-closed verdicts (docs/VERDICTS.md) ------------------------------------------

// Reads `from`, lets `edit` change its layers and metadata, writes `to`.
std::string edited(const std::string &from, const std::string &to,
                   const std::function<void(std::vector<ExrLayer> &,
                                            std::map<std::string, std::string> &)> &edit) {
    std::map<std::string, std::string> meta;
    auto layers = readExrLayers(from, &meta);
    edit(layers, meta);
    const std::string path = test::outputDir("compare") + "/" + to;
    writeExr(path, layers, meta);
    return path;
}

nlohmann::json readJson(const std::string &path) {
    std::ifstream in(path);
    return nlohmann::json::parse(in);
}

// Runs `plumb compare TEST REF -o DIR --json` (DIR and the JSON removed first).
CliRun compareRun(const std::string &test, const std::string &ref, const std::string &dir,
                  const std::string &extra = "") {
    fs::remove_all(dir);
    return plumb("compare " + test + " " + ref + " -o " + dir + " --json " + dir +
                 "/figures.json --quiet " + extra);
}

TEST(CompareVerdict, AllNanTestImageFails) {
    const std::string ref = writeScene("v_nan_ref.exr", 1.f);
    const std::string test = edited(ref, "v_nan_test.exr", [](auto &layers, auto &) {
        for (size_t p = 0; p < layers[0].image.pixels.size(); ++p)
            if (p % 4 != 3) layers[0].image.pixels[p] = std::nanf("");
    });
    const std::string dir = test::outputDir("compare/v_nan");
    const CliRun r = compareRun(test, ref, dir);
    EXPECT_EQ(r.code, 1) << "an all-NaN test image must fail: " << r.err;
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find("nonFinite"), std::string::npos) << r.err;
    const nlohmann::json j = readJson(dir + "/figures.json");
    EXPECT_EQ(j["verdict"], "fail");
    EXPECT_EQ(j["regions"]["all"]["nonFinite"], 32 * 24) << "every pixel is counted";
    EXPECT_EQ(j["regions"]["interior"]["failed"], 1.0);
}

TEST(CompareVerdict, NegativeTestPixelsFail) {
    const std::string ref = writeScene("v_neg_ref.exr", 1.f);
    const std::string test = edited(ref, "v_neg_test.exr", [](auto &layers, auto &) {
        layers[0].image.at(16, 12)[1] = -0.25f;  // one pixel, on the object
    });
    const std::string dir = test::outputDir("compare/v_neg");
    const CliRun r = compareRun(test, ref, dir);
    EXPECT_EQ(r.code, 1) << r.err;
    const nlohmann::json j = readJson(dir + "/figures.json");
    EXPECT_EQ(j["regions"]["all"]["nonFinite"], 1);
    EXPECT_EQ(j["negativePixels"], 1);
}

// A 4x4 image whose 2x2 object is all silhouette: the reference has no interior. Ten
// times the reference there cannot pass: it cannot be judged (exit 2), and nothing is
// written.
TEST(CompareVerdict, RegionEmptyInTheReferenceCannotBeJudged) {
    const std::string ref = writeScene("v_tiny_ref.exr", 1.f, 4, 4);
    const std::string test = writeScene("v_tiny_test.exr", 10.f, 4, 4);
    const std::string dir = test::outputDir("compare/v_tiny");
    const CliRun r = compareRun(test, ref, dir);
    EXPECT_EQ(r.code, 2) << r.out << r.err;
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find("region `interior` is empty in the reference"), std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(dir)) << "no report for a comparison that cannot be judged";
}

// Clipped test pixels below the reference are explained by the clip and left out: when
// that leaves a region empty, the test emptied it (exit 1). Clipped pixels above the
// reference stay in: the clip cannot explain an excess.
TEST(CompareVerdict, ClippedPixelsAreLeftOutOnlyWhereTheClipExplainsThem) {
    const std::string ref = writeScene("v_clip_ref.exr", 2.f);  // object above 1
    auto clippedCopy = [&](const std::string &name, float gain) {
        return edited(ref, name, [gain](auto &layers, auto &meta) {
            ExrLayer clipped{"clipped", {"Y"}, Image(32, 24, 1, 0.f)};
            for (int y = 0; y < 24; ++y)
                for (int x = 0; x < 32; ++x) {
                    float *p = layers[0].image.at(x, y);
                    if (p[3] == 0.f) continue;
                    for (int c = 0; c < 3; ++c) p[c] = std::min(1.f, p[c] * gain);
                    clipped.image.at(x, y)[0] = 1.f;
                }
            layers.push_back(clipped);
            meta["outputEncoding"] = "srgb";
        });
    };
    const std::string dir = test::outputDir("compare/v_clip");
    CliRun r = compareRun(clippedCopy("v_clip_below.exr", 1.f), ref, dir);
    EXPECT_EQ(r.code, 1) << r.out << r.err;
    EXPECT_NE(r.err.find("emptied"), std::string::npos) << r.err;
    // Half the reference, clipped: below it everywhere, still left out (the clip could
    // explain it); but a test above the reference where it clips is judged and fails.
    const std::string above = edited(ref, "v_clip_above.exr", [](auto &layers, auto &) {
        ExrLayer clipped{"clipped", {"Y"}, Image(32, 24, 1, 0.f)};
        clipped.image.at(16, 12)[0] = 1.f;
        layers[0].image.at(16, 12)[0] += 0.5f;  // above the reference, on a clipped pixel
        layers.push_back(clipped);
    });
    r = compareRun(above, ref, dir);
    EXPECT_EQ(r.code, 1) << r.out << r.err;
    const nlohmann::json j = readJson(dir + "/figures.json");
    EXPECT_EQ(j["clippedPixels"], 1);
    EXPECT_EQ(j["clippedExcluded"], 0);
    EXPECT_EQ(j["regions"]["interior"]["failedPixels"], 1);
}

// Coverage per sub-sample: with the same 2 x 2 grid on both sides (plumb/ssaa 2), one
// sub-sample of difference fails the pixel; a program that draws nothing fails them all.
TEST(CompareVerdict, CoverageIsCountedPerSubsample) {
    auto withSsaa = [](auto &, auto &meta) { meta["ssaa"] = "2"; };
    const std::string ref = edited(writeScene("v_cov_src.exr", 1.f), "v_cov_ref.exr", withSsaa);
    const std::string one = edited(ref, "v_cov_one.exr", [](auto &layers, auto &) {
        layers[0].image.at(16, 12)[3] = 0.75f;  // 3 of 4 sub-samples
    });
    const std::string nothing = edited(ref, "v_cov_nothing.exr", [](auto &layers, auto &) {
        for (int y = 0; y < 24; ++y)
            for (int x = 0; x < 32; ++x) {
                float *p = layers[0].image.at(x, y);
                if (p[3] > 0.f) p[0] = 0.1f, p[1] = 0.2f, p[2] = 0.4f, p[3] = 0.f;
            }
    });
    const std::string dir = test::outputDir("compare/v_cov");
    CliRun r = compareRun(one, ref, dir, "--threshold all.coverage=0");
    EXPECT_EQ(r.code, 1) << r.err;
    nlohmann::json j = readJson(dir + "/figures.json");
    EXPECT_EQ(j["regions"]["all"]["coverageFailed"], 1);
    EXPECT_EQ(j["coverageBySubsample"], true);
    r = compareRun(nothing, ref, dir);
    EXPECT_EQ(r.code, 1) << "a program that draws nothing must fail: " << r.err;
    j = readJson(dir + "/figures.json");
    // writeScene's object: |x - 16| < 8 and |y - 12| < 6, 15 x 11 pixels.
    EXPECT_EQ(j["regions"]["all"]["coverageFailed"], 15 * 11);
    EXPECT_EQ(j["regions"]["object:0"]["coverageFailed"], j["regions"]["object:0"]["pixels"]);
}

// Two objects: a large one and a small one (1% of the image). An error confined to the
// small one passes every whole-image bound but fails its object's.
TEST(CompareVerdict, ErrorOnOneSmallObjectFails) {
    const std::string ref =
        edited(writeScene("v_obj_src.exr", 1.f, 64, 48), "v_obj_ref.exr", [](auto &layers, auto &) {
            // objectId 1 on a 6 x 5 block inside the object
            for (int y = 20; y < 25; ++y)
                for (int x = 30; x < 36; ++x) layers[2].image.at(x, y)[0] = 1.f;
        });
    const std::string test = edited(ref, "v_obj_test.exr", [](auto &layers, auto &) {
        for (int y = 20; y < 25; ++y)
            for (int x = 30; x < 36; ++x)
                for (int c = 0; c < 3; ++c) layers[0].image.at(x, y)[c] *= 1.03f;
    });
    const std::string dir = test::outputDir("compare/v_obj");
    // The whole interior: 32 x 24 object minus its ring and the block's ring; the block's
    // interior (4 x 3 = 12 pixels) is 3% off: rell1 over the interior stays well below 1%.
    CliRun r = compareRun(test, ref, dir, "--threshold interior.rell1=0.002");
    EXPECT_EQ(r.code, 0) << "the interior alone does not see it: " << r.err;
    r = compareRun(test, ref, dir);
    EXPECT_EQ(r.code, 1) << "the defaults judge every object: " << r.err;
    nlohmann::json j = readJson(dir + "/figures.json");
    EXPECT_EQ(j["regions"]["object:1"]["pixels"], 12);
    EXPECT_NEAR(j["regions"]["object:1"]["rell1"].get<double>(), 0.03, 1e-4);
    r = compareRun(test, ref, dir, "--tolerance 0.02");
    j = readJson(dir + "/figures.json");
    EXPECT_EQ(j["regions"]["object:1"]["failedPixels"], 12) << "3% > a 2% tolerance";
}

TEST(CompareVerdict, NonFiniteReferenceCannotBeJudged) {
    const std::string ok = writeScene("v_refnan_test.exr", 1.f);
    const std::string ref = edited(ok, "v_refnan_ref.exr", [](auto &layers, auto &) {
        layers[0].image.at(3, 3)[0] = std::nanf("");
    });
    const CliRun r = compareRun(ok, ref, test::outputDir("compare/v_refnan"));
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("the reference has 1 non-finite pixels"), std::string::npos) << r.err;
}

TEST(CompareVerdict, PerObjectBoundWithoutIdsCannotBeJudged) {
    const std::string a = edited(writeScene("v_noid_src.exr", 1.f), "v_noid.exr",
                                 [](auto &layers, auto &) { layers.pop_back(); });
    CliRun r =
        compareRun(a, a, test::outputDir("compare/v_noid"), "--threshold object:*.rell1=0.01");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("no objectId layer"), std::string::npos) << r.err;
    // The defaults judge objects only where the reference has them.
    r = compareRun(a, a, test::outputDir("compare/v_noid"));
    EXPECT_EQ(r.code, 0) << r.err;
}

// The fail-closed figures against a hand computation on a 2 x 1 image.
TEST(CompareVerdict, FiguresByHand) {
    ExrLayer rb{"", {"R", "G", "B", "A"}, Image(2, 1, 4, 1.f)};
    rb.image.pixels = {0.5f, 0.5f, 0.5f, 1.f, 1.f, 2.f, 0.f, 1.f};
    ExrLayer tb = rb;
    tb.image.pixels[0] = 0.515f;  // |e| / (0.5 + 0.01) = 0.0294 > 0.02: fails
    tb.image.pixels[5] = 2.02f;   // 0.02 / 2.01 = 0.00995: holds
    const std::string dir = test::outputDir("compare");
    writeExr(dir + "/v_hand_ref.exr", {rb});
    writeExr(dir + "/v_hand_test.exr", {tb});
    const Comparison c = compareFiles(dir + "/v_hand_test.exr", dir + "/v_hand_ref.exr",
                                      {parseThreshold("all.failed=0.5")}, 0.02);
    const RegionFigures &all = c.figures.front();
    ASSERT_EQ(all.name, "all");
    EXPECT_EQ(all.failedPixels, 1u);
    EXPECT_DOUBLE_EQ(all.failed, 0.5);
    EXPECT_NEAR(all.rell1, (0.015 + 0.02) / (1.5 + 3.0), 1e-6);
    EXPECT_NEAR(all.pixelErrorMax, 0.015 / 0.51, 1e-5);
    EXPECT_TRUE(c.pass) << c.summary();
}

// Both renderers' AOV passes mark back faces: a double-sided plane seen from behind beside
// one seen from the front, through `plumb render --integrator aov` and `plumb raster`
// (skipped without a GL context), and compare takes the back faces out of pass/fail for a
// program that does not read gl_FrontFacing.
TEST(CompareCli, BothRenderersMarkBackFacesOfADoubleSidedPlane) {
    const std::string dir = test::outputDir("compare/frontfacing");
    const std::string scene = dir + "/planes.json";
    {
        std::ofstream f(scene);
        f << R"({"objects": [
  {"shape": "plane", "center": [-1.1, 0, 0], "normal": [0, 0, 1], "size": [2, 2],
   "material": {"baseColor": [0.8, 0.2, 0.2], "doubleSided": true}},
  {"shape": "plane", "center": [1.1, 0, 0], "normal": [0, 0, -1], "size": [2, 2],
   "material": {"baseColor": [0.2, 0.2, 0.8], "doubleSided": true}}],
 "environment": {"constant": [0.5, 0.5, 0.5]},
 "camera": {"position": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0], "yfovDeg": 40},
 "image": {"width": 64, "height": 32}})";
    }
    // The left plane's centre is near pixel (22, 16), the right one's near (42, 16).
    auto facing = [](const std::string &exr, int x, int y) {
        for (const ExrLayer &l : readExrLayers(exr))
            if (l.name == "frontFacing") return l.image.at(x, y)[0];
        ADD_FAILURE() << exr << " has no frontFacing layer";
        return -1.f;
    };
    const std::string aov = dir + "/aov.exr";
    CliRun r = plumb("--quiet render " + scene + " -o " + aov + " --integrator aov");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(facing(aov, 22, 16), 1.f) << "path tracer, front";
    EXPECT_EQ(facing(aov, 42, 16), 0.f) << "path tracer, back";
    EXPECT_TRUE(std::isnan(facing(aov, 0, 0))) << "path tracer, background";

    const std::string ref = dir + "/reference_program.exr";
    r = plumb("raster " + scene + " -o " + ref + " --shader unlit-texture --quiet");
    if (r.code != 0 && r.err.find("EGL") != std::string::npos)
        GTEST_SKIP() << "no GL context here: " << r.err;
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(facing(ref, 22, 16), 1.f) << "GL, front";
    EXPECT_EQ(facing(ref, 42, 16), 0.f) << "GL, back";
    EXPECT_TRUE(std::isnan(facing(ref, 0, 0))) << "GL, background";
    std::map<std::string, std::string> meta;
    readExrLayers(ref, &meta);
    EXPECT_EQ(meta["readsFrontFacing"], "true") << "unlit-texture.frag reads it (shading_point)";

    // A user program that ignores gl_FrontFacing.
    const std::string vert = dir + "/flat.vert", frag = dir + "/flat.frag";
    std::ofstream(vert) << "#version 410 core\nlayout(location = 0) in vec3 position;\n"
                           "uniform mat4 model, view, projection;\n"
                           "void main() { gl_Position = projection * view * model * "
                           "vec4(position, 1.0); }\n";
    std::ofstream(frag) << "#version 410 core\n// not gl_FrontFacing: a comment does not count\n"
                           "uniform vec4 baseColorFactor;\nout vec4 FragColor;\n"
                           "void main() { FragColor = vec4(baseColorFactor.rgb, 1.0); }\n";
    const std::string user = dir + "/user.exr", json = dir + "/figures.json";
    r = plumb("raster " + scene + " -o " + user + " --vert " + vert + " --frag " + frag +
              " --quiet");
    ASSERT_EQ(r.code, 0) << r.err;
    meta.clear();
    readExrLayers(user, &meta);
    EXPECT_EQ(meta["readsFrontFacing"], "false");
    r = plumb("compare " + user + " " + aov + " -o " + dir + " --json " + json + " --quiet");
    ASSERT_NE(r.code, 2) << r.err;
    const nlohmann::json j = nlohmann::json::parse(std::ifstream(json));
    EXPECT_EQ(j["backfaces"]["excluded"], true);
    ASSERT_TRUE(j["regions"].contains("backface"));
    EXPECT_GT(j["regions"]["backface"]["pixels"].get<int>(), 100);
    r = plumb("compare " + ref + " " + aov + " -o " + dir + " --json " + json + " --quiet");
    ASSERT_NE(r.code, 2) << r.err;
    EXPECT_EQ(nlohmann::json::parse(std::ifstream(json))["backfaces"]["excluded"], false);
}

TEST(CompareReport, OpensInHeadlessChromium) {
    const std::string chromium = "/usr/bin/chromium";
    if (!fs::exists(chromium))
        GTEST_SKIP() << chromium
                     << " is absent (Debian package chromium, tools/setup.sh "
                        "--with-chromium): the report is not rendered";
    const std::string a = writeScene("report_a.exr", 1.f), b = writeScene("report_b.exr", 1.3f);
    const std::string dir = test::outputDir("compare/report");
    const Comparison c = compareFiles(b, a, {parseThreshold("relmse=0.01")});
    writeReport(dir, c);
    const std::string shot = dir + "/screenshot.png", profile = dir + "/chromium-profile";
    fs::remove(shot);
    fs::remove_all(profile);
    const std::string cmd = "timeout 90 " + chromium +
                            " --headless --no-sandbox --disable-gpu --disable-quic "
                            "--no-first-run --disable-background-networking "
                            "--disable-component-update --disable-sync --user-data-dir=" +
                            profile + " --screenshot=" + shot + " --window-size=1200,900 file://" +
                            fs::absolute(dir).string() + "/index.html >" + dir +
                            "/chromium.log 2>&1";
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(fs::exists(shot)) << "chromium wrote no screenshot (status " << status << "); see "
                                  << dir << "/chromium.log";
    const Image im = readImage(shot);
    double sum = 0, sum2 = 0;
    size_t nonWhite = 0, n = 0;
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x)
            for (int k = 0; k < std::min(3, im.channels); ++k) {
                const double v = im.at(x, y)[k];
                sum += v;
                sum2 += v * v;
                ++n;
                nonWhite += v < 0.9;
            }
    const double var = sum2 / n - (sum / n) * (sum / n);
    EXPECT_GT(var, 1e-4) << "the screenshot is blank";
    EXPECT_GT(nonWhite, 1000u) << "the screenshot is all white";
}

}  // namespace
}  // namespace plumb
