// The diagnosis's probes (docs/DIAGNOSIS.md "Diagnosis", step 2): the user's program run on
// controlled inputs, the same inputs given to the reference. Each probe is the user's
// scene (its geometry and camera) with the environment, the lights or the materials
// replaced; probes are chosen to fit what the program reads.
//
//   scene        the scene as given
//   lights       environment black, the scene's punctual lights (or one light above the
//                camera when the scene has none): the direct-light terms alone
//   linear-env   radiance L(d) = 0.5 + 0.5 d per channel (RGB = XYZ), white rough
//   dielectric
//                materials (specularFactor 0 where the program reads it): a Lambertian
//                surface then shows its shading normal as a colour, E(n) = 0.5 + n / 3
//                (the cosine-weighted mean of a linear function over the hemisphere),
//                which decodes back to the normal the program used: n = 3 (c - 0.5)
//   tilt-u/v     linear-env with every normal map replaced by one texel tilted along +U
//   or
//                +V (tangent-space (0.5, 0, 0.866) and (0, 0.5, 0.866)): the frame's
//                handedness, green channel and remap show as the wrong decoded tilt
//   stereo-1..6  photometric stereo: environment black, white rough materials, one point
//                light each, 35 degrees off the view axis at six azimuths, far (six scene
//                radii) with E = 1 at the scene's centre; stereo_fit.cpp fits
//                c_k = g . (E_k l_k) + a per pixel (robustly: lights below the horizon
//                and one highlight dropped), n = g / |g| (Woodham 1980, with an ambient
//                term for Blinn-Phong's)
//   face-cube    an environment whose faces have distinct colours, graded along s and t,
//                and mirror-like metals: a remapped cube lookup shows the wrong face
//   white        constant environment of radiance 1 (the furnace): energy and scale terms
//   tangent-frame  linear-env (without IBL: the lights on white rough materials) with every
//                normal map one texel tilted 30 degrees along +U+V and every tangent skewed
//                31 degrees towards its normal and mirrored (T -> -T, w -> -w, as on a
//                mirrored UV island): the reference's Gram-Schmidt frame with B = w cross(N,
//                T) is the scene's with T negated and B kept; a frame not re-orthogonalised
//                or a handedness ignored is not, whatever the scene's own tangents are
//   half-rough-metal  the scene's environment, lights off, every material a white metal of
//                roughness 0.5: the prefilter lod's forms differ there (roughness 0 and 1
//                hide most of them)
//   orm          the scene's lights and environment, every material's metallic-roughness and
//                occlusion textures replaced by one packed texture whose R, G and B vary
//                independently over uv (factors 1): a value read from the wrong channel
//                shows, whether or not the scene has packed textures
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace plumb {

// What the program reads, in the terms the probes need (from its active uniforms).
struct ProbeNeeds {
    bool lights = false;       // any light uniform
    bool irradiance = false;   // irradianceMap
    bool reflections = false;  // prefilterMap or skybox
    bool prefilter = false;    // prefilterMap
    bool normalTexture = false;
    bool specularFactor = false;
    bool packedTextures = false;  // metallicRoughnessTexture or occlusionTexture
    bool ibl = false;             // any environment table
};

struct Probe {
    std::string name;             // "scene", "lights", ...
    std::string description;      // one line for the report
    Scene scene;                  // the probe's scene (geometry and camera are the user's)
    bool decodesNormals = false;  // linear-env family with specularFactor 0: n = 3 (c - 0.5)
    bool stereo = false;          // one of the photometric-stereo set (scene.lights[0])
    bool coarse = false;          // may be measured on a coarser pixel grid (kProbeMinSize)
};

// The coarse probes are measured on every s-th pixel of the user's image in x and y, the
// largest s that keeps at least this many of them across the image's short side (s = 1 up to
// twice this size): docs/PERFORMANCE.md "Probe resolution".
inline constexpr int kProbeMinSize = 96;
inline int probeStride(int width, int height) {
    return std::max(1, std::min(width, height) / kProbeMinSize);
}

// The probes for a program that reads `needs`, on `scene` (copied into each).
std::vector<Probe> makeProbes(const Scene &scene, const ProbeNeeds &needs);

// The normal a linear-env probe's colour decodes to (unit; zero when undecodable).
glm::vec3 decodeLinearEnvNormal(glm::vec3 color);

}  // namespace plumb
