// The GPU precompute of the split-sum tables (raster/gpu_precompute.h) against the CPU
// tables (env/ibl_tables.h), table against table (raster/precompute_check.h): the reference
// shaders within the stated tolerances, the white-environment identity, and user shaders
// with a planted mistake failing the right table. Sizes are small (environment 32-64^2,
// LUT 32-64^2) so that the executable runs in well under a minute on llvmpipe.
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "core/warnings.h"
#include "env/ibl_tables.h"
#include "gl_util.h"
#include "raster/egl_context.h"
#include "raster/gl_program.h"
#include "raster/gpu_precompute.h"
#include "raster/precompute_check.h"
#include "scene/scene_file.h"
#include "test_util.h"

namespace plumb {
namespace {

using test::gl;

std::string caseDir(const std::string &name) {
    return test::outputDir("precompute/" + name);
}

std::string readText(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// The bundled CC0 studio HDR (scenes/default), as a cube of `size`^2 faces.
Environment studio(int size) {
    const std::string dir = caseDir("studio" + std::to_string(size));
    const std::string path = dir + "/scene.json";
    std::ofstream(path) << "{\"objects\": [{\"shape\": \"sphere\", \"center\": [0, 0, 0], "
                           "\"radius\": 1}],\n \"environment\": {\"equirect\": \""
                        << PLUMB_SOURCE_DIR << "/scenes/default/studio_small_03_1k.hdr\", "
                        << "\"resolution\": " << size << "}}\n";
    return loadScene(path).environment;
}

struct Sizes {
    int irradiance, prefilter, levels, lut;
};

// The CPU tables, cached under the test output folder.
IblTables cpuTables(const Environment &env, Profile profile, Sizes s) {
    IblOptions io;
    io.quiet = true;
    io.cacheDir = test::outputDir("precompute/ibl-cache");
    io.irradianceSize = s.irradiance;
    io.prefilterBaseSize = s.prefilter;
    io.prefilterLevels = s.levels;
    io.brdfLutSize = s.lut;
    return buildIblTables(env, profile, io);
}

GpuPrecomputeResult gpuTables(const Environment &env, Profile profile, const IblTables &like,
                              const std::string &irradiance = "", const std::string &prefilter = "",
                              const std::string &lut = "") {
    GpuPrecomputeOptions o = precomputeOptionsLike(like);
    o.irradianceShader = irradiance;
    o.prefilterShader = prefilter;
    o.brdfLutShader = lut;
    Warnings warnings;
    return gpuPrecomputeIblTables(gl(), env, profile, o, warnings);
}

std::vector<TableCheck> checkAndPrint(const std::string &name, const IblTables &gpu,
                                      const IblTables &cpu) {
    const std::vector<TableCheck> checks = checkIblTables(gpu, cpu);
    for (const TableCheck &c : checks)
        std::printf("[ measured ] %-26s %s\n", name.c_str(), c.toString().c_str());
    return checks;
}

void referenceMatches(Profile profile) {
    const Environment env = studio(64);
    const IblTables cpu = cpuTables(env, profile, {32, 64, 5, 64});
    const GpuPrecomputeResult gpu = gpuTables(env, profile, cpu);
    std::printf("[ measured ] GPU precompute %.2f s (irradiance %.2f, prefilter %.2f, LUT %.2f)\n",
                gpu.irradianceSeconds + gpu.prefilterSeconds + gpu.brdfLutSeconds,
                gpu.irradianceSeconds, gpu.prefilterSeconds, gpu.brdfLutSeconds);
    for (const TableCheck &c : checkAndPrint(profileName(profile), gpu.tables, cpu))
        EXPECT_TRUE(c.pass) << profileName(profile) << ": " << c.toString();
}

TEST(GpuPrecompute, ReferenceMatchesCpuTablesLearnOpenGL) {
    referenceMatches(Profile::LearnOpenGL);
}

TEST(GpuPrecompute, ReferenceMatchesCpuTablesGltf) {
    referenceMatches(Profile::Gltf);
}

// A white environment: every sample reads 1, and both estimators are normalised (the
// irradiance by the cosine pdf, the prefilter by its sum of NoL weights), so every texel of
// the irradiance map and of every prefilter level is 1 up to float rounding.
TEST(GpuPrecompute, WhiteEnvironmentGivesOne) {
    std::array<Image, 6> faces;
    for (Image &f : faces) f = Image(32, 32, 3, 1.f);
    Environment env;
    env.kind = Environment::Kind::Cubemap;
    env.cubemap = std::make_shared<Cubemap>(std::move(faces));
    GpuPrecomputeOptions o;
    o.irradianceSize = 16;
    o.prefilterBaseSize = 32;
    o.brdfLutSize = 8;
    Warnings warnings;
    const GpuPrecomputeResult r =
        gpuPrecomputeIblTables(gl(), env, Profile::LearnOpenGL, o, warnings);
    auto maxDeviation = [](const Cubemap &c, int level) {
        double m = 0;
        const int n = c.levelSize(level);
        for (int f = 0; f < 6; ++f)
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    const glm::vec3 v = c.texel(f, level, x, y);
                    for (int k = 0; k < 3; ++k) m = std::max(m, std::abs(double(v[k]) - 1.0));
                }
        return m;
    };
    const double irr = maxDeviation(r.tables.irradiance, 0);
    std::printf("[ measured ] white environment: irradiance max |E - 1| %.3g\n", irr);
    EXPECT_LT(irr, 1e-4) << "irradiance of a white environment";
    ASSERT_EQ(r.tables.prefilter.levels(), 5);
    for (int level = 0; level < 5; ++level) {
        const double d = maxDeviation(r.tables.prefilter, level);
        std::printf("[ measured ] white environment: prefilter level %d max |L - 1| %.3g\n", level,
                    d);
        EXPECT_LT(d, 1e-4) << "prefilter level " << level << " of a white environment";
    }
}

// A user shader: the reference one with `from` replaced by `to` (which must occur).
std::string mutate(const std::string &name, const char *reference, const std::string &from,
                   const std::string &to) {
    std::string text = readText(materialsDir() + "/glsl/" + reference);
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << reference << " has no \"" << from << "\"";
    if (at != std::string::npos) text.replace(at, from.size(), to);
    // Its #includes resolve through materialsDir() (gl_program.h).
    const std::string path = caseDir("user") + "/" + name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

// The learnopengl course's mistakes, each in the user's shader for one table: that table,
// and only that one, fails; an unmodified copy passes all three (the control).
TEST(GpuPrecompute, MutatedUserShadersFailTheirTable) {
    const Environment env = studio(64);
    const IblTables cpu = cpuTables(env, Profile::LearnOpenGL, {32, 64, 5, 64});
    struct Case {
        const char *what;
        int table;  // 0 irradiance, 1 prefilter, 2 brdfLUT; -1: the control
        std::string irradiance, prefilter, lut;
    };
    const std::string irrOut = "FragColor = vec4(irradiance, 1.0);";
    const std::string lutCall = "integrateBrdf(TexCoords.x, TexCoords.y)";
    const Case cases[] = {
        {"unmodified copies", -1,
         mutate("copy_irradiance.frag", "precompute_irradiance.frag", irrOut, irrOut),
         mutate("copy_prefilter.frag", "precompute_prefilter.frag", "weight += NoL;",
                "weight += NoL;"),
         mutate("copy_lut.frag", "precompute_brdf_lut.frag", lutCall, lutCall)},
        {"irradiance without 1/pi (pi too bright)", 0,
         mutate("irradiance_no_inv_pi.frag", "precompute_irradiance.frag", irrOut,
                "FragColor = vec4(3.14159265 * irradiance, 1.0);"),
         "", ""},
        {"prefilter with alpha = roughness (not its square)", 1, "",
         mutate("prefilter_alpha_r.frag", "precompute_prefilter.frag",
                "float alpha = alphaFromRoughness(roughness);", "float alpha = roughness;"),
         ""},
        {"LUT with the punctual k = (r + 1)^2 / 8", 2, "", "",
         mutate("lut_k_direct.frag", "precompute_brdf_lut.frag", "float k = k_IBL(alpha);",
                "float k = k_Direct(roughness);")},
        {"LUT with its axes swapped", 2, "", "",
         mutate("lut_swapped.frag", "precompute_brdf_lut.frag", lutCall,
                "integrateBrdf(TexCoords.y, TexCoords.x)")},
    };
    for (const Case &c : cases) {
        const GpuPrecomputeResult gpu =
            gpuTables(env, Profile::LearnOpenGL, cpu, c.irradiance, c.prefilter, c.lut);
        const std::vector<TableCheck> checks = checkAndPrint(c.what, gpu.tables, cpu);
        ASSERT_EQ(checks.size(), 3u);
        for (int t = 0; t < 3; ++t)
            EXPECT_EQ(checks[size_t(t)].pass, t != c.table)
                << c.what << ": " << checks[size_t(t)].toString();
    }
}

}  // namespace
}  // namespace plumb
