#include "capture/scene_export.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <glm/glm.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

#include "image/image_io.h"
#include "raster/glsl_tokens.h"

namespace plumb {

namespace fs = std::filesystem;

std::optional<std::vector<uint32_t>> readIndices(const std::string &blob, const std::string &type,
                                                 long long count, long long offset,
                                                 std::string *reason) {
    const size_t size = type == "GL_UNSIGNED_INT"     ? 4
                        : type == "GL_UNSIGNED_SHORT" ? 2
                        : type == "GL_UNSIGNED_BYTE"  ? 1
                                                      : 0;
    if (size == 0) return *reason = "index type " + type + " is not one plumb reads", std::nullopt;
    if (count < 0 || offset < 0 || size_t(offset) + size_t(count) * size > blob.size())
        return *reason = "the element buffer holds " + std::to_string(blob.size()) +
                         " bytes, fewer than the draw reads",
               std::nullopt;
    std::vector<uint32_t> out(static_cast<size_t>(count));
    for (size_t i = 0; i < out.size(); ++i) {
        uint32_t v = 0;
        std::memcpy(&v, blob.data() + offset + i * size,
                    size);  // little-endian, as x86 and ARM store it
        out[i] = v;
    }
    return out;
}

namespace {

// The vertex shader's inputs: name -> explicit location (-1 when none).
std::map<std::string, int> vertexInputs(const std::string &source) {
    const std::vector<GlslToken> t = tokenizeGlsl(source);
    const auto at = [&](size_t i) {
        return i < t.size() ? tokenText(source, t[i]) : std::string();
    };
    std::map<std::string, int> out;
    int location = -1;
    for (size_t i = 0; i < t.size(); ++i) {
        const std::string w = at(i);
        if (w == "layout" && at(i + 1) == "(") {
            size_t j = i + 2;
            for (; j < t.size() && at(j) != ")"; ++j)
                if (at(j) == "location" && at(j + 1) == "=")
                    location = std::atoi(at(j + 2).c_str());
            i = j;
            continue;
        }
        if ((w == "in" || w == "attribute") && i + 2 < t.size() && at(i + 2) != "{") {
            out[at(i + 2)] = location;
            i += 2;
        }
        if (w == ";") location = -1;
    }
    return out;
}

// The attribute of each role: the contract's locations (docs/CONTRACT.md: 0 position,
// 1 normal, 2 tangent, 3 uv0), else the words of the names.
std::map<std::string, std::string> attributeRoles(const std::string &vertexSource) {
    std::map<std::string, std::string> roles;
    const std::map<std::string, int> inputs = vertexInputs(vertexSource);
    static const char *kByLocation[4] = {"position", "normal", "tangent", "uv"};
    for (const auto &[name, location] : inputs)
        if (location >= 0 && location < 4) roles[kByLocation[location]] = name;
    for (const auto &[name, location] : inputs) {
        const std::string n = lowerCase(name);
        const auto claim = [&](const char *role) {
            if (!roles.count(role)) roles[role] = name;
        };
        if (location >= 0) continue;
        if (n.find("pos") != std::string::npos)
            claim("position");
        else if (n.find("normal") != std::string::npos)
            claim("normal");
        else if (n.find("tangent") != std::string::npos)
            claim("tangent");
        else if (n.find("uv") != std::string::npos || n.find("tex") != std::string::npos)
            claim("uv");
    }
    return roles;
}

// The program's uniform for contract name `contract` of GLSL type `type`: the bindings file's
// name, the contract's own, then a declared one whose name holds every word of one of `words`.
std::string uniformFor(const CapturedDraw &d, const std::map<std::string, std::string> &bindings,
                       const std::string &contract, const std::string &type,
                       const std::vector<std::vector<std::string>> &words) {
    const auto declared = [&](const std::string &name) {
        for (const UniformDeclaration &u : d.declarations)
            if (u.name == name && u.type == type && d.dump.uniform(name)) return true;
        return false;
    };
    if (const auto b = bindings.find(contract); b != bindings.end() && declared(b->second))
        return b->second;
    if (declared(contract)) return contract;
    for (const std::vector<std::string> &all : words)
        for (const UniformDeclaration &u : d.declarations) {
            if (u.type != type || !d.dump.uniform(u.name)) continue;
            const std::string n = lowerCase(u.name);
            if (std::all_of(all.begin(), all.end(),
                            [&](const std::string &w) { return n.find(w) != std::string::npos; }))
                return u.name;
        }
    return "";
}

std::optional<glm::dmat4> mat4(const CapturedDraw &d, const std::string &name) {
    return name.empty() ? std::nullopt : uniformMat4(*d.dump.uniform(name));
}

std::optional<glm::dvec3> vec3(const CapturedDraw &d, const std::string &name) {
    if (name.empty()) return std::nullopt;
    const std::vector<double> f = uniformNumbers(*d.dump.uniform(name));
    if (f.size() != 3) return std::nullopt;
    return glm::dvec3(f[0], f[1], f[2]);
}

nlohmann::json array3(glm::dvec3 v) {
    return {v.x, v.y, v.z};
}

// The role a sampler plays, as app_findings judges it.
SamplerRole roleOf(const CapturedDraw &d, const UniformDeclaration &u,
                   const std::map<std::string, std::string> &bindings) {
    return samplerRole(u.name, u.type, d.fragmentSource + "\n" + d.vertexSource, bindings);
}

}  // namespace

DrawScene exportDrawScene(const CapturedDraw &d, const std::map<std::string, std::string> &bindings,
                          const std::optional<std::vector<uint32_t>> &indices,
                          const std::optional<std::array<Image, 6>> &sky, const std::string &dir) {
    DrawScene out;
    const auto fail = [&](const std::string &why) {
        out.reason = why;
        return out;
    };
    if (d.call.text("mode") != "GL_TRIANGLES")
        return fail("it draws " + d.call.text("mode") + ", not GL_TRIANGLES");
    // The mesh.
    const std::map<std::string, std::string> roles = attributeRoles(d.vertexSource);
    if (!roles.count("position")) return fail("no vertex input of the vertex shader is a position");
    if (!d.dump.buffers.contains("vertices") || !d.dump.buffers["vertices"].is_array())
        return fail("the state dump holds no vertex buffer");
    const nlohmann::json &vertices = d.dump.buffers["vertices"];
    std::vector<uint32_t> index;
    if (indices)
        index = *indices;
    else
        for (long long i = 0; i < d.call.integer("count", 0); ++i)
            index.push_back(uint32_t(d.call.integer("first", 0) + i));
    if (index.empty() || index.size() % 3)
        return fail("it draws " + std::to_string(index.size()) + " indices, not whole triangles");
    const uint32_t maxIndex = *std::max_element(index.begin(), index.end());
    const uint32_t base = indices ? 0 : uint32_t(d.call.integer("first", 0));
    if (maxIndex - base >= vertices.size())
        return fail("the dump holds " + std::to_string(vertices.size()) +
                    " vertices, the draw reads index " + std::to_string(maxIndex));
    const auto attribute = [&](const std::string &role, size_t n,
                               uint32_t i) -> std::optional<std::vector<float>> {
        const auto r = roles.find(role);
        if (r == roles.end()) return std::nullopt;
        const nlohmann::json &v = vertices[i - base];
        if (!v.contains(r->second)) return std::nullopt;
        std::vector<double> f = uniformNumbers(v[r->second]);
        if (f.size() < n) return std::nullopt;
        return std::vector<float>(f.begin(), f.begin() + ptrdiff_t(n));
    };
    const uint32_t used = maxIndex - base + 1;
    std::string bin;
    const auto append = [&](const std::vector<float> &f) {
        bin.append(reinterpret_cast<const char *>(f.data()), f.size() * 4);
    };
    nlohmann::json accessors = nlohmann::json::array(), views = nlohmann::json::array(), attributes;
    const auto addStream = [&](const std::string &role, const char *gltfName, size_t n,
                               const char *type) {
        if (!attribute(role, n, base)) return;
        const size_t offset = bin.size();
        glm::vec3 lo(INFINITY), hi(-INFINITY);
        for (uint32_t i = base; i < base + used; ++i) {
            const std::vector<float> f = attribute(role, n, i).value_or(std::vector<float>(n, 0.f));
            append(f);
            if (n == 3)
                lo = glm::min(lo, glm::make_vec3(f.data())),
                hi = glm::max(hi, glm::make_vec3(f.data()));
        }
        views.push_back(
            {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bin.size() - offset}});
        nlohmann::json a = {{"bufferView", views.size() - 1},
                            {"componentType", 5126},
                            {"count", used},
                            {"type", type}};
        if (std::string(gltfName) == "POSITION")
            a["min"] = {lo.x, lo.y, lo.z}, a["max"] = {hi.x, hi.y, hi.z};
        accessors.push_back(a);
        attributes[gltfName] = accessors.size() - 1;
    };
    addStream("position", "POSITION", 3, "VEC3");
    addStream("normal", "NORMAL", 3, "VEC3");
    addStream("tangent", "TANGENT", 4, "VEC4");
    addStream("uv", "TEXCOORD_0", 2, "VEC2");
    if (!attributes.contains("NORMAL")) return fail("no vertex input is a normal");
    {
        const size_t offset = bin.size();
        for (uint32_t i : index) {
            const uint32_t local = i - base;
            bin.append(reinterpret_cast<const char *>(&local), 4);
        }
        views.push_back(
            {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bin.size() - offset}});
        accessors.push_back({{"bufferView", views.size() - 1},
                             {"componentType", 5125},
                             {"count", index.size()},
                             {"type", "SCALAR"}});
    }
    // The transforms.
    const std::string modelName = uniformFor(d, bindings, "model", "mat4", {{"model"}, {"world"}});
    const std::string viewName = uniformFor(d, bindings, "view", "mat4", {{"view"}, {"camera"}});
    const std::string projName =
        uniformFor(d, bindings, "projection", "mat4", {{"proj"}, {"persp"}});
    const std::optional<glm::dmat4> model = mat4(d, modelName), view = mat4(d, viewName),
                                    proj = mat4(d, projName);
    if (!view || !proj)
        return fail(
            "no view and projection matrices found among the uniforms (name them in the bindings "
            "file: \"view\", \"projection\")");
    const glm::dmat4 m = model.value_or(glm::dmat4(1.0));
    if (std::fabs(glm::determinant(m)) < 1e-12)
        return fail("the model matrix " + modelName + " is not invertible");
    const glm::dmat4 &p = *proj;
    // A symmetric perspective (glm::perspective, gluPerspective): p[2][3] = -1, no skew.
    if (std::fabs(p[2][3] + 1.0) > 1e-6 || std::fabs(p[3][3]) > 1e-6 || std::fabs(p[2][0]) > 1e-6 ||
        std::fabs(p[2][1]) > 1e-6)
        return fail("the projection " + projName + " is not a symmetric perspective");
    const DumpImage *fb = d.dump.colourBuffer();
    if (!fb) return fail("the dump holds no colour buffer");
    out.width = fb->width, out.height = fb->height;
    const double aspect = p[1][1] / p[0][0];
    if (std::fabs(aspect - double(out.width) / out.height) > 0.01 * aspect)
        return fail("the projection's aspect (" + std::to_string(aspect) +
                    ") is not the framebuffer's");
    const glm::dmat4 cameraToWorld = glm::inverse(*view);
    const glm::dvec3 eye(cameraToWorld[3]), forward = -glm::dvec3(cameraToWorld[2]),
                                            up(cameraToWorld[1]);
    const double yfov = 2.0 * std::atan(1.0 / p[1][1]);
    const double znear = p[3][2] / (p[2][2] - 1.0), zfar = p[3][2] / (p[2][2] + 1.0);
    // The textures.
    fs::create_directories(dir);
    nlohmann::json images = nlohmann::json::array(), textures = nlohmann::json::array(),
                   material = {{"name", "captured"}};
    material["pbrMetallicRoughness"] = {{"metallicFactor", 0.0}, {"roughnessFactor", 0.5}};
    for (const UniformDeclaration &u : d.declarations) {
        if (u.type != "sampler2D" || !d.dump.uniform(u.name) ||
            !d.dump.uniform(u.name)->is_number())
            continue;
        const SamplerRole role = roleOf(d, u, bindings);
        const char *slot = role == SamplerRole::Colour   ? "baseColorTexture"
                           : role == SamplerRole::Normal ? "normalTexture"
                                                         : nullptr;
        if (!slot) continue;
        const DumpImage *img =
            d.dump.texture(d.dump.uniform(u.name)->get<int>(), "GL_TEXTURE_2D", 0);
        if (!img) continue;
        const std::string file = std::string(slot) + ".png";
        writeImage8(dir + "/" + file, img->decode(u.name));
        images.push_back({{"uri", file}});
        textures.push_back({{"source", images.size() - 1}});
        if (role == SamplerRole::Colour)
            material["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", textures.size() - 1}};
        else
            material["normalTexture"] = {{"index", textures.size() - 1}};
    }
    // The glTF (2.0 section 3.7: one mesh, one node holding the model matrix).
    std::ofstream(dir + "/mesh.bin", std::ios::binary) << bin;
    nlohmann::json node = {{"mesh", 0}, {"name", "draw " + std::to_string(d.call.number)}};
    node["matrix"] = nlohmann::json::array();
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) node["matrix"].push_back(m[c][r]);
    nlohmann::json gltf = {
        {"asset", {{"version", "2.0"}, {"generator", "plumb capture"}}},
        {"scene", 0},
        {"scenes", {{{"nodes", {0}}}}},
        {"nodes", {node}},
        {"meshes",
         {{{"primitives",
            {{{"attributes", attributes}, {"indices", accessors.size() - 1}, {"material", 0}}}}}}},
        {"materials", {material}},
        {"buffers", {{{"uri", "mesh.bin"}, {"byteLength", bin.size()}}}},
        {"bufferViews", views},
        {"accessors", accessors}};
    if (!images.empty()) gltf["images"] = images, gltf["textures"] = textures;
    std::ofstream(dir + "/mesh.gltf") << gltf.dump(1) << "\n";
    // The scene: camera, light, environment, image size.
    nlohmann::json scene = {{"description", "draw call " + std::to_string(d.call.number) +
                                                " of a captured frame, rebuilt by plumb capture"},
                            {"gltf", "mesh.gltf"},
                            {"camera",
                             {{"position", array3(eye)},
                              {"target", array3(eye + forward)},
                              {"up", array3(up)},
                              {"yfovDeg", yfov * 180.0 / M_PI},
                              {"znear", znear},
                              {"zfar", zfar}}},
                            {"image", {{"width", out.width}, {"height", out.height}}},
                            {"profile", "learnopengl"}};
    const std::string lightPos =
        uniformFor(d, bindings, "lightPosition", "vec3", {{"light", "pos"}, {"lamp", "pos"}});
    const std::string lightCol =
        uniformFor(d, bindings, "lightColor", "vec3", {{"light", "col"}, {"lamp", "col"}});
    if (const auto lp = vec3(d, lightPos)) {
        const glm::dvec3 colour = vec3(d, lightCol).value_or(glm::dvec3(1.0));
        const double intensity = std::max({colour.x, colour.y, colour.z});
        scene["lights"] = {{{"type", "point"},
                            {"position", array3(*lp)},
                            {"color", array3(intensity > 0 ? colour / intensity : glm::dvec3(1.0))},
                            {"intensity", intensity}}};
    }
    if (sky) {
        static const char *kNames[6] = {"px", "nx", "py", "ny", "pz", "nz"};
        nlohmann::json faces = nlohmann::json::array();
        for (int f = 0; f < 6; ++f) {
            const std::string file = std::string("sky-") + kNames[f] + ".png";
            writeImage8(dir + "/" + file, (*sky)[size_t(f)]);
            faces.push_back(file);
        }
        scene["environment"] = {{"cubemap", faces}};
    } else {
        scene["environment"] = {{"constant", {0, 0, 0}}};
    }
    out.scene = dir + "/scene.json";
    std::ofstream(out.scene) << scene.dump(2) << "\n";
    out.vert = dir + "/shader.vert";
    out.frag = dir + "/shader.frag";
    std::ofstream(out.vert) << d.vertexSource;
    std::ofstream(out.frag) << d.fragmentSource;
    out.uniformsUsed = "model = " + (modelName.empty() ? std::string("identity") : modelName) +
                       ", view = " + viewName + ", projection = " + projName +
                       (lightPos.empty() ? "" : ", light = " + lightPos) +
                       (lightCol.empty() ? "" : ", light colour = " + lightCol);
    out.ok = true;
    return out;
}

}  // namespace plumb
