#include "scene/scene_file.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/input_file.h"
#include "core/memory_budget.h"
#include "env/env_loader.h"
#include "image/image_io.h"
#include "scene/camera.h"
#include "scene/gltf_loader.h"
#include "scene/procedural.h"
#include "scene/strict_json.h"

namespace plumb {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

constexpr float kPi = 3.14159265358979323846f;
constexpr double kFloatMax = 3.4028234663852886e38;  // FLT_MAX

// Reads one JSON object of the scene file, naming the key path in every error
// ("objects[1].material.roughness"), and rejecting keys it was not asked about.
class Reader {
  public:
    Reader(const std::string &file, const json &j, std::string path)
        : file_(file), j_(j), path_(std::move(path)) {
        if (!j_.is_object()) fail("must be an object");
    }

    [[noreturn]] void fail(const std::string &what) const {
        throw InputError(file_,
                         (path_.empty() ? std::string("scene") : "'" + path_ + "'") + " " + what);
    }
    [[noreturn]] void failKey(const std::string &key, const std::string &what) const {
        throw InputError(file_, "'" + keyPath(key) + "' " + what);
    }
    std::string keyPath(const std::string &key) const {
        return path_.empty() ? key : path_ + "." + key;
    }

    bool has(const std::string &key) {
        known_.insert(key);
        return j_.contains(key);
    }
    const json &raw(const std::string &key) {
        known_.insert(key);
        return j_.at(key);
    }

    float number(const std::string &key, float def, float lo = -INFINITY, float hi = INFINITY) {
        if (!has(key)) return def;
        const json &v = j_.at(key);
        if (!v.is_number()) failKey(key, "must be a number, got " + typeName(v));
        // Checked as a double: a double beyond the float range (1e39) would convert to
        // Inf (undefined behaviour in C++), not to a value the range check sees.
        const double d = v.get<double>();
        if (!std::isfinite(d) || d < lo || d > hi || std::abs(d) > kFloatMax)
            failKey(key, "is " + v.dump() + ", allowed " + range(lo, hi));
        return float(d);
    }
    int integer(const std::string &key, int def, int lo, int hi) {
        if (!has(key)) return def;
        const json &v = j_.at(key);
        if (!v.is_number_integer()) failKey(key, "must be an integer, got " + typeName(v));
        long long i = v.get<long long>();
        if (i < lo || i > hi)
            failKey(key, "is " + v.dump() + ", allowed " + std::to_string(lo) + " to " +
                             std::to_string(hi));
        return int(i);
    }
    bool boolean(const std::string &key, bool def) {
        if (!has(key)) return def;
        const json &v = j_.at(key);
        if (!v.is_boolean()) failKey(key, "must be true or false, got " + typeName(v));
        return v.get<bool>();
    }
    std::string string(const std::string &key, const std::string &def) {
        if (!has(key)) return def;
        const json &v = j_.at(key);
        if (!v.is_string()) failKey(key, "must be a string, got " + typeName(v));
        return v.get<std::string>();
    }
    std::string choice(const std::string &key, const std::string &def,
                       const std::vector<std::string> &allowed) {
        std::string s = string(key, def);
        for (const std::string &a : allowed)
            if (s == a) return s;
        std::string list;
        for (const std::string &a : allowed) list += (list.empty() ? "" : ", ") + a;
        failKey(key, "is \"" + s + "\", allowed: " + list);
    }
    std::vector<float> numbers(const std::string &key, std::vector<size_t> sizes) {
        const json &v = j_.at(key);
        bool sizeOk = false;
        for (size_t s : sizes) sizeOk |= v.is_array() && v.size() == s;
        if (!sizeOk) {
            std::string want;
            for (size_t s : sizes) want += (want.empty() ? "" : " or ") + std::to_string(s);
            failKey(key, "must be an array of " + want + " numbers, got " + v.dump());
        }
        std::vector<float> out;
        for (const json &e : v) {
            if (!e.is_number()) failKey(key, "must hold numbers only, got " + v.dump());
            const double d = e.get<double>();
            if (!std::isfinite(d) || std::abs(d) > kFloatMax)
                failKey(key, "holds " + e.dump() + ", beyond the float range (3.4e38)");
            out.push_back(float(d));
        }
        return out;
    }
    glm::vec3 vec3(const std::string &key, glm::vec3 def) {
        if (!has(key)) return def;
        auto v = numbers(key, {3});
        return {v[0], v[1], v[2]};
    }
    glm::vec2 vec2(const std::string &key, glm::vec2 def) {
        if (!has(key)) return def;
        auto v = numbers(key, {2});
        return {v[0], v[1]};
    }
    // A file path relative to the scene file; it must exist.
    std::string file(const std::string &key) {
        std::string rel = string(key, "");
        return resolve(key, rel);
    }
    std::string resolve(const std::string &key, const std::string &rel) {
        if (rel.empty()) failKey(key, "must name a file");
        fs::path p =
            fs::path(rel).is_absolute() ? fs::path(rel) : fs::path(file_).parent_path() / rel;
        std::error_code ec;
        if (!fs::exists(p, ec)) failKey(key, "names " + p.string() + ", which does not exist");
        // Only regular files are read (core/input_file.h): a FIFO would block forever.
        const std::string problem = regularFileProblem(p.string(), "a file");
        if (!problem.empty()) failKey(key, "names " + p.string() + ", which " + problem);
        return p.lexically_normal().string();
    }

