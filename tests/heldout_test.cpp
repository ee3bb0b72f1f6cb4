// Hold-out tests of the calibrated defaults of plumb compare (docs/CALIBRATION.md): `plumb
// check`, with no --threshold and no --tolerance, on programs and scenes the calibration
// (tools/calibrate.py) never saw. Expected values come from the programs themselves (which
// are correct, which are not, and why), never from the code under test: each test asserts
// an exit code and, for a failure, the reason's region and metric.
//
//   (a) examples/course: the course-style programs (normal_mapping.*, pbr_ibl.*) pass;
//   (b) the course report in /work/shared/seed (tests/data/seed/README.md): her reflection
//       program passes, her Blinn-Phong with a normal map fails;
//   (c) scenes on the real models of ../shared/assets (tests/data/heldout_*.json): plumb's
//       pbr-ibl passes, a planted mutation fails. Skipped when ../shared/assets is absent.
// And plumb check --plant / --list-mutations, which the calibration runs on (CheckPlant.*).
// Small images (64 to 128 wide): the whole file runs in well under two minutes on llvmpipe.
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "test_util.h"

namespace plumb {
namespace {

struct Check {
    int code = -1;
    std::string log;  // plumb's stdout and stderr
};

std::string slurp(const std::string &path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// `plumb check SCENE ARGS --no-path` into a fresh report folder under the test output.
Check check(const std::string &name, const std::string &scene, const std::string &args) {
    const std::string dir = test::outputDir("heldout");
    const std::string out = dir + "/" + name, log = dir + "/" + name + ".log";
    std::filesystem::remove_all(out);
    const std::string cmd = std::string(PLUMB_EXE) + " check " + scene + " -o " + out +
                            " --no-path " + args + " > " + log + " 2>&1";
    const int status = std::system(cmd.c_str());
    Check c;
    c.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    c.log = slurp(log);
    return c;
}

std::string src(const std::string &rel) {
    return std::string(PLUMB_SOURCE_DIR) + "/" + rel;
}

// The verdict line plumb compare prints ("plumb compare: FAIL: interior.rell1 <= ...").
bool failsOn(const Check &c, const std::string &metric) {
    const size_t at = c.log.find("FAIL: ");
    if (at == std::string::npos) return false;
    const std::string line = c.log.substr(at, c.log.find('\n', at) - at);
    return line.find("." + metric + " <= ") != std::string::npos;
}

// ---- plumb check --plant, as the calibration uses it ----------------------------------------

// A precomputation mistake is not a surface program: check refuses it, saying so (exit 2,
// no report folder).
TEST(CheckPlant, RefusesPrecomputeMutations) {
    const Check c = check("plant-precompute", src("scenes/diagnose/materials.json"),
                          "--plant lut-uses-k-direct --width 32");
    EXPECT_EQ(c.code, 2) << c.log;
    EXPECT_NE(c.log.find("precomputation shader"), std::string::npos) << c.log;
    EXPECT_NE(c.log.find("plumb diagnose --plant lut-uses-k-direct"), std::string::npos) << c.log;
    EXPECT_FALSE(std::filesystem::exists(test::outputDir("heldout") + "/plant-precompute"));
}

// --list-mutations: one tab-separated line per mutation (id, variant, shader, scene, stage,
// output encoding); lut-axes-swapped is there twice, once per stage.
TEST(CheckPlant, ListsMutations) {
    const std::string out = test::outputDir("heldout") + "/list-mutations.txt";
    const int status =
        std::system((std::string(PLUMB_EXE) + " check --list-mutations > " + out).c_str());
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    const std::string text = slurp(out);
    EXPECT_NE(text.find("lut-axes-swapped\t-\tpbr-ibl\tscenes/diagnose/materials.json\tsurface"),
              std::string::npos)
        << text;
    EXPECT_NE(text.find("lut-axes-swapped\t-\tprecompute_brdf_lut\t"), std::string::npos) << text;
    EXPECT_NE(text.find("texture-units-swapped\tNormalAsBaseColor\t"), std::string::npos) << text;
}

// ---- (a) The course's programs (examples/course/README.md) ---------------------------------

// LearnOpenGL "Normal Mapping" as the course writes it: Blinn-Phong, ambient 0.1, specular
// 0.2, shininess 32, E = lightColor / d^2, gamma 2.2 output; correct for the blinn-phong model.
TEST(HeldOut, CourseNormalMappingPasses) {
    const std::string course = src("examples/course/");
    const Check c = check("course-normal-mapping", src("scenes/normal_map_plane.json"),
                          "--vert " + course + "normal_mapping.vert --frag " + course +
                              "normal_mapping.frag --bindings " + course +
                              "bindings.json --output-encoding gamma2.2 --width 128 "
                              "--height 96");
    EXPECT_EQ(c.code, 0) << c.log;
}

// LearnOpenGL's "Specular IBL" with glTF textures, correct for the learnopengl profile with
// point lights and opaque single-sided materials: the bundled default scene (spheres and a
// textured, normal-mapped floor, one point light, the studio HDR) is such a scene.
TEST(HeldOut, CoursePbrIblPasses) {
    const std::string course = src("examples/course/");
    const Check c = check("course-pbr-ibl", src("scenes/default/default.json"),
                          "--vert " + course + "pbr_ibl.vert --frag " + course +
                              "pbr_ibl.frag --bindings " + course +
                              "pbr_bindings.json --output-encoding reinhard-gamma2.2 "
                              "--width 128 --height 80");
    EXPECT_EQ(c.code, 0) << c.log;
}

// ---- (b) The course report's own shaders (tests/data/seed/README.md) -----------------------

// Her "Cubemaps" reflection: texture(skybox, reflect(I, normalize(N))) with the normal
// matrix: the mirror model exactly (reads only `skybox`, so plumb check infers it).
TEST(HeldOut, SeedReflectionPasses) {
    const std::string seed = test::testData("seed/");
    for (const char *scene : {"scenes/default/default.json", "scenes/sphere_grid.json"}) {
        const Check c = check(
            std::string("seed-reflection-") + std::filesystem::path(scene).stem().string(),
            src(scene),
            "--vert " + seed + "reflection.vert --frag " + seed + "reflection.frag --bindings " +
                seed + "reflection_bindings.json --width 96 --height 96");
        EXPECT_EQ(c.code, 0) << scene << "\n" << c.log;
    }
}

// Her Blinn-Phong with a normal map deviates from the course's model (docs/CONVENTIONS.md
// "Shading models", blinn-phong: albedo (0.1 + NoL E) + 0.2 pow(NoH, 32) E,
// E = lightColor / d^2) in two ways: the ambient term is the full albedo
// (`vec3 ambient = 1.0 * color;`, not 0.1), and the light's irradiance E is left out of the
// diffuse and specular terms (no lightColor, no 1 / d^2: she never reads lightColor). On the
// normal-mapped plane (one point light of intensity 6 about 2 m away, E ~ 1.4) both show
// everywhere: relative L1 of order 1 over the whole plane, so the interior fails on rell1
// and on the failed share.
// plumb diagnose on her Blinn-Phong: her four deviations (tests/data/seed/README.md, read
// from her code: ambient 1.0 where the course has ambientStrength, lightColor never read, no
// 1/d^2, and the tangent declared vec3 with B = cross(N, T), its handedness dropped), found
// as one chain of four bugs, in any order, that together leave the program within the
// budget. The plane's tangents all have w = +1, so the fourth shows only on the
// tangent-frame probe (mirrored tangents): the program is judged, not the scene.
TEST(HeldOut, SeedBlinnPhongDiagnosedAsFourBugs) {
    const std::string seed = test::testData("seed/");
    const std::string dir = test::outputDir("heldout") + "/seed-blinn-phong-diagnose";
    const std::string json = dir + ".json", log = dir + ".log";
    std::filesystem::remove_all(dir);
    const std::string cmd = std::string(PLUMB_EXE) + " diagnose " +
                            src("scenes/normal_map_plane.json") + " --vert " + seed +
                            "blinn_phong_normalmap.vert --frag " + seed +
                            "blinn_phong_normalmap.frag --bindings " + seed +
                            "blinn_phong_bindings.json --width 96 --no-cache -q -o " + dir +
                            " --json " + json + " > " + log + " 2>&1";
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << slurp(log);
    const nlohmann::json d = nlohmann::json::parse(slurp(json));
    std::set<std::string> chain;
    double left = 1e9;
    for (const auto &f : d["findings"])
        if (f["step"].get<int>() > 0) {
            chain.insert(f["id"].get<std::string>());
            left = f["errorAfter"].get<double>();
            if (f["id"] == "ambient-constant-term") {
                EXPECT_NE(f["detail"].get<std::string>().find("ambientStrength is never read"),
                          std::string::npos)
                    << f.dump();
            }
            if (f["id"] == "light-color-ignored") {
                EXPECT_NE(f["detail"].get<std::string>().find("lightColor is never read"),
                          std::string::npos)
                    << f.dump();
            }
        }
    const std::set<std::string> expected = {"ambient-constant-term", "light-color-ignored",
                                            "light-attenuation-missing",
                                            "tangent-handedness-ignored"};
    EXPECT_EQ(chain, expected) << slurp(log) << "\nreport: " << dir << "/index.html";
    EXPECT_LT(left, d["budget"].get<double>()) << slurp(log);
}

TEST(HeldOut, SeedBlinnPhongFails) {
    const std::string seed = test::testData("seed/");
    const Check c = check("seed-blinn-phong", src("scenes/normal_map_plane.json"),
                          "--vert " + seed + "blinn_phong_normalmap.vert --frag " + seed +
                              "blinn_phong_normalmap.frag --bindings " + seed +
                              "blinn_phong_bindings.json --width 128 --height 96");
    EXPECT_EQ(c.code, 1) << c.log;
    EXPECT_TRUE(failsOn(c, "rell1") || failsOn(c, "failed")) << c.log;
    EXPECT_NE(c.log.find("implements blinn-phong"), std::string::npos) << c.log;
}

// ---- (c) The real models of ../shared/assets -------------------------------------------------

// WaterBottle (glTF textures: base colour, normal, occlusion-roughness-metallic, emissive)
// under the Venice sunset HDR and a point light, gltf profile; NormalTangentMirrorTest
// (supplied tangents, mirrored UVs: half its panels have w = -1, double-sided) under the
// Yokohama cube map and a point light, learnopengl profile. (DamagedHelmet is as good a
// model, but its five 2048^2 textures take 12 s to load on this machine, twice a check.)
struct AssetScene {
    const char *name, *json, *model, *mutation;
};

void PrintTo(const AssetScene &s, std::ostream *os) {
    *os << s.name;
}

class HeldOutAssets : public ::testing::TestWithParam<AssetScene> {};

TEST_P(HeldOutAssets, ReferencePassesAndMutationFails) {
    const AssetScene &s = GetParam();
    PLUMB_REQUIRE_SHARED_ASSET(model, s.model);
    const std::string scene = test::testData(s.json);
    const std::string size = " --width 96 --height 96";
    const Check ok =
        check(std::string("assets-") + s.name + "-pbr-ibl", scene, "--shader pbr-ibl" + size);
    EXPECT_EQ(ok.code, 0) << ok.log;
    const Check bad = check(std::string("assets-") + s.name + "-" + s.mutation, scene,
                            std::string("--plant ") + s.mutation + size);
    EXPECT_EQ(bad.code, 1) << bad.log;
}

INSTANTIATE_TEST_SUITE_P(
    Models, HeldOutAssets,
    ::testing::Values(
        // A flipped green channel tilts every normal-mapped facet the wrong way.
        AssetScene{"water-bottle", "heldout_water_bottle.json",
                   "models/WaterBottle/WaterBottle.gltf", "normal-green-flipped"},
        // B = cross(N, T) without w: the mirrored panels' bumps light from the wrong side
        // (upstream's screenshot/supplied-tangents-ignored.png). (Not emissive-missing on any
        // model: a program that drops the emission no longer reads it, and plumb check holds a
        // program to what it reads; plumb diagnose names it as an unused input.)
        AssetScene{"normal-tangent-mirror", "heldout_normal_tangent_mirror.json",
                   "models/NormalTangentMirrorTest/NormalTangentMirrorTest.glb",
                   "tangent-handedness-ignored"}),
    [](const ::testing::TestParamInfo<AssetScene> &i) {
        std::string n = i.param.name;
        for (char &ch : n)
            if (ch == '-') ch = '_';
        return n;
    });

}  // namespace
}  // namespace plumb
