// Environment sources of the scene file: six cube faces, an equirect HDR/EXR, a constant.
#pragma once

#include <array>
#include <string>

#include "env/environment.h"

namespace plumb {

// Six face files in GL order (right, left, top, bottom, front, back = +X -X +Y -Y +Z -Z).
// LDR files (8/16-bit) are sRGB-decoded on the CPU; float files (HDR, EXR) are linear.
// Faces must be square and all of one size: otherwise InputError names the face file and
// both sizes. `resolution` > 0 resamples the faces to that size: box-filtered by halving
// (the 2x2 mip chain) while the size stays >= resolution, then, if the size is not yet
// reached, one seamless bilinear lookup at each new texel centre.
Environment loadCubemapEnvironment(const std::array<std::string, 6> &files, int resolution);

// An equirect .hdr/.exr (2:1) converted to a cube map; `resolution` > 0 sets the face size,
// else equirectFaceSize(width).
Environment loadEquirectEnvironment(const std::string &file, int resolution);

}  // namespace plumb
