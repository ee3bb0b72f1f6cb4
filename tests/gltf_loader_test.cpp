// glTF loading (src/scene/gltf_loader.cpp). Expected values never come from the loader:
// counts and transforms are computed here from the file's own JSON (nlohmann::json, the
// .glb JSON chunk read from its header), and the handmade files below carry their
// expected values, worked out by hand, next to them.
#include "scene/gltf_loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <glm/glm.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>

#include "core/error.h"
#include "image/color.h"
#include "image/image_io.h"
#include "test_util.h"

namespace plumb {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// ---- Independent reading of glTF JSON ------------------------------------------------

std::vector<uint8_t> readBytes(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
}

// The JSON of a .gltf, or of a .glb's first chunk (glTF: Binary glTF Layout; 12-byte
// header, then chunk length, chunk type 'JSON', chunk data).
json readGltfJson(const std::string &path) {
    std::vector<uint8_t> b = readBytes(path);
    if (b.size() >= 4 && std::memcmp(b.data(), "glTF", 4) == 0) {
        uint32_t len = 0, type = 0;
        std::memcpy(&len, &b[12], 4);
        std::memcpy(&type, &b[16], 4);
        EXPECT_EQ(type, 0x4E4F534Au) << path << ": first chunk is not JSON";
        return json::parse(b.begin() + 20, b.begin() + 20 + len);
    }
    return json::parse(b.begin(), b.end());
}

// Triangles one primitive draws, from its accessor counts (glTF: Meshes).
size_t primitiveTriangles(const json &j, const json &prim) {
    const int mode = prim.value("mode", 4);
    size_t n =
        prim.contains("indices")
            ? j["accessors"][prim["indices"].get<int>()]["count"].get<size_t>()
            : j["accessors"][prim["attributes"]["POSITION"].get<int>()]["count"].get<size_t>();
    if (mode == 4) return n / 3;
    if (mode == 5 || mode == 6) return n >= 3 ? n - 2 : 0;
    return 0;
}

struct ExpectedCounts {
    size_t triangles = 0, instances = 0, materials = 0, meshes = 0;
};

// Walks the default scene (or scene 0, or all roots) of `j` and counts per node use.
ExpectedCounts expectedCounts(const json &j) {
    ExpectedCounts c;
    std::vector<int> roots;
    const size_t nodeCount = j.contains("nodes") ? j["nodes"].size() : 0;
    if (j.contains("scenes") && !j["scenes"].empty()) {
        roots = j["scenes"][j.value("scene", 0)].value("nodes", std::vector<int>{});
    } else {
        std::vector<bool> child(nodeCount, false);
        for (const json &n : j["nodes"])
            for (int k : n.value("children", std::vector<int>{})) child[size_t(k)] = true;
        for (size_t i = 0; i < nodeCount; ++i)
            if (!child[i]) roots.push_back(int(i));
    }
    bool needsDefault = false;
    std::set<std::pair<int, int>> usedPrims;
    std::function<void(int)> visit = [&](int n) {
        const json &node = j["nodes"][n];
        if (node.contains("mesh")) {
            const int m = node["mesh"].get<int>();
            const json &prims = j["meshes"][m]["primitives"];
            for (size_t p = 0; p < prims.size(); ++p) {
                const size_t t = primitiveTriangles(j, prims[p]);
                if (t == 0) continue;
                c.triangles += t;
                c.instances += 1;
                usedPrims.insert({m, int(p)});
                if (!prims[p].contains("material")) needsDefault = true;
            }
        }
        for (int k : node.value("children", std::vector<int>{})) visit(k);
    };
    for (int r : roots) visit(r);
    c.materials = (j.contains("materials") ? j["materials"].size() : 0) + (needsDefault ? 1 : 0);
    c.meshes = usedPrims.size();
    return c;
}

// glTF (Transformations): a node's local matrix from its JSON, without glm's quaternion
// code.
glm::dmat4 localFromJson(const json &node) {
    glm::dmat4 m(1.0);
    if (node.contains("matrix")) {
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) m[c][r] = node["matrix"][c * 4 + r].get<double>();
        return m;
    }
    std::vector<double> t = node.value("translation", std::vector<double>{0, 0, 0});
    std::vector<double> q = node.value("rotation", std::vector<double>{0, 0, 0, 1});
    std::vector<double> s = node.value("scale", std::vector<double>{1, 1, 1});
    const double x = q[0], y = q[1], z = q[2], w = q[3];
    // Rotation matrix of the unit quaternion (x, y, z, w), rows.
    const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
                            {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
                            {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}};
    for (int col = 0; col < 3; ++col)
        for (int row = 0; row < 3; ++row) m[col][row] = R[row][col] * s[size_t(col)];
    m[3] = glm::dvec4(t[0], t[1], t[2], 1.0);
    return m;
}

std::string matStr(const glm::mat4 &m) {
    std::ostringstream o;
    o << "[";
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) o << m[c][r] << (c < 3 ? " " : "");
        o << (r < 3 ? "; " : "]");
    }
    return o.str();
}

float maxAbsDiff(const glm::mat4 &a, const glm::mat4 &b) {
    float d = 0;
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) d = std::max(d, std::abs(a[c][r] - b[c][r]));
    return d;
}

const std::vector<std::string> kModels = {
    "BoomBox/BoomBox.gltf",
    "BoxTextured/BoxTextured.glb",
    "DamagedHelmet/DamagedHelmet.glb",
    "MetalRoughSpheresNoTextures/MetalRoughSpheresNoTextures.glb",
    "NormalTangentMirrorTest/NormalTangentMirrorTest.glb",
    "NormalTangentTest/NormalTangentTest.glb",
    "OrientationTest/OrientationTest.glb",
    "Suzanne/Suzanne.gltf",
    "TextureCoordinateTest/TextureCoordinateTest.glb",
    "TwoSidedPlane/TwoSidedPlane.gltf",
    "WaterBottle/WaterBottle.gltf",
};

// ---- Handmade glTF files with data-URI buffers ---------------------------------------

std::string base64(const std::vector<uint8_t> &data) {
    static const char *abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < data.size(); i += 3) {
        uint32_t v = uint32_t(data[i]) << 16;
        if (i + 1 < data.size()) v |= uint32_t(data[i + 1]) << 8;
        if (i + 2 < data.size()) v |= data[i + 2];
        out += abc[(v >> 18) & 63];
        out += abc[(v >> 12) & 63];
        out += i + 1 < data.size() ? abc[(v >> 6) & 63] : '=';
        out += i + 2 < data.size() ? abc[v & 63] : '=';
    }
    return out;
}

constexpr int kFloat = 5126, kU8 = 5121, kU16 = 5123, kU32 = 5125, kI8 = 5120;

