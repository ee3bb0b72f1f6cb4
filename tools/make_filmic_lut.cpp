// Generates src/image/ocio/filmic.spi1d, the tone curve of the bundled OCIO config's
// "Filmic" view (src/image/ocio/config.ocio). Standalone: shares no code with plumb.
//
//   make_filmic_lut > src/image/ocio/filmic.spi1d
//
// The view is: log2 shaper (the config's AllocationTransform) -> this 1D LUT (scene linear
// to display linear) -> the sRGB transfer function. The LUT's input x in [0, 1] is the
// shaper's output, x = (log2(L + o) - lo) / (hi - lo), so entry x holds the curve at
//   L(x) = 2^(lo + x (hi - lo)) - o,   lo = log2(0.18) - 10, hi = log2(0.18) + 15, o = 2^lo
// (25 stops around middle grey; the offset o puts L = 0 exactly at x = 0).
//
// The curve is plumb's own: a Naka-Rushton (Michaelis-Menten) s-curve in log exposure,
//   y(L) = L^c / (L^c + k^c),   c = 1.4,   k = 0.18 (1 / 0.18 - 1)^(1 / c) ~= 0.5317,
// chosen so that middle grey maps to itself (y(0.18) = 0.18, i.e. sRGB 0.46, as in the
// Standard view), with a toe of slope c in log-log below grey and a shoulder that
// approaches 1 without reaching it: y(0) = 0, y is strictly increasing, y(1) ~= 0.71,
// y(4) ~= 0.94, y(16) ~= 0.99, and the last entry (L ~= 5900) is below 1 by 2e-6.
// (Naka & Rushton 1966, "S-potentials from colour units in the retina of fish"; the same
// form as the photoreceptor model of Reinhard & Devlin 2005, "Dynamic range reduction
// inspired by photoreceptor physiology".)
#include <algorithm>
#include <cmath>
#include <cstdio>

int main() {
    const int n = 4096;
    const double lo = std::log2(0.18) - 10, hi = std::log2(0.18) + 15;
    const double offset = std::exp2(lo);
    const double c = 1.4, k = 0.18 * std::pow(1 / 0.18 - 1, 1 / c);
    std::printf("Version 1\nFrom 0.0 1.0\nLength %d\nComponents 1\n{\n", n);
    for (int i = 0; i < n; ++i) {
        const double x = double(i) / (n - 1);
        const double L = std::exp2(lo + x * (hi - lo)) - offset;
        const double Lc = std::pow(std::max(L, 0.0), c);
        const double y = Lc / (Lc + std::pow(k, c));
        std::printf("    %.9g\n", y);
    }
    std::printf("}\n");
    return 0;
}
