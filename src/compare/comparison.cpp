#include "compare/comparison.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "core/error.h"
#include "core/staged_folder.h"

namespace plumb {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The calibrated defaults (docs/CALIBRATION.md has the table they come from).
constexpr double kFloatTolerance = 0.05, kNativeTolerance = 0.15;
constexpr double kCoverageShare = 0.002;
constexpr double kFloatFailedShare = 0.005, kNativeFailedShare = 0.002;
constexpr double kFloatRell1 = 0.005, kNativeRell1 = 0.015;

std::string thresholdSpec(const char *spec, double v) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s=%.6g", spec, v);
    return buf;
}

// The beauty layer's R G B as a 3-channel image; throws naming `path` when absent.
Image beautyRgb(const std::vector<ExrLayer> &layers, const std::string &path) {
    const ExrLayer *b = findLayer(layers, "");
    const int r = b ? channelIndex(*b, "R") : -1, g = b ? channelIndex(*b, "G") : -1,
              bl = b ? channelIndex(*b, "B") : -1;
    if (r < 0 || g < 0 || bl < 0)
        throw InputError(path,
                         "no beauty layer (channels R G B); plumb render and plumb "
                         "raster write one");
    Image out(b->image.width, b->image.height, 3);
    for (size_t p = 0; p < size_t(out.width) * out.height; ++p) {
        const float *s = &b->image.pixels[p * b->image.channels];
        out.pixels[p * 3 + 0] = s[r];
        out.pixels[p * 3 + 1] = s[g];
        out.pixels[p * 3 + 2] = s[bl];
    }
    return out;
}

// Channels c of `layer` as an image with the channels in `names` order.
Image channelsOf(const ExrLayer &layer, const std::vector<std::string> &names) {
    Image out(layer.image.width, layer.image.height, int(names.size()));
    std::vector<int> idx;
    for (const std::string &n : names) idx.push_back(channelIndex(layer, n));
    for (size_t p = 0; p < size_t(out.width) * out.height; ++p)
        for (size_t k = 0; k < idx.size(); ++k)
            out.pixels[p * out.channels + k] =
                layer.image.pixels[p * layer.image.channels + idx[k]];
    return out;
}

nlohmann::json num(double v) {
    if (!std::isfinite(v)) return nullptr;
    return v;
}

nlohmann::json statsJson(const ErrorStats &s) {
    return {{"samples", s.count},      {"skipped", s.skipped},    {"mae", num(s.mae)},
            {"rmse", num(s.rmse)},     {"relmse", num(s.relmse)}, {"psnr", num(s.psnr)},
            {"psnrPeak", num(s.peak)}, {"max", num(s.maxAbs)},    {"maxPixel", {s.maxX, s.maxY}},
            {"p50", num(s.p50)},       {"p90", num(s.p90)},       {"p99", num(s.p99)}};
}

}  // namespace

const std::vector<std::string> &thresholdMetrics() {
    static const std::vector<std::string> m = {
        "mae", "rmse", "relmse", "psnr",  "ssim",   "flip",      "flipLdr",  "max",
        "p50", "p90",  "p99",    "rell1", "failed", "nonFinite", "coverage", "significant"};
    return m;
}

const char *verdictName(Verdict v) {
    switch (v) {
        case Verdict::Pass:
            return "pass";
        case Verdict::Fail:
            return "FAIL";
        case Verdict::CannotJudge:
            return "cannot judge";
    }
    return "?";
}

