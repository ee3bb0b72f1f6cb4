// The GL side (src/raster, materials/glsl) against the C++ side, in one process, on
// llvmpipe with no display (surfaceless EGL): a correct GL program must match the
// reference's comparison integrators to well under 1% (docs/CONVENTIONS.md "The one rule").
//
// Each case writes its scene (JSON, and the textures, cube faces or glTF it needs) under
// the test output folder, loads it with loadScene, renders it with the GL renderer and
// with plumb's C++ side (makeIntegrator("raster-equivalent" / "aov"), set up as
// src/cli/render.cpp does, or, for the two course levels that no integrator implements,
// mirror and phong-normalmap, a loop over the same sub-sample centres calling the C++
// twins) and compares geometry pixels (coverage A = 1 in both) by mean relative error.
//
// The bounds for float textures: both sides evaluate the same formula on the same float
// texels with the same filters (GL_LINEAR, seamless cubes, trilinear prefilter, the
// clamped LUT), at the same sub-sample centres. What is left is float32 arithmetic: GL
// transforms vertices to clip space and llvmpipe snaps them to 1/256 of a (sub-)pixel, so
// a sub-sample shades a point up to ~1e-3 pixel away from the ray's hit, and shader maths
// rounds differently from the CPU's. Measured means (Mesa llvmpipe, printed per case as
// "[ measured ]") are 1e-7 to 2.3e-6; each case's bound is about 3x its own measurement
// (stated where it is set), so that a drift of 0.1% in one term fails, as does a wrong
// term (a Smith k, a Fresnel argument, a flipped cube face, a tangent sign: several
// percent). A driver whose shader maths rounds worse than llvmpipe's may need them
// re-measured.
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <glm/gtc/matrix_transform.hpp>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "accel/embree_scene.h"
#include "core/error.h"
#include "env/ibl_tables.h"
#include "gl_util.h"
#include "image/color.h"
#include "image/image_io.h"
#include "integrators/integrator.h"
#include "materials/blinn_phong.h"
#include "materials/lights.h"
#include "raster/egl_context.h"
#include "raster/gl_program.h"
#include "raster/raster_renderer.h"
#include "raster/shader_contract.h"
#include "scene/frame_inputs.h"
#include "scene/scene_file.h"
#include "test_util.h"

