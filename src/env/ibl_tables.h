// The split-sum image-based-lighting tables of docs/CONVENTIONS.md "Image-based lighting:
// the tables", computed on the CPU (Karis 2013, "Real Shading in Unreal Engine 4", section
// "Image Based Lighting"), cached on disk, and sampled the way GL samples them.
//
//   irradianceMap  cube, 32^2 faces, one level: texel = (1/pi) int L(l) max(n.l, 0) dl at the
//                  texel's centre direction n (a white environment gives 1).
//   prefilterMap   cube, base = min(256, environment size), 5 levels, level i has faces
//                  base >> i and roughness r = i / 4 (alpha = r^2); texel =
//                  int L D NoL dl / int D NoL dl with n = v = r (Karis's assumption),
//                  l = reflect(-v, h), D = D_GGX; level 0 is the environment itself,
//                  resampled to the base size (box halving, then seamless bilinear).
//   brdfLUT        512 x 512, RG float: texel (i, j) at NoV = (i + 0.5) / 512 and
//                  perceptualRoughness = (j + 0.5) / 512; R = A (the scale on F0),
//                  G = B (the bias), with the profile's Smith term (ibl_tables.cpp).
//
// Radiance and intensity. The tables are built on the cube map's radiance WITHOUT the
// environment's `intensity` (and a Kind::Constant environment's tables hold its `constant`
// colour, again without intensity): every table is linear in L, so callers multiply the
// sampled irradiance and prefiltered values by Environment::intensity. The cache key
// therefore does not include intensity either.
//
// LUT axis mapping (written here at the producer; the GL consumer is the harness's upload):
// Image row j of brdfLut is roughness (j + 0.5) / 512, column i is NoV (i + 0.5) / 512; plumb
// uploads Image row 0 as GL row 0 (t = 0) of this 2D texture, so GL samples it with
// texture(brdfLUT, vec2(NoV, roughness)) exactly as LearnOpenGL's shaders do. In the EXR
// files (cache and --write-tables) file row 0, the top row, is roughness 0.
//
// Accuracy (measured by tests/ibl_tables_test.cpp against independent brute force and the
// tools/brdf_lut_quadrature tables; figures in ibl_tables.cpp): irradiance and prefilter
// texels to 0.1% relative, brdfLUT to 1e-4 absolute.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <string>

#include "env/cubemap.h"
#include "env/environment.h"
#include "image/image.h"
#include "materials/profile.h"

