#include "fuzz_targets.h"

#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "env/env_loader.h"
#include "image/image_io.h"
#include "image/texture.h"
#include "raster/shader_contract.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

namespace plumb::fuzz {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void harnessBug(const std::string &what) {
    message(what);
    std::abort();
}

void removeWorkDir();

std::string &workDirStorage() {
    static std::string dir;
    return dir;
}

void removeWorkDir() {
    std::error_code ec;
    if (!workDirStorage().empty()) fs::remove_all(workDirStorage(), ec);
}

// Whether `bytes` name a path under /dev, /proc or /sys, also written with JSON's "\/"
// and "\u002f" or a URI's "%2f" (glTF URIs are percent-decoded): such files can block or
// never end, which is not what is being fuzzed.
bool namesSystemPath(const uint8_t *data, size_t size) {
    std::string s(reinterpret_cast<const char *>(data), size);
    for (char &c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    for (const char *from : {"\\u002f", "%2f", "\\/"}) {
        for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at))
            s.replace(at, std::char_traits<char>::length(from), "/");
    }
    for (const char *sys : {"/dev", "/proc", "/sys"})
        if (s.find(sys) != std::string::npos) return true;
    return false;
}

// Scene JSON the scene target declines: a string holding '/' (any path outside the work
// folder), or a mesh or cube map size over 256 (allowed up to 4096 or 16384, but seconds
// and gigabytes to build: a timeout, not a finding).
bool declineScene(const nlohmann::json &j) {
    if (j.is_string()) return j.get_ref<const std::string &>().find('/') != std::string::npos;
    if (j.is_array()) {
        for (const auto &e : j)
            if (declineScene(e)) return true;
        return false;
    }
    if (!j.is_object()) return false;
    for (auto it = j.begin(); it != j.end(); ++it) {
        if (it.key().find('/') != std::string::npos) return true;
        const bool size = it.key() == "rings" || it.key() == "cells" || it.key() == "resolution";
        if (size && it.value().is_number() && !(it.value().get<double>() <= 256.0)) return true;
        if (declineScene(it.value())) return true;
    }
    return false;
}

// OpenEXR 3.1 (Debian 12) allocates and clears an attribute's declared size before it
// finds the file too short: a 1.6 KB EXR declaring a 2 GiB string makes each read allocate
// 2 GiB and take seconds, then fail with "Unexpected end of file" (upstream, not plumb's
// code: docs/FUZZING.md). Such inputs are declined, so that the fuzzer's time goes to
// plumb. True when `d` is an EXR whose header (any part's) declares an attribute larger
// than the bytes left.
bool exrDeclaresOversizedAttribute(const uint8_t *d, size_t n) {
    if (n < 8 || !std::equal(d, d + 4, "\x76\x2f\x31\x01")) return false;
    const bool multipart = (d[5] & 0x10) != 0;  // version field bit 12
    size_t at = 8;
    auto skipString = [&]() {  // past a NUL-terminated string; false when truncated
        const uint8_t *end = std::find(d + at, d + n, uint8_t(0));
        if (end == d + n) return false;
        at = size_t(end - d) + 1;
        return true;
    };
    while (at < n) {
        if (d[at] == 0) {  // the end of one header
            ++at;
            if (!multipart || at >= n || d[at] == 0) return false;
            continue;
        }
        if (!skipString() || !skipString() || n - at < 4) return false;  // name, type
        int32_t size;
        std::memcpy(&size, d + at, 4);
        at += 4;
        if (size < 0 || size_t(size) > n - at) return true;
        at += size_t(size);
    }
    return false;
}

std::string magicExtension(const uint8_t *d, size_t n) {
    auto starts = [&](const char *m, size_t len) { return n >= len && std::equal(m, m + len, d); };
    if (starts("\x89PNG", 4)) return ".png";
    if (starts("\xff\xd8", 2)) return ".jpg";
    if (starts("#?", 2)) return ".hdr";
    if (starts("\x76\x2f\x31\x01", 4)) return ".exr";
    return ".png";
}

// An InputError must say what is wrong.
void checkMessage(const InputError &e) {
    if (e.message().empty()) harnessBug("InputError with an empty message");
}