namespace plumb {
namespace {

namespace fs = std::filesystem;

// ---- Set-up
// ---------------------------------------------------------------------------------

using test::gl;

std::string caseDir(const std::string &name) {
    return test::outputDir("raster/" + name);
}

std::string writeText(const std::string &path, const std::string &text) {
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

// The bundled CC0 studio HDR (scenes/default), so that no case depends on ../shared.
std::string studioHdr() {
    return std::string(PLUMB_SOURCE_DIR) + "/scenes/default/studio_small_03_1k.hdr";
}

// The IBL tables as render.cpp builds them, cached under the test output folder (the
// first run computes them; a 64^2 environment takes a few seconds).
IblTables tablesFor(const Scene &scene) {
    IblOptions io;
    io.quiet = true;
    io.cacheDir = test::outputDir("raster/ibl-cache");
    return buildIblTables(scene.environment, scene.profile, io);
}

// The C++ side, set up as src/cli/render.cpp does.
Film renderCpp(const Scene &scene, const std::string &integrator, RenderOptions o,
               const IblTables *tables) {
    o.quiet = true;
    const std::unique_ptr<Integrator> in = makeIntegrator(integrator, o);
    const Camera camera(scene.camera, scene.width, scene.height, scene.worldBounds());
    const EmbreeScene accel(scene);
    const RenderContext ctx{scene, camera, accel, nullptr, tables};
    RenderStats stats;
    return in->render(ctx, o, stats);
}

// The C++ twin of a program no integrator implements: `shade` at GL's k x k sub-sample
// centres (raster-equivalent's loop), the environment where the ray misses.
Film renderCppLoop(const Scene &scene, int k,
                   const std::function<glm::vec3(const ShadingPoint &, const Ray &)> &shade) {
    const Camera camera(scene.camera, scene.width, scene.height, scene.worldBounds());
    const EmbreeScene accel(scene);
    Film film(scene.width, scene.height);
    const int beauty = film.addLayer("", {"R", "G", "B", "A"});
    for (int y = 0; y < scene.height; ++y)
        for (int x = 0; x < scene.width; ++x) {
            glm::vec3 sum(0.f);
            float coverage = 0.f;
            for (int b = 0; b < k; ++b)
                for (int a = 0; a < k; ++a) {
                    const glm::vec2 f = subsampleCentre(x, y, a, b, k);
                    const Ray ray = camera.generateRay(f.x, f.y);
                    Hit hit;
                    if (!accel.intersect(ray.origin, ray.dir, ray.tmin,
                                         std::numeric_limits<float>::infinity(), hit)) {
                        sum += scene.environment.radiance(ray.dir);
                        continue;
                    }
                    sum += shade(makeShadingPoint(scene, hit, ray.dir), ray);
                    coverage += 1.f;
                }
            float *p = film.pixel(beauty, x, y);
            const float inv = 1.f / float(k * k);
            p[0] = sum.x * inv;
            p[1] = sum.y * inv;
            p[2] = sum.z * inv;
            p[3] = coverage * inv;
        }
    return film;
}

RasterResult renderGl(const Scene &scene, const std::string &shader, int ssaa,
                      const IblTables *tables, TextureFormat format = TextureFormat::Float) {
    const Camera camera(scene.camera, scene.width, scene.height, scene.worldBounds());
    RasterOptions o;
    o.shader = shader;
    o.ssaa = ssaa;
    o.textureFormat = format;
    Warnings warnings;
    return renderRaster(gl(), scene, camera, tables, o, warnings);
}

const Image *findLayer(const std::vector<ExrLayer> &layers, const std::string &name) {
    for (const ExrLayer &l : layers)
        if (l.name == name) return &l.image;
    return nullptr;
}

// ---- Comparison
// -------------------------------------------------------------------------

struct Comparison {
    double mean = 0, max = 0;  // relative error over the compared pixels
    size_t pixels = 0;
    std::string files;  // written on failure
};

// Which pixels to compare: geometry (A = 1 in both) or background (A = 0 in both).
enum class Region { Geometry, Background };

// Per pixel, relative error = sum_c |gl_c - ref_c| / max(sum_c |ref_c|, 1e-3) over RGB
// (the floor keeps black pixels, e.g. a metal reflecting a black backdrop, from dividing
// by 0).
Comparison compare(const Image &glImg, const Image &ref, Region region, const std::string &name,
                   double bound) {
    Comparison c;
    Image err(ref.width, ref.height, 1, 0.f);
    for (int y = 0; y < ref.height; ++y)
        for (int x = 0; x < ref.width; ++x) {
            const float *a = glImg.at(x, y), *b = ref.at(x, y);
            const bool geometry = a[3] == 1.f && b[3] == 1.f;
            const bool background = a[3] == 0.f && b[3] == 0.f;
            if (region == Region::Geometry ? !geometry : !background) continue;
            double num = 0, den = 0;
            for (int k = 0; k < 3; ++k) {
                num += std::abs(double(a[k]) - double(b[k]));
                den += std::abs(double(b[k]));
            }
            const double e = num / std::max(den, 1e-3);
            err.at(x, y)[0] = float(e);
            c.mean += e;
            c.max = std::max(c.max, e);
            ++c.pixels;
        }
    if (c.pixels) c.mean /= double(c.pixels);
    if (!(c.mean < bound) || c.pixels == 0) {
        const std::string dir = caseDir(name);
        writeImageFloat(dir + "/gl.exr", glImg);
        writeImageFloat(dir + "/reference.exr", ref);
        writeImageFloat(dir + "/relative_error.exr", err);
        c.files = dir + "/{gl,reference,relative_error}.exr";
    }
    std::printf("[ measured ] %-40s mean rel. error %.3g, max %.3g over %zu pixels\n", name.c_str(),
                c.mean, c.max, c.pixels);
    return c;
}

#define EXPECT_MATCHES(cmp, bound, what)                                                     \
    do {                                                                                     \
        const Comparison &c_ = (cmp);                                                        \
        EXPECT_GT(c_.pixels, 0u) << what << ": no pixel to compare";                         \
        EXPECT_LT(c_.mean, bound) << what << ": mean relative error " << c_.mean << " (max " \
                                  << c_.max << ") over " << c_.pixels << " pixels, bound "   \
                                  << bound << "; images: " << c_.files;                      \
    } while (0)

// ---- Scenes
// -------------------------------------------------------------------------------

// A 5 x 5 grid of unit spheres: roughness i / 4 across, metallic j / 4 up.
std::string sphereGrid(const std::string &grey) {
    std::string s;
    for (int j = 0; j < 5; ++j)
        for (int i = 0; i < 5; ++i) {
            char buf[320];
            std::snprintf(buf, sizeof buf,
                          "%s{\"shape\": \"sphere\", \"center\": [%g, %g, 0], \"radius\": 0.45, "
                          "\"rings\": 48, \"material\": {\"baseColor\": %s, \"metallic\": %g, "
                          "\"roughness\": %g}}",
                          s.empty() ? "" : ",\n    ", (i - 2) * 1.0, (j - 2) * 1.0, grey.c_str(),
                          j / 4.0, i / 4.0);
            s += buf;
        }
    return s;
}

const char *kGridCamera =
    "\"camera\": {\"position\": [0.3, 0.4, 9], \"target\": [0, 0, 0], \"yfovDeg\": 34}";

// Six float cube faces (GL order +X -X +Y -Y +Z -Z) coding face and position: R = s ramp,
// G = t ramp (t = 0 at the file's top row), B = (face + 1) / 6, so that a wrong face, a
// flipped or a transposed face all show.
std::string faceCodedCube(const std::string &dir, int size) {
    static const char *names[6] = {"px", "nx", "py", "ny", "pz", "nz"};
    std::string list;
    for (int f = 0; f < 6; ++f) {
        Image img(size, size, 3);
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                float *p = img.at(x, y);
                p[0] = 0.1f + 0.9f * (float(x) + 0.5f) / float(size);
                p[1] = 0.1f + 0.9f * (float(y) + 0.5f) / float(size);
                p[2] = float(f + 1) / 6.f;
            }
        const std::string path = dir + "/" + names[f] + ".exr";
        writeImageFloat(path, img);
        list += (list.empty() ? "\"" : ", \"") + path + "\"";
    }
    return "[" + list + "]";
}

// ---- PBR against raster-equivalent
// ------------------------------------------------------

void sphereGridIbl(const std::string &profile) {
    const std::string dir = caseDir("sphere_grid_ibl_" + profile);
    const std::string json = "{\n  \"objects\": [\n    " + sphereGrid("[0.95, 0.64, 0.54]") +
                             "],\n  \"environment\": {\"equirect\": \"" + studioHdr() +
                             "\", \"resolution\": 64},\n"
                             "  \"lights\": [{\"type\": \"point\", \"position\": [3, 4, 6], "
                             "\"intensity\": 30}],\n  " +
                             kGridCamera +
                             ",\n  \"image\": {\"width\": 96, \"height\": 96},\n"
                             "  \"profile\": \"" +
                             profile + "\"\n}\n";
    const Scene scene = loadScene(writeText(dir + "/scene.json", json));
    const IblTables tables = tablesFor(scene);
    RenderOptions o;
    o.ssaa = 3;
    const Film ref = renderCpp(scene, "raster-equivalent", o, &tables);
    const RasterResult glr = renderGl(scene, "pbr-ibl", o.ssaa, &tables);
    // Measured (Mesa llvmpipe): mean 2.14e-6 (learnopengl), 2.10e-6 (gltf).
    const double bound = 6e-6;
    EXPECT_MATCHES(compare(glr.layers[0].image, ref.layers()[0].image, Region::Geometry,
                           "sphere_grid_ibl_" + profile, bound),
                   bound,
                   "pbr-ibl, " + profile + ", 5x5 spheres under the studio HDR + a point light");
    // The control: GL with the other profile (and that profile's LUT) is far outside the
    // bound, so the comparison can fail and the profile uniform does switch the
    // composition.
    Scene other = scene;
    other.profile = scene.profile == Profile::Gltf ? Profile::LearnOpenGL : Profile::Gltf;
    const IblTables otherTables = tablesFor(other);
    const RasterResult wrong = renderGl(other, "pbr-ibl", o.ssaa, &otherTables);
    EXPECT_GT(compare(wrong.layers[0].image, ref.layers()[0].image, Region::Geometry,
                      "sphere_grid_ibl_" + profile + "_other_profile", 1.0)
                  .mean,
              1e-2)
        << "the other profile should differ by several percent";
    // The background is the skybox behind the program. Measured (Mesa llvmpipe): mean
    // 8.51e-7 (both profiles).
    const double backgroundBound = 2.5e-6;
    EXPECT_MATCHES(compare(glr.layers[0].image, ref.layers()[0].image, Region::Background,
                           "sphere_grid_ibl_" + profile + "_background", backgroundBound),
                   backgroundBound, "pbr-ibl background (skybox), " + profile);
}

TEST(RasterVsReference, PbrIblSphereGridLearnOpenGL) {
    sphereGridIbl("learnopengl");
}
TEST(RasterVsReference, PbrIblSphereGridGltf) {
    sphereGridIbl("gltf");
}

// The prefilter lod follows the table's own level count on both sides (lod = roughness x
// (levels - 1)): with 3 levels instead of 5, a C++ side that kept MAX_REFLECTION_LOD = 4
// would sample level 2 from roughness 0.5 on where GL samples level 1.
TEST(RasterVsReference, PrefilterLodFollowsTheTablesLevelCount) {
    const std::string dir = caseDir("prefilter_levels_3");
    const std::string json = "{\n  \"objects\": [\n    " + sphereGrid("[0.95, 0.64, 0.54]") +
                             "],\n  \"environment\": {\"equirect\": \"" + studioHdr() +
                             "\", \"resolution\": 64},\n  " + kGridCamera +
                             ",\n  \"image\": {\"width\": 64, \"height\": 64}\n}\n";
    const Scene scene = loadScene(writeText(dir + "/scene.json", json));
    IblOptions io;
    io.quiet = true;
    io.useCache = false;
    io.prefilterLevels = 3;
    const IblTables tables = buildIblTables(scene.environment, scene.profile, io);
    ASSERT_EQ(tables.prefilter.levels(), 3);
    RenderOptions o;
    o.ssaa = 2;
    const Film ref = renderCpp(scene, "raster-equivalent", o, &tables);
    const RasterResult glr = renderGl(scene, "pbr-ibl", o.ssaa, &tables);
    // Measured (Mesa llvmpipe): mean 2.26e-6.
    const double bound = 6e-6;
    EXPECT_MATCHES(compare(glr.layers[0].image, ref.layers()[0].image, Region::Geometry,
                           "prefilter_levels_3", bound),
                   bound, "pbr-ibl on a 3-level prefiltered cube");
}

// pbr-direct: point, directional and spot lights, no IBL (the reference shades only the
// inputs the program reads: punctual lights), a constant environment behind.
void sphereGridDirect(const std::string &profile) {
    const std::string json =
        "{\n  \"objects\": [\n    " + sphereGrid("[0.9, 0.7, 0.4]") +
        "],\n  \"environment\": {\"constant\": [0.2, 0.3, 0.4]},\n"
        "  \"lights\": [{\"type\": \"point\", \"position\": [3, 4, 6], \"intensity\": "
        "40},\n"
        "             {\"type\": \"directional\", \"direction\": [0.5, -0.3, -1], "
        "\"intensity\": 1.5,"
        " \"color\": [1, 0.8, 0.6]},\n"
        "             {\"type\": \"spot\", \"position\": [-3, 0, 4], \"direction\": "
        "[0.6, 0, -0.8],"
        " \"innerConeAngle\": 0.2, \"outerConeAngle\": 0.5, \"intensity\": 25}],\n  " +
        std::string(kGridCamera) +
        ",\n  \"image\": {\"width\": 96, \"height\": 96},\n"
        "  \"profile\": \"" +
        profile + "\"\n}\n";
    const std::string name = "sphere_grid_direct_" + profile;
    const Scene scene = loadScene(writeText(caseDir(name) + "/scene.json", json));
    RenderOptions o;
    o.ssaa = 3;
    o.inputs.diffuseIBL = o.inputs.specularIBL = false;
    const Film ref = renderCpp(scene, "raster-equivalent", o, nullptr);
    const RasterResult glr = renderGl(scene, "pbr-direct", o.ssaa, nullptr);
    // Measured (Mesa llvmpipe): mean 9.85e-7 (learnopengl), 9.58e-7 (gltf).
    const double bound = 3e-6;
    EXPECT_MATCHES(
        compare(glr.layers[0].image, ref.layers()[0].image, Region::Geometry, name, bound), bound,
        "pbr-direct, " + profile + ", point + directional + spot lights");

    // The control: GL with the other profile's BRDF is far outside the bound, so the
    // comparison can fail (and the program's profile uniform does switch the model).
    Scene other = scene;
    other.profile = scene.profile == Profile::Gltf ? Profile::LearnOpenGL : Profile::Gltf;
    const RasterResult wrong = renderGl(other, "pbr-direct", o.ssaa, nullptr);
    const Comparison c = compare(wrong.layers[0].image, ref.layers()[0].image, Region::Geometry,
                                 name + "_other_profile", 1.0);
    EXPECT_GT(c.mean, 1e-2) << "the other profile's BRDF should differ by several percent";
}

TEST(RasterVsReference, PbrDirectSphereGridLearnOpenGL) {
    sphereGridDirect("learnopengl");
}
TEST(RasterVsReference, PbrDirectSphereGridGltf) {
    sphereGridDirect("gltf");
}

// ---- Normal mapping with mirrored UVs
// ------------------------------------------------------

std::string base64(const std::string &bytes) {
    static const char *t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const uint32_t v = (uint32_t(uint8_t(bytes[i])) << 16) |
                           (uint32_t(uint8_t(bytes[i + 1])) << 8) | uint8_t(bytes[i + 2]);
        for (int k = 3; k >= 0; --k) out += t[(v >> (6 * k)) & 63];
    }
    const size_t rest = bytes.size() - i;
    if (rest) {
        uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
        if (rest == 2) v |= uint32_t(uint8_t(bytes[i + 1])) << 8;
        out += t[(v >> 18) & 63];
        out += t[(v >> 12) & 63];
        out += rest == 2 ? t[(v >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}

template <typename T>
void append(std::string &buf, const std::vector<T> &v) {
    buf.append(reinterpret_cast<const char *>(v.data()), v.size() * sizeof(T));
}

// A glTF plane facing +Z, 2 x 2 m, made of two quads: the left one with u running along
// +X, the right one mirrored (u running along -X), v down the image on both. It has no
// TANGENT: the loader generates them (MikkTSpace on (u, 1 - v)), giving T = +X, w = +1 on
// the left and T = -X, w = -1 on the right (docs/CONVENTIONS.md "Transforms, normals, tangents": B
// = w cross(N, T) points along -dP/dv = +Y on both halves). Each quad is a 8 x 8 grid.
void writeMirroredPlaneGltf(const std::string &dir) {
    // Textures: an sRGB checker and a normal map whose tilt varies along u and v.
    Image color(16, 16, 3), normal(16, 16, 3);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            const bool c = ((x / 4) + (y / 4)) % 2 == 0;
            float *p = color.at(x, y);
            p[0] = c ? 0.85f : 0.25f;
            p[1] = c ? 0.8f : 0.4f;
            p[2] = c ? 0.7f : 0.3f;
            float *q = normal.at(x, y);
            const float a = 6.2831853f * (float(x) + 0.5f) / 16.f;
            const float b = 6.2831853f * (float(y) + 0.5f) / 16.f;
            q[0] = 0.5f + 0.35f * std::sin(a);
            q[1] = 0.5f + 0.35f * std::sin(b);
            q[2] = 0.85f;
        }
    writeImage8(dir + "/color.png", color);
    writeImage8(dir + "/normal.png", normal);

    std::vector<glm::vec3> pos, nrm;
    std::vector<glm::vec2> uv;
    std::vector<uint32_t> idx;
    const int n = 8;
    for (int half = 0; half < 2; ++half) {
        const uint32_t base = uint32_t(pos.size());
        for (int i = 0; i <= n; ++i)
            for (int j = 0; j <= n; ++j) {
                const float fx = float(j) / n, fy = float(i) / n;  // fy: 0 at the top
                const float x = half == 0 ? -1.f + fx : fx;
                pos.emplace_back(x, 1.f - 2.f * fy, 0.f);
                nrm.emplace_back(0.f, 0.f, 1.f);
                uv.emplace_back(half == 0 ? fx : 1.f - fx, fy);
            }
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                const uint32_t a = base + uint32_t(i * (n + 1) + j), b = a + uint32_t(n + 1);
                // Counter-clockwise seen from +Z: top-left, bottom-left, bottom-right,
                // ...
                idx.insert(idx.end(), {a, b, b + 1, a, b + 1, a + 1});
            }
    }
    std::string buf;
    append(buf, pos);
    append(buf, nrm);
    append(buf, uv);
    append(buf, idx);
    const size_t nv = pos.size();
    const size_t oPos = 0, oNrm = nv * 12, oUv = nv * 24, oIdx = nv * 32;
    std::ostringstream g;
    g << R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
"nodes": [{"mesh": 0, "name": "plane"}],
"meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2},
  "indices": 3, "material": 0}]}],