CompareDefaults compareDefaults(const std::string &textureFormat, bool environmentOnly) {
    // Calibrated on every reference program x bundled scene x profile x texture format on
    // llvmpipe, and every mutation of the catalogue (tools/calibrate.py,
    // docs/CALIBRATION.md): each bound is the worst correct program's figure with its
    // margin. `object:*` holds every object to the same bound as the whole interior.
    const bool native = textureFormat == "native";
    const double failed = native ? kNativeFailedShare : kFloatFailedShare,
                 rell1 = native ? kNativeRell1 : kFloatRell1;
    const double tolerance = native ? kNativeTolerance : kFloatTolerance;
    if (environmentOnly)
        return {tolerance,
                rell1,
                {"all.nonFinite=0", thresholdSpec("all.coverage", kCoverageShare),
                 thresholdSpec("all.failed", failed), thresholdSpec("all.rell1", rell1)}};
    return {tolerance,
            rell1,
            {"all.nonFinite=0", thresholdSpec("all.coverage", kCoverageShare),
             thresholdSpec("object:*.coverage", kCoverageShare),
             thresholdSpec("interior.failed", failed), thresholdSpec("object:*.failed", failed),
             thresholdSpec("interior.rell1", rell1), thresholdSpec("object:*.rell1", rell1)}};
}

double defaultCoverageShare() {
    return kCoverageShare;
}

std::vector<std::string> defaultThresholds() {
    return compareDefaults("float").thresholds;
}

std::string Comparison::summary() const {
    if (verdict == Verdict::Pass) return "PASS";
    std::string out = verdict == Verdict::Fail ? "FAIL: " : "cannot judge: ";
    // One line: the first few reasons (every one is in the report and the JSON).
    const size_t shown = std::min<size_t>(reasons.size(), 4);
    for (size_t i = 0; i < shown; ++i) out += (i ? "; " : "") + reasons[i];
    if (reasons.size() > shown)
        out += "; and " + std::to_string(reasons.size() - shown) + " more (see the report)";
    return out;
}

std::string Threshold::toString() const {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s.%s %s %g", region.c_str(), metric.c_str(),
                  higherIsBetter ? ">=" : "<=", value);
    return buf;
}

Threshold parseThreshold(const std::string &spec) {
    const size_t eq = spec.find('=');
    auto bad = [&](const std::string &why) {
        std::string names;
        for (const std::string &m : thresholdMetrics()) names += (names.empty() ? "" : ", ") + m;
        return InputError("", "--threshold \"" + spec + "\": " + why +
                                  " (expected [REGION.]METRIC=VALUE, METRIC one of " + names + ")");
    };
    if (eq == std::string::npos) throw bad("no '='");
    std::string key = spec.substr(0, eq), value = spec.substr(eq + 1);
    Threshold t;
    const size_t dot = key.rfind('.');
    t.region = dot == std::string::npos ? "interior" : key.substr(0, dot);
    t.metric = dot == std::string::npos ? key : key.substr(dot + 1);
    bool known = false;
    for (const std::string &m : thresholdMetrics()) known = known || m == t.metric;
    if (!known) throw bad("unknown metric \"" + t.metric + "\"");
    char *end = nullptr;
    t.value = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !std::isfinite(t.value)) throw bad("bad value");
    t.higherIsBetter = t.metric == "psnr" || t.metric == "ssim";
    return t;
}

double figure(const RegionFigures &f, const std::string &metric) {
    const ErrorStats &s = f.rgb;
    if (metric == "mae") return s.mae;
    if (metric == "rmse") return s.rmse;
    if (metric == "relmse") return s.relmse;
    if (metric == "psnr") return s.psnr;
    if (metric == "ssim") return f.ssim;
    if (metric == "flip") return f.flip;
    if (metric == "flipLdr") return f.flipLdr;
    if (metric == "max") return s.maxAbs;
    if (metric == "p50") return s.p50;
    if (metric == "p90") return s.p90;
    if (metric == "p99") return s.p99;
    if (metric == "significant") return f.significant;
    if (metric == "rell1") return f.rell1;
    const double n = double(f.pixels);
    if (metric == "failed") return f.pixels ? f.failed : kNaN;
    if (metric == "nonFinite") return f.pixels ? double(f.nonFinite) / n : kNaN;
    if (metric == "coverage") return f.pixels ? double(f.coverageFailed) / n : kNaN;
    return kNaN;
}

