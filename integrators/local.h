// `local`: the camera hit only, with no occlusion: the exact integral of f L cos over the
// environment and the lights, i.e. what a perfect shadowless rasterizer would show.
// Punctual lights are exact (f E NoL); the environment integral over the shading normal's
// hemisphere is estimated with `spp` samples per sub-sample, MIS between environment and
// BRDF sampling (power heuristic), no visibility; a mirror's delta lobe is exact
// (deltaLobeWeight x L(reflect(-v, n))). Occlusion textures multiply the environment
// terms only (glTF 2.0 section 3.9.3). When the program reads only one environment table,
// only that lobe is integrated (irradianceMap: kD baseColor / pi; prefilterMap: F D V).
// GL minus `local` shows bugs plus the split-sum error.
#pragma once

#include "integrators/integrator.h"

namespace plumb {

class LocalIntegrator : public Integrator {
  public:
    explicit LocalIntegrator(const RenderOptions &o) : spp_(o.spp), ssaa_(o.ssaa) {}
    std::string toString() const override;
    bool needsEnvSampler() const override { return true; }
    Film render(const RenderContext &ctx, const RenderOptions &options,
                RenderStats &stats) const override;

  private:
    int spp_, ssaa_;
};

}  // namespace plumb
