// Whether a cube map's six faces were uploaded to the right targets, judged from the face
// images alone: on a correctly assembled cube the texels on either side of each of the
// twelve edges show the same part of the scene, so the colour is continuous across them;
// a face on the wrong target breaks the seams around it. The placement of the faces that
// makes the seams most continuous is searched over all 720 permutations (face orientation
// is kept as uploaded). Seams follow OpenGL's cube map face selection (env/cubemap.h, GL 4.6
// section 8.13, table 8.19).
#pragma once

#include <array>

#include "image/image.h"

namespace plumb {

struct CubeSeamFit {
    // Mean absolute difference across the seams, per texel pair and channel, of values
    // compressed by v / (1 + v) (HDR faces compare like 8-bit ones).
    double uploadedCost = 0, bestCost = 0;
    // best[target] = the uploaded face (by target index, GL order +X -X +Y -Y +Z -Z) that
    // belongs on `target`; the identity when the upload is right.
    std::array<int, 6> best = {0, 1, 2, 3, 4, 5};
    // The upload breaks the seams and a placement restores them: uploadedCost is at least
    // kMisplacedRatio times bestCost and above it by at least kMisplacedMargin.
    bool misplaced = false;
};

inline constexpr double kMisplacedRatio = 2.0, kMisplacedMargin = 0.003;

// `faces` are the six square faces of one size, as uploaded, in target order.
CubeSeamFit fitCubeFaces(const std::array<Image, 6> &faces);

}  // namespace plumb
