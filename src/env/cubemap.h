// OpenGL's cube map, implemented once for the path tracer, the IBL tables and the tests.
//
// Face selection and face coordinates follow GL 4.6 section 8.13 ("Cube Map Texture
// Selection", Table 8.19) exactly; face order +X -X +Y -Y +Z -Z; t = 0 is the first row
// of the decoded face file (uploaded unflipped). Filtering is GL's seamless filtering
// (GL_TEXTURE_CUBE_MAP_SEAMLESS, section 8.14.2 / 8.13.1): a bilinear footprint that
// leaves a face takes its texels from the adjacent face; at a corner, where one of the
// four texels lies outside both of the face's edges, that texel is the average of the
// three texels that meet at the corner. See docs/CONVENTIONS.md "Cubemaps".
#pragma once

#include <array>
#include <glm/glm.hpp>
#include <vector>

#include "image/image.h"

namespace plumb {

enum CubeFace : int { PosX = 0, NegX = 1, PosY = 2, NegY = 3, PosZ = 4, NegZ = 5 };

struct CubeCoord {
    int face;    // 0..5 in GL order
    float s, t;  // in [0, 1] on the face, t = 0 at the face image's top row
};

// GL 4.6 Table 8.19: the major axis of `dir` picks the face, then
// s = (sc / |ma| + 1) / 2, t = (tc / |ma| + 1) / 2. Ties between axes resolve in the
// order X, Y, Z (as Mesa does). `dir` need not be normalised; it must not be zero.
CubeCoord cubeFaceSelect(glm::vec3 dir);

// The inverse of cubeFaceSelect: the (unnormalised) direction through face coordinate
// (s, t) of `face`, with its major-axis component equal to +-1. s and t may lie outside
// [0, 1] (points on the face's plane beyond its edges).
glm::vec3 cubeDirection(int face, float s, float t);

// Normalised direction through the centre of texel (x, y) of a face of `size` texels.
glm::vec3 cubeTexelDirection(int face, int x, int y, int size);

// Solid angle subtended by texel (x, y) of a face of `size` texels (exact, from the
// area-element formula of a cube face, d omega = dA / (1 + u^2 + v^2)^(3/2)).
double cubeTexelSolidAngle(int x, int y, int size);

// A cube map with a mip chain. Every level holds six square RGB float faces; level 0 has
// `size` texels on a side, level i has max(1, size >> i).
class Cubemap {
  public:
    Cubemap() = default;
    // Takes six RGB (or RGBA, alpha dropped) faces in GL order; all must be square and of
    // one size (the caller checks and names the file when they are not).
    explicit Cubemap(std::array<Image, 6> faces);

    int size() const { return size_; }
    int levels() const { return int(levels_.size()); }
    int levelSize(int level) const;

    // Rebuilds levels 1.. by 2x2 box filtering (what glGenerateMipmap does for
    // power-of-two faces), down to 1x1. Odd sizes halve to floor(n / 2) with an
    // area-weighted box (GL leaves that filter to the implementation).
    void buildMipChain();
    // Replaces the level list (used by the prefiltered IBL table, whose levels are not a
    // box-filtered chain).
    void setLevels(std::vector<std::array<Image, 6>> levels);

    const Image &face(int face, int level = 0) const { return levels_[level][face]; }
    Image &face(int face, int level = 0) { return levels_[level][face]; }
    glm::vec3 texel(int face, int level, int x, int y) const;

    // GL_LINEAR with seamless cube filtering at one level.
    glm::vec3 sampleBilinear(glm::vec3 dir, int level = 0) const;
    // GL_LINEAR_MIPMAP_LINEAR at an explicit lod (textureLod): lod clamped to
    // [0, levels - 1], then a linear blend of the two nearest levels' bilinear samples.
    glm::vec3 sampleTrilinear(glm::vec3 dir, float lod) const;

    // Texel value as the seamless filter sees it for indices that may lie one texel
    // outside the face (x or y in [-1, n]); the building block of sampleBilinear, exposed
    // for the environment sampler's 2x2 footprint and for tests.
    glm::vec3 seamlessTexel(int face, int level, int x, int y) const;

  private:
    int size_ = 0;
    std::vector<std::array<Image, 6>> levels_;
};

}  // namespace plumb
