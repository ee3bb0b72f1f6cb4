#include "diagnose/unused_inputs.h"

#include <string>

namespace plumb::diagnose_detail {

std::vector<Finding> unusedInputs(const Scene &scene, const ProgramReading &reading) {
    std::vector<Finding> out;
    const ShadeInputs &in = reading.options.inputs;
    const ShadingModel model = reading.options.model;
    auto count = [&](auto pred) {
        int n = 0;
        for (const Material &m : scene.materials) n += pred(m) ? 1 : 0;
        return n;
    };
    const int materials = int(scene.materials.size());
    auto add = [&](const std::string &what, const std::string &why) {
        Finding f;
        f.id = "unused-input";
        f.detail = what;
        f.stage = mistakeStageName(MistakeStage::Input);
        f.evidence = why;
        out.push_back(f);
    };
    auto texture = [&](bool read, TextureRef Material::*slot, const char *uniform) {
        const int n = count([&](const Material &m) { return (m.*slot).valid(); });
        if (!read && n > 0)
            add(uniform, std::to_string(n) + " of " + std::to_string(materials) +
                             " materials have a " + uniform +
                             " but the program does not sample it: the reference leaves it "
                             "out too, so its absence is not scored as a wrong formula");
    };
    if (!scene.lights.empty() && !reading.needs.lights && model != ShadingModel::Unlit)
        add("lights", "the scene has " + std::to_string(scene.lights.size()) +
                          " punctual light(s) but the program reads no light uniform");
    const bool envStructured = scene.environment.kind != Environment::Kind::Constant;
    if (envStructured && !reading.needs.ibl && model == ShadingModel::Pbr)
        add("environment",
            "the scene has an environment map but the program reads neither "
            "irradianceMap, prefilterMap, brdfLUT nor skybox: no image-based "
            "lighting");
    if (model == ShadingModel::Pbr) {
        if (reading.needs.ibl && !in.diffuseIBL && in.specularIBL)
            add("irradianceMap",
                "the program reads the specular tables but not "
                "irradianceMap: no diffuse image-based lighting");
        // Emission the program does not read is emissive-missing (missingEmission).
        texture(in.metallicRoughnessTexture, &Material::metallicRoughnessTexture,
                "metallicRoughnessTexture");
        texture(in.occlusionTexture, &Material::occlusionTexture, "occlusionTexture");
        texture(in.emissiveTexture, &Material::emissiveTexture, "emissiveTexture");
    }
    if (model != ShadingModel::Mirror) {
        texture(in.baseColorTexture, &Material::baseColorTexture, "colorTexture");
        texture(in.normalTexture, &Material::normalTexture, "normalTexture");
    }
    return out;
}

}  // namespace plumb::diagnose_detail
