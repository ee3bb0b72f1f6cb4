// One comparison of a test EXR against a reference EXR: every figure plumb reports, the
// thresholds and their verdicts. metrics, ssim, regions and noise compute; this file puts
// them together for `plumb compare` (and `plumb check`).
#pragma once

#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "compare/flip.h"
#include "compare/metrics.h"
#include "compare/noise.h"
#include "compare/regions.h"
#include "compare/ssim.h"
#include "image/image_io.h"

namespace plumb {

// Figures of the beauty layer over one region.
struct RegionFigures {
    std::string name;
    size_t pixels = 0;
    ErrorStats rgb;                              // R, G and B pooled
    std::map<std::string, ErrorStats> channels;  // "R", "G", "B", "Y" (Rec.709 luminance)
    double ssim = 0;                             // mean SSIM map over the region (luminance)
    double flip = 0;         // mean HDR-FLIP over the region (the beauty is linear HDR)
    double flipLdr = 0;      // mean LDR-FLIP of the clamped, sRGB-encoded beauty
    double significant = 0;  // share of z-test-significant pixels; NaN without variance
    // Fail-closed figures (regions.h, docs/VERDICTS.md): pixels that fail outright, and
    // the per-pixel relative error e = max over R G B of |t - r| / (r + kPixelErrorFloor).
    size_t nonFinite = 0;       // test NaN, Inf or negative where the reference is finite
    size_t coverageFailed = 0;  // covered sub-sample counts differ
    size_t failedPixels = 0;    // nonFinite, coverageFailed or e > tolerance
    double failed = 0;          // failedPixels / pixels
    double rell1 = 0;           // sum |t - r| / sum |r| over the compared samples
    double pixelErrorP50 = 0, pixelErrorP90 = 0, pixelErrorP99 = 0, pixelErrorP999 = 0,
           pixelErrorMax = 0;    // nearest-rank percentiles of e over the compared pixels
    size_t referencePixels = 0;  // the region's pixels from the reference's layers alone
};

// Figures of a non-beauty layer that both sides have, per common channel, over one region.
struct LayerRegionFigures {
    std::string region;
    std::map<std::string, ErrorStats> channels;
    double differShare = 0;  // share of pixels where any channel differs at all (ids)
};

// A non-beauty layer: `channels` and `differShare` over "all", `regions` over every region
// (in the order of regions.masks, "all" first).
struct LayerFigures {
    std::string name;
    std::map<std::string, ErrorStats> channels;
    double differShare = 0;
    std::vector<LayerRegionFigures> regions;
};

// The floor of the per-pixel relative error's denominator: below it an error is measured
// against 0.01 (linear radiance), so that near-black pixels do not fail on rounding.
constexpr double kPixelErrorFloor = 0.01;

// How a threshold, or a whole comparison, came out. Fail closed: anything that could not
// be judged is CannotJudge (exit 2), never Pass.
enum class Verdict { Pass, Fail, CannotJudge };
const char *verdictName(Verdict v);  // "pass", "FAIL", "cannot judge"

// `[REGION.]METRIC <= VALUE` (or >= for psnr and ssim, where higher is better); REGION
// defaults to "interior"; `object:*` and `material:*` hold every such region to it.
// flip and flipLdr are maximums.
struct Threshold {
    std::string region, metric;
    double value = 0;
    bool higherIsBetter = false;
    double seen = 0;  // the figure it was held against (NaN when none)
    Verdict verdict = Verdict::Pass;
    std::string reason;  // why it failed or could not be judged, in words
    bool pass = true;    // verdict == Pass
    std::string toString() const;
};

// The texture formats a test image may carry (its plumb/textureFormat), each with its
// calibrated defaults (docs/CALIBRATION.md).
struct CompareDefaults {
    double tolerance;  // per-pixel relative error allowed
    double rell1;      // the bound of `rell1`, per region
    std::vector<std::string> thresholds;
};
// "native" (8-bit textures filtered by GL) or anything else (float textures).
// `environmentOnly`: the reference shows no geometry at all (its layers say nothing is
// there at any pixel, as for a skybox program: `plumb render --no-objects`), so there is
// no interior and no object to judge; the same bounds then hold over every pixel.
CompareDefaults compareDefaults(const std::string &textureFormat, bool environmentOnly = false);
// The share of pixels whose coverage may differ by default (GL's rasterization rules
// against ray hits at silhouettes), whatever the texture format.
double defaultCoverageShare();
// The float-texture defaults (README.md).
std::vector<std::string> defaultThresholds();
// Metric names a threshold may use.
const std::vector<std::string> &thresholdMetrics();
// Parses "[REGION.]METRIC=VALUE"; throws InputError naming the option on a bad one.
Threshold parseThreshold(const std::string &spec);

struct Comparison {
    std::string testPath, referencePath;
    int width = 0, height = 0;
    std::map<std::string, std::string> testMeta, referenceMeta;
    Image test, reference;  // beauty, R G B
    Regions regions;
    SsimResult ssim;
    double flipPpd = 0;  // FLIP's pixels per degree
    HdrFlip flip;        // HDR-FLIP of the beauty (map, exposures)
    Image flipLdr;       // LDR-FLIP map of the clamped, sRGB-encoded beauty
    // The test's plumb/readsFrontFacing ("true", "false" or "" when absent): "false" takes
    // back faces out of pass/fail (regions.h).
    std::string readsFrontFacing;
    bool hasVariance = false;
    NoiseTest noise;
    std::vector<RegionFigures> figures;  // in the order of regions.masks
    std::vector<LayerFigures> layers;
    double tolerance = 0;          // per-pixel relative error allowed (the `failed` figures)
    bool defaults = false;         // the thresholds are the defaults for the texture format
    bool environmentOnly = false;  // the reference shows no geometry (defaults judge `all`)
    std::string textureFormat;     // the test's plumb/textureFormat ("" when absent)
    std::vector<Threshold> thresholds;
    Verdict verdict = Verdict::Pass;
    std::vector<std::string> reasons;  // every failure or cannot-judge reason
    bool pass = true;                  // verdict == Pass
    // One line: "PASS", or the reasons joined ("FAIL: ...", "cannot judge: ...").
    std::string summary() const;
};

// Reads both files and computes everything. `thresholds` empty: the defaults for the
// test's texture format (compareDefaults); `tolerance` NaN: the format's default.
// Throws InputError naming the file on a missing or unreadable file, a missing beauty
// layer (R G B) or mismatched sizes; a comparison that cannot be judged is returned with
// verdict CannotJudge and its reasons.
Comparison compareFiles(const std::string &testPath, const std::string &referencePath,
                        const std::vector<Threshold> &thresholds,
                        double tolerance = std::numeric_limits<double>::quiet_NaN());

// Every figure, for --json. Undefined figures (NaN) and PSNR = inf are written as null.
nlohmann::json toJson(const Comparison &c);

// The value of `metric` for a region (NaN when undefined).
double figure(const RegionFigures &f, const std::string &metric);

}  // namespace plumb
