// Rec. 709 luminance: the one scalar plumb derives from a linear colour (the path tracer's
// lobe weights, the environment's importance, compare's luminance maps). Written once so
// that its weights and their order of operations are the same everywhere.
#pragma once

#include <glm/glm.hpp>

namespace plumb {

// Y = 0.2126 R + 0.7152 G + 0.0722 B, linear Rec. 709 primaries and D65 white (ITU-R
// BT.709-6, item 3.2; the Y row of the RGB -> XYZ matrix, rounded to four places as in
// IEC 61966-2-1 sRGB). In float, summed left to right.
inline constexpr float kRec709Y[3] = {0.2126f, 0.7152f, 0.0722f};

inline float luminance(float r, float g, float b) {
    return kRec709Y[0] * r + kRec709Y[1] * g + kRec709Y[2] * b;
}
inline float luminance(const glm::vec3 &c) {
    return luminance(c.r, c.g, c.b);
}
// The same weights in double arithmetic (the IBL table builder's sums).
inline double luminance(const glm::dvec3 &c) {
    return double(kRec709Y[0]) * c.x + double(kRec709Y[1]) * c.y + double(kRec709Y[2]) * c.z;
}

}  // namespace plumb
