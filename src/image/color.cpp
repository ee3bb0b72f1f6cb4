#include "image/color.h"

#include <cmath>

namespace plumb {

float srgbToLinear(float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

float linearToSrgb(float l) {
    return l <= 0.0031308f ? 12.92f * l : 1.055f * std::pow(l, 1.f / 2.4f) - 0.055f;
}

Image decodeSrgb(const Image &stored) {
    Image out = stored;
    const int c = stored.channels;
    const int colour = c >= 3 ? 3 : (c == 2 ? 1 : c);  // grey+alpha: decode grey only
    for (size_t p = 0; p < size_t(stored.width) * stored.height; ++p)
        for (int k = 0; k < colour; ++k)
            out.pixels[p * c + k] = srgbToLinear(stored.pixels[p * c + k]);
    return out;
}

}  // namespace plumb
