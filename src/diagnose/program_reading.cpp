#include "diagnose/program_reading.h"

#include <algorithm>

#include "core/warnings.h"
#include "raster/egl_context.h"
#include "raster/gl_program.h"
#include "raster/shader_contract.h"

namespace plumb {

bool ProgramReading::reads_(const std::string &name) const {
    return std::find(reads.begin(), reads.end(), name) != reads.end();
}

namespace {

std::string glslPathOf(const std::string &file) {
    return materialsDir() + "/glsl/" + file;
}

}  // namespace

// docs/CONTRACT.md "The reference shades with exactly the inputs the program reads".
ProgramReading readProgram(const GlContext &gl, const RasterOptions &raster, bool modelGiven,
                           ShadingModel model) {
    gl.makeCurrent();
    ProgramReading r;
    std::string vert = raster.vertPath, frag = raster.fragPath;
    if (frag.empty()) {
        vert = glslPathOf("surface.vert");
        frag = glslPathOf(raster.shader + ".frag");
    }
    GlProgram program(vert, frag);
    Warnings quiet;  // renderRaster warns about the same program
    const ProgramInterface pi = checkProgramInterface(program, frag, raster.bindings, quiet);
    r.reads = pi.reads;
    r.programName = program.name();
    auto has = [&](const char *n) { return r.reads_(n); };
    ProbeNeeds &n = r.needs;
    n.lights = has("lightPosition") || has("lightColor") || has("lightCount") ||
               has("lightPositions") || has("lightColors");
    n.irradiance = has("irradianceMap");
    n.reflections = has("prefilterMap") || has("skybox");
    n.prefilter = has("prefilterMap");
    n.normalTexture = has("normalTexture");
    n.specularFactor = has("specularFactor");
    n.packedTextures = has("metallicRoughnessTexture") || has("occlusionTexture");
    n.ibl = has("irradianceMap") || has("prefilterMap") || has("brdfLUT") || has("skybox");

    RenderOptions &ro = r.options;
    if (modelGiven) {
        ro.model = model;
    } else if (has("irradianceMap") || has("prefilterMap") || has("brdfLUT") ||
               has("metallicFactor") || has("roughnessFactor") || has("metallicRoughnessTexture")) {
        ro.model = ShadingModel::Pbr;
    } else if (has("skybox")) {
        ro.model = ShadingModel::Mirror;
    } else if (n.lights) {
        ro.model = ShadingModel::BlinnPhong;
    } else {
        ro.model = ShadingModel::Unlit;
    }
    ShadeInputs &in = ro.inputs;
    in.punctualLights = n.lights;
    in.diffuseIBL = has("irradianceMap");
    in.specularIBL = has("prefilterMap");
    in.emission = has("emissiveFactor") || has("emissiveTexture");
    in.baseColorTexture = has("colorTexture");
    in.metallicRoughnessTexture = has("metallicRoughnessTexture");
    in.normalTexture = has("normalTexture");
    in.occlusionTexture = has("occlusionTexture");
    in.emissiveTexture = has("emissiveTexture");
    ro.ssaa = std::max(1, raster.ssaa);
    return r;
}

std::string readsLine(const ProgramReading &r) {
    const ShadeInputs &in = r.options.inputs;
    std::string s = std::string(shadingModelName(r.options.model)) + " model;";
    auto add = [&](bool b, const char *what) {
        if (b) s += std::string(" ") + what;
    };
    if (r.options.model == ShadingModel::Pbr) {
        add(in.punctualLights, "lights");
        add(in.diffuseIBL, "diffuse-IBL");
        add(in.specularIBL, "specular-IBL");
        add(in.emission, "emission");
    }
    add(in.baseColorTexture, "colorTexture");
    add(in.metallicRoughnessTexture, "metallicRoughnessTexture");
    add(in.normalTexture, "normalTexture");
    add(in.occlusionTexture, "occlusionTexture");
    add(in.emissiveTexture, "emissiveTexture");
    return s;
}

}  // namespace plumb
