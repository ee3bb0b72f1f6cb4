#include "fuzz_targets.h"

#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "env/env_loader.h"
#include "image/image_io.h"
#include "image/texture.h"
#include "raster/shader_contract.h"
#include "scene/scene_file.h"

namespace plumb::fuzz {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void harnessBug(const std::string &what) {
    std::fprintf(stderr, "plumb fuzz: %s\n", what.c_str());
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
        const bool size =
            it.key() == "rings" || it.key() == "cells" || it.key() == "resolution";
        if (size && it.value().is_number() && !(it.value().get<double>() <= 256.0))
            return true;
        if (declineScene(it.value())) return true;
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

}  // namespace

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
    loadScene(path);
    return Outcome::Loaded;
}

Outcome gltf(const uint8_t *data, size_t size) {
    if (namesSystemPath(data, size)) return Outcome::Skipped;
    const bool glb = size >= 4 && std::equal(data, data + 4, "glTF");
    const std::string path = writeInput(glb ? "input.glb" : "input.gltf", data, size);
    loadScene(path);
    return Outcome::Loaded;
}

Outcome image(const uint8_t *data, size_t size) {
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