"materials": [{"name": "mirrored", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0},
  "metallicFactor": 0.0, "roughnessFactor": 0.45}, "normalTexture": {"index": 1, "scale": 1.0}}],
"textures": [{"source": 0, "sampler": 0}, {"source": 1, "sampler": 0}],
"images": [{"uri": "color.png"}, {"uri": "normal.png"}],
"samplers": [{"wrapS": 10497, "wrapT": 10497}],
"buffers": [{"byteLength": )"
      << buf.size() << R"(, "uri": "data:application/octet-stream;base64,)" << base64(buf)
      << R"("}],
"bufferViews": [
  {"buffer": 0, "byteOffset": )"
      << oPos << R"(, "byteLength": )" << nv * 12 << R"(},
  {"buffer": 0, "byteOffset": )"
      << oNrm << R"(, "byteLength": )" << nv * 12 << R"(},
  {"buffer": 0, "byteOffset": )"
      << oUv << R"(, "byteLength": )" << nv * 8 << R"(},
  {"buffer": 0, "byteOffset": )"
      << oIdx << R"(, "byteLength": )" << idx.size() * 4 << R"(}],
"accessors": [
  {"bufferView": 0, "componentType": 5126, "count": )"
      << nv << R"(, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0]},
  {"bufferView": 1, "componentType": 5126, "count": )"
      << nv << R"(, "type": "VEC3"},
  {"bufferView": 2, "componentType": 5126, "count": )"
      << nv << R"(, "type": "VEC2"},
  {"bufferView": 3, "componentType": 5125, "count": )"
      << idx.size() << R"(, "type": "SCALAR"}]}
)";
    writeText(dir + "/plane.gltf", g.str());
}

