// Is the difference more than the reference's noise? A per-pixel z-test, as Mitsuba 3's
// render tests do (src/render/tests/test_render.py: z = (t - r) / sqrt(var), two-sided
// normal p-value), but with the Benjamini-Hochberg step-up procedure (Benjamini and
// Hochberg 1995, "Controlling the False Discovery Rate") at alpha = 0.01 over all the
// channel tests, where Mitsuba uses a Sidak-corrected per-pixel level. BH keeps the
// chance of any false alarm at alpha when the images agree and still finds a small shift
// that covers many pixels. BH is valid for independent or positively dependent tests
// (Benjamini and Yekutieli 2001), which the three channels of one path-traced pixel are.
//
//   z_c = (t_c - r_c) / sqrt(var_r,c + var_t,c),  p_c = erfc(|z_c| / sqrt 2)
// var is `variance.R/G/B` (the variance of the pixel mean); var_t is 0 when the test has
// no variance layer. A pixel is significant when any of its channels is rejected.
#pragma once

#include <cstdint>
#include <vector>

#include "image/image.h"

namespace plumb {

constexpr double kNoiseAlpha = 0.01;
// Floor on var_r + var_t, so that a noiseless sample (variance 0) does not give z = inf
// for a float rounding difference.
constexpr double kVarianceFloor = 1e-12;

struct NoiseTest {
    Image z;                           // 3 channels; NaN where the pixel was not tested
    std::vector<uint8_t> significant;  // per pixel
    size_t tests = 0;                  // channel tests made
    size_t rejected = 0;               // channel tests rejected
    double pThreshold = 0;             // BH's largest rejected p-value (0: none rejected)
};

// `valid`: pixels to test. `varTest` may be null.
NoiseTest zTest(const Image &test, const Image &reference, const Image &varReference,
                const Image *varTest, const std::vector<uint8_t> &valid,
                double alpha = kNoiseAlpha);

// Share of the pixels of `mask` that are significant (NaN when the mask is empty).
double significantShare(const NoiseTest &t, const std::vector<uint8_t> &mask);

}  // namespace plumb
