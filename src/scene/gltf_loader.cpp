// glTF 2.0 (.gltf, .glb) into the scene model (Khronos glTF 2.0 specification; its
// sections are cited by title below, "glTF: Meshes").
//
// tinygltf parses the JSON and loads the buffers; everything else is plumb's:
//  - every accessor is read here, bounds-checked against its bufferView and buffer, with
//    byteStride, normalized integers and sparse substitution, so a malformed file is an
//    InputError naming the file and the accessor, never a crash;
//  - images are decoded here with OpenImageIO (image_io.h), not tinygltf's stb: the image
//    callback registered with tinygltf keeps the encoded bytes and decodes nothing;
//  - node world matrices stay per instance (never flattened into the vertices).
#include "scene/gltf_loader.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/input_file.h"
#include "core/memory_budget.h"
#include "image/color.h"
#include "image/image_io.h"
#include "scene/tangents.h"

namespace plumb {

namespace fs = std::filesystem;

namespace {

// glTF enums (glTF: Accessor Data Types; Meshes).
constexpr int kByte = 5120, kUnsignedByte = 5121, kShort = 5122, kUnsignedShort = 5123,
              kUnsignedInt = 5125, kFloat = 5126;
constexpr int kPoints = 0, kLines = 1, kLineLoop = 2, kLineStrip = 3, kTriangles = 4,
              kTriangleStrip = 5, kTriangleFan = 6;

// Extensions plumb reads. Any other one in extensionsRequired makes the file unloadable.
const std::set<std::string> kSupportedExtensions = {
    "KHR_lights_punctual", "KHR_materials_emissive_strength", "KHR_materials_specular",
    "KHR_texture_transform", "KHR_mesh_quantization"};

std::string quoted(const std::string &s) {
    return "'" + s + "'";
}

// tinygltf quotes whole data URIs in its messages (megabytes for an embedded buffer).
std::string shortened(const std::string &s, size_t most = 300) {
    return s.size() <= most ? s : s.substr(0, most) + "...";
}

// Percent-decoding of a relative URI reference (RFC 3986 section 2.1): glTF URIs are
// percent-encoded (glTF: URIs) ("my%20image.png").
std::string percentDecode(const std::string &uri) {
    std::string out;
    for (size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(uint8_t(uri[i + 1])) &&
            std::isxdigit(uint8_t(uri[i + 2]))) {
            out += char(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
            i += 2;
        } else {
            out += uri[i];
        }
    }
    return out;
}

// The image callback given to tinygltf: decode nothing. Images in a bufferView are read,
// bounds-checked, from their buffer later, and external files by path; only the bytes of
// a data URI exist nowhere else, so they are kept.
bool keepEncodedImage(tinygltf::Image *image, const int, std::string *, std::string *, int, int,
                      const unsigned char *bytes, int size, void *) {
    if (image->bufferView < 0 && image->uri.empty() && bytes && size > 0)
        image->image.assign(bytes, bytes + size);
    image->as_is = true;
    return true;
}

// tinygltf's file callbacks, made safe: its own FileExists opens the file (fopen blocks
// on a FIFO until a writer comes) and its ReadWholeFile reads whatever is there (/dev/zero
// never ends). Only regular files are read (core/input_file.h), held to the memory budget.
bool fileExists(const std::string &path, void *) {
    std::error_code ec;
    return fs::exists(path, ec);
}

std::string expandNothing(const std::string &path, void *) {
    return path;
}

// `files` (a std::vector<std::string>, the user data) records every file read.
bool readRegularFile(std::vector<unsigned char> *out, std::string *err, const std::string &path,
                     void *files) {
    const std::string problem = regularFileProblem(path, "a file");
    std::error_code ec;
    const uint64_t size = problem.empty() ? fs::file_size(path, ec) : 0;
    const std::string over = ec ? "" : overMemoryBudget(size);
    if (!problem.empty() || !over.empty()) {
        if (err)
            *err += problem.empty() ? "the file of " + formatBytes(size) + " " + over : problem;
        return false;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        if (err) *err += "cannot open";
        return false;
    }
    out->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (files) static_cast<std::vector<std::string> *>(files)->push_back(path);
    return true;
}

bool writeNothing(std::string *err, const std::string &, const std::vector<unsigned char> &,
                  void *) {
    if (err) *err += "plumb never writes glTF files";
    return false;
}

tinygltf::FsCallbacks regularFilesOnly(std::vector<std::string> *files) {
    return {fileExists, expandNothing, readRegularFile, writeNothing, files};
}

const tinygltf::Value *member(const tinygltf::Value &v, const char *key) {
    if (!v.IsObject() || !v.Has(key)) return nullptr;
    return &v.Get(key);
}

const tinygltf::Value *extension(const tinygltf::ExtensionMap &ext, const char *name) {
    auto it = ext.find(name);
    return it == ext.end() ? nullptr : &it->second;
}

int componentSize(int type) {
    switch (type) {
        case kByte:
        case kUnsignedByte:
            return 1;
        case kShort:
        case kUnsignedShort:
            return 2;
        case kUnsignedInt:
        case kFloat:
            return 4;
        default:
            return 0;
    }
}

const char *componentName(int type) {
    switch (type) {
        case kByte:
            return "BYTE";
        case kUnsignedByte:
            return "UNSIGNED_BYTE";
        case kShort:
            return "SHORT";
        case kUnsignedShort:
            return "UNSIGNED_SHORT";
        case kUnsignedInt:
            return "UNSIGNED_INT";
        case kFloat:
            return "FLOAT";
        default:
            return "an invalid component type";
    }
}

// tinygltf's accessor type for SCALAR and VECn.
int vectorType(int components) {
    switch (components) {
        case 1:
            return TINYGLTF_TYPE_SCALAR;
        case 2:
            return TINYGLTF_TYPE_VEC2;
        case 3:
            return TINYGLTF_TYPE_VEC3;
        default:
            return TINYGLTF_TYPE_VEC4;
    }
}

std::string typeName(int components) {
    return components == 1 ? "SCALAR" : "VEC" + std::to_string(components);
}

// One component as a real number. Normalized integers follow the glTF 2.0 equations
// (glTF: Accessor Data Types; KHR_mesh_quantization uses them): f = c / (2^n - 1)
// unsigned, f = max(c / (2^(n-1) - 1), -1) signed.
double readComponent(const uint8_t *p, int type, bool normalized) {
    switch (type) {
        case kFloat: {
            float f;
            std::memcpy(&f, p, 4);
            return f;
        }
        case kUnsignedByte:
            return normalized ? p[0] / 255.0 : p[0];
        case kByte: {
            int8_t c;
            std::memcpy(&c, p, 1);
            return normalized ? std::max(c / 127.0, -1.0) : c;
        }
        case kUnsignedShort: {
            uint16_t c;
            std::memcpy(&c, p, 2);
            return normalized ? c / 65535.0 : c;
        }
        case kShort: {
            int16_t c;
            std::memcpy(&c, p, 2);
            return normalized ? std::max(c / 32767.0, -1.0) : c;
        }
        case kUnsignedInt: {
            uint32_t c;
            std::memcpy(&c, p, 4);
            return normalized ? c / 4294967295.0 : c;
        }
        default:
            return 0.0;
    }
}

// KHR_texture_transform: uv' = T R S (u, v, 1), with (rows) T = [1 0 ox; 0 1 oy; 0 0 1],
// R = [cos r, sin r, 0; -sin r, cos r, 0; 0 0 1], S = diag(sx, sy, 1). This is the
// extension's GLSL with its mat3 read row by row, the reading its own example needs
// (offset (0, 1), rotation pi/2, scale 0.5 maps the unit square onto the lower-left
// quadrant) and the one the glTF Sample Viewer implements.
struct UvTransform {
    glm::dvec2 offset{0.0}, scale{1.0};
    double rotation = 0.0;
    bool isIdentity() const {
        return offset == glm::dvec2(0.0) && scale == glm::dvec2(1.0) && rotation == 0.0;
    }
    bool operator==(const UvTransform &o) const {
        return offset == o.offset && scale == o.scale && rotation == o.rotation;
    }
    glm::vec2 apply(glm::vec2 uv) const {
        const double c = std::cos(rotation), s = std::sin(rotation);
        const double x = scale.x * uv.x, y = scale.y * uv.y;
        return glm::vec2(float(offset.x + c * x + s * y), float(offset.y - s * x + c * y));
    }
};

// A texture slot of a material, whichever of tinygltf's three TextureInfo types holds it.
struct Slot {
    const char *name;
    int index, texCoord;
    const tinygltf::ExtensionMap *extensions;
    TextureEncoding encoding;
    TextureRef Material::*ref;
};

class GltfLoader {
  public:
    GltfLoader(const std::string &path, Scene &scene, const glm::mat4 &rootTransform)
        : file_(path), scene_(scene), root_(glm::dmat4(rootTransform)) {}