    // Rejects any key that no accessor asked about, naming it and the known ones.
    void finish() const {
        for (auto it = j_.begin(); it != j_.end(); ++it) {
            if (known_.count(it.key())) continue;
            std::string list;
            for (const std::string &k : known_) list += (list.empty() ? "" : ", ") + k;
            throw InputError(file_,
                             "unknown key '" + keyPath(it.key()) + "' (known here: " + list + ")");
        }
    }

    const std::string &file() const { return file_; }
    const std::string &path() const { return path_; }

  private:
    static std::string typeName(const json &v) {
        return std::string(v.type_name()) + " " + v.dump();
    }
    static std::string range(float lo, float hi) {
        std::ostringstream s;
        if (std::isinf(lo) && std::isinf(hi))
            s << "any finite number";
        else if (std::isinf(hi))
            s << ">= " << lo;
        else if (std::isinf(lo))
            s << "<= " << hi;
        else
            s << lo << " to " << hi;
        return s.str();
    }

    const std::string &file_;
    const json &j_;
    std::string path_;
    std::set<std::string> known_;
};

bool finite(glm::vec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
bool finite(const glm::mat3 &m) {
    return finite(m[0]) && finite(m[1]) && finite(m[2]);
}
bool finite(const glm::mat4 &m) {
    for (int c = 0; c < 4; ++c)
        for (int k = 0; k < 4; ++k)
            if (!std::isfinite(m[c][k])) return false;
    return true;
}

// World-space bounds of `mesh` under `model`.
Bounds meshBounds(const Mesh &mesh, const glm::mat4 &model) {
    Bounds b;
    for (const glm::vec3 &p : mesh.positions) b.extend(glm::vec3(model * glm::vec4(p, 1.f)));
    return b;
}

// `key` (rings, cells) would make a mesh of `bytes`: held to the memory budget.
void checkMeshBudget(Reader &r, const std::string &key, int value, uint64_t bytes) {
    const std::string over = overMemoryBudget(bytes);
    if (!over.empty()) r.failKey(key, "is " + std::to_string(value) + ": the mesh " + over);
}

int addTexture(Scene &scene, Reader &r, const std::string &key, TextureEncoding encoding,
               Wrap wrap) {
    if (!r.has(key)) return -1;
    std::string path = r.file(key);
    // A file used again with the same encoding is one texture (the default scene's
    // checker serves two materials).
    for (size_t i = 0; i < scene.textures.size(); ++i)
        if (scene.textures[i].name == path && scene.textures[i].encoding == encoding &&
            scene.textures[i].wrapS == wrap)
            return int(i);
    int bits = 8;
    scene.inputFiles.push_back(path);
    Image stored = readImage(path, &bits);
    if (encoding == TextureEncoding::Srgb && isFloatImageFile(path, bits)) {
        // A float file holds linear values already: decoding it as sRGB would be wrong.
        scene.warnings.add(r.file() + ": '" + r.keyPath(key) +
                           "' is a float image, read as "
                           "linear colour (not sRGB-decoded)");
        encoding = TextureEncoding::Linear;
    }
    Texture t;
    try {
        t = makeTexture(path, stored, bits, encoding);
    } catch (const std::bad_alloc &) {
        throw InputError(path, "out of memory while loading (texture " +
                                   std::to_string(stored.width) + "x" +
                                   std::to_string(stored.height) + " as RGBA float, " +
                                   formatBytes(saturatingProduct(
                                       {uint64_t(stored.width), uint64_t(stored.height), 16})) +
                                   " a copy)");
    }
    t.wrapS = t.wrapT = wrap;
    scene.textures.push_back(std::move(t));
    return int(scene.textures.size()) - 1;
}

Material readMaterial(Scene &scene, Reader &r, const std::string &defaultName) {
    Material m;
    m.name = r.string("name", defaultName);
    if (r.has("baseColor")) {
        auto c = r.numbers("baseColor", {3, 4});
        m.baseColorFactor = glm::vec4(c[0], c[1], c[2], c.size() == 4 ? c[3] : 1.f);
    }
    m.metallicFactor = r.number("metallic", 1.f, 0.f, 1.f);
    m.roughnessFactor = r.number("roughness", 1.f, 0.f, 1.f);
    m.specularFactor = r.number("specularFactor", 1.f, 0.f, 1.f);
    m.emissiveFactor = r.vec3("emissive", glm::vec3(0.f));
    m.emissiveStrength = r.number("emissiveStrength", 1.f, 0.f);
    if (!finite(m.emissiveFactor * m.emissiveStrength))
        r.failKey("emissiveStrength", "times 'emissive' is beyond the float range");
    m.normalScale = r.number("normalScale", 1.f);
    m.occlusionStrength = r.number("occlusionStrength", 1.f, 0.f, 1.f);
    m.doubleSided = r.boolean("doubleSided", false);
    std::string mode = r.choice("alphaMode", "OPAQUE", {"OPAQUE", "MASK", "BLEND"});
    m.alphaMode = mode == "MASK"    ? AlphaMode::Mask
                  : mode == "BLEND" ? AlphaMode::Blend
                                    : AlphaMode::Opaque;
    if (m.alphaMode == AlphaMode::Blend)
        scene.warnings.add(r.file() + ": '" + r.path() +
                           ".alphaMode' BLEND is rendered as OPAQUE by both renderers");
    m.alphaCutoff = r.number("alphaCutoff", 0.5f, 0.f, 1.f);
    std::string wrap = r.choice("wrap", "repeat", {"repeat", "clamp", "mirror"});
    Wrap w = wrap == "clamp"    ? Wrap::ClampToEdge
             : wrap == "mirror" ? Wrap::MirroredRepeat
                                : Wrap::Repeat;
    const TextureEncoding srgb = TextureEncoding::Srgb, linear = TextureEncoding::Linear;
    m.baseColorTexture.texture = addTexture(scene, r, "baseColorTexture", srgb, w);
    m.emissiveTexture.texture = addTexture(scene, r, "emissiveTexture", srgb, w);
    m.normalTexture.texture = addTexture(scene, r, "normalTexture", linear, w);
    m.metallicRoughnessTexture.texture =
        addTexture(scene, r, "metallicRoughnessTexture", linear, w);
    m.occlusionTexture.texture = addTexture(scene, r, "occlusionTexture", linear, w);
    r.finish();
    return m;
}

void readObject(Scene &scene, Reader &r, int index) {
    const std::string shape = r.choice("shape", "", {"sphere", "plane"});
    const std::string name = r.string("name", "objects[" + std::to_string(index) + "]");
    glm::vec3 center = r.vec3("center", glm::vec3(0.f));
    glm::vec3 scale = r.vec3("scale", glm::vec3(1.f));
    if (scale.x == 0.f || scale.y == 0.f || scale.z == 0.f)
        r.failKey("scale", "must not have a zero component (the object would be flat)");
    Mesh mesh;
    if (shape == "sphere") {
        float radius = r.number("radius", 1.f, 1e-9f);
        int rings = r.integer("rings", 128, 4, 4096);
        checkMeshBudget(r, "rings", rings, sphereBytes(rings));
        mesh = makeSphere(radius, rings);
    } else {
        glm::vec3 normal = r.vec3("normal", glm::vec3(0.f, 1.f, 0.f));
        if (glm::length(normal) < 1e-12f) r.failKey("normal", "must not be zero");
        glm::vec2 size = r.vec2("size", glm::vec2(1.f));
        if (size.x <= 0.f || size.y <= 0.f) r.failKey("size", "must be positive");
        int cells = r.integer("cells", 16, 1, 4096);
        checkMeshBudget(r, "cells", cells, planeBytes(cells));
        glm::vec2 uvScale = r.vec2("uvScale", glm::vec2(1.f));
        mesh = makePlane(normal, size, cells, uvScale);
    }
    mesh.name = name;
    Material material;
    material.name = name;
    if (r.has("material")) {
        Reader mr(r.file(), r.raw("material"), r.keyPath("material"));
        material = readMaterial(scene, mr, name);
    }
    r.finish();
    scene.materials.push_back(material);
    mesh.material = int(scene.materials.size()) - 1;
    scene.meshes.push_back(std::move(mesh));
    Instance inst;
    inst.mesh = int(scene.meshes.size()) - 1;
    inst.model = glm::scale(glm::translate(glm::mat4(1.f), center), scale);
    inst.normalMatrix = glm::transpose(glm::inverse(glm::mat3(inst.model)));
    // Finite inputs can still make non-finite geometry: a scale of 1e-39 has no float
    // inverse, a radius of 1e38 times a scale of 10 overflows.
    if (!finite(inst.model) || !finite(inst.normalMatrix))
        r.fail("has a transform (center, scale) whose model or normal matrix is not finite");
    const Bounds b = meshBounds(scene.meshes.back(), inst.model);
    if (!finite(b.lo) || !finite(b.hi))
        r.fail("reaches beyond the float range (radius, size and scale multiply)");
    inst.node = name;
    inst.objectId = int(scene.instances.size());
    scene.instances.push_back(inst);
}

void readEnvironment(Scene &scene, Reader &r) {
    int kinds = int(r.has("cubemap")) + int(r.has("equirect")) + int(r.has("constant"));
    if (kinds != 1)
        r.fail(
            "must have exactly one of \"cubemap\" (6 files), \"equirect\" (a file) or "
            "\"constant\" ([r, g, b])");
    const int resolution = r.integer("resolution", 0, 0, 16384);
    if (resolution > 0) {
        const std::string over = overMemoryBudget(cubemapBytes(resolution));
        if (!over.empty())
            r.failKey("resolution", "is " + std::to_string(resolution) +
                                        ": the cube map (6 RGB float faces with mips) " + over);
    }
    // NaN, Inf and negative texels are an error unless the scene asks for them to be
    // clamped (env_loader.h), so that a broken HDR is never smoothed over silently.
    const bool clamp = r.boolean("clamp", false);
    if (clamp && r.has("constant"))
        r.failKey("clamp",
                  "applies to image environments (cubemap, equirect), not to a "
                  "constant");
    if (r.has("cubemap")) {
        const json &faces = r.raw("cubemap");
        if (!faces.is_array() || faces.size() != 6)
            r.failKey("cubemap",
                      "must list 6 files: right, left, top, bottom, front, back "
                      "(+X -X +Y -Y +Z -Z)");
        std::array<std::string, 6> files;
        for (int i = 0; i < 6; ++i) {
            if (!faces[i].is_string())
                r.failKey("cubemap", "entry " + std::to_string(i) + " must be a file name");
            files[i] = r.resolve("cubemap[" + std::to_string(i) + "]", faces[i].get<std::string>());
        }
        scene.environment = loadCubemapEnvironment(files, resolution, clamp, &scene.warnings);
    } else if (r.has("equirect")) {
        scene.environment =
            loadEquirectEnvironment(r.file("equirect"), resolution, clamp, &scene.warnings);
    } else {
        scene.environment = Environment();
        scene.environment.kind = Environment::Kind::Constant;
        scene.environment.constant = r.vec3("constant", glm::vec3(1.f));
        if (glm::any(glm::lessThan(scene.environment.constant, glm::vec3(0.f))))
            r.failKey("constant", "must not be negative");
    }
    scene.environment.intensity = r.number("intensity", 1.f, 0.f);
    for (const std::string &f : scene.environment.sources) scene.inputFiles.push_back(f);
    r.finish();
}

Light readLight(Scene &scene, Reader &r, int index) {
    Light l;
    std::string type = r.choice("type", "point", {"point", "directional", "spot"});
    l.type = type == "directional" ? Light::Type::Directional
             : type == "spot"      ? Light::Type::Spot
                                   : Light::Type::Point;
    l.name = r.string("name", "lights[" + std::to_string(index) + "]");
    l.color = r.vec3("color", glm::vec3(1.f));
    l.intensity = r.number("intensity", 1.f, 0.f);
    if (!finite(l.color * l.intensity))
        r.failKey("intensity", "times 'color' is beyond the float range");
    if (l.type != Light::Type::Directional) l.position = r.vec3("position", glm::vec3(0.f));
    if (l.type != Light::Type::Point) {
        if (!r.has("direction")) r.fail("needs \"direction\" (the way the light travels)");
        glm::vec3 d = r.vec3("direction", glm::vec3(0.f, 0.f, -1.f));
        if (glm::length(d) < 1e-12f) r.failKey("direction", "must not be zero");
        l.direction = glm::normalize(d);
    }
    if (l.type == Light::Type::Spot) {
        l.outerConeAngle = r.number("outerConeAngle", kPi / 4.f, 0.f, kPi / 2.f);
        l.innerConeAngle = r.number("innerConeAngle", 0.f, 0.f, l.outerConeAngle);
    }
    if (r.has("range")) {
        l.range = r.number("range", 0.f, 0.f);
        scene.warnings.add(r.file() + ": '" + r.path() +
                           ".range' is ignored by both renderers (docs/CONVENTIONS.md \"Lights\")");
    }
    r.finish();
    return l;
}

void readCamera(Scene &scene, Reader &r, bool &fromGltf, int &gltfIndex) {
    if (r.has("gltfCamera")) {
        gltfIndex = r.integer("gltfCamera", 0, 0, 1 << 20);
        fromGltf = true;
        r.finish();
        return;
    }
    CameraDesc &c = scene.camera;
    c.source = "scene file";
    glm::vec3 pos = r.vec3("position", glm::vec3(0.f, 0.f, 5.f));
    glm::vec3 target = r.vec3("target", glm::vec3(0.f));
    glm::vec3 up = r.vec3("up", glm::vec3(0.f, 1.f, 0.f));
    if (glm::length(target - pos) < 1e-12f) r.failKey("target", "must differ from position");
    if (glm::length(glm::cross(target - pos, up)) < 1e-9f * glm::length(target - pos))
        r.failKey("up", "must not be parallel to the view direction");
    if (!finite(target - pos))
        r.failKey("target", "is too far from 'position' (their difference overflows a float)");
    c.cameraToWorld = glm::inverse(glm::lookAt(pos, target, up));
    if (!finite(c.cameraToWorld))
        r.fail("gives a camera matrix that is not finite (position, target and up)");
    c.yfov = r.number("yfovDeg", 40.f, 1e-3f, 179.f) * kPi / 180.f;
    // 0 (the default) means derived from the scene bounds (CameraDesc); given, a plane
    // must be in front of the camera and the far plane beyond the near one.
    if (r.has("znear") && r.number("znear", 0.f) <= 0.f)
        r.failKey("znear", "is " + r.raw("znear").dump() +
                               "; the near plane must be in front of the camera (> 0)");
    if (r.has("zfar") && r.number("zfar", 0.f) <= 0.f)
        r.failKey("zfar", "is " + r.raw("zfar").dump() + "; the far plane must be > 0");
    c.znear = r.number("znear", 0.f, 0.f);
    c.zfar = r.number("zfar", 0.f, 0.f);
    if (c.znear > 0.f && c.zfar > 0.f && c.znear >= c.zfar)
        r.failKey("znear", "is " + r.raw("znear").dump() + ", not below 'zfar' (" +
                               r.raw("zfar").dump() + "); the near plane must be nearer");
    r.finish();
}

void applyMaterialOverride(Scene &scene, const Material &m) {
    for (Material &dst : scene.materials) {
        std::string name = dst.name;
        dst = m;
        dst.name = name + " (overridden)";
    }
}

// The scene file's text, read whole: a regular file (core/input_file.h) held to the memory
// budget.
std::string readText(const std::string &path) {
    std::error_code ec;
    const uint64_t size = fs::file_size(path, ec);
    if (!ec) checkMemoryBudget(path, "the scene file of " + formatBytes(size), size);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, "cannot open");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw InputError(path, "cannot read");
    return text.str();
}

// The default camera, framed on the scene's bounds. Bounds too large for float arithmetic
// (an extent over about 1e19 overflows the radius) are an InputError, not a camera at
// infinity.
CameraDesc framedCamera(const Scene &scene, const std::string &path) {
    CameraDesc c = frameBounds(scene.worldBounds(), scene.camera.yfov, scene.width, scene.height);
    if (!finite(c.cameraToWorld))
        throw InputError(path,
                         "the scene is too large to frame a camera on (its bounds "
                         "overflow float arithmetic); give a \"camera\" in a scene file");
    return c;
}

Scene loadSceneFile(const std::string &path) {
    checkRegularFile(path, "a scene file");
    Scene scene;
    scene.inputFiles.push_back(path);
    scene.file = path;
    std::string ext = fs::path(path).extension().string();
    for (char &ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    if (ext == ".gltf" || ext == ".glb") {
        // A glTF given directly is a scene with every setting at its default.
        loadGltf(path, scene);
        scene.camera = framedCamera(scene, path);
        return scene;
    }

    // Duplicate keys and numbers beyond a double are errors here, not last-wins or a bare
    // library message (strict_json.h).
    const json j = parseStrictJson(path, readText(path));
    Reader r(path, j, "");
    r.string("description", "");
    if (r.has("gltf")) {
        const json &g = r.raw("gltf");
        std::vector<std::string> files;
        if (g.is_string()) {
            files.push_back(r.resolve("gltf", g.get<std::string>()));
        } else if (g.is_array()) {
            for (size_t i = 0; i < g.size(); ++i) {
                if (!g[i].is_string()) r.failKey("gltf", "must hold file names");
                files.push_back(
                    r.resolve("gltf[" + std::to_string(i) + "]", g[i].get<std::string>()));
            }
        } else {
            r.failKey("gltf", "must be a file name or a list of them");
        }
        for (const std::string &f : files) loadGltf(f, scene);
    }
    if (r.has("objects")) {
        const json &objs = r.raw("objects");
        if (!objs.is_array()) r.failKey("objects", "must be an array");
        for (size_t i = 0; i < objs.size(); ++i) {
            Reader o(path, objs[i], "objects[" + std::to_string(i) + "]");
            readObject(scene, o, int(i));
        }
    }
    if (r.has("materialOverride")) {
        Reader mr(path, r.raw("materialOverride"), "materialOverride");
        applyMaterialOverride(scene, readMaterial(scene, mr, "materialOverride"));
    }
    if (r.has("environment")) {
        Reader er(path, r.raw("environment"), "environment");
        readEnvironment(scene, er);
    }
    if (r.has("lights")) {
        const json &ls = r.raw("lights");
        if (!ls.is_array()) r.failKey("lights", "must be an array");
        for (size_t i = 0; i < ls.size(); ++i) {
            Reader lr(path, ls[i], "lights[" + std::to_string(i) + "]");
            scene.lights.push_back(readLight(scene, lr, int(i)));
        }
    }
    if (r.has("image")) {
        Reader ir(path, r.raw("image"), "image");
        scene.width = ir.integer("width", 512, 1, 16384);
        scene.height = ir.integer("height", 512, 1, 16384);
        ir.finish();
    }
    std::string profile = r.choice("profile", "learnopengl", {"learnopengl", "gltf"});
    scene.profile = *parseProfile(profile);

    bool fromGltf = false;
    int gltfIndex = 0;
    if (r.has("camera")) {
        Reader cr(path, r.raw("camera"), "camera");
        readCamera(scene, cr, fromGltf, gltfIndex);
    } else {
        scene.camera = framedCamera(scene, path);
    }
    if (fromGltf) {
        if (gltfIndex >= int(scene.gltfCameras.size()))
            throw InputError(path, "'camera.gltfCamera' is " + std::to_string(gltfIndex) +
                                       " but the glTF has " +
                                       std::to_string(scene.gltfCameras.size()) + " cameras");
        scene.camera = scene.gltfCameras[gltfIndex];
    }
    r.finish();
    if (scene.instances.empty())
        scene.warnings.add(path + ": the scene has no geometry (only the environment shows)");
    return scene;
}

}  // namespace

Scene loadScene(const std::string &path) {
    // Allocation failures while loading name the scene, never a bare "std::bad_alloc"
    // (images, environments and glTF files name themselves where they fail).
    try {
        return loadSceneFile(path);
    } catch (const std::bad_alloc &) {
        throw InputError(path,
                         "out of memory while loading the scene (the memory budget "
                         "per input is " +
                             formatBytes(memoryBudget()) + "; --memory-limit SIZE lowers it)");
    } catch (const std::length_error &e) {
        throw InputError(path,
                         std::string("out of memory while loading the scene (") + e.what() + ")");
    }
}

}  // namespace plumb