namespace {

int metaInt(const std::map<std::string, std::string> &meta, const std::string &key) {
    auto it = meta.find(key);
    if (it == meta.end()) return 0;
    char *end = nullptr;
    const long v = std::strtol(it->second.c_str(), &end, 10);
    return end && *end == '\0' && v > 0 && v <= 1024 ? int(v) : 0;
}

// The figures that fail closed (comparison.h): outright failures, the per-pixel relative
// error and its percentiles, and the relative L1 over the compared samples.
void failClosedFigures(const Comparison &c, const Mask &m, RegionFigures &f) {
    const Regions &r = c.regions;
    std::vector<double> e;
    double sumAbs = 0, sumRef = 0;
    for (size_t p = 0; p < m.in.size(); ++p) {
        if (!m.in[p]) continue;
        f.nonFinite += r.nonFinite[p];
        f.coverageFailed += r.coverageFailed[p];
        bool failed = r.nonFinite[p] || r.coverageFailed[p];
        if (r.valid[p]) {
            double worst = 0;
            for (int ch = 0; ch < 3; ++ch) {
                const double t = c.test.pixels[p * 3 + ch], ref = c.reference.pixels[p * 3 + ch];
                const double d = std::abs(t - ref);
                sumAbs += d;
                sumRef += std::abs(ref);
                worst = std::max(worst, d / (std::abs(ref) + kPixelErrorFloor));
            }
            e.push_back(worst);
            failed = failed || worst > c.tolerance;
        }
        f.failedPixels += failed;
    }
    f.failed = f.pixels ? double(f.failedPixels) / double(f.pixels) : kNaN;
    f.rell1 = sumRef > 0 ? sumAbs / sumRef : sumAbs > 0 ? HUGE_VAL : e.empty() ? kNaN : 0.0;
    if (e.empty()) {
        f.pixelErrorP50 = f.pixelErrorP90 = f.pixelErrorP99 = f.pixelErrorP999 = f.pixelErrorMax =
            kNaN;
        return;
    }
    f.pixelErrorMax = *std::max_element(e.begin(), e.end());
    f.pixelErrorP50 = percentile(e, 50);
    f.pixelErrorP90 = percentile(e, 90);
    f.pixelErrorP99 = percentile(e, 99);
    f.pixelErrorP999 = percentile(e, 99.9);
}

std::string count(size_t n, const char *what) {
    return std::to_string(n) + " " + what;
}

// One threshold on one region's figures (fail closed: see comparison.h).
void judgeOne(Threshold &t, const RegionFigures *f, size_t referencePixels) {
    if (!f || f->pixels == 0) {
        t.seen = kNaN;
        if (referencePixels == 0) {
            t.verdict = Verdict::CannotJudge;
            t.reason = "region `" + t.region + "` is empty in the reference";
        } else {
            t.verdict = Verdict::Fail;
            t.reason = "region `" + t.region +
                       "` has no pixel left to judge: the test "
                       "emptied its " +
                       std::to_string(referencePixels) +
                       " pixels (clipped where the reference is too, or silhouettes)";
        }
        return;
    }
    t.seen = figure(*f, t.metric);
    if (std::isnan(t.seen)) {
        if (f->nonFinite > 0) {
            t.verdict = Verdict::Fail;
            t.reason = t.toString() + " is undefined: " +
                       count(f->nonFinite, "test pixels are NaN, Inf or negative");
        } else {
            t.verdict = Verdict::CannotJudge;
            t.reason = t.metric + " is undefined on region `" + t.region + "` (" +
                       count(f->pixels, "pixels") + ")";
        }
        return;
    }
    const bool holds = t.higherIsBetter ? t.seen >= t.value : t.seen <= t.value;
    t.verdict = holds ? Verdict::Pass : Verdict::Fail;
    if (!holds) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.4g", t.seen);
        t.reason = t.toString() + " (seen " + buf;
        if (t.metric == "nonFinite") t.reason += ": " + count(f->nonFinite, "pixels");
        if (t.metric == "coverage") t.reason += ": " + count(f->coverageFailed, "pixels");
        if (t.metric == "failed") t.reason += ": " + count(f->failedPixels, "pixels");
        t.reason += ")";
    }
}