Scene mirroredPlaneScene(const std::string &name) {
    const std::string dir = caseDir(name);
    writeMirroredPlaneGltf(dir);
    const std::string json = R"({
  "gltf": "plane.gltf",
  "environment": {"constant": [0.05, 0.05, 0.05]},
  "lights": [{"type": "point", "position": [0.6, 0.9, 1.2], "intensity": 2.5}],
  "camera": {"position": [0.2, -0.3, 3.2], "target": [0, 0, 0], "yfovDeg": 40},
  "image": {"width": 96, "height": 96}
})";
    return loadScene(writeText(dir + "/scene.json", json));
}

TEST(RasterVsReference, NormalMappedPlaneWithMirroredUvs) {
    const Scene scene = mirroredPlaneScene("normal_map_mirrored");
    ASSERT_EQ(scene.meshes.size(), 1u);
    ASSERT_TRUE(scene.meshes[0].generatedTangents) << "the case needs the loader's tangents";
    RenderOptions o;
    o.ssaa = 3;
    o.inputs.diffuseIBL = o.inputs.specularIBL = false;
    const Film ref = renderCpp(scene, "raster-equivalent", o, nullptr);
    const RasterResult glr = renderGl(scene, "pbr-direct", o.ssaa, nullptr);
    // Measured (Mesa llvmpipe): mean 1.22e-6.
    const double bound = 3.5e-6;
    EXPECT_MATCHES(compare(glr.layers[0].image, ref.layers()[0].image, Region::Geometry,
                           "normal_map_mirrored_pbr_direct", bound),
                   bound, "pbr-direct on the normal-mapped plane with mirrored UVs");

    // Both halves are in the picture, with the handedness docs/CONVENTIONS.md prescribes
    // ("Transforms, normals, tangents"): w = +1 and T = +X left of the seam, w = -1 and
    // T = -X right of it, on both sides.
    const Film aov = renderCpp(scene, "aov", o, nullptr);
    const Image *tGl = findLayer(glr.layers, "T"), *tRef = findLayer(aov.layers(), "T");
    ASSERT_TRUE(tGl && tRef);
    int plus = 0, minus = 0;
    for (int y = 0; y < scene.height; ++y)
        for (int x = 0; x < scene.width; ++x) {
            const float *a = tGl->at(x, y), *b = tRef->at(x, y);
            if (b[3] == 0.f) continue;  // background
            EXPECT_NEAR(a[3], b[3], 1e-5f) << "T.W at (" << x << ", " << y << ")";
            if (b[3] > 0.f) {
                ++plus;
                EXPECT_GT(b[0], 0.99f) << "T.X left of the seam at (" << x << ", " << y << ")";
            } else {
                ++minus;
                EXPECT_LT(b[0], -0.99f) << "T.X right of the seam at (" << x << ", " << y << ")";
            }
        }
    EXPECT_GT(plus, 500) << "too few pixels on the unmirrored half";
    EXPECT_GT(minus, 500) << "too few pixels on the mirrored half";
}

// phong-normalmap: no integrator implements Blinn-Phong; its C++ twin (blinn_phong.h) at
// the same sub-sample centres is the reference, lit by the first point light.
TEST(RasterVsReference, PhongNormalMapMirroredUvs) {
    const Scene scene = mirroredPlaneScene("phong_normalmap");
    const Light &light = scene.lights.at(0);
    const Film ref = renderCppLoop(scene, 3, [&](const ShadingPoint &sp, const Ray &ray) {
        const LightSample ls = illuminate(frameLight(light), sp.p);
        const glm::vec3 v = -ray.dir;
        const glm::vec3 h = glm::normalize(v + ls.l);
        const float NoL = glm::max(glm::dot(sp.n, ls.l), 0.f);
        const float NoH = glm::max(glm::dot(sp.n, h), 0.f);
        return shadeBlinnPhong(sp.baseColor, NoL, NoH, ls.E, kBlinnPhongAmbientStrength,
                               kBlinnPhongSpecularStrength, kBlinnPhongShininess);
    });
    const RasterResult glr = renderGl(scene, "phong-normalmap", 3, nullptr);
    // Measured (Mesa llvmpipe): mean 9.39e-7.
    const double bound = 3e-6;
    EXPECT_MATCHES(compare(glr.layers[0].image, ref.layers()[0].image, Region::Geometry,
                           "phong_normalmap", bound),
                   bound, "phong-normalmap on the normal-mapped plane with mirrored UVs");
}

// ---- Cubemaps: mirror and skybox on a face-coded cube
// --------------------------------------

TEST(RasterVsReference, MirrorSphereInFaceCodedCube) {
    const std::string dir = caseDir("mirror_face_coded");
    const std::string json =
        "{\n  \"objects\": [{\"shape\": \"sphere\", \"radius\": 1, "
        "\"rings\": 96, \"scale\": [1.2, 0.9, 1]}],\n"
        "  \"environment\": {\"cubemap\": " +
        faceCodedCube(dir, 32) +
        "},\n  \"camera\": {\"position\": [1.5, 1.2, 3.5], \"target\": [0, 0, 0],"
        " \"yfovDeg\": 45},\n  \"image\": {\"width\": 96, \"height\": 96}\n}\n";
    const Scene scene = loadScene(writeText(dir + "/scene.json", json));
    const Film ref = renderCppLoop(scene, 3, [&](const ShadingPoint &sp, const Ray &ray) {
        // env(reflect(I, normalize(N_interp))) at level 0 (docs/CONVENTIONS.md "Shading
        // models", `mirror`).
        const glm::vec3 r = glm::reflect(ray.dir, sp.nInterp);
        return scene.environment.radiance(r);
    });
    const RasterResult glr = renderGl(scene, "mirror", 3, nullptr);
    // Bilinear cube lookups of a face-coded cube: the same 2x2 texels on both sides; at
    // face edges both average the same two (or three) faces. Measured (Mesa llvmpipe):
    // mean 1.1e-6.
    const double bound = 3e-6;
    EXPECT_MATCHES(compare(glr.layers[0].image, ref.layers()[0].image, Region::Geometry,
                           "mirror_face_coded", bound),
                   bound, "mirror: a non-uniformly scaled sphere in a face-coded cube");
}

// skybox against the reference's background (raster-equivalent's missed rays), and
// against docs/CONVENTIONS.md "Cubemaps" directly: looking along +X with +Y up, the face +X
// fills the centre, and, since sc = -rz and tc = -ry there, its s ramp (red) decreases to
// the right (image right is +Z) and its t ramp (green) increases downwards (the face file's
// top row is t = 0).
TEST(RasterVsReference, SkyboxFaceCodedCubeOrientation) {
    const std::string dir = caseDir("skybox_face_coded");
    const std::string faces = faceCodedCube(dir, 32);
    struct View {
        const char *name, *target, *up;
    };
    const View views[] = {{"px", "[1, 0, 0]", "[0, 1, 0]"},
                          {"oblique", "[0.8, 0.7, -1]", "[0, 1, 0]"},
                          {"up", "[0.1, 1, 0.2]", "[0, 0, -1]"},
                          {"down", "[-0.3, -1, 0.4]", "[0, 0, -1]"}};
    for (const View &v : views) {
        const std::string json =
            "{\n  \"environment\": {\"cubemap\": " + faces +
            "},\n  \"camera\": {\"position\": [0, 0, 0], \"target\": " + v.target +
            ", \"up\": " + v.up +
            ", \"yfovDeg\": 100},\n  \"image\": {\"width\": 64, \"height\": 64}\n}\n";
        const Scene scene = loadScene(writeText(dir + "/scene_" + v.name + ".json", json));
        RenderOptions o;
        o.ssaa = 2;
        const Film ref = renderCpp(scene, "raster-equivalent", o, nullptr);
        const RasterResult glr = renderGl(scene, "skybox", o.ssaa, nullptr);
        // Measured (Mesa llvmpipe): mean 1.81e-7 (px), 8.74e-8 (oblique), 1.19e-7 (up),
        // 1.07e-7 (down).
        const double bound = 5e-7;
        EXPECT_MATCHES(compare(glr.layers[0].image, ref.layers()[0].image, Region::Background,
                               std::string("skybox_") + v.name, bound),
                       bound, std::string("skybox, view ") + v.name);
        if (std::string(v.name) == "px") {
            const Image &img = glr.layers[0].image;
            const float *c = img.at(32, 32), *l = img.at(26, 32), *r = img.at(38, 32),
                        *u = img.at(32, 26), *d = img.at(32, 38);
            EXPECT_NEAR(c[2], 1.f / 6.f, 1e-6f) << "the centre looking along +X is not face +X";
            EXPECT_GT(l[0], r[0]) << "face +X: s (red) must decrease to the right";
            EXPECT_LT(u[1], d[1]) << "face +X: t (green) must increase downwards";
        }
    }
}

