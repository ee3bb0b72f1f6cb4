#include "compare/ssim.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace plumb {

namespace {

// Separable "valid" Gaussian filter of a double plane: out(x, y) is defined for
// x, y in [r, size - r) and left 0 elsewhere.
std::vector<double> filterValid(const std::vector<double> &in, int w, int h,
                                const std::vector<double> &g) {
    const int r = kSsimRadius;
    std::vector<double> tmp(in.size(), 0.0), out(in.size(), 0.0);
    for (int y = 0; y < h; ++y)
        for (int x = r; x < w - r; ++x) {
            double s = 0;
            for (int k = -r; k <= r; ++k) s += g[k + r] * in[size_t(y) * w + x + k];
            tmp[size_t(y) * w + x] = s;
        }
    for (int y = r; y < h - r; ++y)
        for (int x = r; x < w - r; ++x) {
            double s = 0;
            for (int k = -r; k <= r; ++k) s += g[k + r] * tmp[size_t(y + k) * w + x];
            out[size_t(y) * w + x] = s;
        }
    return out;
}

}  // namespace

SsimResult ssimMap(const Image &testY, const Image &referenceY, const std::vector<uint8_t> *valid) {
    const int w = referenceY.width, h = referenceY.height, r = kSsimRadius;
    const size_t n = size_t(w) * h;
    SsimResult result;
    result.map = Image(w, h, 1, std::numeric_limits<float>::quiet_NaN());

    // The 1D factor of the 2D Gaussian window, normalised so that the 2D window sums
    // to 1.
    std::vector<double> g(2 * r + 1);
    double sum = 0;
    for (int k = -r; k <= r; ++k)
        sum += g[k + r] = std::exp(-k * k / (2 * kSsimSigma * kSsimSigma));
    for (double &v : g) v /= sum;

    // Invalid samples (outside `valid` or non-finite) are zeroed and counted by `bad`.
    std::vector<double> x(n), y(n), xx(n), yy(n), xy(n), bad(n);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (size_t p = 0; p < n; ++p) {
        const double t = testY.pixels[p], ref = referenceY.pixels[p];
        const bool ok = (!valid || (*valid)[p]) && std::isfinite(t) && std::isfinite(ref);
        bad[p] = ok ? 0.0 : 1.0;
        x[p] = ok ? t : 0.0;
        y[p] = ok ? ref : 0.0;
        xx[p] = x[p] * x[p];
        yy[p] = y[p] * y[p];
        xy[p] = x[p] * y[p];
        if (ok) {
            lo = std::min(lo, ref);
            hi = std::max(hi, ref);
        }
    }
    const double L = hi > lo ? hi - lo : 1.0;
    result.dynamicRange = L;
    const double C1 = (kSsimK1 * L) * (kSsimK1 * L), C2 = (kSsimK2 * L) * (kSsimK2 * L);
    if (w < 2 * r + 1 || h < 2 * r + 1) return result;

    const auto mx = filterValid(x, w, h, g), my = filterValid(y, w, h, g);
    const auto sxx = filterValid(xx, w, h, g), syy = filterValid(yy, w, h, g),
               sxy = filterValid(xy, w, h, g), sbad = filterValid(bad, w, h, g);
    for (int py = r; py < h - r; ++py)
        for (int px = r; px < w - r; ++px) {
            const size_t p = size_t(py) * w + px;
            if (sbad[p] > 0) continue;  // every Gaussian weight is > 0: one bad pixel shows
            const double vx = sxx[p] - mx[p] * mx[p], vy = syy[p] - my[p] * my[p],
                         cxy = sxy[p] - mx[p] * my[p];
            result.map.pixels[p] = float(((2 * mx[p] * my[p] + C1) * (2 * cxy + C2)) /
                                         ((mx[p] * mx[p] + my[p] * my[p] + C1) * (vx + vy + C2)));
        }
    return result;
}

double meanSsim(const Image &map, const std::vector<uint8_t> *mask) {
    double sum = 0;
    size_t n = 0;
    for (size_t p = 0; p < map.pixels.size(); ++p) {
        if (mask && !(*mask)[p]) continue;
        if (!std::isfinite(map.pixels[p])) continue;
        sum += map.pixels[p];
        ++n;
    }
    return n ? sum / double(n) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace plumb
