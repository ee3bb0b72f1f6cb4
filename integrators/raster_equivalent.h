// `raster-equivalent`: the program's own formula at GL's sub-sample centres: the C++ kernel of
// the course level (materials/programs.h, the twin of the GLSL program) with no mistake. Punctual
// lights exactly (f E NoL, no shadows, no occlusion: glTF applies occlusion to indirect
// light only), image-based lighting by the split-sum approximation evaluated on the very
// tables GL is given (irradianceMap, prefilterMap, brdfLUT) through the same seamless
// bilinear and trilinear lookups (src/env), plus emission. A correct GL program matches
// it to well under 1% (docs/CONVENTIONS.md "The one rule"). The lower course levels have
// their own models (RenderOptions::model): `unlit` (baseColor), `blinn-phong` (the
// phong-normalmap level: albedo (ambientStrength + NoL E) + specularStrength NoH^shininess E
// for the first point light, E = lightColor / d^2) and `mirror`
// (env(reflect(I, normalize(N_interp))) at level 0).
#pragma once

#include "integrators/integrator.h"

namespace plumb {

class RasterEquivalentIntegrator : public Integrator {
  public:
    explicit RasterEquivalentIntegrator(const RenderOptions &o) : ssaa_(o.ssaa), model_(o.model) {}
    std::string toString() const override;
    bool needsIblTables() const override { return true; }
    Film render(const RenderContext &ctx, const RenderOptions &options,
                RenderStats &stats) const override;

  private:
    int ssaa_;
    ShadingModel model_;
};

}  // namespace plumb
