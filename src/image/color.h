// Colour encodings. plumb renders and compares in linear Rec.709; sRGB appears only at the
// edges: decoding sRGB textures and LDR cube faces on load, encoding previews.
#pragma once

#include "image/image.h"

namespace plumb {

// IEC 61966-2-1:1999 sRGB transfer function, the exact piecewise form:
// linear = c / 12.92 for c <= 0.04045, else ((c + 0.055) / 1.055)^2.4.
float srgbToLinear(float c);
// Its inverse: 12.92 l for l <= 0.0031308, else 1.055 l^(1/2.4) - 0.055.
float linearToSrgb(float l);

// Decodes the first three channels of `stored` (values in [0, 1]) from sRGB to linear;
// alpha (channel 3) is linear in glTF (glTF 2.0 section 3.9.2) and is kept as is.
Image decodeSrgb(const Image &stored);
// The same in place, for an image the caller no longer needs (saves a copy of a large face).
Image decodeSrgb(Image &&stored);

}  // namespace plumb