class GltfBuilder {
  public:
    GltfBuilder() {
        j["asset"] = {{"version", "2.0"}};
        j["accessors"] = json::array();
        j["bufferViews"] = json::array();
    }
    // Appends bytes (4-byte aligned) and a bufferView over them.
    int view(const void *data, size_t size, size_t stride = 0) {
        while (bin.size() % 4) bin.push_back(0);
        json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", size}};
        if (stride) v["byteStride"] = stride;
        const uint8_t *p = static_cast<const uint8_t *>(data);
        bin.insert(bin.end(), p, p + size);
        j["bufferViews"].push_back(v);
        return int(j["bufferViews"].size()) - 1;
    }
    int accessor(int view, size_t offset, int componentType, size_t count, const char *type,
                 bool normalized = false) {
        json a = {{"bufferView", view},
                  {"byteOffset", offset},
                  {"componentType", componentType},
                  {"count", count},
                  {"type", type}};
        if (normalized) a["normalized"] = true;
        j["accessors"].push_back(a);
        return int(j["accessors"].size()) - 1;
    }
    int floats(const std::vector<float> &v, const char *type, int components) {
        return accessor(view(v.data(), v.size() * 4), 0, kFloat, v.size() / size_t(components),
                        type);
    }
    template <class T>
    int indices(const std::vector<T> &v, int componentType) {
        return accessor(view(v.data(), v.size() * sizeof(T)), 0, componentType, v.size(), "SCALAR");
    }
    // One mesh with one primitive, one node using it; returns the primitive JSON to edit.
    json &addMeshNode(const json &attributes, int indicesAccessor = -1, int mode = 4) {
        json prim = {{"attributes", attributes}};
        if (indicesAccessor >= 0) prim["indices"] = indicesAccessor;
        if (mode != 4) prim["mode"] = mode;
        j["meshes"].push_back({{"name", "m" + std::to_string(j["meshes"].size())},
                               {"primitives", json::array({prim})}});
        j["nodes"].push_back({{"mesh", j["meshes"].size() - 1}});
        return j["meshes"].back()["primitives"][0];
    }
    std::string write(const std::string &dir, const std::string &name) {
        j["buffers"] =
            json::array({{{"byteLength", bin.size()},
                          {"uri", "data:application/octet-stream;base64," + base64(bin)}}});
        const std::string path = (fs::path(dir) / name).string();
        std::ofstream(path) << j.dump(1);
        return path;
    }
    json j;
    std::vector<uint8_t> bin;
};

// A unit right triangle in the XY plane facing +Z, uv = xy (with v down the image).
GltfBuilder triangleBuilder() {
    GltfBuilder b;
    const int pos = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    const int uv = b.floats({0, 0, 1, 0, 0, 1}, "VEC2", 2);
    b.addMeshNode({{"POSITION", pos}, {"TEXCOORD_0", uv}});
    return b;
}

std::string outDir() {
    return test::outputDir("gltf_loader");
}

// A small PNG written with plumb's own writer; values are k/255 so they survive 8 bits.
std::string writePng(const std::string &name, int w, int h, int channels,
                     const std::vector<float> &pixels) {
    Image img(w, h, channels);
    img.pixels = pixels;
    const std::string path = (fs::path(outDir()) / name).string();
    writeImage8(path, img);
    return path;
}

// Expects `f` to throw an InputError whose message is one line and contains every part.
void expectInputError(const std::function<void()> &f, const std::vector<std::string> &parts) {
    try {
        f();
        ADD_FAILURE() << "expected an InputError mentioning '" << parts[0] << "', nothing thrown";
    } catch (const InputError &e) {
        const std::string what = e.what();
        EXPECT_EQ(what.find('\n'), std::string::npos) << "message spans lines: " << what;
        for (const std::string &p : parts)
            EXPECT_NE(what.find(p), std::string::npos)
                << "expected '" << p << "' in the message, seen: " << what;
    } catch (const std::exception &e) {
        ADD_FAILURE() << "expected InputError, seen another exception: " << e.what();
    }
}

bool hasWarning(const Scene &s, const std::string &part) {
    for (const std::string &w : s.warnings.list())
        if (w.find(part) != std::string::npos) return true;
    return false;
}

std::string warningsStr(const Scene &s) {
    std::string out;
    for (const std::string &w : s.warnings.list()) out += "\n  " + w;
    return out.empty() ? " (none)" : out;
}

// ---- Shared models --------------------------------------------------------------------

TEST(GltfLoader, AllSharedModelsLoad) {
    PLUMB_REQUIRE_SHARED_ASSET(probe, "models/BoxTextured/BoxTextured.glb");
    for (const std::string &rel : kModels) {
        const std::string path = test::sharedAsset("models/" + rel);
        ASSERT_FALSE(path.empty()) << rel << " is missing from ../shared/assets/models";
        SCOPED_TRACE(path);
        Scene scene;
        ASSERT_NO_THROW(loadGltf(path, scene)) << path;
        const json j = readGltfJson(path);
        const ExpectedCounts e = expectedCounts(j);
        EXPECT_EQ(scene.triangleCount(), e.triangles) << path << ": triangles over instances";
        EXPECT_EQ(scene.instances.size(), e.instances) << path << ": instances";
        EXPECT_EQ(scene.materials.size(), e.materials) << path << ": materials";
        EXPECT_EQ(scene.meshes.size(), e.meshes) << path << ": meshes (one per used primitive)";
        EXPECT_EQ(scene.gltfNodeCount, int(j["nodes"].size())) << path;
        for (size_t i = 0; i < scene.instances.size(); ++i)
            EXPECT_EQ(scene.instances[i].objectId, int(i)) << path;
        for (const Mesh &m : scene.meshes) {
            const size_t n = m.positions.size();
            EXPECT_EQ(m.normals.size(), n) << path << " " << m.name;
            EXPECT_EQ(m.tangents.size(), n) << path << " " << m.name;
            EXPECT_EQ(m.uv0.size(), n) << path << " " << m.name;
            EXPECT_EQ(m.indices.size() % 3, 0u) << path << " " << m.name;
            for (uint32_t i : m.indices) ASSERT_LT(i, n) << path << " " << m.name;
            EXPECT_GE(m.material, 0);
            EXPECT_LT(m.material, int(scene.materials.size()));
        }
        for (const Texture &t : scene.textures) {
            ASSERT_TRUE(t.image && t.stored) << path << " " << t.name;
            EXPECT_EQ(t.image->channels, 4) << t.name;
            EXPECT_EQ(t.stored->channels, 4) << t.name;
        }
        std::cout << rel << ": " << scene.meshes.size() << " meshes, " << scene.instances.size()
                  << " instances, " << scene.triangleCount() << " triangles, "
                  << scene.materials.size() << " materials, " << scene.textures.size()
                  << " textures; warnings:" << warningsStr(scene) << "\n";
    }
}

