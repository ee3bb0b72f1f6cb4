// The integrators (docs/CONVENTIONS.md "Image-based lighting: what each integrator computes"):
//   path               full light transport, the ground truth
//   local              the camera hit only, no occlusion: the exact integral of f L cos
//   raster-equivalent  the program's own formula: split-sum IBL on the tables, exact lights
//   aov                the layers both renderers write (normals, uv, per-term BRDF values)
// The comparison integrators (local, raster-equivalent, aov) shade GL's k x k sub-sample
// centres without jitter; only `path` jitters.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "integrators/film.h"
#include "integrators/shading_point.h"
#include "materials/brdf.h"
#include "materials/programs.h"
#include "scene/camera.h"
#include "scene/frame_inputs.h"

namespace plumb {

class EmbreeScene;
class EnvSampler;
struct IblTables;

// The shading model a comparison integrator evaluates (ShadingModel, materials/programs.h):
// the course's levels. `path` and `local` are always the PBR profile.
const char *shadingModelName(ShadingModel m);
// The model named `name` (shadingModelName's names); nullopt for another name.
std::optional<ShadingModel> parseShadingModel(const std::string &name);

// ShadeInputs as text (`plumb render --inputs`, `plumb check`): a comma-separated list of
// the inputs used, from lights, diffuse-ibl, specular-ibl, emission, colorTexture,
// metallicRoughnessTexture, normalTexture, occlusionTexture, emissiveTexture ("all" = every
// one, "none" = none of them).
std::vector<std::string> shadeInputNames();
std::string formatShadeInputs(const ShadeInputs &in);
// Throws InputError naming `what` (the option) and the allowed names for an unknown name.
ShadeInputs parseShadeInputs(const std::string &list, const std::string &what);

struct RenderOptions {
    int spp = 64;  // path: samples per pixel; local: environment samples per sub-sample
    uint64_t seed = 0;
    int maxDepth = 8;  // path: bounces (1 = direct light only)
    int ssaa = 4;      // comparison integrators: k for GL's k x k sub-samples
    Crop crop;
    ShadeInputs inputs;                      // what shading uses (comparison integrators)
    ShadingModel model = ShadingModel::Pbr;  // raster-equivalent's model
    bool quiet = false;
};

struct RenderStats {
    double seconds = 0;
    uint64_t cameraSamples = 0;  // one per camera path, background hits included
    uint64_t rays = 0;           // closest-hit + shadow rays
    uint64_t nanSamples = 0;     // NaN or Inf samples, dropped (never written)
};

// What an integrator reads. tables and envSampler are built by the caller when the
// integrator asks for them (needsIblTables / needsEnvSampler).
struct RenderContext {
    const Scene &scene;
    const Camera &camera;
    const EmbreeScene &accel;
    const EnvSampler *envSampler = nullptr;
    const IblTables *tables = nullptr;
};

class Integrator {
  public:
    virtual ~Integrator() = default;
    // One line: name and settings (docs/CODE_STYLE.md 11).
    virtual std::string toString() const = 0;
    virtual bool needsIblTables() const { return false; }
    virtual bool needsEnvSampler() const { return false; }
    // Renders the options' crop of the image into a film of the camera's size.
    virtual Film render(const RenderContext &ctx, const RenderOptions &options,
                        RenderStats &stats) const = 0;
};

// The frame a program reading `inputs` sees in `ctx` (its tables' own prefilter levels).
FrameInputs frameInputs(const RenderContext &ctx, const ShadeInputs &inputs);

// GL's k x k sub-sample centres of pixel (x, y), docs/CONVENTIONS.md "Pixels and samples":
// (x + (a + 0.5) / k, y + (b + 0.5) / k), a, b in [0, k).
inline glm::vec2 subsampleCentre(int x, int y, int a, int b, int k) {
    return {float(x) + (float(a) + 0.5f) / float(k), float(y) + (float(b) + 0.5f) / float(k)};
}

// Calls fn(subsampleCentre(x, y, a, b, k)) for pixel (x, y)'s k x k sub-samples, row b
// outer, column a inner, or fn(centre, j) with j = b k + a, the sub-sample's index in that
// order. The order is part of the results: sums over sub-samples accumulate in it, and j
// numbers random streams and buffers.
template <class Fn>
void forEachSubsample(int x, int y, int k, Fn &&fn) {
    for (int b = 0; b < k; ++b)
        for (int a = 0; a < k; ++a) {
            const glm::vec2 f = subsampleCentre(x, y, a, b, k);
            if constexpr (std::is_invocable_v<Fn &, glm::vec2, int>)
                fn(f, b * k + a);
            else
                fn(f);
        }
}

// "path", "local", "raster-equivalent" or "aov"; null for an unknown name.
std::unique_ptr<Integrator> makeIntegrator(const std::string &name, const RenderOptions &o);
std::vector<std::string> integratorNames();

}  // namespace plumb