// ---- unlit-texture against the aov baseColor layer
// -----------------------------------------

Scene texturedScene(const std::string &name) {
    const std::string dir = caseDir(name);
    // A smooth sRGB gradient with a checker on top: 8-bit steps, mid-tones where the sRGB
    // curve is steepest.
    Image tex(32, 32, 3);
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            float *p = tex.at(x, y);
            const float c = ((x / 8) + (y / 8)) % 2 ? 1.f : 0.6f;
            p[0] = c * (0.2f + 0.75f * float(x) / 31.f);
            p[1] = c * (0.2f + 0.75f * float(y) / 31.f);
            p[2] = c * 0.5f;
        }
    writeImage8(dir + "/texture.png", tex);
    const std::string json = R"({
  "objects": [
    {"shape": "sphere", "center": [-0.6, 0, 0], "radius": 0.5, "rings": 64,
     "material": {"baseColorTexture": "texture.png", "baseColor": [1, 0.9, 0.8]}},
    {"shape": "plane", "center": [0.5, 0, -0.3], "normal": [-0.3, 0.2, 1], "size": [1.4, 1.4],
     "uvScale": [2, 2], "material": {"baseColorTexture": "texture.png", "wrap": "mirror"}}],
  "camera": {"position": [0, 0.2, 3], "target": [0, 0, 0], "yfovDeg": 40},
  "image": {"width": 96, "height": 64}
})";
    return loadScene(writeText(dir + "/scene.json", json));
}

TEST(RasterVsReference, UnlitTextureMatchesAovBaseColor) {
    const Scene scene = texturedScene("unlit_texture");
    RenderOptions o;
    o.ssaa = 1;  // the aov integrator shades pixel centres: GL at 1x shades the same points
    const Film aov = renderCpp(scene, "aov", o, nullptr);
    const RasterResult glr = renderGl(scene, "unlit-texture", 1, nullptr);
    // Measured (Mesa llvmpipe): mean 1.03e-6.
    const double bound = 3e-6;
    // The aov beauty layer is baseColor with A = coverage.
    EXPECT_MATCHES(compare(glr.layers[0].image, aov.layers()[0].image, Region::Geometry,
                           "unlit_texture", bound),
                   bound, "unlit-texture vs the aov baseColor");
}

// --texture-format native: the 8-bit texels uploaded as GL_SRGB8_ALPHA8, decoded and
// filtered by llvmpipe. Its sRGB decode is a polynomial up to 2.5% off (0.5% on average,
// docs/CONVENTIONS.md "Colour and textures", measured), and 8-bit filtering quantises bilinear
// weights to 1/256 (up to 1/512 of the step between two texels): the bound is 1% mean, 5x
// the average decode error, still tight enough that a missing or doubled decode (tens of
// percent) fails.
TEST(RasterVsReference, NativeTexturesWithinTheirWiderBound) {
    const Scene scene = texturedScene("unlit_texture_native");
    RenderOptions o;
    o.ssaa = 1;
    const Film aov = renderCpp(scene, "aov", o, nullptr);
    const RasterResult glr = renderGl(scene, "unlit-texture", 1, nullptr, TextureFormat::Native);
    const double bound = 1e-2;
    const Comparison c = compare(glr.layers[0].image, aov.layers()[0].image, Region::Geometry,
                                 "unlit_texture_native", bound);
    EXPECT_MATCHES(c, bound, "unlit-texture, native 8-bit sRGB textures");
    // And it does differ: llvmpipe's decode is not the exact one (else this case tests
    // nothing).
    EXPECT_GT(c.mean, 1e-5) << "native upload gave float-exact values: was it uploaded as float?";
}

// ---- The AOV layers, pixel by pixel
// ---------------------------------------------------------