// OrientationTest: arrows placed by TRS and by matrix. The loader's per-instance model
// matrix must equal the world matrix computed here from the JSON.
TEST(GltfLoader, OrientationTestWorldTransforms) {
    PLUMB_REQUIRE_SHARED_ASSET(path, "models/OrientationTest/OrientationTest.glb");
    Scene scene;
    loadGltf(path, scene);
    const json j = readGltfJson(path);
    std::map<std::string, glm::dmat4> expected;
    std::function<void(int, glm::dmat4)> visit = [&](int n, glm::dmat4 parent) {
        const glm::dmat4 world = parent * localFromJson(j["nodes"][n]);
        expected[j["nodes"][n].value("name", "node " + std::to_string(n))] = world;
        for (int k : j["nodes"][n].value("children", std::vector<int>{})) visit(k, world);
    };
    for (int r : j["scenes"][j.value("scene", 0)]["nodes"]) visit(r, glm::dmat4(1.0));
    int matrixNodes = 0, trsNodes = 0;
    for (const json &n : j["nodes"]) (n.contains("matrix") ? matrixNodes : trsNodes) += 1;
    EXPECT_GT(matrixNodes, 0);
    EXPECT_GT(trsNodes, 0);
    ASSERT_EQ(scene.instances.size(), expected.size());
    for (const Instance &inst : scene.instances) {
        ASSERT_TRUE(expected.count(inst.node)) << "unexpected node " << inst.node;
        const glm::mat4 e(expected[inst.node]);
        EXPECT_LT(maxAbsDiff(inst.model, e), 1e-5f)
            << path << " node " << inst.node << ": expected " << matStr(e) << ", seen "
            << matStr(inst.model);
        const glm::mat3 en = glm::transpose(glm::inverse(glm::mat3(e)));
        EXPECT_LT(maxAbsDiff(glm::mat4(inst.normalMatrix), glm::mat4(en)), 1e-5f)
            << "normalMatrix of " << inst.node;
    }
    // The two kinds must disagree with their transposes (a transposed matrix or a
    // conjugated quaternion would still pass a symmetric check).
    for (const char *name : {"ArrowX1", "ArrowX2", "ArrowY2", "ArrowZ2"}) {
        const glm::mat3 r(expected[name]);
        EXPECT_GT(maxAbsDiff(glm::mat4(r), glm::mat4(glm::transpose(r))), 0.05f) << name;
    }
}

// Roles decide the encoding: baseColor and emissive sRGB-decoded, the others linear; the
// stored texels are kept undecoded.
TEST(GltfLoader, TexturesDecodedByRole) {
    PLUMB_REQUIRE_SHARED_ASSET(path, "models/WaterBottle/WaterBottle.gltf");
    Scene scene;
    loadGltf(path, scene);
    ASSERT_EQ(scene.materials.size(), 1u);
    const Material &m = scene.materials[0];
    struct Expect {
        const char *slot;
        TextureRef ref;
        TextureEncoding enc;
    };
    for (const Expect &e :
         {Expect{"baseColor", m.baseColorTexture, TextureEncoding::Srgb},
          Expect{"emissive", m.emissiveTexture, TextureEncoding::Srgb},
          Expect{"metallicRoughness", m.metallicRoughnessTexture, TextureEncoding::Linear},
          Expect{"normal", m.normalTexture, TextureEncoding::Linear},
          Expect{"occlusion", m.occlusionTexture, TextureEncoding::Linear}}) {
        ASSERT_TRUE(e.ref.valid()) << e.slot;
        const Texture &t = scene.textures[size_t(e.ref.texture)];
        EXPECT_EQ(t.encoding, e.enc) << e.slot;
        EXPECT_TRUE(fs::exists(t.name)) << e.slot << ": name should be the file, seen " << t.name;
        EXPECT_EQ(t.bitsPerChannel, 8) << t.name;
        EXPECT_EQ(t.wrapS, Wrap::Repeat);
        EXPECT_EQ(t.wrapT, Wrap::Repeat);
        const Image &img = *t.image, &st = *t.stored;
        ASSERT_EQ(img.width, st.width);
        for (int k = 0; k < 50; ++k) {
            const int x = (k * 37) % img.width, y = (k * 91) % img.height;
            for (int c = 0; c < 4; ++c) {
                const float s = st.at(x, y)[c];
                const float expected =
                    (e.enc == TextureEncoding::Srgb && c < 3) ? srgbToLinear(s) : s;
                EXPECT_NEAR(img.at(x, y)[c], expected, 1e-6f)
                    << t.name << " texel " << x << "," << y;
            }
        }
    }
    // WaterBottle packs occlusion, roughness and metallic into one image.
    EXPECT_EQ(scene.textures[size_t(m.occlusionTexture.texture)].stored,
              scene.textures[size_t(m.metallicRoughnessTexture.texture)].stored);

    PLUMB_REQUIRE_SHARED_ASSET(glb, "models/BoxTextured/BoxTextured.glb");
    Scene box;
    loadGltf(glb, box);
    ASSERT_EQ(box.textures.size(), 1u);
    EXPECT_EQ(box.textures[0].name, glb + "#image 0");
    EXPECT_EQ(box.textures[0].encoding, TextureEncoding::Srgb);
    EXPECT_EQ(box.textures[0].minFilter, 9986);
    EXPECT_EQ(box.textures[0].magFilter, 9729);
}

// ---- Handmade files -----------------------------------------------------------------

// One image used as baseColor (sRGB) and as metallicRoughness (linear): two Textures over
// the same stored texels. An RGB PNG gets alpha 1; a grey one is expanded to grey RGB.
TEST(GltfLoader, ImageUsedAsSrgbAndLinearGivesTwoTextures) {
    const std::string rgb =
        writePng("rgb.png", 2, 1, 3, {51 / 255.f, 102 / 255.f, 204 / 255.f, 1.f, 0.f, 128 / 255.f});
    const std::string grey = writePng("grey.png", 1, 1, 1, {64 / 255.f});
    GltfBuilder b = triangleBuilder();
    b.j["images"] = {{{"uri", "rgb.png"}},
                     {{"uri", "data:image/png;base64," + base64(readBytes(grey))}}};
    b.j["samplers"] = {{{"wrapS", 33071}, {"wrapT", 33648}}};
    b.j["textures"] = {{{"source", 0}, {"sampler", 0}}, {{"source", 1}}};
    b.j["materials"] = {
        {{"pbrMetallicRoughness",
          {{"baseColorTexture", {{"index", 0}}}, {"metallicRoughnessTexture", {{"index", 0}}}}},
         {"occlusionTexture", {{"index", 1}}}}};
    b.j["meshes"][0]["primitives"][0]["material"] = 0;
    const std::string path = b.write(outDir(), "two_encodings.gltf");
    Scene s;
    loadGltf(path, s);
    ASSERT_EQ(s.textures.size(), 3u)
        << "(texture 0, sRGB), (texture 0, linear), (texture 1, linear)";
    const Material &m = s.materials[0];
    const Texture &bc = s.textures[size_t(m.baseColorTexture.texture)];
    const Texture &mr = s.textures[size_t(m.metallicRoughnessTexture.texture)];
    const Texture &occ = s.textures[size_t(m.occlusionTexture.texture)];
    EXPECT_NE(m.baseColorTexture.texture, m.metallicRoughnessTexture.texture);
    EXPECT_EQ(bc.encoding, TextureEncoding::Srgb);
    EXPECT_EQ(mr.encoding, TextureEncoding::Linear);
    EXPECT_EQ(bc.stored, mr.stored);
    EXPECT_EQ(bc.wrapS, Wrap::ClampToEdge);
    EXPECT_EQ(bc.wrapT, Wrap::MirroredRepeat);
    EXPECT_EQ(occ.wrapS, Wrap::Repeat) << "no sampler: glTF default REPEAT";
    EXPECT_EQ(bc.name, (fs::path(outDir()) / "rgb.png").string());
    EXPECT_EQ(occ.name, path + "#image 1");
    // Stored: (51, 102, 204)/255 with alpha 1; decoded: the exact sRGB function.
    const float stored[4] = {51 / 255.f, 102 / 255.f, 204 / 255.f, 1.f};
    for (int c = 0; c < 4; ++c) {
        EXPECT_NEAR(mr.image->at(0, 0)[c], stored[c], 1e-6f) << "channel " << c;
        EXPECT_NEAR(bc.stored->at(0, 0)[c], stored[c], 1e-6f) << "channel " << c;
        const float lin = c < 3 ? srgbToLinear(stored[c]) : 1.f;
        EXPECT_NEAR(bc.image->at(0, 0)[c], lin, 1e-6f) << "channel " << c;
    }
    // 204/255 = 0.8 decodes to ((0.8 + 0.055) / 1.055)^2.4 = 0.6038.
    EXPECT_NEAR(bc.image->at(0, 0)[2], 0.603827f, 1e-5f);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(occ.image->at(0, 0)[c], 64 / 255.f, 1e-6f);
    EXPECT_EQ(occ.image->at(0, 0)[3], 1.f);
}