bool finite(float x) {
    return std::isfinite(x);
}
template <int N>
bool finite(const glm::vec<N, float> &v) {
    for (int i = 0; i < N; ++i)
        if (!std::isfinite(v[i])) return false;
    return true;
}
template <int C, int R>
bool finite(const glm::mat<C, R, float> &m) {
    for (int c = 0; c < C; ++c)
        if (!finite(m[c])) return false;
    return true;
}

// What the renderers take for granted of a loaded scene (scene/scene.h): a loader that
// accepts an input and breaks one of these is a finding, since the crash (an index out of
// range, a NaN in a BVH, a PLUMB_CHECK in tangents.cpp) would come later, in a renderer.
void checkScene(const Scene &scene) {
    auto bad = [](const std::string &what) { harnessBug("loaded scene breaks: " + what); };
    auto validTexture = [&](const TextureRef &t) {
        return t.texture == -1 || (t.texture >= 0 && size_t(t.texture) < scene.textures.size());
    };
    for (size_t i = 0; i < scene.meshes.size(); ++i) {
        const Mesh &m = scene.meshes[i];
        const std::string name = "mesh " + std::to_string(i) + " '" + m.name + "': ";
        const size_t n = m.positions.size();
        if (m.normals.size() != n || m.tangents.size() != n || m.uv0.size() != n)
            bad(name + "attribute arrays of different lengths");
        if (m.indices.size() % 3 != 0) bad(name + "indices not in triples");
        for (uint32_t k : m.indices)
            if (k >= n) bad(name + "index out of range");
        if (m.material < 0 || size_t(m.material) >= scene.materials.size())
            bad(name + "material out of range");
        for (size_t v = 0; v < n; ++v) {
            if (!finite(m.positions[v])) bad(name + "non-finite position");
            if (!finite(m.normals[v])) bad(name + "non-finite normal");
            if (!finite(m.tangents[v])) bad(name + "non-finite tangent");
            if (m.tangents[v].w != 1.f && m.tangents[v].w != -1.f) bad(name + "tangent w not +-1");
            if (!finite(m.uv0[v])) bad(name + "non-finite uv");
        }
    }
    for (const Material &m : scene.materials) {
        if (!validTexture(m.baseColorTexture) || !validTexture(m.metallicRoughnessTexture) ||
            !validTexture(m.normalTexture) || !validTexture(m.occlusionTexture) ||
            !validTexture(m.emissiveTexture))
            bad("material '" + m.name + "': texture out of range");
        if (!finite(m.baseColorFactor) || !finite(m.emissiveFactor) || !finite(m.metallicFactor) ||
            !finite(m.roughnessFactor) || !finite(m.normalScale) || !finite(m.occlusionStrength) ||
            !finite(m.emissiveStrength) || !finite(m.specularFactor) || !finite(m.alphaCutoff))
            bad("material '" + m.name + "': non-finite factor");
    }
    for (const Texture &t : scene.textures) {
        if (!t.image || !t.stored) bad("texture '" + t.name + "' without an image");
        for (const Image *im : {t.image.get(), t.stored.get()})
            if (im->width <= 0 || im->height <= 0 || im->channels != 4 ||
                im->pixels.size() != size_t(im->width) * im->height * 4)
                bad("texture '" + t.name + "': not a non-empty RGBA image");
    }
    for (const Instance &inst : scene.instances) {
        if (inst.mesh < 0 || size_t(inst.mesh) >= scene.meshes.size())
            bad("instance '" + inst.node + "': mesh out of range");
        if (!finite(inst.model) || !finite(inst.normalMatrix))
            bad("instance '" + inst.node + "': non-finite matrix");
    }
    for (const Light &l : scene.lights)
        if (!finite(l.color) || !finite(l.intensity) || !finite(l.position) ||
            !finite(l.direction) || !finite(l.innerConeAngle) || !finite(l.outerConeAngle))
            bad("light '" + l.name + "': non-finite value");
    const Environment &env = scene.environment;
    if (env.kind != Environment::Kind::Constant && (!env.cubemap || env.cubemap->size() <= 0))
        bad("an environment without a cube map");
    if (!finite(env.intensity) || !finite(env.constant)) bad("non-finite environment");
    std::vector<CameraDesc> cameras = scene.gltfCameras;
    cameras.push_back(scene.camera);
    for (const CameraDesc &c : cameras)
        if (!finite(c.cameraToWorld) || !finite(c.yfov) || !(c.yfov > 0.f))
            bad("camera '" + c.source + "': non-finite pose or field of view");
    if (scene.width <= 0 || scene.height <= 0) bad("an empty image size");
}

}  // namespace

