// Whether an image's content is a tangent-space normal map, judged by what one is rather
// than by its mean colour: each texel c decodes to n = 2c - 1 (glTF 2.0 section 3.9.3,
// "normalTexture"), which for a normal map is of nearly unit length and points out of the
// surface (z > 0). A colour image meets both conditions only by chance, on few texels.
#pragma once

#include <cstddef>

#include "image/image.h"

namespace plumb {

struct NormalMapFit {
    double fraction = 0;  // of the texels that fit
    size_t texels = 0;    // how many were judged (0: the image has fewer than 3 channels)
};

// `stored` holds the texels as stored (0..1, not colour-decoded). A texel fits when
// | |n| - 1 | <= kNormalLengthTolerance and n.z > 0.
inline constexpr double kNormalLengthTolerance = 0.15;
NormalMapFit normalMapFit(const Image &stored);

// "Nearly every texel": the fraction above which an image is called a normal map, and below
// which (kNotNormalMapFraction) it is called a colour image on a normal sampler.
inline constexpr double kNormalMapFraction = 0.9;
inline constexpr double kNotNormalMapFraction = 0.5;

}  // namespace plumb