// KHR_texture_transform with one transform on every slot: baked into uv0.
// offset (0.5, 0.25), rotation pi/2, scale (2, 3): u' = 0.5 + cos r 2u + sin r 3v = 0.5 +
// 3v, v' = 0.25 - sin r 2u + cos r 3v = 0.25 - 2u. So (0,0) -> (0.5, 0.25), (1,0) ->
// (0.5, -1.75), (0,1) -> (3.5, 0.25).
TEST(GltfLoader, TextureTransformBakedIntoUv0) {
    writePng("white.png", 1, 1, 3, {1, 1, 1});
    GltfBuilder b = triangleBuilder();
    const json tt = {{"KHR_texture_transform",
                      {{"offset", {0.5, 0.25}}, {"rotation", M_PI / 2}, {"scale", {2, 3}}}}};
    b.j["extensionsUsed"] = {"KHR_texture_transform"};
    b.j["images"] = {{{"uri", "white.png"}}};
    b.j["textures"] = {{{"source", 0}}};
    b.j["materials"] = {
        {{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}, {"extensions", tt}}}}},
         {"normalTexture", {{"index", 0}, {"extensions", tt}}}}};
    b.j["meshes"][0]["primitives"][0]["material"] = 0;
    Scene s;
    loadGltf(b.write(outDir(), "transform.gltf"), s);
    ASSERT_EQ(s.meshes.size(), 1u);
    const Mesh &m = s.meshes[0];
    // The mesh may have been re-indexed by tangent generation: look vertices up by
    // position.
    const std::map<std::pair<float, float>, glm::vec2> expected = {
        {{0.f, 0.f}, {0.5f, 0.25f}}, {{1.f, 0.f}, {0.5f, -1.75f}}, {{0.f, 1.f}, {3.5f, 0.25f}}};
    for (size_t i = 0; i < m.positions.size(); ++i) {
        const glm::vec2 e = expected.at({m.positions[i].x, m.positions[i].y});
        EXPECT_NEAR(m.uv0[i].x, e.x, 1e-6f) << "vertex " << i;
        EXPECT_NEAR(m.uv0[i].y, e.y, 1e-6f) << "vertex " << i;
    }
    EXPECT_FALSE(hasWarning(s, "not matched")) << warningsStr(s);
}

TEST(GltfLoader, DifferentTextureTransformsWarnAndAreNotBaked) {
    writePng("white.png", 1, 1, 3, {1, 1, 1});
    GltfBuilder b = triangleBuilder();
    b.j["images"] = {{{"uri", "white.png"}}};
    b.j["textures"] = {{{"source", 0}}};
    b.j["materials"] = {
        {{"pbrMetallicRoughness",
          {{"baseColorTexture",
            {{"index", 0}, {"extensions", {{"KHR_texture_transform", {{"offset", {0.5, 0}}}}}}}}}},
         {"emissiveTexture", {{"index", 0}, {"texCoord", 1}}},
         {"normalTexture", {{"index", 0}}}}};
    b.j["meshes"][0]["primitives"][0]["material"] = 0;
    const std::string path = b.write(outDir(), "transform_mixed.gltf");
    Scene s;
    loadGltf(path, s);
    const Mesh &m = s.meshes[0];
    for (size_t i = 0; i < m.positions.size(); ++i)
        EXPECT_EQ(m.uv0[i], glm::vec2(m.positions[i])) << "uv0 must stay as stored, vertex " << i;
    EXPECT_TRUE(hasWarning(s, "different KHR_texture_transforms")) << warningsStr(s);
    EXPECT_TRUE(hasWarning(s, "TEXCOORD_1")) << warningsStr(s);
    for (const std::string &w : s.warnings.list()) EXPECT_EQ(w.rfind(path + ": ", 0), 0u) << w;
}

// Interleaved vertices, stride 20: POSITION float3 at 0, TEXCOORD_0 normalized u16x2 at
// 12, NORMAL normalized i8x3 at 16 (glTF Accessor Data Types: u16 c -> c / 65535, i8 c ->
// max(c / 127, -1)).
TEST(GltfLoader, StridedNormalizedAccessors) {
    struct Vertex {
        float p[3];
        uint16_t uv[2];
        int8_t n[3];
        int8_t pad;
    };
    static_assert(sizeof(Vertex) == 20, "tightly packed");
    const Vertex v[3] = {{{0, 0, 0}, {0, 65535}, {0, 0, 127}, 0},
                         {{1, 0, 0}, {65535, 32768}, {0, 0, 127}, 0},
                         {{0, 1, 0}, {13107, 0}, {-128, 0, 0}, 0}};
    GltfBuilder b;
    const int view = b.view(v, sizeof v, 20);
    const int pos = b.accessor(view, 0, kFloat, 3, "VEC3");
    const int uv = b.accessor(view, 12, kU16, 3, "VEC2", true);
    const int nrm = b.accessor(view, 16, kI8, 3, "VEC3", true);
    b.j["extensionsUsed"] = {"KHR_mesh_quantization"};
    b.j["extensionsRequired"] = {"KHR_mesh_quantization"};
    b.addMeshNode({{"POSITION", pos}, {"TEXCOORD_0", uv}, {"NORMAL", nrm}});
    Scene s;
    loadGltf(b.write(outDir(), "strided.gltf"), s);
    ASSERT_EQ(s.meshes.size(), 1u);
    const Mesh &m = s.meshes[0];
    const glm::vec2 euv[3] = {{0, 1}, {1, 32768 / 65535.f}, {13107 / 65535.f, 0}};  // 13107 = 0.2
    const glm::vec3 en[3] = {{0, 0, 1}, {0, 0, 1}, {-1, 0, 0}};  // -128 clamps to -1
    for (size_t i = 0; i < m.positions.size(); ++i) {
        int k = m.positions[i] == glm::vec3(0, 0, 0)   ? 0
                : m.positions[i] == glm::vec3(1, 0, 0) ? 1
                                                       : 2;
        EXPECT_NEAR(m.uv0[i].x, euv[k].x, 1e-7f) << "vertex " << k;
        EXPECT_NEAR(m.uv0[i].y, euv[k].y, 1e-7f) << "vertex " << k;
        EXPECT_NEAR(glm::length(m.normals[i] - en[k]), 0.f, 1e-6f) << "vertex " << k;
    }
    EXPECT_NEAR(euv[2].x, 0.2f, 1e-7f);
}

