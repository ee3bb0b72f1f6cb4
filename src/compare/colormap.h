// Error maps as 8-bit-ready images (values in [0, 1], for writeImage8), each with a
// colour bar and its scale drawn below it in a tiny built-in 3x5 bitmap font.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "image/image.h"

namespace plumb {

using Rgb = std::array<float, 3>;

// Viridis (van der Walt and Smith 2015, matplotlib's default map, CC0): linear
// interpolation between 17 of its 256 published entries (matplotlib _cm_listed.py, every
// 16th and the last). t in [0, 1], clamped.
Rgb viridis(double t);

// Magma (van der Walt and Smith 2015, matplotlib, CC0), the same way: 17 of its 256
// entries (every 16th and the last). FLIP's error maps use it, as the FLIP papers do.
Rgb magma(double t);

// Diverging blue-white-red: t in [-1, 1] (clamped); -1 is the blue end, 0 white, +1 red
// (end colours of Moreland 2009, "Diverging Color Maps for Scientific Visualization").
Rgb blueWhiteRed(double t);

// `v` with 2 significant digits in the bitmap font's alphabet ("0.012", "-1.5e+03").
std::string formatScale(double v);

// Draws `text` (digits . - + e, space) with its top-left at (x, y), each font pixel
// `scale` x `scale`; characters outside the alphabet are drawn as blanks.
void drawText(Image &rgb, int x, int y, const std::string &text, Rgb colour, int scale = 2);
int textWidth(const std::string &text, int scale = 2);

// Signed map of `error` (1 channel, t - r) on the symmetric scale [-scale, +scale]:
// blue = test below the reference, red = above. Pixels outside `mask` are mid grey.
Image signedErrorMap(const Image &error, const std::vector<uint8_t> &mask, double scale);

enum class HeatColours { Viridis, Magma };

// Heat map of `magnitude` (1 channel, >= 0) on [0, scale] with viridis (or magma).
Image magnitudeMap(const Image &magnitude, const std::vector<uint8_t> &mask, double scale,
                   HeatColours colours = HeatColours::Viridis);

}  // namespace plumb