// GL's AOV pass against the aov integrator: N, T, uv, baseColor, metallic, roughness,
// depth and ids per pixel, excluding silhouette pixels (an objectId discontinuity to a
// 4-neighbour in either image), where a pixel centre may land on either side of an edge.
// The scene has a non-uniform scale, a mirroring instance (det M < 0: glFrontFace CW) and
// a double-sided plane seen from behind (N and T negated, docs/CONVENTIONS.md "Faces").
// Both profiles: the per-term layers differ (learnopengl writes brdf.G, gltf brdf.V).
void layersMatchTheAovIntegrator(const std::string &profile) {
    const std::string dir = caseDir("layers_" + profile);
    const std::string json = R"({
  "objects": [
    {"shape": "sphere", "center": [-0.7, 0.1, 0], "radius": 0.5, "rings": 64, "scale": [1.3, 0.8, 1],
     "material": {"metallic": 0.3, "roughness": 0.6, "baseColor": [0.8, 0.5, 0.2]}},
    {"shape": "sphere", "center": [0.6, 0.2, 0.1], "radius": 0.45, "rings": 64, "scale": [-1, 1, 1],
     "material": {"metallic": 0.9, "roughness": 0.2}},
    {"shape": "plane", "center": [0, -0.5, -0.4], "normal": [0.1, -1, -0.3], "size": [3, 2],
     "material": {"doubleSided": true, "roughness": 0.7, "metallic": 0, "baseColor": [0.3, 0.6, 0.9]}}],
  "lights": [{"type": "point", "position": [1.5, 2, 2.5], "intensity": 20}],
  "camera": {"position": [0.2, 0.8, 3], "target": [0, -0.1, 0], "yfovDeg": 45},
  "image": {"width": 96, "height": 72},
  "environment": {"equirect": "ENV", "resolution": 32},
  "profile": "PROFILE"
})";
    std::string text = json;
    text.replace(text.find("ENV"), 3, studioHdr());
    text.replace(text.find("PROFILE"), 7, profile);
    const Scene scene = loadScene(writeText(dir + "/scene.json", text));
    const IblTables tables = tablesFor(scene);
    RenderOptions o;
    const Film aov = renderCpp(scene, "aov", o, &tables);
    const RasterResult glr = renderGl(scene, "pbr-ibl", 1, &tables);
    const std::vector<ExrLayer> &A = glr.layers;
    const std::vector<ExrLayer> &B = aov.layers();
    const Image *idA = findLayer(A, "objectId"), *idB = findLayer(B, "objectId");
    const Image *dA = findLayer(A, "depth"), *dB = findLayer(B, "depth");
    ASSERT_TRUE(idA && idB && dA && dB);
    const int w = scene.width, h = scene.height;
    auto silhouette = [&](int x, int y) {
        const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
        for (const Image *id : {idA, idB})
            for (int k = 0; k < 4; ++k) {
                const int nx = std::clamp(x + dx[k], 0, w - 1),
                          ny = std::clamp(y + dy[k], 0, h - 1);
                if (id->at(nx, ny)[0] != id->at(x, y)[0]) return true;
            }
        return false;
    };
    // The layers and their per-channel tolerances: unit vectors and uv to 1e-3 (float
    // interpolation; a wrong sign or frame is O(1)), depth to 1e-4 relative.
    struct Check {
        const char *layer;
        float tolerance;
    };
    const Check checks[] = {{"N", 1e-3f},         {"T", 1e-3f},        {"uv", 1e-3f},
                            {"baseColor", 1e-4f}, {"metallic", 1e-6f}, {"roughness", 1e-6f},
                            {"occlusion", 1e-6f}, {"objectId", 0.f},   {"materialId", 0.f},
                            {"Ng", 2e-3f}};
    int compared = 0, backFacing = 0;
    for (const Check &c : checks) {
        const Image *a = findLayer(A, c.layer), *b = findLayer(B, c.layer);
        ASSERT_TRUE(a && b) << "layer " << c.layer << " missing";
        ASSERT_EQ(a->channels, b->channels) << c.layer;
        int bad = 0, n = 0;
        std::string first;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                if (silhouette(x, y)) continue;
                ++n;
                for (int k = 0; k < a->channels; ++k) {
                    const float va = a->at(x, y)[k], vb = b->at(x, y)[k];
                    if (!(std::abs(va - vb) <= c.tolerance)) {
                        if (!bad++)
                            first = "(" + std::to_string(x) + ", " + std::to_string(y) + ") " +
                                    std::to_string(va) + " vs " + std::to_string(vb);
                    }
                }
            }
        // Ng from GL's derivatives can pick the neighbouring triangle of a sphere where a
        // pixel centre lies on an edge (1.4 degrees apart at 64 rings): allow 1% of
        // pixels.
        const int allowed = std::string(c.layer) == "Ng" ? n / 100 : 0;
        EXPECT_LE(bad, allowed) << "layer " << c.layer << ": " << bad << " of " << n
                                << " channel values differ by more than " << c.tolerance
                                << "; first at " << first;
        compared = n;
    }
    // Depth: relative, +inf on the background of both.
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            if (silhouette(x, y)) continue;
            const float a = dA->at(x, y)[0], b = dB->at(x, y)[0];
            if (std::isinf(b)) {
                EXPECT_TRUE(std::isinf(a)) << "depth at (" << x << ", " << y << ")";
                continue;
            }
            EXPECT_NEAR(a, b, 1e-4f * b) << "depth at (" << x << ", " << y << ")";
            if (idB->at(x, y)[0] == 2.f && findLayer(B, "N")->at(x, y)[1] > 0.f) ++backFacing;
        }
    // The per-term layers (first light, and the tables at n and reflect(-v, n)), relative
    // to max(1, |value|): they inherit N's float differences through dot products, and GL
    // filters the tables. Bounds: about 3x the largest difference measured (Mesa
    // llvmpipe; both profiles where they share a layer): brdf.D 8.95e-5, brdf.G 2.32e-6
    // (learnopengl), brdf.V 1.31e-5 (gltf), ibl.irradiance 5.25e-6, ibl.prefiltered
    // 1.61e-5, ibl.dfg 2.03e-6 (learnopengl; gltf 1.61e-6). brdf.F, brdf.kD and ibl.lod
    // measured 0 (bit for bit): 1e-6 (8 ULP of 1) for them, so that a driver rounding
    // otherwise passes and a 0.1% drift does not.
    const bool gltf = profile == "gltf";
    ASSERT_EQ(scene.profile, gltf ? Profile::Gltf : Profile::LearnOpenGL);
    const Check terms[] = {
        {"brdf.D", 2.5e-4f},         {gltf ? "brdf.V" : "brdf.G", gltf ? 4e-5f : 7e-6f},
        {"brdf.F", 1e-6f},           {"brdf.kD", 1e-6f},
        {"ibl.irradiance", 1.5e-5f}, {"ibl.prefiltered", 5e-5f},
        {"ibl.dfg", 6e-6f},          {"ibl.lod", 1e-6f}};
    for (const Check &c : terms) {
        const Image *a = findLayer(A, c.layer), *b = findLayer(B, c.layer);
        ASSERT_TRUE(a && b) << "layer " << c.layer << " missing";
        ASSERT_EQ(a->channels, b->channels) << c.layer;
        int bad = 0, n = 0, nonzero = 0;
        double worst = 0;
        std::string first;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                if (silhouette(x, y)) continue;
                ++n;
                for (int k = 0; k < a->channels; ++k) {
                    const float va = a->at(x, y)[k], vb = b->at(x, y)[k];
                    nonzero += vb != 0.f;
                    const double e = std::abs(va - vb) / std::max(1.f, std::abs(vb));
                    worst = std::max(worst, e);
                    if (!(e <= c.tolerance) && !bad++)
                        first = "(" + std::to_string(x) + ", " + std::to_string(y) + ") " +
                                std::to_string(va) + " vs " + std::to_string(vb);
                }
            }
        // As Ng: a pixel centre on a sphere's triangle edge may interpolate differently.
        EXPECT_LE(bad, n / 100) << "layer " << c.layer << ": " << bad << " of " << n
                                << " values differ by more than " << c.tolerance
                                << " (relative); first at " << first;
        EXPECT_GT(nonzero, n / 4) << "layer " << c.layer << " is mostly zero";
        std::printf("[ measured ] %s layer %-16s max rel. difference %.3g, %d over %g\n",
                    profile.c_str(), c.layer, worst, bad, double(c.tolerance));
    }
    EXPECT_GT(compared, 3000);
    // The plane's normal points down and away; the camera sees its back face: N flipped
    // up.
    EXPECT_GT(backFacing, 200) << "the double-sided plane's back face is not in view";
    std::printf("[ measured ] layers compared on %d interior pixels\n", compared);
}

TEST(RasterLayers, MatchTheAovIntegrator) {
    layersMatchTheAovIntegrator("learnopengl");
}
TEST(RasterLayers, MatchTheAovIntegratorGltf) {
    layersMatchTheAovIntegrator("gltf");
}

// ---- The GLSL preprocessor and compile errors
// ----------------------------------------------

TEST(GlslProgram, CompileErrorsNameTheIncludedFileAndLine) {
    gl();
    const std::string dir = caseDir("glsl_errors");
    writeText(dir + "/helper.glsl",
              "// helper\nfloat helper(float x) {\n    return x + vec2(1.0);\n}\n");
    writeText(dir + "/ok.vert",
              "#version 410 core\nlayout(location = 0) in vec3 position;\n"
              "void main() { gl_Position = vec4(position, 1.0); }\n");
    writeText(dir + "/bad.frag",
              "#version 410 core\n#include \"ggx.glsl\"\n#include \"helper.glsl\"\n"
              "out vec4 c;\nvoid main() { c = vec4(helper(D_GGX(0.5, 0.3))); }\n");
    try {
        GlProgram p(dir + "/ok.vert", dir + "/bad.frag");
        FAIL() << "a program with a type error compiled";
    } catch (const InputError &e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(dir + "/helper.glsl:3:"), std::string::npos)
            << "the error must name helper.glsl line 3, got:\n"
            << msg;
    }
    writeText(dir + "/bad2.frag",
              "#version 410 core\n#include \"ggx.glsl\"\nout vec4 c;\n"
              "void main() {\n    c = vec4(undefinedThing);\n}\n");
    try {
        GlProgram p(dir + "/ok.vert", dir + "/bad2.frag");
        FAIL() << "a program with an undefined name compiled";
    } catch (const InputError &e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(dir + "/bad2.frag:5:"), std::string::npos)
            << "the error must name bad2.frag line 5 (after the include), got:\n"
            << msg;
    }
}

// ---- The user's own program (docs/CONTRACT.md "Shader contract")
// -----------------------------------

