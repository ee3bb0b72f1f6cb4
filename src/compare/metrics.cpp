#include "compare/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/luminance.h"

namespace plumb {

Image luminance(const Image &rgb) {
    Image y(rgb.width, rgb.height, 1);
    for (size_t p = 0; p < size_t(rgb.width) * rgb.height; ++p) {
        const float *c = &rgb.pixels[p * rgb.channels];
        y.pixels[p] = plumb::luminance(c[0], c[1], c[2]);
    }
    return y;
}

double percentile(std::vector<double> &values, double p) {
    if (values.empty()) return 0;
    size_t rank = size_t(std::ceil(p / 100.0 * double(values.size())));
    rank = std::clamp<size_t>(rank, 1, values.size());
    std::nth_element(values.begin(), values.begin() + (rank - 1), values.end());
    return values[rank - 1];
}

ErrorStats errorStats(const Image &test, const Image &reference, const std::vector<int> &channels,
                      const std::vector<uint8_t> *mask) {
    ErrorStats s;
    double sumAbs = 0, sumSq = 0, sumRel = 0;
    double peak = -std::numeric_limits<double>::infinity();
    std::vector<double> absErr;
    for (int y = 0; y < reference.height; ++y)
        for (int x = 0; x < reference.width; ++x) {
            const size_t p = size_t(y) * reference.width + x;
            if (mask && !(*mask)[p]) continue;
            for (int c : channels) {
                const double t = test.at(x, y)[c], r = reference.at(x, y)[c];
                if (!std::isfinite(t) || !std::isfinite(r)) {
                    ++s.skipped;
                    continue;
                }
                const double d = t - r, a = std::abs(d);
                sumAbs += a;
                sumSq += d * d;
                sumRel += d * d / (r * r + kRelMseEpsilon);
                peak = std::max(peak, r);
                if (a > s.maxAbs || s.maxX < 0) {
                    s.maxAbs = a;
                    s.maxX = x;
                    s.maxY = y;
                    s.maxChannel = c;
                }
                absErr.push_back(a);
            }
        }
    s.count = absErr.size();
    if (s.count == 0) {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        s.mae = s.rmse = s.relmse = s.psnr = s.peak = s.maxAbs = s.p50 = s.p90 = s.p99 = nan;
        return s;
    }
    const double n = double(s.count), mse = sumSq / n;
    s.mae = sumAbs / n;
    s.rmse = std::sqrt(mse);
    s.relmse = sumRel / n;
    s.peak = peak;
    if (peak <= 0)
        s.psnr = std::numeric_limits<double>::quiet_NaN();
    else if (mse == 0)
        s.psnr = std::numeric_limits<double>::infinity();
    else
        s.psnr = 10.0 * std::log10(peak * peak / mse);
    s.p50 = percentile(absErr, 50);
    s.p90 = percentile(absErr, 90);
    s.p99 = percentile(absErr, 99);
    return s;
}

}  // namespace plumb
