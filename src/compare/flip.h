// FLIP, the perceptual difference of two images as a person flipping between them sees
// it, per pixel in [0, 1] (0: indistinguishable):
//   LDR-FLIP: Andersson, Nilsson, Akenine-Moller, Oskarsson, Astrom, Fairchild 2020,
//             "FLIP: A Difference Evaluator for Alternating Images", HPG 2020.
//   HDR-FLIP: Andersson, Nilsson, Shirley, Akenine-Moller 2021, "Visualizing Errors in
//             Rendered High Dynamic Range Images", Eurographics 2021 short paper.
// Written for plumb from the papers' text; no code of NVIDIA's implementation is used.
// Boundary handling (clamp to edge) and the median guard below are plumb's choices.
//
// LDR-FLIP (2020, section 4), on linear RGB in [0, 1] (sRGB input is decoded first):
//  Colour pipeline (section 4.1)
//   1. linear RGB -> XYZ (sRGB primaries, D65) -> YyCxCz (an opponent space, CIELAB made
//      linear in XYZ):  Yy = 116 Y/Yn - 16, Cx = 500 (X/Xn - Y/Yn),
//      Cz = 200 (Y/Yn - Z/Zn), (Xn, Yn, Zn) = the white (1, 1, 1) in XYZ.
//   2. Each channel convolved with its contrast sensitivity function as a spatial filter,
//      a sum of Gaussians in visual degrees r:  S(r) = a1 sqrt(pi/b1) exp(-pi^2 r^2 / b1)
//      + a2 sqrt(pi/b2) exp(-pi^2 r^2 / b2), with (a1, b1, a2, b2) = Yy (1, 0.0047, 0,
//      1e-5), Cx (1, 0.0053, 0, 1e-5), Cz (34.1, 0.04, 13.5, 0.025); one pixel is 1/ppd
//      degrees; the kernel radius is ceil(3 sqrt(b_max / (2 pi^2)) ppd) pixels, b_max =
//      0.04, and each channel's kernel is normalised to sum 1.
//   3. Back to linear RGB, clamped to [0, 1]; then CIELAB and the Hunt effect:
//      a_H = 0.01 L a, b_H = 0.01 L b.
//   4. HyAB distance (Abasi et al. 2020): dE = |dL| + sqrt(da_H^2 + db_H^2).
//   5. dE^qc (qc = 0.7) is remapped piecewise linearly onto [0, 1]: with cmax = (the HyAB
//      distance of Hunt-adjusted green (0, 1, 0) and blue (0, 0, 1))^qc, values below
//      pc cmax (pc = 0.4) map onto [0, pt] (pt = 0.95), the rest onto [pt, 1].
//  Feature pipeline (section 4.2), on the achromatic channel (Yy + 16) / 116 = Y/Yn
//   6. Edges: the gradient of a Gaussian, points: its second derivatives, sigma =
//      0.5 w ppd pixels (w = 0.082 degrees), radius ceil(3 sigma); each filter's positive
//      weights sum to 1 and its negative weights to -1. Edge feature |(I * Gx, I * Gy)|,
//      point feature |(I * Gxx, I * Gyy)|.
//   7. dE_f = (max(|edge_r - edge_t|, |point_r - point_t|) / sqrt 2)^qf, qf = 0.5.
//  Then (section 4.3)
//   8. FLIP = dE_c^(1 - dE_f).
// The viewing condition (section 5): ppd = d (R / W) pi / 180 for a monitor W wide with R
// pixels across seen from d; the paper's default, 0.7 m from a 0.7 m wide 3840-pixel
// monitor, is 67.0 pixels per degree.
//
// HDR-FLIP (2021, section 3), on linear HDR RGB (negative values taken as 0):
//   LDR-FLIP of tone-mapped exposures, t(2^c I) clamped to [0, 1], for N exposures c
//   evenly spaced from c_start to c_stop; the per-pixel maximum over them. Tone mapper:
//   t(x) = (k0 x^2 + k1 x + k2) / (k3 x^2 + k4 x + k5), the ACES fit of Narkowicz 2015
//   with its 0.6 pre-exposure: k = (0.6^2 2.51, 0.6 0.03, 0, 0.6^2 2.43, 0.6 0.59, 0.14).
//   Automatic exposures from the reference's luminance Y (Rec.709 weights): x_p solves
//   t(x_p) = 0.85 (the positive root of (0.85 k3 - k0) x^2 + (0.85 k4 - k1) x + 0.85 k5 -
//   k2 = 0); c_start = log2(x_p / Y_max), c_stop = log2(x_p / Y_median), N = max(2,
//   ceil(c_stop - c_start)). plumb's guards: Y_median = 0 (more than half the pixels
//   black) takes the median of the positive luminances; an all-black reference gives
//   c_start = c_stop = 0.
#pragma once

#include <cstdint>
#include <vector>

#include "image/image.h"

namespace plumb {

// LDR-FLIP's constants (2020, sections 4.1 and 4.2).
constexpr double kFlipQc = 0.7, kFlipPc = 0.4, kFlipPt = 0.95, kFlipQf = 0.5,
                 kFlipFeatureWidth = 0.082;
// HDR-FLIP's tone-mapped target of the automatic exposures (2021, section 3).
constexpr double kFlipExposureTarget = 0.85;

// Pixels per degree of a monitor `width` wide with `pixels` across, seen from `distance`.
double flipPixelsPerDegree(double distance, double width, double pixels);
// The papers' default: 0.7 m, 0.7 m wide, 3840 pixels (67.02).
double flipDefaultPpd();

// LDR-FLIP map (one channel) of `test` against `reference`, linear RGB (channels 0-2)
// of one size, values clamped to [0, 1]. Symmetric in its two images.
Image flipLdrLinear(const Image &test, const Image &reference, double ppd);
// The same for sRGB-encoded display values in [0, 1] (the paper's LDR input).
Image flipLdrSrgb(const Image &test, const Image &reference, double ppd);

// ACES as HDR-FLIP uses it, per channel value x >= 0 (not clamped).
double flipToneMap(double x);

struct FlipExposures {
    double start = 0, stop = 0;  // c_start, c_stop (stops)
    std::vector<double> values;  // the N exposures, start to stop
};

// The automatic exposures of `reference` (linear RGB) over the pixels of `valid` (all
// when null); non-finite pixels are skipped.
FlipExposures flipExposures(const Image &reference, const std::vector<uint8_t> *valid = nullptr);

struct HdrFlip {
    Image map;          // one channel, the maximum over the exposures
    Image exposureMap;  // one channel: index of the exposure giving it (first on ties)
    FlipExposures exposures;
};

// HDR-FLIP of `test` against `reference` (linear RGB, one size), with the exposures of
// the reference over `valid`. Non-finite values enter the filters as 0.
HdrFlip flipHdr(const Image &test, const Image &reference, double ppd,
                const std::vector<uint8_t> *valid = nullptr);

// The exposed, tone-mapped and clamped image HDR-FLIP compares at exposure c: linear
// display values in [0, 1], min(1, t(2^c max(v, 0))) per channel.
Image flipExposed(const Image &linear, double c);

// Mean of a one-channel map over the pixels of `mask` (all when null); NaN when empty.
double meanOver(const Image &map, const std::vector<uint8_t> *mask = nullptr);

}  // namespace plumb
