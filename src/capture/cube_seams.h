// Whether a cube map's six faces were uploaded to the right targets, judged from the face
// images alone: on a correctly assembled cube the texels on either side of each of the
// twelve edges show the same part of the scene, so the colour is continuous across them;
// a face on the wrong target, or turned or mirrored, breaks the seams around it. The
// placement that makes the seams most continuous is searched over all 720 permutations of
// the faces under each of the 8 orientations applied to all of them (a loader's vertical
// flip turns every face), then refined face by face (one face turned, two swapped), and
// from the upload face by face. The world turned or mirrored as a whole (the cube's 48
// symmetries) meets at the seams as well as the right one: of the placements within the
// sampling noise of the best, the one nearest the upload is kept. Seams follow OpenGL's cube
// map face selection (env/cubemap.h, GL 4.6 section 8.13, table 8.19).
#pragma once

#include <array>

#include "image/image.h"

namespace plumb {

// The 8 ways a square image can be turned or mirrored (the dihedral group of the square):
// fixed(x, y) = uploaded(cubeFaceOrientationSource(o, x, y, n)).
inline constexpr int kFaceOrientations = 8;
const char *cubeFaceOrientationName(int o);  // "as uploaded", "flipped vertically", ...
std::array<int, 2> cubeFaceOrientationSource(int o, int x, int y, int n);

struct CubeSeamFit {
    // Mean absolute difference across the seams, per texel pair and channel, of values
    // compressed by v / (1 + v) (HDR faces compare like 8-bit ones).
    double uploadedCost = 0, bestCost = 0;
    // best[target] = the uploaded face (by target index, GL order +X -X +Y -Y +Z -Z) that
    // belongs on `target`; the identity when the upload is right.
    std::array<int, 6> best = {0, 1, 2, 3, 4, 5};
    // orientation[target]: how that image must be turned to belong there (0: as uploaded).
    std::array<int, 6> orientation = {0, 0, 0, 0, 0, 0};
    // The best placement's mirror image: the same world upside down (GL's cube is symmetric
    // under y -> -y: the +Y and -Y faces trade places and every face is flipped vertically),
    // whose seams are exactly as continuous. The seams cannot tell the two apart; a loader
    // that flips every image vertically gives the upload one of them.
    std::array<int, 6> mirrored = {0, 1, 2, 3, 4, 5};
    std::array<int, 6> mirroredOrientation = {1, 1, 1, 1, 1, 1};
    // The upload breaks the seams and a placement restores them: uploadedCost is at least
    // kMisplacedRatio times bestCost and above it by at least kMisplacedMargin.
    bool misplaced = false;
};

inline constexpr double kMisplacedRatio = 2.0, kMisplacedMargin = 0.003;

// `faces` are the six square faces of one size, as uploaded, in target order.
CubeSeamFit fitCubeFaces(const std::array<Image, 6> &faces);

}  // namespace plumb
