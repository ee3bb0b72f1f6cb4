#include "integrators/integrator.h"

#include "integrators/aov.h"
#include "integrators/local.h"
#include "integrators/path.h"
#include "integrators/raster_equivalent.h"

namespace plumb {

SurfaceParams surfaceParams(const ShadingPoint &sp) {
    SurfaceParams p;
    p.baseColor = sp.baseColor;
    p.metallic = sp.metallic;
    p.perceptualRoughness = sp.perceptualRoughness;
    p.specularFactor = sp.specularFactor;
    return p;
}

const char *shadingModelName(ShadingModel m) {
    switch (m) {
        case ShadingModel::BlinnPhong: return "blinn-phong";
        case ShadingModel::Unlit: return "unlit";
        case ShadingModel::Mirror: return "mirror";
        default: return "pbr";
    }
}

std::vector<std::string> integratorNames() {
    return {"path", "local", "raster-equivalent", "aov"};
}

std::unique_ptr<Integrator> makeIntegrator(const std::string &name, const RenderOptions &o) {
    if (name == "path") return std::make_unique<PathIntegrator>(o);
    if (name == "local") return std::make_unique<LocalIntegrator>(o);
    if (name == "raster-equivalent") return std::make_unique<RasterEquivalentIntegrator>(o);
    if (name == "aov") return std::make_unique<AovIntegrator>(o);
    return nullptr;
}

}  // namespace plumb
