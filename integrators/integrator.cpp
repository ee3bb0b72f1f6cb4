#include "integrators/integrator.h"

#include <algorithm>

#include "core/error.h"
#include "env/ibl_tables.h"

#include "integrators/aov.h"
#include "integrators/local.h"
#include "integrators/path.h"
#include "integrators/raster_equivalent.h"

namespace plumb {

FrameInputs frameInputs(const RenderContext &ctx, const ShadeInputs &inputs) {
    return frameInputs(ctx.scene, ctx.tables, ctx.tables ? ctx.tables->prefilter.levels() : 0,
                       inputs);
}

const char *shadingModelName(ShadingModel m) {
    switch (m) {
        case ShadingModel::BlinnPhong:
            return "blinn-phong";
        case ShadingModel::Unlit:
            return "unlit";
        case ShadingModel::Mirror:
            return "mirror";
        default:
            return "pbr";
    }
}

std::optional<ShadingModel> parseShadingModel(const std::string &name) {
    for (ShadingModel m :
         {ShadingModel::Pbr, ShadingModel::BlinnPhong, ShadingModel::Unlit, ShadingModel::Mirror})
        if (name == shadingModelName(m)) return m;
    return std::nullopt;
}

namespace {

// The fields of ShadeInputs by their names, in shadeInputNames() order.
bool ShadeInputs::*const kInputFields[] = {
    &ShadeInputs::punctualLights,   &ShadeInputs::diffuseIBL,
    &ShadeInputs::specularIBL,      &ShadeInputs::emission,
    &ShadeInputs::baseColorTexture, &ShadeInputs::metallicRoughnessTexture,
    &ShadeInputs::normalTexture,    &ShadeInputs::occlusionTexture,
    &ShadeInputs::emissiveTexture};

}  // namespace

std::vector<std::string> shadeInputNames() {
    return {"lights",        "diffuse-ibl",      "specular-ibl",
            "emission",      "colorTexture",     "metallicRoughnessTexture",
            "normalTexture", "occlusionTexture", "emissiveTexture"};
}

std::string formatShadeInputs(const ShadeInputs &in) {
    const std::vector<std::string> names = shadeInputNames();
    std::string s;
    for (size_t i = 0; i < names.size(); ++i)
        if (in.*kInputFields[i]) s += (s.empty() ? "" : ",") + names[i];
    return s.empty() ? "none" : s;
}

ShadeInputs parseShadeInputs(const std::string &list, const std::string &what) {
    const std::vector<std::string> names = shadeInputNames();
    ShadeInputs in;
    if (list == "all") return in;
    for (bool ShadeInputs::*f : kInputFields) in.*f = false;
    if (list == "none") return in;
    size_t start = 0;
    while (start <= list.size()) {
        const size_t end = std::min(list.find(',', start), list.size());
        const std::string name = list.substr(start, end - start);
        const auto it = std::find(names.begin(), names.end(), name);
        if (it == names.end()) {
            std::string known;
            for (const std::string &n : names) known += (known.empty() ? "" : ", ") + n;
            throw InputError(what,
                             "unknown input '" + name + "' (known: all, none, " + known + ")");
        }
        in.*kInputFields[it - names.begin()] = true;
        start = end + 1;
    }
    return in;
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