void judge(Comparison &c, const std::vector<Threshold> &thresholds, const Regions &refOnly) {
    auto figuresOf = [&](const std::string &name) -> const RegionFigures * {
        for (const RegionFigures &f : c.figures)
            if (f.name == name) return &f;
        return nullptr;
    };
    if (c.regions.nanReference > 0)
        c.reasons.push_back("the reference has " +
                            count(c.regions.nanReference, "non-finite pixels") +
                            " (they cannot be judged)");
    for (const Threshold &given : thresholds) {
        std::vector<std::string> names;
        const bool wildcard =
            given.region.size() > 2 && given.region.compare(given.region.size() - 2, 2, ":*") == 0;
        if (wildcard) {
            const std::string prefix = given.region.substr(0, given.region.size() - 1);
            for (const Mask &m : refOnly.masks)
                if (m.name.compare(0, prefix.size(), prefix) == 0) names.push_back(m.name);
            if (names.empty()) {
                // A default per-object bound needs the reference's id layers; a bound the
                // user asked for cannot be judged without them.
                if (c.defaults) continue;
                Threshold t = given;
                t.seen = kNaN;
                t.verdict = Verdict::CannotJudge;
                t.reason = "no `" + given.region + "` region: the reference has no " +
                           (prefix == "object:" ? "objectId" : "materialId") + " layer";
                t.pass = false;
                c.thresholds.push_back(t);
                continue;
            }
        } else {
            names.push_back(given.region);
        }
        for (const std::string &name : names) {
            Threshold t = given;
            t.region = name;
            const Mask *rm = refOnly.find(name);
            judgeOne(t, figuresOf(name), rm ? rm->count() : 0);
            t.pass = t.verdict == Verdict::Pass;
            c.thresholds.push_back(t);
        }
    }
    bool cannot = c.regions.nanReference > 0, failed = false;
    for (const Threshold &t : c.thresholds) {
        if (t.verdict == Verdict::Pass) continue;
        cannot = cannot || t.verdict == Verdict::CannotJudge;
        failed = failed || t.verdict == Verdict::Fail;
        c.reasons.push_back(t.reason);
    }
    if (c.thresholds.empty() && !cannot) {
        cannot = true;
        c.reasons.push_back("no threshold applies");
    }
    // A definite failure is the test's fault whatever else could not be judged.
    c.verdict = failed ? Verdict::Fail : cannot ? Verdict::CannotJudge : Verdict::Pass;
    c.pass = c.verdict == Verdict::Pass;
}

}  // namespace