std::string example(const std::string &file) {
    return std::string(PLUMB_SOURCE_DIR) + "/examples/course/" + file;
}

// The course-style example, through its bindings file and --output-encoding gamma2.2,
// against the C++ Blinn-Phong twin (as PhongNormalMapMirroredUvs), on pixels its display
// encoding did not clip. Bound as for the reference programs: the example follows
// the conventions of docs/CONVENTIONS.md, and the pow(1/2.2) / pow(2.2) round trip adds ~1e-7.
TEST(UserProgram, CourseExampleMatchesReference) {
    const Scene scene = mirroredPlaneScene("user_course_example");
    const Light &light = scene.lights.at(0);
    const Film ref = renderCppLoop(scene, 3, [&](const ShadingPoint &sp, const Ray &ray) {
        const LightSample ls = illuminate(frameLight(light), sp.p);
        const glm::vec3 h = glm::normalize(-ray.dir + ls.l);
        return shadeBlinnPhong(sp.baseColor, glm::max(glm::dot(sp.n, ls.l), 0.f),
                               glm::max(glm::dot(sp.n, h), 0.f), ls.E, kBlinnPhongAmbientStrength,
                               kBlinnPhongSpecularStrength, kBlinnPhongShininess);
    });
    const Camera camera(scene.camera, scene.width, scene.height, scene.worldBounds());
    RasterOptions o;
    o.vertPath = example("normal_mapping.vert");
    o.fragPath = example("normal_mapping.frag");
    o.bindings = readBindings(example("bindings.json"));
    o.outputEncoding = OutputEncoding::Gamma22;
    o.ssaa = 3;
    Warnings warnings;
    const RasterResult glr = renderRaster(gl(), scene, camera, nullptr, o, warnings);
    EXPECT_TRUE(warnings.empty()) << "the example should bind cleanly, got: " << warnings.list()[0];
    const Image *clipped = findLayer(glr.layers, "clipped");
    ASSERT_TRUE(clipped) << "a display encoding writes the clipped layer";
    Image beauty = glr.layers[0].image;
    int unclipped = 0;
    for (int y = 0; y < beauty.height; ++y)
        for (int x = 0; x < beauty.width; ++x) {
            if (clipped->at(x, y)[0] > 0.f)
                beauty.at(x, y)[3] = 0.5f;  // excluded
            else
                ++unclipped;
        }
    EXPECT_GT(unclipped, 3000);
    // Measured (Mesa llvmpipe): mean 9.87e-7.
    const double bound = 3e-6;
    EXPECT_MATCHES(
        compare(beauty, ref.layers()[0].image, Region::Geometry, "user_course_example", bound),
        bound, "examples/course with bindings.json and gamma2.2");
    EXPECT_NE(glr.explanation.find("viewPos  = contract 'cameraPosition'"), std::string::npos)
        << glr.explanation;
}

std::string writeProgram(const std::string &dir, const std::string &name, const std::string &frag) {
    writeText(dir + "/" + name + ".vert",
              "#version 410 core\nlayout(location = 0) in vec3 position;\n"
              "layout(location = 3) in vec2 uv0;\nuniform mat4 model, view, projection;\n"
              "out vec2 vUv;\nvoid main() {\n    vUv = uv0;\n"
              "    gl_Position = projection * view * model * vec4(position, 1.0);\n}\n");
    writeText(dir + "/" + name + ".frag", frag);
    return dir + "/" + name;
}

// Contract checks after linking: a colour factor's vec3/vec4 mismatch is adapted with a
// warning, an unknown uniform and derivatives are warned; any other type mismatch is an
// InputError naming the uniform.
TEST(UserProgram, ContractChecksOnActiveUniforms) {
    const Scene scene = texturedScene("user_contract");
    const Camera camera(scene.camera, scene.width, scene.height, scene.worldBounds());
    const std::string dir = caseDir("user_contract");
    const std::string ok = writeProgram(
        dir, "ok",
        "#version 410 core\nin vec2 vUv;\nuniform vec3 baseColorFactor;\nuniform float "
        "exposure;\n"
        "uniform sampler2D colorTexture;\nout vec4 c;\nvoid main() {\n"
        "    vec3 t = texture(colorTexture, vUv).rgb * baseColorFactor * exposure;\n"
        "    c = vec4(t + 0.0 * fwidth(vUv.x), 1.0);\n}\n");
    RasterOptions o;
    o.vertPath = ok + ".vert";
    o.fragPath = ok + ".frag";
    o.ssaa = 1;
    o.layers = false;
    Warnings warnings;
    const RasterResult r = renderRaster(gl(), scene, camera, nullptr, o, warnings);
    std::string all;
    for (const std::string &w : warnings.list()) all += w + "\n";
    EXPECT_NE(all.find("'baseColorFactor' is declared vec3, the contract has vec4: adapted"),
              std::string::npos)
        << all;
    EXPECT_NE(all.find("uniform 'exposure' (float) is not in the shader contract"),
              std::string::npos)
        << all;
    EXPECT_NE(all.find("uses dFdx/dFdy/fwidth"), std::string::npos) << all;
    EXPECT_EQ(all.find("attribute"), std::string::npos)
        << "vec3 at 0 and vec2 at 3 are the contract's: expected no attribute warning, "
           "got\n"
        << all;
    EXPECT_EQ(r.layers.size(), 1u) << "layers = false writes beauty only";

    const std::string bad =
        writeProgram(dir, "bad",
                     "#version 410 core\nin vec2 vUv;\nuniform vec3 metallicFactor;\nout vec4 c;\n"
                     "void main() { c = vec4(metallicFactor, 1.0); }\n");
    o.vertPath = bad + ".vert";
    o.fragPath = bad + ".frag";
    try {
        renderRaster(gl(), scene, camera, nullptr, o, warnings);
        FAIL() << "metallicFactor declared vec3 must be an error";
    } catch (const InputError &e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("'metallicFactor' is declared vec3 but the shader contract has float"),
                  std::string::npos)
            << msg;
        EXPECT_NE(msg.find("bad.frag"), std::string::npos) << msg;
    }
}

// --texture-decode manual uploads baseColor as stored; a program that outputs it as is,
// read with --output-encoding srgb, gives back the decoded colour. A constant texture
// makes the filter exact, so the match is to float precision.
// A user program on a sphere with a constant base-colour texture `rgb`, against the aov
// integrator's baseColor layer on geometry pixels (bound 1e-5: both sides read the same
// float texel). `configure` sets the program's options beyond its shader files.
void expectUserProgramShowsBaseColor(const std::string &name, glm::vec3 rgb,
                                     const std::string &frag,
                                     const std::function<void(RasterOptions &)> &configure,
                                     const std::string &what) {
    const std::string dir = caseDir(name);
    Image tex(4, 4, 3);
    for (size_t i = 0; i < tex.pixels.size(); i += 3) {
        tex.pixels[i] = rgb.r;
        tex.pixels[i + 1] = rgb.g;
        tex.pixels[i + 2] = rgb.b;
    }
    writeImage8(dir + "/flat.png", tex);
    const std::string json = R"({
  "objects": [{"shape": "sphere", "radius": 0.8, "rings": 32, "material": {"baseColorTexture": "flat.png"}}],
  "camera": {"position": [0, 0, 3], "target": [0, 0, 0], "yfovDeg": 40},
  "image": {"width": 48, "height": 48}
})";
    const Scene scene = loadScene(writeText(dir + "/scene.json", json));
    const Camera camera(scene.camera, scene.width, scene.height, scene.worldBounds());
    const std::string prog = writeProgram(dir, "program", frag);
    RasterOptions o;
    o.vertPath = prog + ".vert";
    o.fragPath = prog + ".frag";
    o.ssaa = 2;
    o.layers = false;
    configure(o);
    Warnings warnings;
    const RasterResult r = renderRaster(gl(), scene, camera, nullptr, o, warnings);
    RenderOptions ro;
    ro.ssaa = 1;
    const Film aov = renderCpp(scene, "aov", ro, nullptr);
    const double bound = 1e-5;
    EXPECT_MATCHES(compare(r.layers[0].image, aov.layers()[0].image, Region::Geometry, name, bound),
                   bound, what);
}