// Strips (glTF Meshes: p_i = {v_i, v_{i+(1+i%2)}, v_{i+(2-i%2)}}) and fans
// (p_i = {v_{i+1}, v_{i+2}, v_0}), with u8 indices, and a non-indexed strip. Every
// triangle of the 5-vertex zig-zag below then faces +Z.
TEST(GltfLoader, TriangleStripsAndFansWithU8Indices) {
    GltfBuilder b;
    // Strip vertices v0..v4 = (0,0), (1,0), (0,1), (1,1), (0,2).
    const int pos = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0}, "VEC3", 3);
    const int stripIdx = b.indices(std::vector<uint8_t>{0, 1, 2, 3, 4}, kU8);
    b.addMeshNode({{"POSITION", pos}}, stripIdx, 5);
    // Fan around vertex 0 of a unit square: (0,0),(1,0),(1,1),(0,1).
    const int fanPos = b.floats({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, "VEC3", 3);
    const int fanIdx = b.indices(std::vector<uint8_t>{0, 1, 2, 3}, kU8);
    b.addMeshNode({{"POSITION", fanPos}}, fanIdx, 6);
    b.addMeshNode({{"POSITION", pos}}, -1, 5);  // non-indexed strip
    const int triIdx = b.indices(std::vector<uint8_t>{0, 1, 2, 2, 1, 3}, kU8);
    b.addMeshNode({{"POSITION", pos}}, triIdx, 4);
    Scene s;
    loadGltf(b.write(outDir(), "strips.gltf"), s);
    ASSERT_EQ(s.meshes.size(), 4u);
    // Expected corner positions per triangle, by hand from the formulas above.
    using P = glm::vec2;
    const std::vector<std::vector<P>> expected[4] = {
        {{P(0, 0), P(1, 0), P(0, 1)}, {P(1, 0), P(1, 1), P(0, 1)}, {P(0, 1), P(1, 1), P(0, 2)}},
        {{P(1, 0), P(1, 1), P(0, 0)}, {P(1, 1), P(0, 1), P(0, 0)}},
        {{P(0, 0), P(1, 0), P(0, 1)}, {P(1, 0), P(1, 1), P(0, 1)}, {P(0, 1), P(1, 1), P(0, 2)}},
        {{P(0, 0), P(1, 0), P(0, 1)}, {P(0, 1), P(1, 0), P(1, 1)}}};
    for (int k = 0; k < 4; ++k) {
        const Mesh &m = s.meshes[size_t(k)];
        ASSERT_EQ(m.triangleCount(), expected[k].size()) << "mesh " << k;
        for (size_t t = 0; t < m.triangleCount(); ++t) {
            glm::vec3 p[3];
            for (int c = 0; c < 3; ++c) {
                p[c] = m.positions[m.indices[3 * t + c]];
                EXPECT_EQ(glm::vec2(p[c]), expected[k][t][size_t(c)])
                    << "mesh " << k << " triangle " << t << " corner " << c;
            }
            EXPECT_GT(glm::cross(p[1] - p[0], p[2] - p[0]).z, 0.f)
                << "mesh " << k << " triangle " << t << " must face +Z (winding)";
        }
    }
}

// Sparse accessor (glTF: Sparse Accessors): base positions, vertex 1 replaced by (2, 0,
// 0); and an accessor with no bufferView (zeros) with vertex 2 replaced by (0, 3, 0).
TEST(GltfLoader, SparseAccessorApplied) {
    GltfBuilder b;
    const int pos = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    const std::vector<uint16_t> si = {1};
    const std::vector<float> sv = {2, 0, 0};
    const int iv = b.view(si.data(), 2), vv = b.view(sv.data(), 12);
    b.j["accessors"][pos]["sparse"] = {{"count", 1},
                                       {"indices", {{"bufferView", iv}, {"componentType", kU16}}},
                                       {"values", {{"bufferView", vv}}}};
    b.addMeshNode({{"POSITION", pos}});
    const std::vector<uint8_t> si2 = {2};
    const std::vector<float> sv2 = {0, 3, 0};
    const int iv2 = b.view(si2.data(), 1), vv2 = b.view(sv2.data(), 12);
    b.j["accessors"].push_back({{"componentType", kFloat},
                                {"count", 3},
                                {"type", "VEC3"},
                                {"sparse",
                                 {{"count", 1},
                                  {"indices", {{"bufferView", iv2}, {"componentType", kU8}}},
                                  {"values", {{"bufferView", vv2}}}}}});
    b.addMeshNode({{"POSITION", int(b.j["accessors"].size()) - 1}});
    Scene s;
    loadGltf(b.write(outDir(), "sparse.gltf"), s);
    ASSERT_EQ(s.meshes.size(), 2u);
    auto contains = [](const Mesh &m, glm::vec3 p) {
        return std::find(m.positions.begin(), m.positions.end(), p) != m.positions.end();
    };
    EXPECT_TRUE(contains(s.meshes[0], {2, 0, 0}));
    EXPECT_FALSE(contains(s.meshes[0], {1, 0, 0}));
    EXPECT_TRUE(contains(s.meshes[1], {0, 3, 0}));
    EXPECT_TRUE(contains(s.meshes[1], {0, 0, 0}));
}

TEST(GltfLoader, PointsAndLinesSkippedWithWarning) {
    GltfBuilder b;
    const int pos = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    b.addMeshNode({{"POSITION", pos}}, -1, 0);
    b.addMeshNode({{"POSITION", pos}}, -1, 1);
    b.addMeshNode({{"POSITION", pos}}, -1, 4);
    Scene s;
    loadGltf(b.write(outDir(), "points.gltf"), s);
    EXPECT_EQ(s.meshes.size(), 1u);
    EXPECT_EQ(s.instances.size(), 1u);
    EXPECT_TRUE(hasWarning(s, "POINTS is not supported")) << warningsStr(s);
    EXPECT_TRUE(hasWarning(s, "LINES is not supported")) << warningsStr(s);
}

