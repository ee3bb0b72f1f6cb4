// plumb info SCENE: what was loaded, as a person reads it (or as JSON for scripts).
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/command.h"
#include "scene/camera.h"
#include "scene/scene_file.h"

namespace plumb::cli {

namespace {

const char *encodingName(TextureEncoding e) {
    return e == TextureEncoding::Srgb ? "sRGB colour" : "linear data";
}
const char *lightTypeName(Light::Type t) {
    return t == Light::Type::Directional ? "directional"
           : t == Light::Type::Spot      ? "spot"
                                         : "point";
}
const char *envKindName(Environment::Kind k) {
    return k == Environment::Kind::Cubemap    ? "cubemap"
           : k == Environment::Kind::Equirect ? "equirect"
                                              : "constant";
}
const char *wrapName(Wrap w) {
    return w == Wrap::ClampToEdge ? "clamp" : w == Wrap::MirroredRepeat ? "mirror" : "repeat";
}

nlohmann::json toJson(const Scene &s) {
    using nlohmann::json;
    json j;
    j["file"] = s.file;
    j["profile"] = profileName(s.profile);
    j["image"] = {{"width", s.width}, {"height", s.height}};
    j["nodes"] = s.gltfNodeCount;
    j["instances"] = s.instances.size();
    j["meshes"] = s.meshes.size();
    j["triangles"] = s.triangleCount();
    int genN = 0, genT = 0;
    json meshes = json::array();
    for (const Mesh &m : s.meshes) {
        genN += m.generatedNormals;
        genT += m.generatedTangents;
        meshes.push_back({{"name", m.name},
                          {"triangles", m.triangleCount()},
                          {"vertices", m.positions.size()},
                          {"material", m.material},
                          {"generatedNormals", m.generatedNormals},
                          {"generatedTangents", m.generatedTangents},
                          {"hasUVs", m.hasUVs},
                          {"degenerateUVTriangles", m.degenerateUVTriangles}});
    }
    j["meshList"] = meshes;
    j["generatedNormals"] = genN;
    j["generatedTangents"] = genT;
    json mats = json::array();
    auto tex = [&](const TextureRef &t) -> json {
        if (!t.valid()) return nullptr;
        const Texture &x = s.textures[t.texture];
        return {{"name", x.name},
                {"role", encodingName(x.encoding)},
                {"width", x.image->width},
                {"height", x.image->height},
                {"bits", x.bitsPerChannel},
                {"wrap", std::string(wrapName(x.wrapS)) + "/" + wrapName(x.wrapT)}};
    };
    for (const Material &m : s.materials) {
        const glm::vec4 &c = m.baseColorFactor;
        mats.push_back({{"name", m.name},
                        {"baseColorFactor", {c.r, c.g, c.b, c.a}},
                        {"metallic", m.metallicFactor},
                        {"roughness", m.roughnessFactor},
                        {"specularFactor", m.specularFactor},
                        {"emissive", {m.emissiveFactor.r, m.emissiveFactor.g, m.emissiveFactor.b}},
                        {"emissiveStrength", m.emissiveStrength},
                        {"normalScale", m.normalScale},
                        {"occlusionStrength", m.occlusionStrength},
                        {"doubleSided", m.doubleSided},
                        {"alphaMode", m.alphaMode == AlphaMode::Mask    ? "MASK"
                                      : m.alphaMode == AlphaMode::Blend ? "BLEND"
                                                                        : "OPAQUE"},
                        {"alphaCutoff", m.alphaCutoff},
                        {"baseColorTexture", tex(m.baseColorTexture)},
                        {"metallicRoughnessTexture", tex(m.metallicRoughnessTexture)},
                        {"normalTexture", tex(m.normalTexture)},
                        {"occlusionTexture", tex(m.occlusionTexture)},
                        {"emissiveTexture", tex(m.emissiveTexture)}});
    }
    j["materials"] = mats;
    j["textures"] = s.textures.size();
    json lights = json::array();
    for (const Light &l : s.lights)
        lights.push_back({{"name", l.name},
                          {"type", lightTypeName(l.type)},
                          {"color", {l.color.r, l.color.g, l.color.b}},
                          {"intensity", l.intensity},
                          {"position", {l.position.x, l.position.y, l.position.z}},
                          {"direction", {l.direction.x, l.direction.y, l.direction.z}}});
    j["lights"] = lights;
    j["gltfCameras"] = s.gltfCameras.size();
    const Environment &e = s.environment;
    json env = {{"kind", envKindName(e.kind)}, {"intensity", e.intensity}};
    if (e.kind == Environment::Kind::Constant) {
        env["constant"] = {e.constant.r, e.constant.g, e.constant.b};
    } else {
        env["faceSize"] = e.cubemap->size();
        env["levels"] = e.cubemap->levels();
        env["sources"] = e.sources;
        env["sourceSize"] = {e.sourceWidth, e.sourceHeight};
        env["sourceIsSrgb"] = e.sourceIsSrgb;
    }
    j["environment"] = env;
    Bounds b = s.worldBounds();
    if (!b.empty())
        j["bounds"] = {{"min", {b.lo.x, b.lo.y, b.lo.z}}, {"max", {b.hi.x, b.hi.y, b.hi.z}}};
    Camera cam(s.camera, s.width, s.height, b);
    glm::vec3 p = cam.position(), f = cam.forward();
    j["camera"] = {{"source", s.camera.source},  {"position", {p.x, p.y, p.z}},
                   {"forward", {f.x, f.y, f.z}}, {"yfovDeg", cam.yfov() * 180.0 / 3.14159265358979},
                   {"znear", cam.znear()},       {"zfar", cam.zfar()}};
    j["warnings"] = s.warnings.list();
    return j;
}

std::string fmt3(const nlohmann::json &a) {
    std::ostringstream o;
    o.precision(4);
    o << "(" << a[0].get<double>() << ", " << a[1].get<double>() << ", " << a[2].get<double>()
      << ")";
    return o.str();
}

void printText(const nlohmann::json &j) {
    std::printf("scene      %s\n", j["file"].get<std::string>().c_str());
    std::printf("profile    %s, image %dx%d\n", j["profile"].get<std::string>().c_str(),
                j["image"]["width"].get<int>(), j["image"]["height"].get<int>());
    std::printf("geometry   %d glTF nodes, %zu instances of %zu meshes, %zu triangles\n",
                j["nodes"].get<int>(), j["instances"].get<size_t>(), j["meshes"].get<size_t>(),
                j["triangles"].get<size_t>());
    std::printf("           generated normals on %d meshes, tangents on %d meshes\n",
                j["generatedNormals"].get<int>(), j["generatedTangents"].get<int>());
    if (j.contains("bounds"))
        std::printf("bounds     %s to %s\n", fmt3(j["bounds"]["min"]).c_str(),
                    fmt3(j["bounds"]["max"]).c_str());
    std::printf("materials  %zu, textures %zu\n", j["materials"].size(),
                j["textures"].get<size_t>());
    for (const auto &m : j["materials"]) {
        std::printf(
            "  %-24s metallic %.3g roughness %.3g%s%s\n", m["name"].get<std::string>().c_str(),
            m["metallic"].get<double>(), m["roughness"].get<double>(),
            m["doubleSided"].get<bool>() ? " doubleSided" : "",
            m["alphaMode"] != "OPAQUE" ? (" " + m["alphaMode"].get<std::string>()).c_str() : "");
        for (const char *slot : {"baseColorTexture", "metallicRoughnessTexture", "normalTexture",
                                 "occlusionTexture", "emissiveTexture"}) {
            const auto &t = m[slot];
            if (t.is_null()) continue;
            std::printf("    %-25s %s (%dx%d, %d-bit, %s, wrap %s)\n", slot,
                        t["name"].get<std::string>().c_str(), t["width"].get<int>(),
                        t["height"].get<int>(), t["bits"].get<int>(),
                        t["role"].get<std::string>().c_str(), t["wrap"].get<std::string>().c_str());
        }
    }
    std::printf("lights     %zu\n", j["lights"].size());
    for (const auto &l : j["lights"])
        std::printf("  %-24s %s, intensity %g, colour %s\n", l["name"].get<std::string>().c_str(),
                    l["type"].get<std::string>().c_str(), l["intensity"].get<double>(),
                    fmt3(l["color"]).c_str());
    const auto &e = j["environment"];
    if (e["kind"] == "constant")
        std::printf("environment constant %s x %g\n", fmt3(e["constant"]).c_str(),
                    e["intensity"].get<double>());
    else
        std::printf(
            "environment %s, faces %d^2 (%d levels) from %dx%d %s, intensity %g\n",
            e["kind"].get<std::string>().c_str(), e["faceSize"].get<int>(), e["levels"].get<int>(),
            e["sourceSize"][0].get<int>(), e["sourceSize"][1].get<int>(),
            e["sourceIsSrgb"].get<bool>() ? "sRGB" : "linear", e["intensity"].get<double>());
    const auto &c = j["camera"];
    std::printf("camera     %s: at %s looking %s, yfov %.4g deg, near %.4g far %.4g\n",
                c["source"].get<std::string>().c_str(), fmt3(c["position"]).c_str(),
                fmt3(c["forward"]).c_str(), c["yfovDeg"].get<double>(), c["znear"].get<double>(),
                c["zfar"].get<double>());
    std::printf("glTF cameras %zu\n", j["gltfCameras"].get<size_t>());
    std::printf("warnings   %zu\n", j["warnings"].size());
    for (const auto &w : j["warnings"]) std::printf("  %s\n", w.get<std::string>().c_str());
}

}  // namespace

Command registerInfo(CLI::App &app) {
    struct Options {
        std::string scene;
        bool json = false;
    };
    auto opt = std::make_shared<Options>();
    CLI::App *sub = app.add_subcommand("info",
                                       "Print what a scene loads: geometry, "
                                       "materials, textures, lights, camera, warnings");
    sub->add_option("scene", opt->scene, "Scene file (.json) or glTF (.gltf/.glb)")->required();
    sub->add_flag("--json", opt->json, "Print JSON instead of text");
    return {sub, [opt]() {
                Scene scene = loadScene(opt->scene);
                nlohmann::json j = toJson(scene);
                if (opt->json)
                    std::printf("%s\n", j.dump(2).c_str());
                else
                    printText(j);
                return 0;
            }};
}

}  // namespace plumb::cli
