// Pixel masks from the layers both renderers write (docs/CONVENTIONS.md "Layers both renderers
// write"): where to look at an error, and which pixels to leave out.
//
//   all         every pixel whose reference beauty R G B is finite (less the clipped
//               pixels left out, below)
//   background  the reference (or, lacking the layer, the test) says nothing is there:
//               depth.Z = +inf, or objectId.Y = -1, or beauty A = 0, whichever it has
//   geometry    all minus background
//   silhouette  on either side: a depth discontinuity (one side of a 4-neighbour pair
//               infinite, or a relative step > kDepthStep) or an objectId change with any
//               4-neighbour, or fractional coverage 0 < A < 1
//   interior    geometry minus silhouette (default thresholds apply here: silhouettes
//               differ by sampling pattern alone, jittered path tracer against GL's grid)
//   backface    (only when either side has a `frontFacing.Y` layer: 1 front, 0 back, NaN
//               background) pixels where the test's or the reference's frontFacing is 0.
//               docs/CONVENTIONS.md "Faces": for a program that does not read gl_FrontFacing (the
//               test's `plumb/readsFrontFacing` metadata is "false"), back faces are
//               reported in this region only and taken out of every other region, so they
//               never enter pass/fail; otherwise they stay in the other regions too
//   object:N, material:N   interior pixels with the reference's objectId / materialId N
//               (silhouettes are judged by coverage, not by value: see below)
// Which pixels are judged (docs/VERDICTS.md "Verdicts fail closed"):
//   - the regions are the reference's: a pixel where the reference's beauty is finite is in
//     `all` whatever the test holds there, so a test that breaks a pixel cannot remove it
//     from judgement. A non-finite reference pixel cannot be judged: Regions counts it and
//     the comparison says it cannot judge (exit 2);
//   - a test pixel that is NaN, Inf or negative (below -kNegativeTolerance) where the
//     reference is finite is `nonFinite`: a failed pixel, kept in its regions;
//   - coverage: the share of sub-samples that hit geometry (beauty A). With the sub-sample
//     grid known on both sides (plumb/ssaa, same k) a pixel whose covered counts differ at
//     all is `coverageFailed`; otherwise (a jittered path-traced side) when the shares
//     differ by more than one half. Kept in its regions, a failed pixel;
//   - a display-clipped test pixel (`clipped.Y` > 0, written by plumb raster for
//     display-encoded output: some of its sub-samples are only known to be >= 1, so its
//     value is a lower bound of the program's) is left out only where the reference is
//     at or above it too, in every channel (within kClipSlack): there the clip explains
//     the difference. Elsewhere it is compared as it is: the program wrote more than the
//     reference has, and clipping cannot explain an excess.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "image/image_io.h"

namespace plumb {

constexpr double kDepthStep = 0.05;
// A test value below this is negative (radiance cannot be): a failed pixel.
constexpr double kNegativeTolerance = 1e-6;
// Relative slack of the clipped-pixel test (float rounding of the box filter).
constexpr double kClipSlack = 1e-4;

struct Mask {
    std::string name;
    std::vector<uint8_t> in;  // width x height, 1 inside
    size_t count() const;
};

struct Regions {
    int width = 0, height = 0;
    std::vector<Mask> masks;  // in the order listed above
    // Finite beauty on both sides and not left out as clipped: the pixels whose values
    // enter the figures, the maps, SSIM, FLIP and the z-test (back faces included).
    std::vector<uint8_t> valid;
    // Per pixel, 1 where the test fails outright (see above); both inside `all`.
    std::vector<uint8_t> nonFinite, coverageFailed;
    bool hasFrontFacing = false;           // either side has frontFacing.Y
    bool backfacesExcluded = false;        // back faces taken out of every region but `backface`
    bool coverageBySubsample = false;      // both sides' plumb/ssaa known and equal
    size_t nanTest = 0, nanReference = 0;  // pixels with non-finite beauty R G B
    size_t negativeTest = 0;               // test pixels below -kNegativeTolerance
    size_t clippedTest = 0;                // display-clipped test pixels
    size_t clippedExcluded = 0;            // ... of which left out (reference >= 1 too)
    const Mask *find(const std::string &name) const;
};

// The layer named `name` ("" is beauty), or null.
const ExrLayer *findLayer(const std::vector<ExrLayer> &layers, const std::string &name);
// Index of channel `channel` in `layer`, or -1.
int channelIndex(const ExrLayer &layer, const std::string &channel);

// Both sides must have the same size and a beauty layer with R G B (checked by the
// caller). `excludeBackfaces`: the test's program does not read gl_FrontFacing.
// `testSsaa`, `referenceSsaa`: each side's k of its k x k sub-sample grid (plumb/ssaa), 0
// when unknown (a jittered or foreign image).
Regions buildRegions(const std::vector<ExrLayer> &test, const std::vector<ExrLayer> &reference,
                     bool excludeBackfaces = false, int testSsaa = 0, int referenceSsaa = 0);

}  // namespace plumb
