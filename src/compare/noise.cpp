#include "compare/noise.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace plumb {

NoiseTest zTest(const Image &test, const Image &reference, const Image &varReference,
                const Image *varTest, const std::vector<uint8_t> &valid, double alpha) {
    const size_t n = size_t(reference.width) * reference.height;
    NoiseTest out;
    out.z = Image(reference.width, reference.height, 3, std::numeric_limits<float>::quiet_NaN());
    out.significant.assign(n, 0);

    // Step 1: z and p for every channel of every valid pixel.
    std::vector<std::pair<double, size_t>> pValues;  // (p, pixel)
    for (size_t p = 0; p < n; ++p) {
        if (!valid[p]) continue;
        for (int c = 0; c < 3; ++c) {
            const double t = test.pixels[p * test.channels + c],
                         r = reference.pixels[p * reference.channels + c];
            double var = varReference.pixels[p * varReference.channels + c];
            if (varTest) var += varTest->pixels[p * varTest->channels + c];
            if (!std::isfinite(t) || !std::isfinite(r) || !std::isfinite(var)) continue;
            const double z = (t - r) / std::sqrt(std::max(var, kVarianceFloor));
            out.z.pixels[p * 3 + c] = float(z);
            pValues.push_back({std::erfc(std::abs(z) / std::sqrt(2.0)), p});
        }
    }
    out.tests = pValues.size();
    if (pValues.empty()) return out;

    // Step 2: Benjamini-Hochberg: with p sorted ascending, reject p_(1..k) for the
    // largest k with p_(k) <= k alpha / m.
    std::sort(pValues.begin(), pValues.end());
    const double m = double(pValues.size());
    size_t k = 0;
    for (size_t i = 0; i < pValues.size(); ++i)
        if (pValues[i].first <= double(i + 1) * alpha / m) k = i + 1;
    out.rejected = k;
    if (k) out.pThreshold = pValues[k - 1].first;
    for (size_t i = 0; i < k; ++i) out.significant[pValues[i].second] = 1;
    return out;
}

double significantShare(const NoiseTest &t, const std::vector<uint8_t> &mask) {
    size_t in = 0, sig = 0;
    for (size_t p = 0; p < mask.size(); ++p) {
        if (!mask[p]) continue;
        ++in;
        sig += t.significant[p];
    }
    return in ? double(sig) / double(in) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace plumb
