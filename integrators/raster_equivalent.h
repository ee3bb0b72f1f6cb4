// `raster-equivalent`: the program's own formula at GL's sub-sample centres. Punctual
// lights exactly (f E NoL, no shadows, no occlusion: glTF applies occlusion to indirect
// light only), image-based lighting by the split-sum approximation evaluated on the very
// tables GL is given (irradianceMap, prefilterMap, brdfLUT) through the same seamless
// bilinear and trilinear lookups (src/env), plus emission. A correct GL program matches
// it to well under 1% (DESIGN.md).
#pragma once

#include "integrators/integrator.h"

namespace plumb {

class RasterEquivalentIntegrator : public Integrator {
public:
    explicit RasterEquivalentIntegrator(const RenderOptions &o) : ssaa_(o.ssaa) {}
    std::string toString() const override;
    bool needsIblTables() const override { return true; }
    Film render(const RenderContext &ctx, const RenderOptions &options,
                RenderStats &stats) const override;

    // The colour of one shading point (exposed for the diagnosis and tests).
    static glm::vec3 shade(const RenderContext &ctx, const ShadingPoint &sp, glm::vec3 v,
                           const ShadeInputs &inputs);

private:
    int ssaa_;
};

}  // namespace plumb