Comparison compareFiles(const std::string &testPath, const std::string &referencePath,
                        const std::vector<Threshold> &thresholdsGiven, double tolerance) {
    Comparison c;
    // Named as a reader will find them (plumb check stages its EXRs with the report).
    c.testPath = finalPath(testPath);
    c.referencePath = finalPath(referencePath);
    const auto testLayers = readExrLayers(testPath, &c.testMeta);
    const auto refLayers = readExrLayers(referencePath, &c.referenceMeta);
    c.test = beautyRgb(testLayers, testPath);
    c.reference = beautyRgb(refLayers, referencePath);
    if (c.test.width != c.reference.width || c.test.height != c.reference.height)
        throw InputError(testPath, "is " + std::to_string(c.test.width) + "x" +
                                       std::to_string(c.test.height) + " but the reference " +
                                       referencePath + " is " + std::to_string(c.reference.width) +
                                       "x" + std::to_string(c.reference.height));
    c.width = c.reference.width;
    c.height = c.reference.height;

    // Step 1: regions (back faces out of pass/fail when the test's program does not read
    // gl_FrontFacing), SSIM on luminance, FLIP, the z-test when the reference has variance.
    if (auto it = c.testMeta.find("readsFrontFacing"); it != c.testMeta.end())
        c.readsFrontFacing = it->second;
    const bool excludeBackfaces = c.readsFrontFacing == "false";
    const int ssaaTest = metaInt(c.testMeta, "ssaa"), ssaaRef = metaInt(c.referenceMeta, "ssaa");
    c.regions = buildRegions(testLayers, refLayers, excludeBackfaces, ssaaTest, ssaaRef);
    // The regions as the reference's layers alone make them: a region empty there cannot
    // be judged (exit 2); one the test emptied is the test's failure (exit 1).
    // The reference's layers, with the test's geometry layers where the reference has
    // none (plumb raster writes them from the harness's own AOV program, not from the
    // program under test), and never the test's beauty.
    std::vector<ExrLayer> refView = refLayers;
    for (const char *name : {"depth", "objectId", "materialId", "frontFacing"})
        if (!findLayer(refView, name))
            if (const ExrLayer *l = findLayer(testLayers, name)) refView.push_back(*l);
    const Regions refOnly = buildRegions(refView, refView, excludeBackfaces);
    if (auto it = c.testMeta.find("textureFormat"); it != c.testMeta.end())
        c.textureFormat = it->second;
    // No geometry anywhere in the reference (a skybox's): the defaults judge every pixel.
    const Mask *refGeometry = refOnly.find("geometry"), *refBackground = refOnly.find("background");
    c.environmentOnly =
        refGeometry && refBackground && refGeometry->count() == 0 && refBackground->count() > 0;
    const CompareDefaults defaults = compareDefaults(c.textureFormat, c.environmentOnly);
    c.tolerance = std::isnan(tolerance) ? defaults.tolerance : tolerance;
    c.defaults = thresholdsGiven.empty();
    std::vector<Threshold> thresholds = thresholdsGiven;
    if (c.defaults)
        for (const std::string &spec : defaults.thresholds)
            thresholds.push_back(parseThreshold(spec));
    const std::vector<uint8_t> &valid = c.regions.valid;
    const Image testY = luminance(c.test), refY = luminance(c.reference);
    c.ssim = ssimMap(testY, refY, &valid);
    // FLIP: HDR-FLIP of the linear beauty (exposures from the reference's valid pixels),
    // and LDR-FLIP of the display image, clamped to [0, 1] and sRGB-encoded: LDR-FLIP
    // decodes sRGB first, so that is LDR-FLIP of the clamped linear values.
    c.flipPpd = flipDefaultPpd();
    c.flip = flipHdr(c.test, c.reference, c.flipPpd, &valid);
    c.flipLdr = flipLdrLinear(c.test, c.reference, c.flipPpd);
    const ExrLayer *varRef = findLayer(refLayers, "variance");
    const std::vector<std::string> rgbNames = {"R", "G", "B"};
    auto hasRgb = [&](const ExrLayer *l) {
        return l && channelIndex(*l, "R") >= 0 && channelIndex(*l, "G") >= 0 &&
               channelIndex(*l, "B") >= 0;
    };
    c.hasVariance = hasRgb(varRef);
    if (c.hasVariance) {
        const ExrLayer *varTest = findLayer(testLayers, "variance");
        Image vr = channelsOf(*varRef, rgbNames), vt;
        if (hasRgb(varTest)) vt = channelsOf(*varTest, rgbNames);
        c.noise = zTest(c.test, c.reference, vr, vt.empty() ? nullptr : &vt, valid);
    }

    // Step 2: beauty figures per region.
    for (const Mask &m : c.regions.masks) {
        RegionFigures f;
        f.name = m.name;
        f.pixels = m.count();
        f.rgb = errorStats(c.test, c.reference, {0, 1, 2}, &m.in);
        f.channels["R"] = errorStats(c.test, c.reference, {0}, &m.in);
        f.channels["G"] = errorStats(c.test, c.reference, {1}, &m.in);
        f.channels["B"] = errorStats(c.test, c.reference, {2}, &m.in);
        f.channels["Y"] = errorStats(testY, refY, {0}, &m.in);
        f.ssim = meanSsim(c.ssim.map, &m.in);
        f.flip = meanOver(c.flip.map, &m.in);
        f.flipLdr = meanOver(c.flipLdr, &m.in);
        f.significant = c.hasVariance ? significantShare(c.noise, m.in) : kNaN;
        failClosedFigures(c, m, f);
        if (const Mask *rm = refOnly.find(m.name)) f.referencePixels = rm->count();
        c.figures.push_back(std::move(f));
    }

    // Step 3: the other layers both sides have, per region.
    for (const ExrLayer &tl : testLayers) {
        if (tl.name.empty()) continue;
        const ExrLayer *rl = findLayer(refLayers, tl.name);
        if (!rl) continue;
        std::vector<std::string> common;
        for (const std::string &ch : tl.channels)
            if (channelIndex(*rl, ch) >= 0) common.push_back(ch);
        if (common.empty()) continue;
        const Image ti = channelsOf(tl, common), ri = channelsOf(*rl, common);
        // Per pixel: does any channel differ at all (NaN equals NaN: the background's)?
        std::vector<uint8_t> differs(valid.size(), 0);
        for (size_t p = 0; p < valid.size(); ++p)
            for (int k = 0; k < ti.channels; ++k) {
                const float a = ti.pixels[p * ti.channels + k], b = ri.pixels[p * ri.channels + k];
                differs[p] |= !(a == b || (std::isnan(a) && std::isnan(b)));
            }
        LayerFigures lf;
        lf.name = tl.name;
        for (const Mask &m : c.regions.masks) {
            LayerRegionFigures rf;
            rf.region = m.name;
            for (size_t k = 0; k < common.size(); ++k)
                rf.channels[common[k]] = errorStats(ti, ri, {int(k)}, &m.in);
            size_t in = 0, differ = 0;
            for (size_t p = 0; p < m.in.size(); ++p)
                if (m.in[p]) {
                    ++in;
                    differ += differs[p];
                }
            rf.differShare = in ? double(differ) / double(in) : kNaN;
            lf.regions.push_back(std::move(rf));
        }
        lf.channels = lf.regions.front().channels;  // "all" is the first mask
        lf.differShare = lf.regions.front().differShare;
        c.layers.push_back(std::move(lf));
    }

    // Step 4: the verdict.
    judge(c, thresholds, refOnly);
    return c;
}