// Two nodes share one mesh (one Mesh, two instances); the file appends after what the
// scene already holds; a primitive without material gets the glTF default one.
TEST(GltfLoader, InstancesShareMeshesAndAppend) {
    GltfBuilder b = triangleBuilder();
    b.j["nodes"] = {{{"name", "parent"}, {"translation", {0, 0, 5}}, {"children", {1, 2}}},
                    {{"name", "a"}, {"mesh", 0}, {"translation", {1, 0, 0}}},
                    {{"name", "b"}, {"mesh", 0}, {"scale", {2, 2, 2}}}};
    b.j["scenes"] = {{{"nodes", {0}}}};
    b.j["scene"] = 0;
    Scene s;
    s.meshes.emplace_back();
    s.materials.emplace_back();
    s.textures.emplace_back();
    s.instances.emplace_back();
    s.gltfNodeCount = 4;
    loadGltf(b.write(outDir(), "instances.gltf"), s);
    ASSERT_EQ(s.meshes.size(), 2u);
    ASSERT_EQ(s.instances.size(), 3u);
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.gltfNodeCount, 7);
    EXPECT_EQ(s.instances[1].mesh, 1);
    EXPECT_EQ(s.instances[2].mesh, 1);
    EXPECT_EQ(s.instances[1].node, "a");
    EXPECT_EQ(s.instances[2].node, "b");
    EXPECT_EQ(s.instances[1].objectId, 1);
    EXPECT_EQ(s.instances[2].objectId, 2);
    EXPECT_EQ(s.meshes[1].material, 1);
    const Material &d = s.materials[1];
    EXPECT_EQ(d.baseColorFactor, glm::vec4(1.f));
    EXPECT_EQ(d.metallicFactor, 1.f);
    EXPECT_EQ(d.roughnessFactor, 1.f);
    EXPECT_FALSE(d.doubleSided);
    EXPECT_EQ(glm::vec3(s.instances[1].model[3]), glm::vec3(1, 0, 5));
    EXPECT_EQ(glm::vec3(s.instances[2].model[3]), glm::vec3(0, 0, 5));
    EXPECT_EQ(s.instances[2].model[0][0], 2.f);
    EXPECT_NEAR(s.instances[2].normalMatrix[0][0], 0.5f, 1e-7f);
}

// Missing NORMAL: smooth normals generated, with a warning; missing TEXCOORD_0: uv0 = 0.
TEST(GltfLoader, MissingNormalsAndUvsAreGenerated) {
    GltfBuilder b;
    const int pos = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    b.addMeshNode({{"POSITION", pos}});
    Scene s;
    loadGltf(b.write(outDir(), "bare.gltf"), s);
    const Mesh &m = s.meshes[0];
    EXPECT_TRUE(m.generatedNormals);
    EXPECT_TRUE(m.generatedTangents);
    EXPECT_FALSE(m.hasUVs);
    for (size_t i = 0; i < m.positions.size(); ++i) {
        EXPECT_NEAR(glm::length(m.normals[i] - glm::vec3(0, 0, 1)), 0.f, 1e-6f);
        EXPECT_EQ(m.uv0[i], glm::vec2(0.f));
        EXPECT_NEAR(std::abs(glm::dot(glm::vec3(m.tangents[i]), m.normals[i])), 0.f, 1e-6f);
        EXPECT_EQ(m.tangents[i].w, 1.f);
    }
    EXPECT_TRUE(hasWarning(s, "smooth normals were generated")) << warningsStr(s);
}

// KHR_lights_punctual and cameras, placed by their nodes (and by rootTransform).
// Node "spot": translation (1, 2, 3), rotation 90 degrees about +Y (q = (0, sin 45, 0,
// cos 45)): local -Z turns to world -X. Camera node: translation (0, 0, 10).
TEST(GltfLoader, CamerasAndLightsPlacedByNodes) {
    GltfBuilder b = triangleBuilder();
    const double h = std::sqrt(0.5);
    b.j["extensionsUsed"] = {"KHR_lights_punctual"};
    b.j["extensions"] = {{"KHR_lights_punctual",
                          {{"lights",
                            {{{"type", "spot"},
                              {"name", "key"},
                              {"color", {1, 0.5, 0.25}},
                              {"intensity", 20},
                              {"range", 7},
                              {"spot", {{"innerConeAngle", 0.1}, {"outerConeAngle", 0.5}}}},
                             {{"type", "directional"}}}}}}};
    b.j["cameras"] = {{{"type", "perspective"},
                       {"name", "main"},
                       {"perspective", {{"yfov", 0.8}, {"znear", 0.05}, {"aspectRatio", 1.5}}}},
                      {{"type", "orthographic"},
                       {"orthographic", {{"xmag", 1}, {"ymag", 1}, {"znear", 0.1}, {"zfar", 10}}}}};
    b.j["nodes"].push_back({{"name", "spot"},
                            {"translation", {1, 2, 3}},
                            {"rotation", {0, h, 0, h}},
                            {"extensions", {{"KHR_lights_punctual", {{"light", 0}}}}}});
    b.j["nodes"].push_back({{"extensions", {{"KHR_lights_punctual", {{"light", 1}}}}}});
    b.j["nodes"].push_back({{"camera", 0}, {"translation", {0, 0, 10}}});
    b.j["nodes"].push_back({{"camera", 1}});
    Scene s;
    const glm::mat4 root = glm::mat4(1.f);
    loadGltf(b.write(outDir(), "lights.gltf"), s, root);
    ASSERT_EQ(s.lights.size(), 2u);
    const Light &l = s.lights[0];
    EXPECT_EQ(l.type, Light::Type::Spot);
    EXPECT_EQ(l.name, "key");
    EXPECT_EQ(l.color, glm::vec3(1, 0.5f, 0.25f));
    EXPECT_EQ(l.intensity, 20.f);
    EXPECT_NEAR(glm::length(l.position - glm::vec3(1, 2, 3)), 0.f, 1e-6f);
    EXPECT_NEAR(glm::length(l.direction - glm::vec3(-1, 0, 0)), 0.f, 1e-6f)
        << "seen " << l.direction.x << " " << l.direction.y << " " << l.direction.z;
    EXPECT_FLOAT_EQ(l.innerConeAngle, 0.1f);
    EXPECT_FLOAT_EQ(l.outerConeAngle, 0.5f);
    ASSERT_TRUE(l.range.has_value());
    EXPECT_EQ(*l.range, 7.f);
    EXPECT_TRUE(hasWarning(s, "range is ignored")) << warningsStr(s);
    EXPECT_EQ(s.lights[1].type, Light::Type::Directional);
    EXPECT_EQ(s.lights[1].direction, glm::vec3(0, 0, -1));
    EXPECT_FALSE(s.lights[1].range.has_value());
    ASSERT_EQ(s.gltfCameras.size(), 1u);
    const CameraDesc &c = s.gltfCameras[0];
    EXPECT_FLOAT_EQ(c.yfov, 0.8f);
    EXPECT_FLOAT_EQ(c.znear, 0.05f);
    EXPECT_EQ(c.zfar, 0.f);
    EXPECT_EQ(glm::vec3(c.cameraToWorld[3]), glm::vec3(0, 0, 10));
    EXPECT_EQ(c.source, "glTF camera 0 'main'");
    EXPECT_TRUE(hasWarning(s, "orthographic cameras are not supported")) << warningsStr(s);

    // rootTransform pre-multiplies every node: a translation by (0, -1, 0).
    Scene t;
    const glm::mat4 shift = glm::mat4(glm::vec4(1, 0, 0, 0), glm::vec4(0, 1, 0, 0),
                                      glm::vec4(0, 0, 1, 0), glm::vec4(0, -1, 0, 1));
    loadGltf(b.write(outDir(), "lights.gltf"), t, shift);
    EXPECT_NEAR(glm::length(t.lights[0].position - glm::vec3(1, 1, 3)), 0.f, 1e-6f);
    EXPECT_EQ(glm::vec3(t.gltfCameras[0].cameraToWorld[3]), glm::vec3(0, -1, 10));
    EXPECT_EQ(glm::vec3(t.instances[0].model[3]), glm::vec3(0, -1, 0));
}