    void load() {
        parse();
        checkExtensions();
        materialOffset_ = int(scene_.materials.size());
        uvTransforms_.resize(model_.materials.size());
        for (size_t i = 0; i < model_.materials.size(); ++i) loadMaterial(int(i));
        if (!model_.animations.empty()) warn("animations are not supported (ignored)");
        traverseNodes();
        scene_.gltfNodeCount += int(model_.nodes.size());
    }

  private:
    [[noreturn]] void fail(const std::string &message) const { throw InputError(file_, message); }
    void warn(const std::string &message) { scene_.warnings.add(file_ + ": " + message); }

    // ---- Parsing ----------------------------------------------------------------------

    void parse() {
        checkRegularFile(file_, "a glTF file");
        scene_.inputFiles.push_back(file_);
        std::error_code ec;
        const uint64_t size = fs::file_size(file_, ec);
        if (!ec) checkMemoryBudget(file_, "the file of " + formatBytes(size), size);
        std::ifstream in(file_, std::ios::binary);
        if (!in) fail("cannot open");
        std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                         std::istreambuf_iterator<char>());
        if (bytes.empty()) fail("empty file");
        if (bytes.size() >= std::numeric_limits<unsigned int>::max())
            fail("file is 4 GiB or larger");
        baseDir_ = fs::path(file_).parent_path();
        std::string ext = fs::path(file_).extension().string();
        for (char &c : ext) c = char(std::tolower(uint8_t(c)));
        binary_ = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
        if (ext == ".glb" && !binary_)
            fail("not a binary glTF: the file does not start with 'glTF'");
        if (binary_) {
            // GLB header (glTF: Binary glTF Layout): magic, version, total length, each
            // uint32 LE.
            if (bytes.size() < 12)
                fail("truncated .glb: " + std::to_string(bytes.size()) +
                     " bytes, the header alone needs 12");
            uint32_t version, length;
            std::memcpy(&version, &bytes[4], 4);
            std::memcpy(&length, &bytes[8], 4);
            if (version != 2)
                fail(".glb version " + std::to_string(version) + ", only 2 is supported");
            if (length > bytes.size())
                fail("truncated .glb: its header says " + std::to_string(length) +
                     " bytes, the file has " + std::to_string(bytes.size()));
        }

        tinygltf::TinyGLTF gltf;
        gltf.SetImageLoader(keepEncodedImage, nullptr);
        gltf.SetFsCallbacks(regularFilesOnly(&scene_.inputFiles));
        std::string err, warnings;
        bool ok = false;
        try {
            const std::string base = baseDir_.string();
            ok = binary_ ? gltf.LoadBinaryFromMemory(&model_, &err, &warnings, bytes.data(),
                                                     unsigned(bytes.size()), base)
                         : gltf.LoadASCIIFromString(&model_, &err, &warnings,
                                                    reinterpret_cast<const char *>(bytes.data()),
                                                    unsigned(bytes.size()), base);
        } catch (const std::exception &e) {
            fail("cannot parse glTF: " + oneLine(e.what()));
        }
        if (!ok)
            fail("cannot parse glTF: " +
                 (err.empty() ? std::string("unknown error") : shortened(oneLine(err))));
        std::istringstream lines(warnings);
        for (std::string line; std::getline(lines, line);)
            if (!line.empty()) warn("tinygltf: " + oneLine(line));
    }

    void checkExtensions() {
        for (const std::string &e : model_.extensionsRequired) {
            if (kSupportedExtensions.count(e)) continue;
            std::string supported;
            for (const std::string &s : kSupportedExtensions)
                supported += (supported.empty() ? "" : ", ") + s;
            fail("requires extension " + e +
                 ", which plumb does not support (supported: " + supported + ")");
        }
        for (const std::string &e : model_.extensionsUsed)
            if (!kSupportedExtensions.count(e)) warn(e + " is not supported (ignored)");
    }

    // ---- Accessors --------------------------------------------------------------------

    std::string accessorName(int index) const {
        const tinygltf::Accessor &a = model_.accessors[size_t(index)];
        return "accessor " + std::to_string(index) + (a.name.empty() ? "" : " " + quoted(a.name));
    }

