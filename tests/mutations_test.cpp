// The catalogue's mistakes planted in the reference GLSL (src/diagnose/mutations.h): every
// entry but unused-input has a mutation; every mutation plants (each patch found exactly once
// in the flattened reference), compiles, links and changes the image of the scene chosen for
// it (relative L1 over the geometry pixels, printed per mutation); the precompute mutations
// make their own table, and only it, fail checkIblTables. A reference that no longer holds a
// patched text fails loudly (InputError naming the file). Runs on llvmpipe (surfaceless EGL)
// at the scenes' 80 x 80, one sample per pixel.
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "core/error.h"
#include "core/warnings.h"
#include "diagnose/mutations.h"
#include "env/ibl_tables.h"
#include "gl_util.h"
#include "image/color.h"
#include "image/image_io.h"
#include "materials/mistakes.h"
#include "raster/egl_context.h"
#include "raster/gl_program.h"
#include "raster/gpu_precompute.h"
#include "raster/precompute_check.h"
#include "raster/raster_renderer.h"
#include "raster/shader_contract.h"
#include "scene/scene_file.h"
#include "test_util.h"

namespace plumb {
namespace {

namespace fs = std::filesystem;

using test::gl;

std::string label(const Mutation &m) {
    return m.id + (m.precompute ? " (precompute)" : "") +
           (m.variant.empty() ? "" : " [" + m.variant + "]");
}

std::string caseDir(const Mutation &m) {
    std::string name =
        m.id + (m.precompute ? "-precompute" : "") + (m.variant.empty() ? "" : "-" + m.variant);
    return test::outputDir("mutations/" + name);
}

std::string readText(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// A scene of scenes/diagnose/ with its IBL tables (cached under the test output folder).
struct LoadedScene {
    Scene scene;
    IblTables tables;
};

const LoadedScene &loaded(const std::string &rel) {
    static std::map<std::string, std::unique_ptr<LoadedScene>> cache;
    std::unique_ptr<LoadedScene> &s = cache[rel];
    if (!s) {
        s = std::make_unique<LoadedScene>();
        s->scene = loadScene(std::string(PLUMB_SOURCE_DIR) + "/" + rel);
        IblOptions io;
        io.quiet = true;
        io.cacheDir = test::outputDir("mutations/ibl-cache");
        s->tables = buildIblTables(s->scene.environment, s->scene.profile, io);
    }
    return *s;
}

RasterResult render(const LoadedScene &s, const RasterOptions &o) {
    const Camera camera(s.scene.camera, s.scene.width, s.scene.height, s.scene.worldBounds());
    Warnings warnings;
    return renderRaster(gl(), s.scene, camera, &s.tables, o, warnings);
}

RasterOptions options() {
    RasterOptions o;
    o.ssaa = 1;
    o.layers = false;
    return o;
}

// The reference program's beauty, once per (scene, shader).
const Image &referenceImage(const std::string &scene, const std::string &shader) {
    static std::map<std::string, Image> cache;
    const std::string key = scene + "|" + shader;
    auto it = cache.find(key);
    if (it == cache.end()) {
        RasterOptions o = options();
        o.shader = shader;
        it = cache.emplace(key, render(loaded(scene), o).layers.at(0).image).first;
    }
    return it->second;
}

// sum |test - ref| / sum |ref| over RGB of the pixels with coverage 1 in both. Where it is
// undefined (images of different sizes, no pixel covered in both, a reference that is black
// over them) it fails the calling test, saying which, and returns NaN, which every bound
// of the callers rejects as well.
double relativeL1(const Image &test, const Image &ref, int *pixels, const std::string &what) {
    *pixels = 0;
    if (test.width != ref.width || test.height != ref.height || test.channels != ref.channels ||
        ref.channels < 4 || ref.empty()) {
        ADD_FAILURE() << what << ": relative L1 of a " << test.width << "x" << test.height << "x"
                      << test.channels << " image against a " << ref.width << "x" << ref.height
                      << "x" << ref.channels << " reference is undefined (same size, RGBA needed)";
        return std::nan("");
    }
    double num = 0, den = 0;
    for (int y = 0; y < ref.height; ++y)
        for (int x = 0; x < ref.width; ++x) {
            const float *t = test.at(x, y), *r = ref.at(x, y);
            if (r[3] < 1.f || t[3] < 1.f) continue;
            ++*pixels;
            for (int c = 0; c < 3; ++c) {
                num += std::abs(double(t[c]) - double(r[c]));
                den += std::abs(double(r[c]));
            }
        }
    if (*pixels == 0) {
        ADD_FAILURE() << what << ": no pixel has coverage 1 in both images, so the relative L1 "
                      << "compares nothing";
        return std::nan("");
    }
    if (!(den > 0)) {
        ADD_FAILURE() << what << ": the reference is black (or not finite) over the " << *pixels
                      << " covered pixels, so the relative L1 is undefined";
        return std::nan("");
    }
    return num / den;
}

// An sRGB preview (RGB) of a linear beauty image, for a person looking at a failure.
void writePreview(const std::string &path, const Image &beauty) {
    Image out(beauty.width, beauty.height, 3);
    for (int y = 0; y < beauty.height; ++y)
        for (int x = 0; x < beauty.width; ++x)
            for (int c = 0; c < 3; ++c) out.at(x, y)[c] = linearToSrgb(beauty.at(x, y)[c]);
    writeImage8(path, out);
}

// ---- The catalogue is covered --------------------------------------------------------------

TEST(Mutations, EveryCatalogueEntryHasOne) {
    for (const MistakeInfo &info : mistakeCatalogue()) {
        if (info.id == MistakeId::UnusedInput) continue;
        const bool pre = info.stage == MistakeStage::Precompute;
        const Mutation *m = findMutation(info.name, pre);
        EXPECT_NE(m, nullptr) << "no mutation plants " << info.name << (pre ? " (precompute)" : "");
        if (m) {
            EXPECT_EQ(m->precompute, pre) << info.name;
            EXPECT_TRUE(fs::exists(std::string(PLUMB_SOURCE_DIR) + "/" + m->scene))
                << info.name << ": scene " << m->scene;
        }
    }
    for (const Mutation &m : mutations()) {
        EXPECT_NE(findMistake(m.id, m.precompute), nullptr)
            << label(m) << " is not a catalogue entry";
        EXPECT_NO_THROW(parseOutputEncoding(m.outputEncoding)) << label(m);
    }
    // The variants the brief asks for.
    EXPECT_NE(findMutation("texture-units-swapped", false, "NormalAsBaseColor"), nullptr);
    int cube = 0;
    for (const Mutation &m : mutations()) cube += m.id == "cubemap-lookup-remapped";
    EXPECT_GE(cube, 2);
}

// ---- Precompute: the right table fails -----------------------------------------------------

TEST(Mutations, PrecomputeMutationsFailTheirTable) {
    const LoadedScene &s = loaded("scenes/diagnose/materials.json");
    IblOptions io;
    io.quiet = true;
    io.cacheDir = test::outputDir("mutations/ibl-cache");
    io.irradianceSize = 32;
    io.prefilterBaseSize = 64;
    io.prefilterLevels = 5;
    io.brdfLutSize = 64;
    const IblTables cpu = buildIblTables(s.scene.environment, s.scene.profile, io);
    int planted = 0;
    for (const Mutation &m : mutations()) {
        if (!m.precompute) continue;
        ++planted;
        const PlantedProgram p = plantMutation(m, caseDir(m));
        GpuPrecomputeOptions o = precomputeOptionsLike(cpu);
        o.irradianceShader = p.irradiance;
        o.prefilterShader = p.prefilter;
        o.brdfLutShader = p.brdfLut;
        const int table = !p.irradiance.empty() ? 0 : !p.prefilter.empty() ? 1 : 2;
        ASSERT_EQ(int(!p.irradiance.empty()) + int(!p.prefilter.empty()) + int(!p.brdfLut.empty()),
                  1)
            << label(m) << " plants exactly one precompute shader";
        Warnings warnings;
        const GpuPrecomputeResult gpu =
            gpuPrecomputeIblTables(gl(), s.scene.environment, s.scene.profile, o, warnings);
        const std::vector<TableCheck> checks = checkIblTables(gpu.tables, cpu);
        ASSERT_EQ(checks.size(), 3u);
        for (int t = 0; t < 3; ++t) {
            const TableCheck &c = checks[size_t(t)];
            std::printf("[ measured ] %-28s %s\n", label(m).c_str(), c.toString().c_str());
            EXPECT_EQ(c.pass, t != table) << label(m) << ": " << c.toString();
        }
    }
    EXPECT_EQ(planted, 4);
}

// ---- Surface programs: plant, compile, link, change the image ------------------------------

// The smallest change a mutation must make on its scene (relative L1 over geometry pixels).
constexpr double kMinChange = 0.01;

TEST(Mutations, SurfaceMutationsChangeTheImage) {
    std::string table;
    for (const Mutation &m : mutations()) {
        if (m.precompute) continue;
        SCOPED_TRACE(label(m));
        const PlantedProgram p = plantMutation(m, caseDir(m));
        ASSERT_FALSE(p.vert.empty());
        ASSERT_FALSE(p.frag.empty());
        EXPECT_TRUE(readText(p.frag).find("plumb mutation " + m.id) != std::string::npos ||
                    readText(p.vert).find("plumb mutation " + m.id) != std::string::npos)
            << "the planted program names its mutation";
        const Image &ref = referenceImage(m.scene, m.shader);
        writePreview(caseDir(m) + "/reference.png", ref);
        RasterOptions o = options();
        o.vertPath = p.vert;
        o.fragPath = p.frag;
        o.outputEncoding = parseOutputEncoding(p.outputEncoding);
        RasterResult r;
        try {
            r = render(loaded(m.scene), o);
        } catch (const InputError &e) {
            ADD_FAILURE() << label(m) << " does not compile or link: " << e.what();
            continue;
        }
        writePreview(caseDir(m) + "/mutation.png", r.layers.at(0).image);
        // A vertex-stage mutation may move the surfaces: it changes the coverage (pixels
        // covered in one image only), which counts as a change of the image.
        const MistakeInfo *info = findMistake(m.id);
        if (info && info->stage == MistakeStage::Vertex) {
            const Image &t = r.layers.at(0).image;
            size_t covered = 0, moved = 0;
            for (int y = 0; y < ref.height; ++y)
                for (int x = 0; x < ref.width; ++x) {
                    covered += ref.at(x, y)[3] >= 1.f;
                    moved += (ref.at(x, y)[3] >= 1.f) != (t.at(x, y)[3] >= 1.f);
                }
            if (moved > covered / 100) {
                std::printf("[ measured ] %-44s coverage differs on %zu of %zu pixels\n",
                            label(m).c_str(), moved, covered);
                continue;
            }
        }
        int pixels = 0;
        const double d = relativeL1(r.layers.at(0).image, ref, &pixels, label(m));
        char line[256];
        std::snprintf(line, sizeof line, "[ measured ] %-44s %-14s %-22s rel. L1 %7.4f (%d px)\n",
                      label(m).c_str(), m.shader.c_str(),
                      fs::path(m.scene).filename().string().c_str(), d, pixels);
        std::printf("%s", line);
        table += line;
        EXPECT_GT(pixels, 1000) << "the scene's geometry covers too little of the image";
        EXPECT_GT(d, kMinChange) << label(m) << " barely changes " << m.scene << ": relative L1 "
                                 << d;
    }
    std::ofstream(test::outputDir("mutations") + "/differences.txt") << table;
}

// Two renders of the same reference program are identical, bit for bit, on every pixel and
// channel (coverage included), so every difference measured above is the mutation's.
TEST(Mutations, ReferenceRenderIsDeterministic) {
    const std::string scene = "scenes/diagnose/materials.json";
    RasterOptions o = options();
    o.shader = "pbr-ibl";
    const Image a = render(loaded(scene), o).layers.at(0).image;
    const Image &b = referenceImage(scene, "pbr-ibl");
    ASSERT_FALSE(a.empty());
    ASSERT_EQ(a.width, b.width);
    ASSERT_EQ(a.height, b.height);
    ASSERT_EQ(a.channels, b.channels);
    ASSERT_EQ(a.pixels.size(), b.pixels.size());
    ASSERT_GE(a.channels, 4);
    // Something was drawn: two empty images would be identical too.
    int covered = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) covered += a.at(x, y)[3] >= 1.f;
    EXPECT_GT(covered, 1000) << "the scene's geometry covers too little of the image";
    size_t differing = 0, first = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i)
        if (std::memcmp(&a.pixels[i], &b.pixels[i], sizeof(float)) != 0 && differing++ == 0)
            first = i;
    if (differing > 0) {
        const size_t px = first / size_t(a.channels);
        ADD_FAILURE() << differing << " of " << a.pixels.size()
                      << " floats differ between two renders; the first at pixel ("
                      << px % size_t(a.width) << ", " << px / size_t(a.width) << ") channel "
                      << first % size_t(a.channels) << ": " << a.pixels[first] << " vs "
                      << b.pixels[first];
    }
}

// ---- The course-style program of the end-to-end test --------------------------------------

// examples/course/pbr_ibl.*: LearnOpenGL's names through pbr_bindings.json, Reinhard and
// gamma 2.2 declared. It is correct: it matches the reference pbr-ibl on every diagnose
// scene to float rounding (what is left is the order of operations and the decoded display
// encoding).
TEST(CourseProgram, MatchesReferencePbrIbl) {
    const std::string course = std::string(PLUMB_SOURCE_DIR) + "/examples/course/";
    for (const char *scene : {"scenes/diagnose/materials.json", "scenes/diagnose/lights.json",
                              "scenes/diagnose/tangent.json"}) {
        RasterOptions o = options();
        o.vertPath = course + "pbr_ibl.vert";
        o.fragPath = course + "pbr_ibl.frag";
        o.bindings = readBindings(course + "pbr_bindings.json");
        o.outputEncoding = OutputEncoding::ReinhardGamma22;
        const Image image = render(loaded(scene), o).layers.at(0).image;
        writePreview(
            test::outputDir("mutations/course") + "/" + fs::path(scene).stem().string() + ".png",
            image);
        int pixels = 0;
        const double d = relativeL1(image, referenceImage(scene, "pbr-ibl"), &pixels, scene);
        std::printf("[ measured ] course pbr_ibl on %-30s rel. L1 %.2e (%d px)\n", scene, d,
                    pixels);
        EXPECT_LT(d, 2e-3) << scene;
    }
}

// The same through the command line: `plumb check` passes (exit 0) on each diagnose scene.
TEST(CourseProgram, PlumbCheckPasses) {
    const std::string src = PLUMB_SOURCE_DIR;
    const std::string course = src + "/examples/course/";
    for (const char *scene : {"materials", "lights", "tangent"}) {
        const std::string out = test::outputDir(std::string("mutations/course-check/") + scene);
        const std::string cmd = std::string(PLUMB_EXE) + " check " + src + "/scenes/diagnose/" +
                                scene + ".json -o " + out + " --vert " + course +
                                "pbr_ibl.vert --frag " + course + "pbr_ibl.frag --bindings " +
                                course + "pbr_bindings.json --output-encoding reinhard-gamma2.2" +
                                " --no-path --ssaa 2 > " + out + "/log.txt 2>&1";
        const int status = std::system(cmd.c_str());
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
            << scene << ": plumb check failed, see " << out << "/log.txt:\n"
            << readText(out + "/log.txt");
    }
}

// ---- A changed reference breaks the mutation loudly ----------------------------------------

TEST(Mutations, ChangedReferenceThrowsNamingTheFile) {
    // A copy of materials/ whose pbr-ibl kernel lost the switch of lut-axes-swapped.
    const std::string dir = test::outputDir("mutations/changed-reference");
    const fs::path materials = fs::path(dir) / "materials";
    fs::remove_all(materials);
    fs::copy(std::string(PLUMB_SOURCE_DIR) + "/materials", materials, fs::copy_options::recursive);
    const fs::path kernel = materials / "pbr_ibl.glsl";
    std::string text = readText(kernel.string());
    const std::string from = "PLUMB_MISTAKE_LUT_AXES_SWAPPED";
    ASSERT_NE(text.find(from), std::string::npos);
    text.replace(text.find(from), from.size(), "PLUMB_MISTAKE_SOMETHING_ELSE");
    std::ofstream(kernel, std::ios::binary) << text;

    const char *old = std::getenv("PLUMB_DATA_DIR");
    const std::string saved = old ? old : "";
    setenv("PLUMB_DATA_DIR", dir.c_str(), 1);
    const Mutation *m = findMutation("lut-axes-swapped");
    ASSERT_NE(m, nullptr);
    try {
        plantMutation(*m, dir + "/planted");
        ADD_FAILURE() << "planted lut-axes-swapped in a reference without its switch";
    } catch (const InputError &e) {
        EXPECT_NE(std::string(e.what()).find("pbr-ibl.frag"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("never tests PLUMB_MISTAKE_LUT_AXES_SWAPPED"),
                  std::string::npos)
            << e.what();
    }
    if (old)
        setenv("PLUMB_DATA_DIR", saved.c_str(), 1);
    else
        unsetenv("PLUMB_DATA_DIR");
}

}  // namespace
}  // namespace plumb