namespace plumb {

class Warnings;

// Bump when a table's definition, method or file layout changes: old cache files then miss.
inline constexpr int kIblTablesVersion = 1;
// The table parameters of docs/CONVENTIONS.md "Image-based lighting: the tables" (course
// shaders hard-code MAX_REFLECTION_LOD = 4.0).
inline constexpr int kIrradianceSize = 32;
inline constexpr int kPrefilterBaseSize = 256;
inline constexpr int kPrefilterLevels = 5;
inline constexpr float kPrefilterMaxLod = 4.f;

// The prefiltered cube's mip level for a perceptual roughness: level i of `levels` holds
// roughness i / (levels - 1), so lod = roughness (levels - 1), from the table's own level
// count (a table of other than kPrefilterLevels levels, shrunk in tests or given with
// --prefilter, keeps the mapping). GL twin: `roughness * prefilterMaxLod`, the uniform
// set to levels - 1 (raster_renderer.cpp setFrameUniforms); prefilterRoughness inverts it.
inline float prefilterLod(float perceptualRoughness, int levels) {
    return perceptualRoughness * float(levels > 1 ? levels - 1 : 0);
}
inline constexpr int kBrdfLutSize = 512;

struct IblOptions {
    std::string cacheDir;          // "" = defaultIblCacheDir()
    bool useCache = true;          // read and write the cache
    bool quiet = false;            // no progress bar
    Warnings *warnings = nullptr;  // where cache warnings go (stderr when null)
    // Table parameters (docs/CONVENTIONS.md's values; tests shrink them).
    int irradianceSize = kIrradianceSize;
    int prefilterBaseSize = kPrefilterBaseSize;  // capped at the environment's face size
    int prefilterLevels = kPrefilterLevels;
    int brdfLutSize = kBrdfLutSize;
};

struct IblTables {
    Profile profile = Profile::LearnOpenGL;  // the LUT's profile (the cubes do not depend on it)
    Cubemap irradiance;                      // one level
    Cubemap prefilter;                       // prefilterLevels levels
    Image brdfLut;                           // RG, rows = roughness (see the file comment)
    // Which tables came from the cache (for logs and tests).
    bool irradianceFromCache = false, prefilterFromCache = false, brdfLutFromCache = false;
};

// All three tables for `env` and `profile`, from the cache when a valid entry exists, else
// computed (multithreaded) and written to the cache. A Kind::Constant environment gets tables
// filled with its constant colour (exact: a constant L gives L in both cubes), at small sizes,
// so callers need no special case. A cache file that cannot be read, or that does not match
// its key, size or levels, is recomputed with a warning; a cache folder that cannot be
// written only warns.
IblTables buildIblTables(const Environment &env, Profile profile, const IblOptions &opt = {});

// Variants of the tables as a precompute mistake of materials/mistakes.h computes them
// (src/diagnose/precompute_findings.cpp names the mistake a user's table matches); the
// defaults are docs/CONVENTIONS.md's tables, bit for bit.
enum class PrefilterWeighting {
    NoL,         // int L D NoL dl / int D NoL dl (Karis 2013; docs/CONVENTIONS.md)
    Unweighted,  // int L D dl / int D dl over NoL > 0: prefilter-weighting-wrong (samples
                 // h ~ D NoH averaged without their NoL weight)
};
enum class LutSmith {
    Profile,  // the profile's Smith term (learnopengl: Schlick-GGX, k = alpha / 2; gltf: V)
    KDirect,  // Schlick-GGX with the punctual k = (r + 1)^2 / 8, either profile:
              // lut-uses-k-direct
};

// The tables' computations, uncached. `env` is the radiance (level 0 is used; its mip levels
// are ignored).
Cubemap computeIrradianceMap(const Cubemap &env, int size = kIrradianceSize, bool quiet = true);
Cubemap computePrefilterMap(const Cubemap &env, int baseSize = kPrefilterBaseSize,
                            int levels = kPrefilterLevels, bool quiet = true,
                            PrefilterWeighting weighting = PrefilterWeighting::NoL);
Image computeBrdfLut(Profile profile, int size = kBrdfLutSize, bool quiet = true,
                     LutSmith smith = LutSmith::Profile);

// One texel of each table, for tests and tools: the irradiance (1/pi) int L max(n.l, 0) dl
// at unit direction n, and the prefiltered radiance at unit direction r for perceptual
// roughness `roughness` in (0, 1]. Both use the same quadrature as the tables (below) but
// build its moment tree on every call: slow, for a handful of directions.
glm::vec3 irradianceAt(const Cubemap &env, glm::vec3 n);
glm::vec3 prefilteredAt(const Cubemap &env, glm::vec3 r, float roughness);
// (A, B) of the LUT at one (NoV, perceptualRoughness), NoV in (0, 1].
glm::vec2 brdfLutAt(Profile profile, float NoV, float roughness);

// ---- Sampling the tables as GL does (docs/CONVENTIONS.md: raster-equivalent reads these) -------

// irradianceMap: GL_LINEAR, seamless, level 0.
glm::vec3 sampleIrradiance(const IblTables &t, glm::vec3 n);
// prefilterMap: GL_LINEAR_MIPMAP_LINEAR at lod = roughness x 4 (textureLod(prefilterMap, R,
// roughness * MAX_REFLECTION_LOD)), clamped to the last level.
glm::vec3 samplePrefilter(const IblTables &t, glm::vec3 r, float roughness);
// brdfLUT: GL_LINEAR with CLAMP_TO_EDGE at (s, t) = (NoV, roughness): u = NoV * W - 0.5,
// v = roughness * H - 0.5, texel indices clamped to the table. Returns (A, B).
glm::vec2 sampleBrdfLut(const Image &lut, float NoV, float roughness);

// ---- Files ----------------------------------------------------------------------------------

// $PLUMB_CACHE_DIR, else $XDG_CACHE_HOME/plumb, else $HOME/.cache/plumb.
std::string defaultIblCacheDir();

// Writes the tables as EXR into `dir` (created if missing), for `plumb render --write-tables`:
// irradiance.exr (layers px nx py ny pz nz, GL face order, channels R G B), prefilter_<i>.exr
// for each level i (the same layers), brdf_lut_<profile>.exr (channels R G, file row 0 =
// roughness 0). Throws InputError naming the path when it cannot write.
void writeIblTables(const IblTables &t, const std::string &dir);

// The hash of a cube map's level-0 content (face size and every face texel), the cache key's
// environment part.
uint64_t hashCubemapContent(const Cubemap &env);

}  // namespace plumb