    // The bytes of `count` elements of `elementSize` bytes at `byteOffset` in bufferView
    // `view`, `stride` apart (0: the view's byteStride, else tightly packed when that is
    // 0; tight: always packed, as sparse arrays are). Fails unless every byte is in
    // range.
    const uint8_t *viewBytes(int view, size_t byteOffset, size_t elementSize, size_t count,
                             bool tight, const std::string &what, size_t *stride) const {
        if (view < 0 || size_t(view) >= model_.bufferViews.size())
            fail(what + ": bufferView " + std::to_string(view) + " does not exist (the file has " +
                 std::to_string(model_.bufferViews.size()) + ")");
        const tinygltf::BufferView &bv = model_.bufferViews[size_t(view)];
        if (bv.buffer < 0 || size_t(bv.buffer) >= model_.buffers.size())
            fail(what + ": bufferView " + std::to_string(view) + " names buffer " +
                 std::to_string(bv.buffer) + ", which does not exist");
        const tinygltf::Buffer &buf = model_.buffers[size_t(bv.buffer)];
        if (bv.byteOffset > buf.data.size() || bv.byteLength > buf.data.size() - bv.byteOffset)
            fail(what + ": bufferView " + std::to_string(view) + " (bytes " +
                 std::to_string(bv.byteOffset) + " to " +
                 std::to_string(bv.byteOffset + bv.byteLength) + ") exceeds buffer " +
                 std::to_string(bv.buffer) + " (" + std::to_string(buf.data.size()) + " bytes)");
        *stride = (tight || bv.byteStride == 0) ? elementSize : bv.byteStride;
        if (*stride < elementSize)
            fail(what + ": bufferView " + std::to_string(view) + " has byteStride " +
                 std::to_string(*stride) + ", less than the element size " +
                 std::to_string(elementSize));
        // Checked even when nothing is read (count 0): the pointer returned below is
        // formed either way, and forming it past the view's end is undefined behaviour.
        if (byteOffset > bv.byteLength)
            fail(what + ": byteOffset " + std::to_string(byteOffset) + " exceeds bufferView " +
                 std::to_string(view) + " (" + std::to_string(bv.byteLength) + " bytes)");
        if (count > 0) {
            // count <= byteLength and stride <= byteLength keep the product in range.
            const bool fits = count <= bv.byteLength && *stride <= bv.byteLength &&
                              byteOffset <= bv.byteLength &&
                              *stride * (count - 1) + elementSize <= bv.byteLength - byteOffset;
            if (!fits)
                fail(what + ": " + std::to_string(count) + " elements of " +
                     std::to_string(elementSize) + " bytes (stride " + std::to_string(*stride) +
                     ") from byte " + std::to_string(byteOffset) + " exceed bufferView " +
                     std::to_string(view) + " (" + std::to_string(bv.byteLength) + " bytes)");
        }
        return buf.data.data() + bv.byteOffset + byteOffset;
    }

    // Accessor `index` as `components` reals per element (glTF: Accessors), sparse values
    // applied (glTF: Sparse Accessors). `allowed` lists the component types the attribute
    // may use.
    std::vector<double> readAccessor(int index, int components, const std::vector<int> &allowed,
                                     const std::string &what) const {
        if (index < 0 || size_t(index) >= model_.accessors.size())
            fail(what + ": accessor " + std::to_string(index) + " does not exist (the file has " +
                 std::to_string(model_.accessors.size()) + ")");
        const tinygltf::Accessor &a = model_.accessors[size_t(index)];
        const std::string name = what + ": " + accessorName(index);
        if (a.type != vectorType(components)) fail(name + " is not " + typeName(components));
        if (std::find(allowed.begin(), allowed.end(), a.componentType) == allowed.end()) {
            std::string list;
            for (int t : allowed)
                list += (list.empty() ? "" : ", ") + std::string(componentName(t));
            fail(name + " has componentType " + componentName(a.componentType) +
                 " (allowed: " + list + ")");
        }
        const size_t cs = size_t(componentSize(a.componentType));
        const size_t elementSize = cs * size_t(components);
        const size_t count = a.count;
        std::vector<double> out;
        if (a.bufferView >= 0) {
            size_t stride = 0;
            const uint8_t *p =
                viewBytes(a.bufferView, a.byteOffset, elementSize, count, false, name, &stride);
            out.resize(count * components);
            for (size_t i = 0; i < count; ++i)
                for (int c = 0; c < components; ++c)
                    out[i * components + c] =
                        readComponent(p + i * stride + c * cs, a.componentType, a.normalized);
        } else {
            // No bufferView: zeros (glTF: Sparse Accessors), to be replaced by sparse
            // values.
            constexpr size_t kMaxZeros = size_t(1) << 26;
            if (!a.sparse.isSparse) fail(name + " has neither a bufferView nor sparse values");
            if (count > kMaxZeros)
                fail(name + " has count " + std::to_string(count) + " without a bufferView");
            out.assign(count * components, 0.0);
        }
        if (a.sparse.isSparse) {
            const auto &s = a.sparse;
            if (s.count < 0 || size_t(s.count) > count)
                fail(name + ": sparse count " + std::to_string(s.count) + " is not in [0, " +
                     std::to_string(count) + "]");
            const int it = s.indices.componentType;
            if (it != kUnsignedByte && it != kUnsignedShort && it != kUnsignedInt)
                fail(name + ": sparse indices have componentType " + componentName(it) +
                     " (allowed: UNSIGNED_BYTE, UNSIGNED_SHORT, UNSIGNED_INT)");
            if (s.indices.byteOffset < 0 || s.values.byteOffset < 0)
                fail(name + ": sparse byteOffset is negative");
            size_t istride = 0, vstride = 0;
            const uint8_t *ip = viewBytes(s.indices.bufferView, size_t(s.indices.byteOffset),
                                          size_t(componentSize(it)), size_t(s.count), true,
                                          name + " sparse indices", &istride);
            const uint8_t *vp =
                viewBytes(s.values.bufferView, size_t(s.values.byteOffset), elementSize,
                          size_t(s.count), true, name + " sparse values", &vstride);
            for (size_t k = 0; k < size_t(s.count); ++k) {
                const double target = readComponent(ip + k * istride, it, false);
                if (target >= double(count))
                    fail(name + ": sparse index " + std::to_string(size_t(target)) +
                         " is out of range (count " + std::to_string(count) + ")");
                for (int c = 0; c < components; ++c)
                    out[size_t(target) * components + c] =
                        readComponent(vp + k * vstride + c * cs, a.componentType, a.normalized);
            }
        }
        return out;
    }

    // ---- Images and textures ----------------------------------------------------------

    struct DecodedImage {
        std::shared_ptr<const Image> stored;  // RGBA as stored (undecoded)
        std::shared_ptr<const Image> srgbDecoded;
        int bits = 8;
        std::string name;
    };