TEST(GltfLoader, MaterialFactorsAndExtensions) {
    GltfBuilder b = triangleBuilder();
    b.j["extensionsUsed"] = {"KHR_materials_emissive_strength", "KHR_materials_specular",
                             "KHR_materials_clearcoat"};
    b.j["materials"] = {{{"name", "mat"},
                         {"pbrMetallicRoughness",
                          {{"baseColorFactor", {0.5, 0.25, 0.125, 0.75}},
                           {"metallicFactor", 0.3},
                           {"roughnessFactor", 0.6}}},
                         {"emissiveFactor", {1, 0.5, 0}},
                         {"doubleSided", true},
                         {"alphaMode", "MASK"},
                         {"alphaCutoff", 0.3},
                         {"extensions",
                          {{"KHR_materials_emissive_strength", {{"emissiveStrength", 4}}},
                           {"KHR_materials_specular",
                            {{"specularFactor", 0.5}, {"specularColorFactor", {1, 0.9, 0.8}}}},
                           {"KHR_materials_clearcoat", {{"clearcoatFactor", 1}}}}}},
                        {{"alphaMode", "BLEND"}}};
    b.j["meshes"][0]["primitives"][0]["material"] = 0;
    const std::string path = b.write(outDir(), "materials.gltf");
    Scene s;
    loadGltf(path, s);
    ASSERT_EQ(s.materials.size(), 2u);
    const Material &m = s.materials[0];
    EXPECT_EQ(m.name, "mat");
    EXPECT_EQ(m.baseColorFactor, glm::vec4(0.5f, 0.25f, 0.125f, 0.75f));
    EXPECT_FLOAT_EQ(m.metallicFactor, 0.3f);
    EXPECT_FLOAT_EQ(m.roughnessFactor, 0.6f);
    EXPECT_EQ(m.emissiveFactor, glm::vec3(1, 0.5f, 0));
    EXPECT_EQ(m.emissiveStrength, 4.f);
    EXPECT_TRUE(m.doubleSided);
    EXPECT_EQ(m.alphaMode, AlphaMode::Mask);
    EXPECT_FLOAT_EQ(m.alphaCutoff, 0.3f);
    EXPECT_TRUE(m.hasKhrSpecular);
    EXPECT_EQ(m.khrSpecularFactor, 0.5f);
    EXPECT_NEAR(m.khrSpecularColorFactor.y, 0.9f, 1e-7f);
    EXPECT_EQ(m.specularFactor, 1.f) << "plumb's knob is not KHR_materials_specular";
    EXPECT_EQ(s.materials[1].alphaMode, AlphaMode::Blend);
    EXPECT_TRUE(hasWarning(s, "BLEND is not matched")) << warningsStr(s);
    EXPECT_TRUE(hasWarning(s, "KHR_materials_specular is loaded but")) << warningsStr(s);
    // Each unsupported feature once, with a stable message.
    int clearcoat = 0;
    for (const std::string &w : s.warnings.list())
        clearcoat += w == path + ": KHR_materials_clearcoat is not supported (ignored)";
    EXPECT_EQ(clearcoat, 1) << warningsStr(s);
}

// Features plumb does not match are named once each, however often they occur.
TEST(GltfLoader, UnsupportedFeaturesWarnOnce) {
    GltfBuilder b;
    const int pos = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    const int uv = b.floats({0, 0, 1, 0, 0, 1}, "VEC2", 2);
    const int col = b.floats({1, 0, 0, 1, 0, 1, 0, 1, 0, 0, 1, 1}, "VEC4", 4);
    const int time = b.floats({0, 1}, "SCALAR", 1);
    const int move = b.floats({0, 0, 0, 1, 0, 0}, "VEC3", 3);
    for (int k = 0; k < 2; ++k) {
        json &prim = b.addMeshNode(
            {{"POSITION", pos}, {"TEXCOORD_0", uv}, {"TEXCOORD_1", uv}, {"COLOR_0", col}});
        prim["targets"] = {{{"POSITION", pos}}};
        b.j["nodes"].back()["skin"] = 0;
    }
    b.j["skins"] = {{{"joints", {0}}}};
    json sampler = {{"input", time}, {"output", move}};
    json channel = {{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}};
    b.j["animations"] =
        json::array({{{"samplers", json::array({sampler})}, {"channels", json::array({channel})}}});
    const std::string path = b.write(outDir(), "unsupported.gltf");
    Scene s;
    loadGltf(path, s);
    EXPECT_EQ(s.instances.size(), 2u);
    for (const char *part :
         {"COLOR_0 is not matched", "TEXCOORD_1 is not matched", "skins are not supported",
          "morph targets are not supported", "animations are not supported"}) {
        int n = 0;
        for (const std::string &w : s.warnings.list()) n += w.find(part) != std::string::npos;
        EXPECT_EQ(n, 1) << "'" << part << "' warned " << n << " times:" << warningsStr(s);
    }
}

// ---- Bad input: one InputError line naming the file and the problem -----------------

TEST(GltfLoader, TruncatedGlbIsInputError) {
    PLUMB_REQUIRE_SHARED_ASSET(src, "models/BoxTextured/BoxTextured.glb");
    const std::vector<uint8_t> bytes = readBytes(src);
    const std::string dir = test::outputDir("gltf_loader/truncated");
    for (size_t keep : {size_t(6), size_t(40), bytes.size() / 2, bytes.size() - 1}) {
        const std::string path = dir + "/BoxTextured_" + std::to_string(keep) + ".glb";
        std::ofstream(path, std::ios::binary)
            .write(reinterpret_cast<const char *>(bytes.data()), std::streamsize(keep));
        Scene s;
        expectInputError([&] { loadGltf(path, s); }, {path, "truncated"});
    }
}