int &messageFd() {
    static int fd = 2;
    return fd;
}

void message(const std::string &what) {
    const std::string line = "plumb fuzz: " + what + "\n";
    if (write(messageFd(), line.data(), line.size()) < 0) {
        // Nowhere left to say it.
    }
}

const std::string &workDir() {
    std::string &dir = workDirStorage();
    if (!dir.empty()) return dir;
    const char *tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/plumb-fuzz-XXXXXX";
    if (!mkdtemp(pattern.data())) harnessBug("cannot create a work folder " + pattern);
    dir = pattern;
    std::atexit(removeWorkDir);
#ifdef PLUMB_FUZZ_FIXTURES_DIR
    std::error_code ec;
    for (const auto &entry : fs::directory_iterator(PLUMB_FUZZ_FIXTURES_DIR, ec))
        if (entry.is_regular_file())
            fs::copy_file(entry.path(), fs::path(dir) / entry.path().filename(), ec);
#endif
    return dir;
}

std::string writeInput(const std::string &name, const uint8_t *data, size_t size) {
    const std::string path = workDir() + "/" + name;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char *>(data), std::streamsize(size));
    out.close();
    if (!out) harnessBug("cannot write " + path);
    return path;
}

Outcome sceneFile(const uint8_t *data, size_t size) {
    const nlohmann::json j = nlohmann::json::parse(data, data + size, nullptr, false);
    if (!j.is_discarded() && declineScene(j)) return Outcome::Skipped;
    const std::string path = writeInput("scene.json", data, size);
    checkScene(loadScene(path));
    return Outcome::Loaded;
}

Outcome gltf(const uint8_t *data, size_t size) {
    if (namesSystemPath(data, size)) return Outcome::Skipped;
    const bool glb = size >= 4 && std::equal(data, data + 4, "glTF");
    const std::string path = writeInput(glb ? "input.glb" : "input.gltf", data, size);
    checkScene(loadScene(path));
    return Outcome::Loaded;
}

Outcome image(const uint8_t *data, size_t size) {
    if (exrDeclaresOversizedAttribute(data, size)) return Outcome::Skipped;
    const std::string ext = magicExtension(data, size);
    // An embedded image (.glb bufferView or data URI), named as the glTF loader names it.
    // It probes fewer formats than a file does, so failing here alone is no finding.
    try {
        int bits = 0;
        const Image stored =
            readImageFromMemory(data, size, workDir() + "/input.glb#image 0", &bits);
        makeTexture("input.glb#image 0", stored, bits, TextureEncoding::Srgb);
    } catch (const InputError &e) {
        checkMessage(e);
    }
    // A file, as a scene's texture and environment.
    const std::string path = writeInput("input" + ext, data, size);
    int bits = 0;
    const Image stored = readImage(path, &bits);
    const bool isFloat = isFloatImageFile(path, bits);
    makeTexture(path, stored, bits, isFloat ? TextureEncoding::Linear : TextureEncoding::Srgb);
    if (isFloat && stored.width == 2 * stored.height && stored.width <= 4096)
        loadEquirectEnvironment(path, 8);
    return Outcome::Loaded;
}

Outcome bindings(const uint8_t *data, size_t size) {
    readBindings(writeInput("bindings.json", data, size));
    return Outcome::Loaded;
}

Outcome exr(const uint8_t *data, size_t size) {
    if (exrDeclaresOversizedAttribute(data, size)) return Outcome::Skipped;
    const std::string path = writeInput("input.exr", data, size);
    std::map<std::string, std::string> meta;
    const std::vector<ExrLayer> layers = readExrLayers(path, &meta);
    for (const ExrLayer &l : layers) {
        const Image &im = l.image;
        if (im.channels != int(l.channels.size()) || im.width != layers[0].image.width ||
            im.height != layers[0].image.height ||
            im.pixels.size() != size_t(im.width) * im.height * im.channels)
            harnessBug("readExrLayers returned an inconsistent layer '" + l.name + "'");
    }
    return Outcome::Loaded;
}

const std::vector<Target> &targets() {
    static const std::vector<Target> list = {{"scene_file", sceneFile},
                                             {"gltf", gltf},
                                             {"image", image},
                                             {"bindings", bindings},
                                             {"exr", exr}};
    return list;
}

}  // namespace plumb::fuzz
