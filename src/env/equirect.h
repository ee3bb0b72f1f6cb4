// Equirectangular (latitude-longitude) maps, converted once to a cube map
// (docs/CONVENTIONS.md "Cubemaps"): each cube texel centre takes direction d and reads the
// source bilinearly (wrapping in u, clamped in v) at u = 0.5 + atan2(d.x, -d.z) / (2 pi),
// v = acos(d.y) / pi (v = 0 the top row).
#pragma once

#include <glm/glm.hpp>

#include "env/cubemap.h"
#include "image/image.h"

namespace plumb {

// The (u, v) of direction `dir` (unit) in an equirect image.
glm::vec2 equirectUV(glm::vec3 dir);
// Its inverse: the unit direction at (u, v).
glm::vec3 equirectDirection(glm::vec2 uv);

// Face size chosen from the source: width / 4 (the cube then has about as many texels
// around the equator as the source), rounded up to a power of two.
int equirectFaceSize(int equirectWidth);

// Converts an RGB(A) equirect image to a cube map of faces `faceSize`, one bilinear
// source lookup at each cube texel's centre direction (docs/CONVENTIONS.md 6). Both renderers then
// read this cube map, so its resampling error is common to both and never a finding.
Cubemap equirectToCubemap(const Image &equirect, int faceSize);

}  // namespace plumb