TEST(GltfLoader, MissingTextureFileIsInputError) {
    GltfBuilder b = triangleBuilder();
    b.j["images"] = {{{"uri", "no_such_image.png"}}};
    b.j["textures"] = {{{"source", 0}}};
    b.j["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    b.j["meshes"][0]["primitives"][0]["material"] = 0;
    const std::string path = b.write(outDir(), "missing_texture.gltf");
    Scene s;
    expectInputError([&] { loadGltf(path, s); },
                     {path + ": ", "image 0 'no_such_image.png' not found",
                      (fs::path(outDir()) / "no_such_image.png").string()});
}

TEST(GltfLoader, NonFinitePositionIsInputError) {
    GltfBuilder b;
    const int pos = b.floats({0, 0, 0, 1, std::nanf(""), 0, 0, 1, 0}, "VEC3", 3);
    b.j["meshes"] = {{{"name", "bad"}, {"primitives", {{{"attributes", {{"POSITION", pos}}}}}}}};
    b.j["nodes"] = {{{"mesh", 0}}};
    const std::string path = b.write(outDir(), "nan.gltf");
    Scene s;
    expectInputError(
        [&] { loadGltf(path, s); },
        {path + ": mesh 'bad' primitive 0: POSITION has a non-finite value at vertex 1"});
    GltfBuilder c;
    const int p2 = c.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    const int uv = c.floats({0, 0, INFINITY, 0, 0, 1}, "VEC2", 2);
    c.addMeshNode({{"POSITION", p2}, {"TEXCOORD_0", uv}});
    const std::string path2 = c.write(outDir(), "inf_uv.gltf");
    expectInputError([&] { loadGltf(path2, s); },
                     {path2, "TEXCOORD_0 has a non-finite value at vertex 1"});
}

TEST(GltfLoader, BadAccessorIsInputError) {
    {
        GltfBuilder b;
        const int pos = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
        b.addMeshNode({{"POSITION", pos}, {"NORMAL", 7}});
        const std::string path = b.write(outDir(), "bad_accessor_index.gltf");
        Scene s;
        expectInputError([&] { loadGltf(path, s); }, {path, "NORMAL", "accessor 7 does not exist"});
    }
    {
        // count 4 of VEC3 float needs 48 bytes; the view holds 36.
        GltfBuilder b;
        const int pos = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
        b.j["accessors"][pos]["count"] = 4;
        b.j["accessors"][pos]["name"] = "positions";
        b.addMeshNode({{"POSITION", pos}});
        const std::string path = b.write(outDir(), "bad_accessor_range.gltf");
        Scene s;
        expectInputError([&] { loadGltf(path, s); },
                         {path, "accessor 0 'positions'", "exceed bufferView"});
    }
    {
        // A bufferView past the end of its buffer.
        GltfBuilder b;
        const int pos = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
        b.j["bufferViews"][0]["byteOffset"] = 1000000;
        b.addMeshNode({{"POSITION", pos}});
        const std::string path = b.write(outDir(), "bad_view_range.gltf");
        Scene s;
        expectInputError([&] { loadGltf(path, s); }, {path, "accessor 0", "exceeds buffer 0"});
    }
    {
        // Wrong type: POSITION as VEC2.
        GltfBuilder b;
        const int pos = b.floats({0, 0, 1, 0, 0, 1}, "VEC2", 2);
        b.addMeshNode({{"POSITION", pos}});
        const std::string path = b.write(outDir(), "bad_accessor_type.gltf");
        Scene s;
        expectInputError([&] { loadGltf(path, s); }, {path, "POSITION: accessor 0 is not VEC3"});
    }
}

TEST(GltfLoader, IndexOutOfRangeIsInputError) {
    GltfBuilder b;
    const int pos = b.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", 3);
    const int idx = b.indices(std::vector<uint16_t>{0, 1, 3}, kU16);
    b.addMeshNode({{"POSITION", pos}}, idx);
    const std::string path = b.write(outDir(), "bad_index.gltf");
    Scene s;
    expectInputError([&] { loadGltf(path, s); }, {path, "index 2 is 3, out of range (3 vertices)"});
}

TEST(GltfLoader, UnsupportedRequiredExtensionIsInputError) {
    for (const char *ext :
         {"KHR_draco_mesh_compression", "EXT_meshopt_compression", "KHR_texture_basisu"}) {
        GltfBuilder b = triangleBuilder();
        b.j["extensionsUsed"] = {ext};
        b.j["extensionsRequired"] = {ext};
        const std::string path = b.write(outDir(), std::string("required_") + ext + ".gltf");
        Scene s;
        expectInputError([&] { loadGltf(path, s); }, {path, ext});
    }
}

TEST(GltfLoader, MalformedJsonIsInputError) {
    const std::string path = (fs::path(outDir()) / "malformed.gltf").string();
    std::ofstream(path) << "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [ {\"mesh\": 0 ";
    Scene s;
    expectInputError([&] { loadGltf(path, s); }, {path});
    const std::string missing = (fs::path(outDir()) / "does_not_exist.gltf").string();
    expectInputError([&] { loadGltf(missing, s); }, {missing, "not found"});
}

// Corrupted copies of a small valid file (bytes flipped, cut short) either load or throw
// one InputError line: never another exception, never a crash. A failure of the scene
// must leave it untouched.
TEST(GltfLoader, CorruptedFilesNeverCrash) {
    writePng("white.png", 1, 1, 3, {1, 1, 1});
    GltfBuilder b = triangleBuilder();
    const int idx = b.indices(std::vector<uint16_t>{0, 1, 2}, kU16);
    b.j["meshes"][0]["primitives"][0]["indices"] = idx;
    b.j["images"] = {{{"uri", "white.png"}}};
    b.j["textures"] = {{{"source", 0}}};
    b.j["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
    b.j["meshes"][0]["primitives"][0]["material"] = 0;
    const std::string good = b.write(outDir(), "fuzz_base.gltf");
    const std::string text = b.j.dump();
    std::mt19937 rng(12345);
    int loaded = 0, rejected = 0;
    for (int trial = 0; trial < 300; ++trial) {
        std::string t = text;
        if (trial % 3 == 0) {
            t.resize(rng() % t.size());
        } else {
            for (int k = 0; k < 1 + trial % 4; ++k)
                t[rng() % t.size()] = "0123456789-.,:{}[]\"e"[rng() % 20];
        }
        const std::string path = (fs::path(outDir()) / "fuzz.gltf").string();
        std::ofstream(path, std::ios::binary | std::ios::trunc) << t;
        Scene s;
        s.materials.emplace_back();
        try {
            loadGltf(path, s);
            ++loaded;
        } catch (const InputError &e) {
            ++rejected;
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
            EXPECT_EQ(s.materials.size(), 1u) << "a failed load changed the scene";
        } catch (const std::exception &e) {
            ADD_FAILURE() << "trial " << trial << ": non-InputError exception " << e.what();
        }
    }
    std::cout << "corrupted .gltf: " << loaded << " loaded, " << rejected << " rejected\n";
    EXPECT_GT(rejected, 0);
    (void)good;
}

// The same for a .glb: random bytes of BoxTextured.glb changed (header, JSON chunk, BIN
// chunk with its vertices and its PNG).
TEST(GltfLoader, CorruptedGlbNeverCrashes) {
    PLUMB_REQUIRE_SHARED_ASSET(src, "models/BoxTextured/BoxTextured.glb");
    const std::vector<uint8_t> bytes = readBytes(src);
    const std::string path = (fs::path(outDir()) / "fuzz.glb").string();
    std::mt19937 rng(777);
    int loaded = 0, rejected = 0;
    for (int trial = 0; trial < 200; ++trial) {
        std::vector<uint8_t> b = bytes;
        for (int k = 0; k < 1 + trial % 8; ++k) {
            // Half the changes hit the first 2 KiB (header and JSON), half anywhere.
            const size_t at = (k % 2 ? rng() % b.size() : rng() % std::min<size_t>(2048, b.size()));
            b[at] = uint8_t(rng());
        }
        std::ofstream(path, std::ios::binary | std::ios::trunc)
            .write(reinterpret_cast<const char *>(b.data()), std::streamsize(b.size()));
        Scene s;
        try {
            loadGltf(path, s);
            ++loaded;
        } catch (const InputError &e) {
            ++rejected;
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
        } catch (const std::exception &e) {
            ADD_FAILURE() << "trial " << trial << ": non-InputError exception " << e.what();
        }
    }
    std::cout << "corrupted .glb: " << loaded << " loaded, " << rejected << " rejected\n";
    EXPECT_GT(rejected, 0);
}

}  // namespace
}  // namespace plumb
