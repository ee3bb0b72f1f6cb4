// Environment sources of the scene file: six cube faces, an equirect HDR/EXR, a constant.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "core/warnings.h"
#include "env/environment.h"

namespace plumb {

// Every source texel read must be radiance, finite and non-negative (radiance_check.h).
// Otherwise, with `clampBadTexels` false, InputError names the file, the count of bad
// texels and the first one; with it true they are clamped (NaN and negative to 0, +Inf to
// the image's largest finite value) and `warnings`, when given, gets one line per file.
// Faces and equirect images must have 1 to 4 channels (grey, grey + alpha, RGB, RGBA).

// Six face files in GL order (right, left, top, bottom, front, back = +X -X +Y -Y +Z -Z).
// LDR files (8/16-bit) are sRGB-decoded on the CPU; float files (HDR, EXR) are linear.
// Faces must be square and all of one size: otherwise InputError names the face file and
// both sizes. `resolution` > 0 resamples the faces to that size: box-filtered by halving
// (the 2x2 mip chain) while the size stays >= resolution, then, if the size is not yet
// reached, one seamless bilinear lookup at each new texel centre.
Environment loadCubemapEnvironment(const std::array<std::string, 6> &files, int resolution,
                                   bool clampBadTexels = false, Warnings *warnings = nullptr);

// An equirect .hdr/.exr (2:1) converted to a cube map; `resolution` > 0 sets the face size,
// else equirectFaceSize(width).
Environment loadEquirectEnvironment(const std::string &file, int resolution,
                                    bool clampBadTexels = false, Warnings *warnings = nullptr);

// The bytes a cube map of `faceSize` holds: 6 RGB float faces and their mip chain (4/3),
// what the memory budget is held to (core/memory_budget.h) before one is made.
uint64_t cubemapBytes(int faceSize);

}  // namespace plumb