    DecodedImage &decodeImage(int index) {
        if (images_.size() < model_.images.size()) images_.resize(model_.images.size());
        std::optional<DecodedImage> &slot = images_[size_t(index)];
        if (slot) return *slot;
        const tinygltf::Image &gi = model_.images[size_t(index)];
        const std::string label = "image " + std::to_string(index);
        DecodedImage d;
        Image raw;
        try {
            if (gi.bufferView >= 0) {
                const tinygltf::BufferView *bv = size_t(gi.bufferView) < model_.bufferViews.size()
                                                     ? &model_.bufferViews[size_t(gi.bufferView)]
                                                     : nullptr;
                size_t stride = 0;
                const uint8_t *p =
                    viewBytes(gi.bufferView, 0, 1, bv ? bv->byteLength : 0, true, label, &stride);
                d.name = file_ + "#image " + std::to_string(index);
                raw = readImageFromMemory(p, bv->byteLength, d.name, &d.bits);
            } else if (!gi.uri.empty()) {
                const fs::path path = baseDir_ / percentDecode(gi.uri);
                const std::string problem = regularFileProblem(path.string(), "an image");
                if (problem == "file not found")
                    fail(label + " " + quoted(gi.uri) + " not found (" + path.string() + ")");
                if (!problem.empty())
                    fail(label + " " + quoted(gi.uri) + " (" + path.string() + ") " + problem);
                d.name = path.string();
                raw = readImage(d.name, &d.bits);
            } else if (!gi.image.empty()) {
                d.name = file_ + "#image " + std::to_string(index);
                raw = readImageFromMemory(gi.image.data(), gi.image.size(), d.name, &d.bits);
            } else {
                fail(label + " has no data");
            }
            // The RGBA float copy, and its sRGB decode when a colour slot uses it, beside
            // the decode: held to the memory budget with it (core/memory_budget.h).
            checkMemoryBudget(d.name,
                              "image " + std::to_string(raw.width) + "x" +
                                  std::to_string(raw.height) +
                                  " as RGBA float (stored and sRGB-decoded copies beside the "
                                  "decode)",
                              saturatingProduct({uint64_t(raw.width), uint64_t(raw.height),
                                                 4 * sizeof(float), 2}) +
                                  raw.pixels.size() * sizeof(float));
        } catch (const InputError &e) {
            if (e.file() == file_) throw;
            // The image's own error in the glTF's context; an embedded image's name
            // ("<file>#image N") would only repeat the label.
            const bool embedded = e.file().rfind(file_ + "#", 0) == 0;
            fail(label + ": " + oneLine(embedded ? e.message() : e.what()));
        }
        d.stored = std::make_shared<const Image>(expandToRgba(raw));
        slot = std::move(d);
        return *slot;
    }

    // The scene texture for glTF texture `index` decoded as `encoding` (one per pair).
    TextureRef texture(int index, TextureEncoding encoding, const std::string &what) {
        if (index < 0) return {};
        if (size_t(index) >= model_.textures.size())
            fail(what + ": texture " + std::to_string(index) + " does not exist (the file has " +
                 std::to_string(model_.textures.size()) + ")");
        const auto key = std::make_pair(index, int(encoding));
        if (auto it = textures_.find(key); it != textures_.end()) return {it->second};
        const tinygltf::Texture &gt = model_.textures[size_t(index)];
        std::string extNames;
        for (const auto &e : gt.extensions) extNames += (extNames.empty() ? "" : ", ") + e.first;
        if (gt.source < 0)
            fail("texture " + std::to_string(index) + " has no source image" +
                 (extNames.empty() ? "" : " (it uses " + extNames + ", which is not supported)"));
        if (size_t(gt.source) >= model_.images.size())
            fail("texture " + std::to_string(index) + ": image " + std::to_string(gt.source) +
                 " does not exist (the file has " + std::to_string(model_.images.size()) + ")");
        if (!extNames.empty())
            warn(extNames + " is not supported (the fallback source image is used)");
        DecodedImage &img = decodeImage(gt.source);

        Texture t;
        t.name = img.name;
        t.stored = img.stored;
        t.encoding = encoding;
        t.bitsPerChannel = img.bits;
        if (encoding == TextureEncoding::Srgb) {
            if (!img.srgbDecoded)
                img.srgbDecoded = std::make_shared<const Image>(decodeSrgb(*img.stored));
            t.image = img.srgbDecoded;
        } else {
            t.image = img.stored;
        }
        if (gt.sampler >= 0) {
            if (size_t(gt.sampler) >= model_.samplers.size())
                fail("texture " + std::to_string(index) + ": sampler " +
                     std::to_string(gt.sampler) + " does not exist (the file has " +
                     std::to_string(model_.samplers.size()) + ")");
            const tinygltf::Sampler &s = model_.samplers[size_t(gt.sampler)];
            t.wrapS = wrapOf(s.wrapS, gt.sampler);
            t.wrapT = wrapOf(s.wrapT, gt.sampler);
            t.minFilter = s.minFilter;
            t.magFilter = s.magFilter;
        }
        scene_.textures.push_back(std::move(t));
        const int sceneIndex = int(scene_.textures.size()) - 1;
        textures_[key] = sceneIndex;
        return {sceneIndex};
    }

    Wrap wrapOf(int mode, int sampler) {
        if (mode == int(Wrap::Repeat) || mode == int(Wrap::ClampToEdge) ||
            mode == int(Wrap::MirroredRepeat))
            return Wrap(mode);
        warn("sampler " + std::to_string(sampler) + " has wrap mode " + std::to_string(mode) +
             " (allowed: 10497, 33071, 33648): REPEAT used");
        return Wrap::Repeat;
    }

    // ---- Materials (glTF: Materials) -------------------------------------------------

    UvTransform readUvTransform(const tinygltf::Value &v, const std::string &what, int *texCoord) {
        UvTransform t;
        auto number = [&](const tinygltf::Value *x, const char *key) {
            if (!x->IsNumber() || !std::isfinite(x->GetNumberAsDouble()))
                fail(what + ": KHR_texture_transform " + key + " is not a finite number");
            return x->GetNumberAsDouble();
        };
        auto pair = [&](const char *key, glm::dvec2 &out) {
            if (const tinygltf::Value *x = member(v, key)) {
                if (!x->IsArray() || x->ArrayLen() != 2)
                    fail(what + ": KHR_texture_transform " + key + " must be 2 numbers");
                out = glm::dvec2(number(&x->Get(0), key), number(&x->Get(1), key));
            }
        };
        pair("offset", t.offset);
        pair("scale", t.scale);
        if (const tinygltf::Value *x = member(v, "rotation")) t.rotation = number(x, "rotation");
        if (const tinygltf::Value *x = member(v, "texCoord")) {
            // A set index; checked before the conversion (1e300 has no int: undefined).
            const double set = number(x, "texCoord");
            if (!(set >= 0 && set <= std::numeric_limits<int>::max()) || set != std::floor(set))
                fail(what + ": KHR_texture_transform texCoord must be a whole number >= 0");
            *texCoord = int(set);
        }
        return t;
    }