nlohmann::json toJson(const Comparison &c) {
    nlohmann::json j;
    j["pass"] = c.pass;
    j["verdict"] = c.verdict == Verdict::Pass   ? "pass"
                   : c.verdict == Verdict::Fail ? "fail"
                                                : "cannot judge";
    j["reasons"] = c.reasons;
    j["tolerance"] = c.tolerance;
    j["defaultThresholds"] = c.defaults;
    j["environmentOnly"] = c.environmentOnly;
    j["textureFormat"] = c.textureFormat;
    j["test"] = c.testPath;
    j["reference"] = c.referencePath;
    j["width"] = c.width;
    j["height"] = c.height;
    j["definitions"] = {
        {"rgb", "figures of the beauty layer over R, G and B pooled"},
        {"relmse", "mean of (t - r)^2 / (r^2 + 0.01) (pbrt-v4 MRSE)"},
        {"psnr", "10 log10(peak^2 / MSE), peak = max of the reference over the region"},
        {"ssim",
         "Wang et al. 2004, 11x11 Gaussian sigma 1.5, K1 0.01, K2 0.03, on Rec.709 "
         "luminance, L = max - min of the reference luminance"},
        {"flip",
         "mean HDR-FLIP (Andersson et al. 2021) of the linear beauty over the region: the "
         "per-pixel maximum of LDR-FLIP over the ACES-tone-mapped exposures of flipSettings"},
        {"flipLdr",
         "mean LDR-FLIP (Andersson et al. 2020) of the beauty clamped to [0, 1] and "
         "sRGB-encoded, over the region"},
        {"percentiles", "nearest rank of |t - r|"},
        {"backface",
         "pixels either side's frontFacing.Y marks 0 (a back face); with the test's "
         "plumb/readsFrontFacing false they are in this region only (backfaces.excluded)"},
        {"nonFinite", "test pixels NaN, Inf or negative where the reference is finite"},
        {"coverageFailed",
         "pixels whose covered sub-sample counts differ (beauty A x k^2; with no common "
         "sub-sample grid, shares differing by more than 0.5)"},
        {"pixelError", "max over R G B of |t - r| / (r + 0.01), per pixel"},
        {"failed",
         "share of the region's pixels that are nonFinite, coverageFailed or whose "
         "pixelError exceeds tolerance"},
        {"rell1", "sum |t - r| / sum |r| over the compared samples"},
        {"significant",
         "share of pixels whose z-test is rejected by Benjamini-Hochberg at "
         "alpha 0.01 (null without variance.R/G/B in the reference)"}};
    j["ssimDynamicRange"] = c.ssim.dynamicRange;
    j["nanPixels"] = {{"test", c.regions.nanTest}, {"reference", c.regions.nanReference}};
    j["negativePixels"] = c.regions.negativeTest;
    j["clippedPixels"] = c.regions.clippedTest;
    j["clippedExcluded"] = c.regions.clippedExcluded;
    j["coverageBySubsample"] = c.regions.coverageBySubsample;
    j["flipSettings"] = {{"ppd", c.flipPpd},
                         {"exposureStart", c.flip.exposures.start},
                         {"exposureStop", c.flip.exposures.stop},
                         {"exposures", c.flip.exposures.values}};
    j["backfaces"] = {{"layer", c.regions.hasFrontFacing},
                      {"readsFrontFacing", c.readsFrontFacing.empty()
                                               ? nlohmann::json(nullptr)
                                               : nlohmann::json(c.readsFrontFacing == "true")},
                      {"excluded", c.regions.backfacesExcluded}};
    nlohmann::json regions = nlohmann::json::object();
    for (const RegionFigures &f : c.figures) {
        nlohmann::json r = statsJson(f.rgb);
        r["pixels"] = f.pixels;
        r["ssim"] = num(f.ssim);
        r["flip"] = num(f.flip);
        r["flipLdr"] = num(f.flipLdr);
        r["significant"] = num(f.significant);
        r["referencePixels"] = f.referencePixels;
        r["nonFinite"] = f.nonFinite;
        r["coverageFailed"] = f.coverageFailed;
        r["failedPixels"] = f.failedPixels;
        r["failed"] = num(f.failed);
        r["rell1"] = f.rell1 == HUGE_VAL ? nlohmann::json("inf") : num(f.rell1);
        r["pixelError"] = {{"p50", num(f.pixelErrorP50)},
                           {"p90", num(f.pixelErrorP90)},
                           {"p99", num(f.pixelErrorP99)},
                           {"p999", num(f.pixelErrorP999)},
                           {"max", num(f.pixelErrorMax)}};
        for (const auto &ch : f.channels) r["channels"][ch.first] = statsJson(ch.second);
        regions[f.name] = r;
    }
    j["regions"] = regions;
    nlohmann::json layers = nlohmann::json::object();
    for (const LayerFigures &l : c.layers) {
        nlohmann::json lj;
        for (const auto &ch : l.channels) lj["channels"][ch.first] = statsJson(ch.second);
        lj["differShare"] = num(l.differShare);
        for (const LayerRegionFigures &rf : l.regions) {
            nlohmann::json rj;
            for (const auto &ch : rf.channels) rj["channels"][ch.first] = statsJson(ch.second);
            rj["differShare"] = num(rf.differShare);
            lj["regions"][rf.region] = rj;
        }
        layers[l.name] = lj;
    }
    j["layers"] = layers;
    if (c.hasVariance)
        j["noise"] = {{"tests", c.noise.tests},
                      {"rejected", c.noise.rejected},
                      {"alpha", kNoiseAlpha},
                      {"correction", "Benjamini-Hochberg"},
                      {"pThreshold", c.noise.pThreshold}};
    nlohmann::json th = nlohmann::json::array();
    for (const Threshold &t : c.thresholds)
        th.push_back({{"threshold", t.toString()},
                      {"region", t.region},
                      {"metric", t.metric},
                      {"value", t.value},
                      {"seen", num(t.seen)},
                      {"verdict", verdictName(t.verdict)},
                      {"reason", t.reason},
                      {"pass", t.pass}});
    j["thresholds"] = th;
    j["settings"] = {{"test", c.testMeta}, {"reference", c.referenceMeta}};
    return j;
}

}  // namespace plumb
