// `aov`: the layers both renderers write (docs/CONVENTIONS.md "Layers both renderers write"), at
// pixel centres (GL's layer pass is 1x; ids are never averaged). A difference between the
// two renderers is traced to the first layer where they part.
//   N.X/Y/Z shading normal (world)   Ng.X/Y/Z geometric normal   T.X/Y/Z/W tangent, w
//   uv.U/V   baseColor.R/G/B   metallic.Y   roughness.Y   occlusion.Y
//   depth.Z  view-space distance along -Z (+inf for the background)
//   objectId.Y, materialId.Y (-1 for the background)
//   frontFacing.Y 1 on a front face, 0 on a back face (double-sided materials; single-sided
//   back faces are never hit), NaN for the background
//   brdf.D.Y, brdf.G.Y (learnopengl) or brdf.V.Y (gltf), brdf.F.R/G/B, brdf.kD.R/G/B for
//   the first punctual light (0 without one)
//   ibl.irradiance.R/G/B, ibl.prefiltered.R/G/B, ibl.dfg.A/B, ibl.lod.Y at
//   l = reflect(-v, n), from the shared tables
// The beauty layer holds baseColor (what the unlit-texture level shows), A = coverage.
#pragma once

#include "integrators/integrator.h"

namespace plumb {

class AovIntegrator : public Integrator {
  public:
    explicit AovIntegrator(const RenderOptions &) {}
    std::string toString() const override {
        return "aov (pixel centres, the layers of docs/CONVENTIONS.md)";
    }
    bool needsIblTables() const override { return true; }
    Film render(const RenderContext &ctx, const RenderOptions &options,
                RenderStats &stats) const override;
};

}  // namespace plumb