    void loadMaterial(int index) {
        const tinygltf::Material &gm = model_.materials[size_t(index)];
        const std::string label =
            "material " + std::to_string(index) + (gm.name.empty() ? "" : " " + quoted(gm.name));
        Material m;
        m.name = gm.name.empty() ? "material " + std::to_string(index) : gm.name;
        const auto &pbr = gm.pbrMetallicRoughness;
        auto finite = [&](double x, const char *key) {
            if (!std::isfinite(x)) fail(label + ": " + key + " is not a finite number");
            return float(x);
        };
        if (pbr.baseColorFactor.size() == 4)
            for (int i = 0; i < 4; ++i)
                m.baseColorFactor[i] = finite(pbr.baseColorFactor[size_t(i)], "baseColorFactor");
        m.metallicFactor = finite(pbr.metallicFactor, "metallicFactor");
        m.roughnessFactor = finite(pbr.roughnessFactor, "roughnessFactor");
        m.normalScale = finite(gm.normalTexture.scale, "normalTexture.scale");
        m.occlusionStrength = finite(gm.occlusionTexture.strength, "occlusionTexture.strength");
        if (gm.emissiveFactor.size() == 3)
            for (int i = 0; i < 3; ++i)
                m.emissiveFactor[i] = finite(gm.emissiveFactor[size_t(i)], "emissiveFactor");
        m.doubleSided = gm.doubleSided;
        m.alphaCutoff = finite(gm.alphaCutoff, "alphaCutoff");
        if (gm.alphaMode == "OPAQUE" || gm.alphaMode.empty()) {
            m.alphaMode = AlphaMode::Opaque;
        } else if (gm.alphaMode == "MASK") {
            m.alphaMode = AlphaMode::Mask;
        } else if (gm.alphaMode == "BLEND") {
            m.alphaMode = AlphaMode::Blend;
            warn("alphaMode BLEND is not matched (both renderers draw it opaque)");
        } else {
            fail(label + ": alphaMode " + quoted(gm.alphaMode) + " (allowed: OPAQUE, MASK, BLEND)");
        }

        // Extensions on the material.
        for (const auto &[name, value] : gm.extensions) {
            if (name == "KHR_materials_emissive_strength") {
                if (const tinygltf::Value *s = member(value, "emissiveStrength")) {
                    if (!s->IsNumber()) fail(label + ": emissiveStrength is not a number");
                    m.emissiveStrength = finite(s->GetNumberAsDouble(), "emissiveStrength");
                }
            } else if (name == "KHR_materials_specular") {
                m.hasKhrSpecular = true;
                if (const tinygltf::Value *s = member(value, "specularFactor"); s && s->IsNumber())
                    m.khrSpecularFactor = finite(s->GetNumberAsDouble(), "specularFactor");
                if (const tinygltf::Value *c = member(value, "specularColorFactor");
                    c && c->IsArray() && c->ArrayLen() == 3)
                    for (int i = 0; i < 3; ++i)
                        m.khrSpecularColorFactor[i] =
                            finite(c->Get(i).GetNumberAsDouble(), "specularColorFactor");
                const bool textured =
                    member(value, "specularTexture") || member(value, "specularColorTexture");
                if (m.khrSpecularFactor != 1.f || m.khrSpecularColorFactor != glm::vec3(1.f) ||
                    textured)
                    warn(
                        "KHR_materials_specular is loaded but the shading models do not "
                        "apply it");
            } else {
                warn(name + " is not supported (ignored)");
            }
        }

        // Texture slots, their texCoord sets and KHR_texture_transform.
        const Slot slots[] = {
            {"baseColorTexture", pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord,
             &pbr.baseColorTexture.extensions, TextureEncoding::Srgb, &Material::baseColorTexture},
            {"metallicRoughnessTexture", pbr.metallicRoughnessTexture.index,
             pbr.metallicRoughnessTexture.texCoord, &pbr.metallicRoughnessTexture.extensions,
             TextureEncoding::Linear, &Material::metallicRoughnessTexture},
            {"normalTexture", gm.normalTexture.index, gm.normalTexture.texCoord,
             &gm.normalTexture.extensions, TextureEncoding::Linear, &Material::normalTexture},
            {"occlusionTexture", gm.occlusionTexture.index, gm.occlusionTexture.texCoord,
             &gm.occlusionTexture.extensions, TextureEncoding::Linear, &Material::occlusionTexture},
            {"emissiveTexture", gm.emissiveTexture.index, gm.emissiveTexture.texCoord,
             &gm.emissiveTexture.extensions, TextureEncoding::Srgb, &Material::emissiveTexture},
        };
        std::vector<UvTransform> used;  // transforms of the slots on TEXCOORD_0
        for (const Slot &s : slots) {
            if (s.index < 0) continue;
            const std::string what = label + " " + s.name;
            m.*(s.ref) = texture(s.index, s.encoding, what);
            int texCoord = s.texCoord;
            UvTransform t;
            if (const tinygltf::Value *x = extension(*s.extensions, "KHR_texture_transform"))
                t = readUvTransform(*x, what, &texCoord);
            if (texCoord != 0) {
                warn(label + " " + s.name + " uses TEXCOORD_" + std::to_string(texCoord) +
                     ": not matched (TEXCOORD_0 is used)");
                continue;
            }
            used.push_back(t);
        }
        if (!used.empty()) {
            const bool same = std::all_of(used.begin(), used.end(),
                                          [&](const UvTransform &t) { return t == used[0]; });
            if (!same)
                warn(label +
                     ": its textures use different KHR_texture_transforms: not matched "
                     "(none is baked into uv0)");
            else if (!used[0].isIdentity())
                uvTransforms_[size_t(index)] = used[0];
        }
        scene_.materials.push_back(std::move(m));
    }

    int defaultMaterial() {
        if (defaultMaterial_ < 0) {
            Material m;  // glTF default material: white, metallic 1, roughness 1
            m.name = "default (glTF)";
            scene_.materials.push_back(m);
            defaultMaterial_ = int(scene_.materials.size()) - 1;
        }
        return defaultMaterial_;
    }

    // ---- Meshes (glTF: Meshes) -------------------------------------------------------

    template <int N>
    std::vector<glm::vec<N, float>> readVectors(int accessor, const std::vector<int> &allowed,
                                                const std::string &label, const char *attribute) {
        const std::vector<double> raw =
            readAccessor(accessor, N, allowed, label + ": " + attribute);
        std::vector<glm::vec<N, float>> out(raw.size() / N);
        for (size_t i = 0; i < out.size(); ++i)
            for (int c = 0; c < N; ++c) {
                const float x = float(raw[i * N + c]);
                if (!std::isfinite(x))
                    fail(label + ": " + attribute + " has a non-finite value at vertex " +
                         std::to_string(i));
                out[i][c] = x;
            }
        return out;
    }

