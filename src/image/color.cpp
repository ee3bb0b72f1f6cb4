#include "image/color.h"

#include <array>
#include <cmath>
#include <utility>

namespace plumb {

namespace {

// 8-bit files arrive from OpenImageIO as k x (1/255) (its uint8 -> float conversion);
// a table of srgbToLinear at exactly those 256 values decodes them without a pow each
// (a 2048^2 cube face: about 180 ms -> 15 ms). Any other value takes srgbToLinear, so the
// result is bit for bit srgbToLinear(c) either way.
struct Srgb8Table {
    std::array<float, 256> key, linear;
    Srgb8Table() {
        for (int k = 0; k < 256; ++k) {
            key[k] = float(k) * (1.f / 255.f);
            linear[k] = srgbToLinear(key[k]);
        }
    }
};

float decodeOne(const Srgb8Table &table, float c) {
    const float scaled = c * 255.f + 0.5f;
    if (scaled >= 0.f && scaled < 256.f) {
        const int k = int(scaled);
        if (table.key[k] == c) return table.linear[k];
    }
    return srgbToLinear(c);
}

}  // namespace

float srgbToLinear(float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

float linearToSrgb(float l) {
    return l <= 0.0031308f ? 12.92f * l : 1.055f * std::pow(l, 1.f / 2.4f) - 0.055f;
}

Image decodeSrgb(const Image &stored) {
    return decodeSrgb(Image(stored));
}

Image decodeSrgb(Image &&stored) {
    static const Srgb8Table table;
    Image out = std::move(stored);
    const int c = out.channels;
    const int colour = c >= 3 ? 3 : (c == 2 ? 1 : c);  // grey+alpha: decode grey only
    for (size_t p = 0; p < size_t(out.width) * out.height; ++p)
        for (int k = 0; k < colour; ++k) {
            float &v = out.pixels[p * c + k];
            v = decodeOne(table, v);
        }
    return out;
}

}  // namespace plumb
