// SSIM: Wang, Bovik, Sheikh, Simoncelli 2004, "Image Quality Assessment: From Error
// Visibility to Structural Similarity", eq. 13, with the paper's settings: an 11x11
// circular-symmetric Gaussian window of sigma 1.5 (normalised to sum 1), K1 = 0.01,
// K2 = 0.03, C1 = (K1 L)^2, C2 = (K2 L)^2. plumb computes it on Rec.709 luminance.
//
// L, the dynamic range: the images are HDR, so L is taken from the reference as
// max(Y_ref) - min(Y_ref) over its valid pixels (1 when that is 0).
// As in the paper's ssim_index.m, the map exists only where the whole window lies inside
// the image ("valid" filtering); plumb also drops windows that touch an invalid pixel.
#pragma once

#include <cstdint>
#include <vector>

#include "image/image.h"

namespace plumb {

constexpr int kSsimRadius = 5;  // 11x11 window
constexpr double kSsimSigma = 1.5, kSsimK1 = 0.01, kSsimK2 = 0.03;

struct SsimResult {
    Image map;                // 1 channel; NaN where no full valid window exists
    double dynamicRange = 1;  // L
};

// `testY`, `referenceY`: one-channel luminance images of one size; `valid` (optional):
// the pixels that may enter a window.
SsimResult ssimMap(const Image &testY, const Image &referenceY,
                   const std::vector<uint8_t> *valid = nullptr);

// Mean of the map over the pixels of `mask` (all when null) where the map is defined;
// NaN when none is.
double meanSsim(const Image &map, const std::vector<uint8_t> *mask = nullptr);

}  // namespace plumb