TEST(UserProgram, ManualTextureDecodeAndSrgbOutput) {
    expectUserProgramShowsBaseColor(
        "user_manual_decode", {0.2f, 0.5f, 0.8f},
        "#version 410 core\nin vec2 vUv;\nuniform sampler2D colorTexture;\nout vec4 c;\n"
        "void main() { c = vec4(texture(colorTexture, vUv).rgb, 1.0); }\n",
        [](RasterOptions &o) {
            o.decodeSrgbTextures = false;
            o.outputEncoding = OutputEncoding::Srgb;
        },
        "manual decode + srgb output of a constant texture");
}

// A program that declares samplers nothing in the contract provides (of both types, 2D
// and cube): each still gets a unit of its own with a dummy of its type (docs/CONTRACT.md "Shader
// contract"). Were they left on unit 0 beside colorTexture, GL would refuse to draw (two
// sampler types on one unit) and the image would be black.
TEST(UserProgram, UnboundSamplersDoNotBlackenTheImage) {
    expectUserProgramShowsBaseColor(
        "user_unbound_samplers", {0.3f, 0.6f, 0.9f},
        "#version 410 core\nin vec2 vUv;\nuniform sampler2D colorTexture;\n"
        "uniform sampler2D myDetailMap;\nuniform samplerCube myCube;\nout vec4 c;\n"
        "void main() {\n"
        "    vec3 unused = texture(myDetailMap, vUv).rgb + texture(myCube, vec3(0, 0, 1)).rgb;\n"
        "    c = vec4(texture(colorTexture, vUv).rgb + 0.0 * unused, 1.0);\n}\n",
        [](RasterOptions &) {}, "a program with samplers nothing provides");
}

TEST(UserProgram, OutputEncodingsInvert) {
    for (float x : {0.f, 0.001f, 0.02f, 0.18f, 0.5f, 0.9f}) {
        EXPECT_NEAR(decodeOutput(OutputEncoding::Srgb, linearToSrgb(x)), x, 1e-6f + 1e-5f * x);
        EXPECT_NEAR(decodeOutput(OutputEncoding::Gamma22, std::pow(x, 1.f / 2.2f)), x,
                    1e-6f + 1e-5f * x);
        const float r = x / (1.f + x);
        EXPECT_NEAR(decodeOutput(OutputEncoding::ReinhardGamma22, std::pow(r, 1.f / 2.2f)), x,
                    1e-6f + 1e-4f * x);
        EXPECT_EQ(decodeOutput(OutputEncoding::Linear, x + 3.f), x + 3.f);
    }
    EXPECT_EQ(decodeOutput(OutputEncoding::Gamma22, 1.5f), 1.f) << "display values clamp at 1";
}

// ---- The command line
// -------------------------------------------------------------------------

int run(const std::string &args, std::string *err = nullptr) {
    // One file per test: ctest runs the tests of this file in parallel processes.
    const std::string dir = caseDir("cli");
    const std::string errFile =
        dir + "/stderr-" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".txt";
    const int status =
        std::system((std::string(PLUMB_EXE) + " " + args + " >/dev/null 2>" + errFile).c_str());
    if (err) {
        std::ifstream in(errFile);
        std::stringstream s;
        s << in.rdbuf();
        *err = s.str();
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// `plumb raster` writes the same layer names and channels as `plumb render --integrator
// aov`.
TEST(RasterCli, WritesTheReferenceLayers) {
    const Scene scene = texturedScene("cli");
    const std::string dir = caseDir("cli");
    const std::string glOut = dir + "/gl.exr", refOut = dir + "/aov.exr";
    std::string err;
    ASSERT_EQ(run("raster " + dir + "/scene.json -o " + glOut +
                      " --shader pbr-direct --ssaa 2 --width 48 --height 32 --quiet",
                  &err),
              0)
        << err;
    ASSERT_EQ(run("-q render " + dir + "/scene.json -o " + refOut +
                      " --integrator aov --width 48 --height 32",
                  &err),
              0)
        << err;
    std::map<std::string, std::string> meta;
    const std::vector<ExrLayer> a = readExrLayers(glOut, &meta), b = readExrLayers(refOut);
    for (const ExrLayer &l : a) {
        bool found = false;
        for (const ExrLayer &r : b)
            if (r.name == l.name) {
                found = true;
                EXPECT_EQ(l.channels, r.channels) << "layer '" << l.name << "'";
            }
        EXPECT_TRUE(found) << "GL layer '" << l.name << "' is not a reference layer";
    }
    EXPECT_GE(a.size(), 12u);
    EXPECT_EQ(meta["shader"], "pbr-direct");
}

TEST(RasterCli, NoGlIsOneClearErrorExit2) {
    const Scene scene = texturedScene("cli_nogl");
    const std::string dir = caseDir("cli_nogl");
    const std::string out = dir + "/out.exr";
    fs::remove(out);
    std::string err;
    // An unknown forced platform stands for a machine with no usable EGL platform.
    const int code = run("raster " + dir + "/scene.json -o " + out, &err);
    ASSERT_EQ(code, 0) << err;
    fs::remove(out);
    ::setenv("PLUMB_EGL_PLATFORM", "none", 1);
    const int bad = run("raster " + dir + "/scene.json -o " + out, &err);
    ::unsetenv("PLUMB_EGL_PLATFORM");
    EXPECT_EQ(bad, 2) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_NE(err.find("no headless OpenGL"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(out));
    // A bad output path fails before any GL work.
    EXPECT_EQ(run("raster " + dir + "/scene.json -o /nonexistent/dir/out.exr", &err), 2) << err;
}

// A compile error names the user's file and line, exit 2, no output file; --explain
// prints what the program reads.
TEST(RasterCli, UserProgramErrorsAndExplain) {
    const Scene scene = texturedScene("cli_user");
    const std::string dir = caseDir("cli_user");
    const std::string out = dir + "/out.exr";
    const std::string prog = writeProgram(dir, "broken",
                                          "#version 410 core\nin vec2 vUv;\nout vec4 "
                                          "c;\n\nvoid main() {\n    c = vec4(vUv, 0.0);\n"
                                          "    c += notDeclared;\n}\n");
    fs::remove(out);
    std::string err;
    EXPECT_EQ(run("raster " + dir + "/scene.json -o " + out + " --vert " + prog + ".vert --frag " +
                      prog + ".frag",
                  &err),
              2)
        << err;
    EXPECT_NE(err.find(prog + ".frag:7:"), std::string::npos)
        << "expected broken.frag:7, got " << err;
    EXPECT_FALSE(fs::exists(out));

    const std::string cmd = std::string(PLUMB_EXE) + " raster " + dir + "/scene.json -o " + out +
                            " --quiet --vert " + example("normal_mapping.vert") + " --frag " +
                            example("normal_mapping.frag") + " --bindings " +
                            example("bindings.json") + " --output-encoding gamma2.2 --explain > " +
                            dir + "/explain.txt 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    std::ifstream in(dir + "/explain.txt");
    std::stringstream text;
    text << in.rdbuf();
    for (const char *needle : {"vec3 viewPos  = contract 'cameraPosition'",
                               "sampler2D normalTexture", "punctual lights", "no diffuse IBL"})
        EXPECT_NE(text.str().find(needle), std::string::npos) << needle << " in:\n" << text.str();
    EXPECT_TRUE(fs::exists(out));
}

}  // namespace
}  // namespace plumb