    // The scene mesh of (glTF mesh, primitive), built on first use; -1 when skipped.
    int mesh(int meshIndex, int primIndex) {
        const auto key = std::make_pair(meshIndex, primIndex);
        if (auto it = meshes_.find(key); it != meshes_.end()) return it->second;
        const int result = buildMesh(meshIndex, primIndex);
        meshes_[key] = result;
        return result;
    }

    int buildMesh(int meshIndex, int primIndex) {
        const tinygltf::Mesh &gm = model_.meshes[size_t(meshIndex)];
        const tinygltf::Primitive &prim = gm.primitives[size_t(primIndex)];
        const std::string meshName = gm.name.empty() ? std::to_string(meshIndex) : quoted(gm.name);
        const std::string label = "mesh " + meshName + " primitive " + std::to_string(primIndex);

        const int mode = prim.mode < 0 ? kTriangles : prim.mode;
        if (mode == kPoints || mode == kLines || mode == kLineLoop || mode == kLineStrip) {
            static const char *names[] = {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP"};
            warn(std::string("primitive mode ") + names[mode] + " is not supported (skipped)");
            return -1;
        }
        if (mode != kTriangles && mode != kTriangleStrip && mode != kTriangleFan)
            fail(label + ": unknown primitive mode " + std::to_string(mode));
        if (!prim.targets.empty()) warn("morph targets are not supported (the base shape is used)");
        auto attribute = [&](const char *name) {
            auto it = prim.attributes.find(name);
            return it == prim.attributes.end() ? -1 : it->second;
        };
        if (attribute("COLOR_0") >= 0) warn("COLOR_0 is not matched (vertex colours are ignored)");
        if (attribute("TEXCOORD_1") >= 0) warn("TEXCOORD_1 is not matched (ignored)");
        const int posAcc = attribute("POSITION");
        if (posAcc < 0) {
            warn(label + " has no POSITION (skipped)");
            return -1;
        }

        Mesh m;
        m.name = gm.name.empty() ? "mesh " + std::to_string(meshIndex) : gm.name;
        if (gm.primitives.size() > 1) m.name += " primitive " + std::to_string(primIndex);
        const std::vector<int> quantized = {kFloat, kByte, kUnsignedByte, kShort, kUnsignedShort};
        m.positions = readVectors<3>(posAcc, quantized, label, "POSITION");
        const size_t n = m.positions.size();
        if (n > std::numeric_limits<uint32_t>::max()) fail(label + ": too many vertices");
        auto checkCount = [&](size_t count, const char *name) {
            if (count != n)
                fail(label + ": " + name + " has " + std::to_string(count) +
                     " elements, POSITION has " + std::to_string(n));
        };
        if (int a = attribute("NORMAL"); a >= 0) {
            m.normals = readVectors<3>(a, {kFloat, kByte, kShort}, label, "NORMAL");
            checkCount(m.normals.size(), "NORMAL");
        }
        if (int a = attribute("TANGENT"); a >= 0) {
            m.tangents = readVectors<4>(a, {kFloat, kByte, kShort}, label, "TANGENT");
            checkCount(m.tangents.size(), "TANGENT");
        }
        if (int a = attribute("TEXCOORD_0"); a >= 0) {
            m.uv0 = readVectors<2>(a, {kFloat, kByte, kUnsignedByte, kShort, kUnsignedShort}, label,
                                   "TEXCOORD_0");
            checkCount(m.uv0.size(), "TEXCOORD_0");
        } else {
            m.uv0.assign(n, glm::vec2(0.f));
            m.hasUVs = false;
        }

        // Indices (glTF: Meshes), then triangle lists.
        std::vector<uint32_t> idx;
        if (prim.indices >= 0) {
            const std::vector<double> raw =
                readAccessor(prim.indices, 1, {kUnsignedByte, kUnsignedShort, kUnsignedInt},
                             label + ": indices");
            idx.resize(raw.size());
            for (size_t i = 0; i < raw.size(); ++i) {
                if (raw[i] >= double(n))
                    fail(label + ": index " + std::to_string(i) + " is " +
                         std::to_string(uint64_t(raw[i])) + ", out of range (" + std::to_string(n) +
                         " vertices)");
                idx[i] = uint32_t(raw[i]);
            }
        } else {
            idx.resize(n);
            for (size_t i = 0; i < n; ++i) idx[i] = uint32_t(i);
        }
        m.indices = triangulate(idx, mode, label);
        if (m.indices.empty()) {
            warn(label + " has no triangles (skipped)");
            return -1;
        }

        // Material.
        if (prim.material >= 0) {
            if (size_t(prim.material) >= model_.materials.size())
                fail(label + ": material " + std::to_string(prim.material) +
                     " does not exist (the file has " + std::to_string(model_.materials.size()) +
                     ")");
            m.material = materialOffset_ + prim.material;
            if (const auto &t = uvTransforms_[size_t(prim.material)]; t && m.hasUVs)
                for (glm::vec2 &uv : m.uv0) {
                    uv = t->apply(uv);
                    // Finite factors can still overflow float (a scale of 1e300).
                    if (!std::isfinite(uv.x) || !std::isfinite(uv.y))
                        fail(label + ": TEXCOORD_0 under material " +
                             std::to_string(prim.material) +
                             "'s KHR_texture_transform is not a finite number");
                }
        } else {
            m.material = defaultMaterial();
        }

        // Normals: generated (smooth) when absent; stored ones normalised.
        if (m.normals.empty()) {
            // glTF asks for flat normals here; plumb generates smooth ones (one stable
            // warning per file; Mesh::generatedNormals says which meshes).
            generateNormals(m);
            warn(
                "primitives without NORMAL: smooth normals were generated (glTF "
                "specifies flat normals)");
        } else {
            size_t zero = 0;
            for (glm::vec3 &nn : m.normals) {
                const float l = glm::length(nn);
                if (l > 0)
                    nn /= l;
                else
                    ++zero;
            }
            if (zero) {
                Mesh copy = m;
                generateNormals(copy);
                for (size_t i = 0; i < n; ++i)
                    if (!(glm::length(m.normals[i]) > 0)) m.normals[i] = copy.normals[i];
                warn(label + ": NORMAL has " + std::to_string(zero) +
                     " zero-length vectors, replaced by generated smooth normals");
            }
        }

        // Tangents: generated when absent; stored ones orthonormalised against N
        // (Gram-Schmidt), w = +-1.
        if (m.tangents.empty()) {
            generateTangents(m);
        } else {
            size_t bad = 0;
            for (size_t i = 0; i < n; ++i) {
                const glm::vec3 N = m.normals[i];
                glm::vec3 T = glm::vec3(m.tangents[i]);
                T -= N * glm::dot(N, T);
                const float l = glm::length(T);
                if (l > 1e-6f) {
                    T /= l;
                } else {
                    // Any unit vector perpendicular to N.
                    const glm::vec3 a =
                        std::abs(N.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
                    T = glm::normalize(glm::cross(a, N));
                    ++bad;
                }
                m.tangents[i] = glm::vec4(T, m.tangents[i].w < 0.f ? -1.f : 1.f);
            }
            if (bad)
                warn(label + ": TANGENT has " + std::to_string(bad) +
                     " vectors that are zero or parallel to the normal (replaced)");
        }

        scene_.meshes.push_back(std::move(m));
        return int(scene_.meshes.size()) - 1;
    }

    // glTF (Meshes, topology types): strips p_i = {v_i, v_{i+(1+i%2)}, v_{i+(2-i%2)}}
    // (alternate triangles swap their last two corners to keep the winding), fans p_i =
    // {v_{i+1}, v_{i+2}, v_0}.
    std::vector<uint32_t> triangulate(const std::vector<uint32_t> &v, int mode,
                                      const std::string &label) {
        std::vector<uint32_t> out;
        const size_t n = v.size();
        if (mode == kTriangles) {
            if (n % 3)
                warn(label + ": " + std::to_string(n) +
                     " indices are not a multiple of 3 (the rest ignored)");
            out.assign(v.begin(), v.begin() + (n / 3) * 3);
        } else if (mode == kTriangleStrip) {
            for (size_t i = 0; i + 2 < n; ++i) {
                out.push_back(v[i]);
                out.push_back(v[i + 1 + i % 2]);
                out.push_back(v[i + 2 - i % 2]);
            }
        } else {  // kTriangleFan
            for (size_t i = 0; i + 2 < n; ++i) {
                out.push_back(v[i + 1]);
                out.push_back(v[i + 2]);
                out.push_back(v[0]);
            }
        }
        return out;
    }

    // ---- Nodes (glTF: Nodes and Hierarchy) -------------------------------------------

    glm::dmat4 localMatrix(int index) const {
        const tinygltf::Node &n = model_.nodes[size_t(index)];
        const std::string label =
            "node " + std::to_string(index) + (n.name.empty() ? "" : " " + quoted(n.name));
        auto check = [&](const std::vector<double> &v, size_t size, const char *key) {
            if (!v.empty() && v.size() != size)
                fail(label + ": " + key + " has " + std::to_string(v.size()) + " numbers, not " +
                     std::to_string(size));
            for (double x : v)
                if (!std::isfinite(x)) fail(label + ": " + key + " has a non-finite value");
        };
        if (!n.matrix.empty()) {
            check(n.matrix, 16, "matrix");
            return glm::make_mat4(n.matrix.data());  // column-major, as glTF stores it
        }
        check(n.translation, 3, "translation");
        check(n.rotation, 4, "rotation");
        check(n.scale, 3, "scale");
        glm::dmat4 T(1.0), R(1.0), S(1.0);
        if (!n.translation.empty())
            T = glm::translate(glm::dmat4(1.0),
                               glm::dvec3(n.translation[0], n.translation[1], n.translation[2]));
        if (!n.rotation.empty()) {
            // glTF stores (x, y, z, w); glm's constructor takes (w, x, y, z).
            glm::dquat q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
            if (!(glm::length(q) > 0)) fail(label + ": rotation is a zero quaternion");
            R = glm::mat4_cast(glm::normalize(q));
        }
        if (!n.scale.empty())
            S = glm::scale(glm::dmat4(1.0), glm::dvec3(n.scale[0], n.scale[1], n.scale[2]));
        return T * R * S;  // glTF (Transformations): M = T * R * S
    }

    void traverseNodes() {
        const size_t nodeCount = model_.nodes.size();
        std::vector<int> roots;
        if (!model_.scenes.empty()) {
            int s = model_.defaultScene >= 0 ? model_.defaultScene : 0;
            if (size_t(s) >= model_.scenes.size())
                fail("scene " + std::to_string(s) + " does not exist (the file has " +
                     std::to_string(model_.scenes.size()) + ")");
            roots = model_.scenes[size_t(s)].nodes;
        } else {
            std::vector<char> isChild(nodeCount, 0);
            for (const tinygltf::Node &n : model_.nodes)
                for (int c : n.children)
                    if (c >= 0 && size_t(c) < nodeCount) isChild[size_t(c)] = 1;
            for (size_t i = 0; i < nodeCount; ++i)
                if (!isChild[i]) roots.push_back(int(i));
        }

        // Depth-first without recursion (a deep chain must not overflow the stack); a
        // node met again on its own path is a cycle.
        struct Item {
            int node;
            glm::dmat4 parent;
            bool exit;
        };
        std::vector<Item> stack;
        for (auto it = roots.rbegin(); it != roots.rend(); ++it)
            stack.push_back({*it, root_, false});
        std::vector<char> onPath(nodeCount, 0);
        size_t visits = 0;
        while (!stack.empty()) {
            Item item = stack.back();
            stack.pop_back();
            if (item.exit) {
                onPath[size_t(item.node)] = 0;
                continue;
            }
            if (item.node < 0 || size_t(item.node) >= nodeCount)
                fail("node " + std::to_string(item.node) + " does not exist (the file has " +
                     std::to_string(nodeCount) + ")");
            if (onPath[size_t(item.node)])
                fail("node " + std::to_string(item.node) +
                     " is its own ancestor (the node hierarchy has a cycle)");
            if (++visits > (size_t(1) << 20))
                fail("the node hierarchy is not a tree (over 2^20 node visits)");
            const glm::dmat4 world = item.parent * localMatrix(item.node);
            visitNode(item.node, world);
            onPath[size_t(item.node)] = 1;
            stack.push_back({item.node, world, true});
            const auto &children = model_.nodes[size_t(item.node)].children;
            for (auto it = children.rbegin(); it != children.rend(); ++it)
                stack.push_back({*it, world, false});
        }
    }

    void visitNode(int index, const glm::dmat4 &world) {
        const tinygltf::Node &n = model_.nodes[size_t(index)];
        const std::string nodeName = n.name.empty() ? "node " + std::to_string(index) : n.name;
        const glm::mat4 model(world);
        // A finite double matrix can overflow float (a translation of 1e39): such a node
        // would put a mesh or a camera at infinity.
        bool finiteInFloat = true;
        for (int c = 0; c < 4; ++c)
            for (int k = 0; k < 4; ++k) finiteInFloat = finiteInFloat && std::isfinite(model[c][k]);
        if (n.skin >= 0) warn("skins are not supported (meshes are drawn in their bind pose)");

        if (n.mesh >= 0) {
            if (size_t(n.mesh) >= model_.meshes.size())
                fail("node " + std::to_string(index) + ": mesh " + std::to_string(n.mesh) +
                     " does not exist (the file has " + std::to_string(model_.meshes.size()) + ")");
            const glm::mat3 m3(model);
            const float det = glm::determinant(m3);
            if (!finiteInFloat || !std::isfinite(det) || std::abs(det) < 1e-30f) {
                warn("node " + quoted(nodeName) +
                     " has a singular transform (its mesh is skipped)");
            } else {
                const glm::mat3 normalMatrix = glm::transpose(glm::inverse(m3));
                for (size_t p = 0; p < model_.meshes[size_t(n.mesh)].primitives.size(); ++p) {
                    const int mi = mesh(n.mesh, int(p));
                    if (mi < 0) continue;
                    Instance inst;
                    inst.mesh = mi;
                    inst.model = model;
                    inst.normalMatrix = normalMatrix;
                    inst.node = nodeName;
                    inst.objectId = int(scene_.instances.size());
                    scene_.instances.push_back(inst);
                }
            }
        }

        if (n.camera >= 0) {
            if (size_t(n.camera) >= model_.cameras.size())
                fail("node " + std::to_string(index) + ": camera " + std::to_string(n.camera) +
                     " does not exist (the file has " + std::to_string(model_.cameras.size()) +
                     ")");
            const tinygltf::Camera &c = model_.cameras[size_t(n.camera)];
            if (c.type == "perspective") {
                const auto &p = c.perspective;
                // Below pi: a larger double (1e300) would also overflow the float yfov.
                if (!(p.yfov > 0) || !(p.yfov < 3.14159265358979323846))
                    fail("camera " + std::to_string(n.camera) +
                         ": yfov must be a positive number below pi (radians)");
                if (!finiteInFloat)
                    fail("node " + std::to_string(index) + ": camera " + std::to_string(n.camera) +
                         ": the node's world transform is not finite in float");
                CameraDesc d;
                d.cameraToWorld = model;
                d.yfov = float(p.yfov);
                d.znear = std::isfinite(p.znear) && p.znear > 0 ? float(p.znear) : 0.f;
                d.zfar = std::isfinite(p.zfar) && p.zfar > 0 ? float(p.zfar) : 0.f;
                d.aspectRatio =
                    std::isfinite(p.aspectRatio) && p.aspectRatio > 0 ? float(p.aspectRatio) : 0.f;
                d.source = "glTF camera " + std::to_string(n.camera) +
                           (c.name.empty() ? "" : " " + quoted(c.name));
                scene_.gltfCameras.push_back(d);
            } else {
                warn(c.type == "orthographic"
                         ? "orthographic cameras are not supported (ignored)"
                         : "camera type " + quoted(c.type) + " is not supported (ignored)");
            }
        }

        if (const tinygltf::Value *ext = extension(n.extensions, "KHR_lights_punctual")) {
            const tinygltf::Value *li = member(*ext, "light");
            if (!li || !li->IsNumber())
                fail("node " + std::to_string(index) + ": KHR_lights_punctual has no light index");
            const int l = li->GetNumberAsInt();
            if (l < 0 || size_t(l) >= model_.lights.size())
                fail("node " + std::to_string(index) + ": light " + std::to_string(l) +
                     " does not exist (the file has " + std::to_string(model_.lights.size()) + ")");
            placeLight(l, model);
        }
    }

    // KHR_lights_punctual: a light sits at its node's origin and shines down its local
    // -Z.
    void placeLight(int index, const glm::mat4 &world) {
        const tinygltf::Light &gl = model_.lights[size_t(index)];
        const std::string label =
            "light " + std::to_string(index) + (gl.name.empty() ? "" : " " + quoted(gl.name));
        Light l;
        if (gl.type == "point")
            l.type = Light::Type::Point;
        else if (gl.type == "directional")
            l.type = Light::Type::Directional;
        else if (gl.type == "spot")
            l.type = Light::Type::Spot;
        else {
            warn("light type " + quoted(gl.type) + " is not supported (ignored)");
            return;
        }
        l.name = gl.name.empty() ? "light " + std::to_string(index) : gl.name;
        if (gl.color.size() == 3)
            l.color = glm::vec3(float(gl.color[0]), float(gl.color[1]), float(gl.color[2]));
        l.intensity = float(gl.intensity);
        if (!std::isfinite(l.color.x + l.color.y + l.color.z + l.intensity))
            fail(label + ": color or intensity is not a finite number");
        l.position = glm::vec3(world[3]);
        const glm::vec3 dir = glm::vec3(world * glm::vec4(0.f, 0.f, -1.f, 0.f));
        if (!(glm::length(dir) > 0)) fail(label + ": its node's transform is singular");
        l.direction = glm::normalize(dir);
        if (l.type == Light::Type::Spot) {
            l.innerConeAngle = float(gl.spot.innerConeAngle);
            l.outerConeAngle = float(gl.spot.outerConeAngle);
        }
        if (gl.range > 0) {
            l.range = float(gl.range);
            warn("KHR_lights_punctual range is ignored by both renderers");
        }
        scene_.lights.push_back(l);
    }

    const std::string file_;
    Scene &scene_;
    const glm::dmat4 root_;
    fs::path baseDir_;
    bool binary_ = false;
    tinygltf::Model model_;
    int materialOffset_ = 0;
    int defaultMaterial_ = -1;
    std::vector<std::optional<UvTransform>> uvTransforms_;  // per glTF material, to bake
    std::map<std::pair<int, int>, int> meshes_;             // (mesh, primitive) -> scene mesh, -1
    std::map<std::pair<int, int>, int> textures_;           // (texture, encoding) -> scene texture
    std::vector<std::optional<DecodedImage>> images_;
};

}  // namespace

void loadGltf(const std::string &path, Scene &scene, const glm::mat4 &rootTransform) {
    // Load into a copy so that a failure leaves `scene` as it was.
    Scene loaded = scene;
    try {
        GltfLoader(path, loaded, rootTransform).load();
    } catch (const InputError &) {
        throw;
    } catch (const std::bad_alloc &) {
        throw InputError(path, "out of memory while loading (a count in the file is too large?)");
    } catch (const std::exception &e) {
        throw InputError(path, "cannot load: " + oneLine(e.what()));
    }
    scene = std::move(loaded);
}

}  // namespace plumb
