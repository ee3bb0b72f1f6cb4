// Per-sample error statistics of a test image against a reference: MAE, RMSE, relative
// MSE, PSNR, maximum absolute error with its pixel, and percentiles of |error|.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "image/image.h"

namespace plumb {

// pbrt-v4's relative MSE (MRSE): mean of (t - r)^2 / (r^2 + epsilon).
constexpr double kRelMseEpsilon = 0.01;

struct ErrorStats {
    size_t count = 0;    // samples (pixel x channel) that entered; non-finite ones are skipped
    size_t skipped = 0;  // samples left out because t or r was not finite
    double mae = 0, rmse = 0, relmse = 0;
    // PSNR = 10 log10(peak^2 / MSE) with peak = the maximum of the reference over the
    // same samples (not 1: the images are HDR); +inf when MSE = 0, NaN when peak <= 0.
    double psnr = 0, peak = 0;
    double maxAbs = 0;                          // max |t - r| ...
    int maxX = -1, maxY = -1, maxChannel = -1;  // ... and where
    // Percentiles of |t - r| by nearest rank: the ceil(p/100 n)-th smallest.
    double p50 = 0, p90 = 0, p99 = 0;
};

// Statistics over the listed `channels` of two images of the same size and layout, pooled
// (every sample counts once), over the pixels where `mask` is non-zero (all when null).
ErrorStats errorStats(const Image &test, const Image &reference, const std::vector<int> &channels,
                      const std::vector<uint8_t> *mask = nullptr);

// Rec.709 luminance Y = 0.2126 R + 0.7152 G + 0.0722 B of channels 0-2 (ITU-R BT.709-6,
// item 3.2), as a one-channel image.
Image luminance(const Image &rgb);

// The nearest-rank percentile p (0-100] of `values` (reordered in place); 0 when empty.
double percentile(std::vector<double> &values, double p);

}  // namespace plumb
