// The loop guard (src/raster/loop_guard.h): plumb notices a user's program that did not
// finish and never judges the frame.
//  - LoopGuardText.*: the rewriting on tricky GLSL (comments and #define strings that
//    mention loops, for(;;), do-while, nested loops and switches, loops in functions,
//    macros that hold loops), the lines it keeps, and what it refuses.
//  - LoopGuard.*: on llvmpipe, an endless loop in the fragment or the vertex stage is
//    named, a loop budget the driver cut is named, and the guard leaves every image it
//    does not stop bit for bit as the plain program renders it (long finite loops, the
//    reference programs, the precompute shaders); programs without an output or without
//    #version are bad programs.
//  - LoopGuardCli.*: `plumb raster`, `check` and `diagnose` exit 1 with one line and
//    write nothing when the program did not finish.
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "env/ibl_tables.h"
#include "gl_util.h"
#include "raster/gl_program.h"
#include "raster/gpu_precompute.h"
#include "raster/loop_guard.h"
#include "raster/raster_renderer.h"
#include "scene/scene_file.h"
#include "test_util.h"

namespace plumb {
namespace {

namespace fs = std::filesystem;
using test::gl;

std::string caseDir(const std::string &name) {
    return test::outputDir("loop_guard/" + name);
}

std::string writeText(const std::string &path, const std::string &text) {
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

std::vector<std::string> lines(const std::string &text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) out.push_back(line);
    return out;
}

GuardedGlsl guard(const std::string &text, ShaderStage stage = ShaderStage::Fragment) {
    return guardLoops(text, stage, {"user.frag"});
}

// ---- The rewriting ----------------------------------------------------------------------

TEST(LoopGuardText, LeavesProgramsWithoutLoopsAlone) {
    const std::string text =
        "#version 410 core\n// for (;;) in a comment\n/* while (true) */\nout vec4 c;\n"
        "void main() { c = vec4(1.0); }\n";
    const GuardedGlsl g = guard(text);
    EXPECT_EQ(g.loops, 0);
    EXPECT_EQ(g.text, text);
}

TEST(LoopGuardText, GuardsEveryLoopAndKeepsEveryLine) {
    const std::string text = R"glsl(#version 410 core
// a comment with for( and while (
/* a block comment with for (;;) { and do { */
#define URL "http://plumb /* not a comment, for (;;)"
out vec4 c;
uniform int n;
float sum(int m) {
    float s = 0.0;
    for (int i = 0; i < m; ++i) { if (i > 100) break; s += 1.0; }
    return s;
}
void main() {
    int k = 0;
    for (;;) { k++; if (k > 10) break; }
    while (n == 0 &&
           k < (5 + (2 * 3))) { k++; }
    do k++; while (k < 20);
    for (int i = 0; i < 3; ++i) {
        switch (i) { case 0: break; default: k++; }
        for (int j = 0; j < 3; ++j) { if (j == n) return; }
    }
    c = vec4(sum(k));
}
)glsl";
    const GuardedGlsl g = guard(text);
    EXPECT_EQ(g.loops, 6);
    const std::vector<std::string> in = lines(text), out = lines(g.text);
    ASSERT_EQ(out.size(), in.size() + 1) << "one line added, after the last:\n" << g.text;
    // Comments, strings in #define and the lines before the first function: unchanged.
    for (int i = 0; i < 6; ++i) EXPECT_EQ(out[size_t(i)], in[size_t(i)]) << "line " << i + 1;
    // The declarations go on the first function's line, before it.
    EXPECT_NE(out[6].find("bool plumb_loopGuard("), std::string::npos) << out[6];
    EXPECT_NE(out[6].find("float sum(int m) {"), std::string::npos) << out[6];
    EXPECT_NE(out[8].find("for (int i = 0; plumb_loopGuard(0, (i < m)); ++i)"), std::string::npos)
        << out[8];
    EXPECT_NE(out[8].find("{ plumb_loopN[0] = 0; break; }"), std::string::npos) << out[8];
    EXPECT_NE(out[11].find("void plumb_userMain()"), std::string::npos) << out[11];
    EXPECT_NE(out[13].find("for (;plumb_loopGuard(1, true);)"), std::string::npos) << out[13];
    EXPECT_NE(out[14].find("while (plumb_loopGuard(2, (n == 0 &&"), std::string::npos) << out[14];
    EXPECT_NE(out[15].find("k < (5 + (2 * 3))))) { k++; }"), std::string::npos) << out[15];
    EXPECT_NE(out[16].find("do k++; while (plumb_loopGuard(3, (k < 20)));"), std::string::npos)
        << out[16];
    // A switch's break is the switch's own.
    EXPECT_NE(out[18].find("case 0: break; default"), std::string::npos) << out[18];
    // A return inside two loops resets both.
    EXPECT_NE(out[19].find("{ plumb_loopN[4] = 0; plumb_loopN[5] = 0; return; }"),
              std::string::npos)
        << out[19];
    EXPECT_NE(out.back().find("void main() {"), std::string::npos) << out.back();
    EXPECT_NE(out.back().find("plumb_userMain();"), std::string::npos) << out.back();
}

TEST(LoopGuardText, ExpandsMacrosThatHoldLoops) {
    const std::string text = R"glsl(#version 410 core
#define BODY(x) { x += 1; if (x > 3) break; }
#define REPEAT(count, body) for (int q = 0; q < count; ++q) body
#define FOREVER while (true)
#define SCALE 2.0
out vec4 c;
void main() {
    int n = 0;
    REPEAT(5,
           BODY(n))
    FOREVER { if (n++ > 9) break; }
    c = vec4(float(n) * SCALE);
}
)glsl";
    const GuardedGlsl g = guard(text);
    EXPECT_EQ(g.loops, 2);
    const std::vector<std::string> in = lines(text), out = lines(g.text);
    ASSERT_EQ(out.size(), in.size() + 1) << g.text;
    EXPECT_NE(out[8].find("for (int q = 0; plumb_loopGuard(0, (q < 5)) ; ++q) { n += 1;"),
              std::string::npos)
        << "the use expands in place, `++q` stays one token:\n"
        << out[8];
    EXPECT_NE(out[8].find("{ plumb_loopN[0] = 0; break; }"), std::string::npos) << out[8];
    EXPECT_EQ(out[9], "") << "the use's second line stays, empty";
    EXPECT_NE(out[10].find("while (plumb_loopGuard(1, (true)))"), std::string::npos) << out[10];
    EXPECT_NE(out[11].find("SCALE"), std::string::npos)
        << "macros without statements are the compiler's";
}

void expectRefused(const std::string &text, int line, const std::string &why) {
    try {
        guard(text);
        ADD_FAILURE() << "guarded what it cannot follow:\n" << text;
    } catch (const LoopGuardError &e) {
        EXPECT_EQ(e.line(), line) << e.what();
        EXPECT_EQ(e.file(), "user.frag");
        EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
}

TEST(LoopGuardText, RefusesWhatItCannotFollow) {
    expectRefused(
        "#version 410 core\n#ifdef FAST\n#define LOOP for (int i = 0; i < 2; ++i)\n#else\n"
        "#define LOOP for (int i = 0; i < 4; ++i)\n#endif\nout vec4 c;\n"
        "void main() { int n = 0; LOOP n++; c = vec4(n); }\n",
        8, "defined inside #if");
    expectRefused(
        "#version 410 core\nout vec4 c;\nvoid main() {\n    int n = 0;\n#ifdef A\n"
        "    for (int i = 0; i < 3; ++i) {\n#else\n    while (n < 4) {\n#endif\n"
        "        n++;\n    }\n    c = vec4(n);\n}\n",
        5, "each must hold whole statements");
    expectRefused(
        "#version 410 core\nout vec4 c;\nbool f() { return false; }\nvoid main() {\n"
        "    int n = 0;\n    while (bool b = f()) n++;\n    c = vec4(n);\n}\n",
        6, "a declaration as a loop condition");
}

// Whole-statement branches are fine, and the guard's declarations then go on lines of
// their own before the #if, with a #line that keeps the numbering.
TEST(LoopGuardText, ConditionalBlocksKeepTheirLineNumbers) {
    const std::string text = R"glsl(#version 410 core
out vec4 c;
#if 1
float g(float x) {
#ifdef A
    for (int i = 0; i < 2; ++i) x *= 2.0;
#else
    while (x < 8.0) x *= 2.0;
#endif
    return x;
}
#endif
void main() { c = vec4(g(1.0)); }
)glsl";
    const GuardedGlsl g = guard(text);
    EXPECT_EQ(g.loops, 2);
    const std::vector<std::string> out = lines(g.text);
    ASSERT_GE(out.size(), 5u);
    EXPECT_EQ(out[3], "#line 3 0") << g.text;
    EXPECT_EQ(out[4], "#if 1") << g.text;
}

// Errors in an #included file name that file and its line (the preprocessor's #line).
TEST(LoopGuardText, RefusalsNameTheIncludedFile) {
    const std::string dir = caseDir("include");
    writeText(dir + "/helper.glsl",
              "// helper\nbool more();\nfloat spin() {\n    float s = 0.0;\n"
              "    while (bool b = more()) s += 1.0;\n    return s;\n}\n");
    writeText(dir + "/main.frag",
              "#version 410 core\n#include \"helper.glsl\"\nout vec4 c;\n"
              "bool more() { return false; }\nvoid main() { c = vec4(spin()); }\n");
    const GlslSource src = preprocessGlsl(dir + "/main.frag");
    try {
        guardLoops(src.text, ShaderStage::Fragment, src.files);
        FAIL() << "a declaration condition was guarded";
    } catch (const LoopGuardError &e) {
        EXPECT_EQ(e.file(), dir + "/helper.glsl");
        EXPECT_EQ(e.line(), 5);
    }
}

// ---- On llvmpipe --------------------------------------------------------------------------

std::string kVert =
    "#version 410 core\nlayout(location = 0) in vec3 position;\n"
    "uniform mat4 model, view, projection;\n"
    "void main() { gl_Position = projection * view * model * vec4(position, 1.0); }\n";

Scene sphereScene(const std::string &dir) {
    const std::string json = R"({
  "objects": [{"shape": "sphere", "radius": 0.8, "rings": 16, "material": {"baseColor": [0.8, 0.5, 0.2]}},
              {"shape": "sphere", "center": [0.6, 0.3, -1.5], "radius": 0.7, "rings": 16}],
  "environment": {"constant": [0.2, 0.3, 0.4]},
  "lights": [{"type": "point", "position": [1, 2, 3], "intensity": 4}],
  "camera": {"position": [0, 0, 3], "target": [0, 0, 0], "yfovDeg": 40},
  "image": {"width": 24, "height": 24}
})";
    return loadScene(writeText(dir + "/scene.json", json));
}

struct Program {
    std::string vert, frag;
};

Program writeProgram(const std::string &dir, const std::string &name, const std::string &frag,
                     const std::string &vert = kVert) {
    return {writeText(dir + "/" + name + ".vert", vert),
            writeText(dir + "/" + name + ".frag", frag)};
}

RasterResult render(const Scene &scene, const Program &p, bool guarded = true) {
    const Camera camera(scene.camera, scene.width, scene.height, scene.worldBounds());
    RasterOptions o;
    o.vertPath = p.vert;
    o.fragPath = p.frag;
    o.ssaa = 2;
    o.layers = false;
    o.guardLoops = guarded;
    Warnings warnings;
    return renderRaster(gl(), scene, camera, nullptr, o, warnings);
}

std::string didNotFinish(const Scene &scene, const Program &p) {
    try {
        render(scene, p);
    } catch (const ProgramDidNotFinish &e) {
        return e.what();
    }
    return "";
}

bool llvmpipe() {
    return gl().renderer().find("llvmpipe") != std::string::npos;
}

TEST(LoopGuard, EndlessFragmentLoopDidNotFinish) {
    const std::string dir = caseDir("endless_fragment");
    const Scene scene = sphereScene(dir);
    const Program p = writeProgram(dir, "endless",
                                   "#version 410 core\nout vec4 c;\nvoid main() {\n"
                                   "    float x = 0.0;\n    while (true) { x += 1.0; }\n"
                                   "    c = vec4(x);\n}\n");
    EXPECT_EQ(didNotFinish(scene, p),
              "the program did not finish: a loop ran past 65000 iterations (" + p.frag + ")");
}

// The endless loop runs only on a small sphere drawn first and then hidden entirely by a
// nearer one: no pixel of the frame shows it, the flags still do (MAX blending).
TEST(LoopGuard, OverdrawnFragmentsStillCount) {
    const std::string dir = caseDir("overdrawn");
    const Scene scene = loadScene(writeText(dir + "/scene.json", R"({
  "objects": [{"shape": "sphere", "center": [0, 0, -2], "radius": 0.3, "rings": 16},
              {"shape": "sphere", "radius": 0.8, "rings": 16}],
  "camera": {"position": [0, 0, 3], "target": [0, 0, 0], "yfovDeg": 40},
  "image": {"width": 24, "height": 24}
})"));
    const Program p = writeProgram(dir, "hidden",
                                   "#version 410 core\nuniform int objectId;\nout vec4 c;\n"
                                   "void main() {\n    float x = 0.0;\n"
                                   "    if (objectId == 0) while (true) x += 1.0;\n"
                                   "    c = vec4(0.5 + x, 0.5, 0.5, 1.0);\n}\n");
    EXPECT_EQ(didNotFinish(scene, p),
              "the program did not finish: a loop ran past 65000 iterations (" + p.frag + ")");
}

// A loop of llvmpipe's whole budget in all, none of it endless: llvmpipe cuts it.
TEST(LoopGuard, LoopBudgetTheDriverCutIsNamed) {
    if (!llvmpipe()) GTEST_SKIP() << "llvmpipe's loop budget; this GL is " << gl().renderer();
    const std::string dir = caseDir("driver_cut");
    const Scene scene = sphereScene(dir);
    const Program p = writeProgram(
        dir, "nested",
        "#version 410 core\nout vec4 c;\nvoid main() {\n    float x = 0.0;\n"
        "    for (int i = 0; i < 300; ++i)\n        for (int j = 0; j < 300; ++j) x += 1.0;\n"
        "    c = vec4(x * 1e-5);\n}\n");
    const std::string message = didNotFinish(scene, p);
    EXPECT_NE(message.find("the program did not finish: the GL driver stopped a loop"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find(p.frag), std::string::npos) << message;
}

// Off screen, so no fragment would ever show it: transform feedback still does.
TEST(LoopGuard, EndlessVertexLoopDidNotFinish) {
    const std::string dir = caseDir("endless_vertex");
    const Scene scene = sphereScene(dir);
    const Program p = writeProgram(
        dir, "endless", "#version 410 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n",
        "#version 410 core\nlayout(location = 0) in vec3 position;\nuniform int lightCount;\n"
        "void main() {\n    float k = 0.0;\n    do { k += 1.0; } while (lightCount > 0);\n"
        "    gl_Position = vec4(10.0, 10.0, 0.5, 1.0) + 0.0 * k;\n}\n");
    EXPECT_EQ(didNotFinish(scene, p),
              "the program did not finish: a loop ran past 65000 iterations (" + p.vert + ")");
}

bool sameBits(const Image &a, const Image &b) {
    return a.width == b.width && a.height == b.height && a.channels == b.channels &&
           std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(float)) == 0;
}

// Long but finite loops, with break, continue and return, in both stages: the guarded
// program's image is the plain program's, bit for bit.
TEST(LoopGuard, FiniteLoopsRenderBitForBit) {
    const std::string dir = caseDir("finite");
    const Scene scene = sphereScene(dir);
    const Program p = writeProgram(
        dir, "finite",
        "#version 410 core\nuniform vec4 baseColorFactor;\nuniform int lightCount;\n"
        "out vec4 c;\n"
        "float wave(float x) {\n"
        "    for (int i = 0; i < 100000; ++i) { if (i == 40 + lightCount) return x; x = sin(x + "
        "1.0); }\n"
        "    return 0.0;\n}\n"
        "void main() {\n    float x = 0.0;\n"
        "    for (int i = 0; i < 5000; ++i) x += sin(float(i) * 0.001 + gl_FragCoord.x);\n"
        "    int j = 0;\n    while (true) { if (++j > 300) break; if (j % 2 == 0) continue; x += "
        "1e-3 * float(j); }\n"
        "    do { x *= 0.999; } while (--j > 0);\n"
        "    c = vec4(baseColorFactor.rgb * (1.0 + 1e-4 * x) * wave(gl_FragCoord.y), 1.0);\n}\n",
        "#version 410 core\nlayout(location = 0) in vec3 position;\n"
        "uniform mat4 model, view, projection;\n"
        "void main() {\n    vec3 p = position;\n"
        "    for (int i = 0; i < 2000; ++i) p = mix(p, position, 0.5);\n"
        "    gl_Position = projection * view * model * vec4(p, 1.0);\n}\n");
    const RasterResult guarded = render(scene, p), plain = render(scene, p, false);
    EXPECT_TRUE(sameBits(guarded.layers[0].image, plain.layers[0].image));
    double sum = 0;
    for (float v : guarded.layers[0].image.pixels) sum += v;
    EXPECT_GT(sum, 1.0) << "the program draws something";
}

// plumb's own programs (materials/glsl), guarded as a user's program, against themselves
// as reference programs (unguarded): bit for bit.
TEST(LoopGuard, ReferenceProgramsRenderBitForBit) {
    const std::string dir = caseDir("reference_programs");
    Scene scene = sphereScene(dir);
    // The bundled studio HDR, for tables that vary.
    scene.environment = loadScene(writeText(dir + "/studio.json",
                                            R"({
  "environment": {"equirect": ")" + std::string(PLUMB_SOURCE_DIR) +
                                                "/scenes/default/studio_small_03_1k.hdr" + R"("},
  "objects": [{"shape": "sphere", "radius": 1}],
  "camera": {"position": [0, 0, 3], "target": [0, 0, 0], "yfovDeg": 40}
})"))
                            .environment;
    IblOptions io;
    io.quiet = true;
    io.cacheDir = test::outputDir("loop_guard/ibl-cache");
    io.irradianceSize = 8;
    io.prefilterBaseSize = 16;
    io.brdfLutSize = 32;
    const IblTables tables = buildIblTables(scene.environment, scene.profile, io);
    const Camera camera(scene.camera, scene.width, scene.height, scene.worldBounds());
    for (const char *shader :
         {"unlit-texture", "phong-normalmap", "mirror", "pbr-direct", "pbr-ibl"}) {
        RasterOptions o;
        o.shader = shader;
        o.ssaa = 2;
        o.layers = false;
        Warnings warnings;
        const RasterResult reference = renderRaster(gl(), scene, camera, &tables, o, warnings);
        o.vertPath = materialsDir() + "/glsl/surface.vert";
        o.fragPath = materialsDir() + "/glsl/" + shader + ".frag";
        const RasterResult user = renderRaster(gl(), scene, camera, &tables, o, warnings);
        EXPECT_TRUE(sameBits(user.layers[0].image, reference.layers[0].image)) << shader;
        // Two images that drew nothing would be the same bits too.
        double sum = 0;
        for (float v : reference.layers[0].image.pixels) sum += v;
        EXPECT_GT(sum, 1.0) << shader << ": the reference program draws something";
    }
}

// The precompute's reference shaders, passed as the user's (guarded), give the same
// tables bit for bit; an endless user shader ends the precompute.
TEST(LoopGuard, PrecomputeShadersAreGuarded) {
    const std::string dir = caseDir("precompute");
    Environment env;
    env.kind = Environment::Kind::Constant;
    env.constant = glm::vec3(0.5f, 0.25f, 1.f);
    GpuPrecomputeOptions o;
    o.irradianceSize = 4;
    o.prefilterBaseSize = 8;
    o.prefilterLevels = 2;
    o.brdfLutSize = 8;
    o.prefilterSamples = o.brdfLutSamples = 256;
    Warnings warnings;
    const GpuPrecomputeResult reference =
        gpuPrecomputeIblTables(gl(), env, Profile::LearnOpenGL, o, warnings);
    GpuPrecomputeOptions user = o;
    user.irradianceShader = materialsDir() + "/glsl/precompute_irradiance.frag";
    user.prefilterShader = materialsDir() + "/glsl/precompute_prefilter.frag";
    user.brdfLutShader = materialsDir() + "/glsl/precompute_brdf_lut.frag";
    const GpuPrecomputeResult guarded =
        gpuPrecomputeIblTables(gl(), env, Profile::LearnOpenGL, user, warnings);
    // Tables of the asked sizes (empty ones would be the same bits too).
    ASSERT_EQ(reference.tables.brdfLut.width, o.brdfLutSize);
    ASSERT_EQ(reference.tables.irradiance.face(0, 0).width, o.irradianceSize);
    ASSERT_EQ(reference.tables.prefilter.levels(), o.prefilterLevels);
    EXPECT_TRUE(sameBits(guarded.tables.brdfLut, reference.tables.brdfLut));
    for (int f = 0; f < 6; ++f) {
        EXPECT_TRUE(
            sameBits(guarded.tables.irradiance.face(f, 0), reference.tables.irradiance.face(f, 0)));
        for (int l = 0; l < o.prefilterLevels; ++l)
            EXPECT_TRUE(sameBits(guarded.tables.prefilter.face(f, l),
                                 reference.tables.prefilter.face(f, l)));
    }
    user.irradianceShader =
        writeText(dir + "/endless_irradiance.frag",
                  "#version 410 core\nin vec3 localPos;\nuniform samplerCube environmentMap;\n"
                  "out vec4 FragColor;\nvoid main() {\n    vec3 s = vec3(0.0);\n"
                  "    for (;;) s += texture(environmentMap, localPos).rgb;\n"
                  "    FragColor = vec4(s, 1.0);\n}\n");
    try {
        gpuPrecomputeIblTables(gl(), env, Profile::LearnOpenGL, user, warnings);
        FAIL() << "an endless precompute shader finished";
    } catch (const ProgramDidNotFinish &e) {
        EXPECT_EQ(std::string(e.what()),
                  "the program did not finish: a loop ran past 65000 iterations (" +
                      user.irradianceShader + ")");
    }
}

std::string inputError(const Scene &scene, const Program &p) {
    try {
        render(scene, p);
    } catch (const InputError &e) {
        return e.what();
    }
    return "";
}

TEST(LoopGuard, ProgramWithoutOutputIsABadProgram) {
    const std::string dir = caseDir("no_output");
    const Scene scene = sphereScene(dir);
    for (const char *frag : {"#version 410 core\nvoid main() { }\n",
                             "#version 410 core\nout vec4 c;\nvoid main() { }\n"}) {
        const Program p = writeProgram(dir, "silent", frag);
        const std::string message = inputError(scene, p);
        EXPECT_NE(message.find(p.frag + ": the fragment shader declares no output variable"),
                  std::string::npos)
            << message;
        EXPECT_NE(message.find("write `layout(location = 0) out vec4 ...`"), std::string::npos)
            << message;
    }
}

TEST(LoopGuard, MissingVersionGetsAHint) {
    const std::string dir = caseDir("no_version");
    const Scene scene = sphereScene(dir);
    const Program p =
        writeProgram(dir, "old", "// no version\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n");
    const std::string message = inputError(scene, p);
    EXPECT_NE(message.find(p.frag + ":2:"), std::string::npos) << message;
    EXPECT_NE(message.find("the first line must be `#version 330 core` or later"),
              std::string::npos)
        << message;
    const Program q = writeProgram(
        dir, "typo", "#version 410 core\nout vec4 c;\nvoid main() { c = vec4(1.0) }\n");
    EXPECT_EQ(inputError(scene, q).find("#version 330"), std::string::npos)
        << "no hint when the program has its #version";
}

// A compile error in a program with loops names the user's line and none of the guard's
// names.
TEST(LoopGuard, CompileErrorsNameTheUsersLine) {
    const std::string dir = caseDir("compile_error");
    const Scene scene = sphereScene(dir);
    const Program p =
        writeProgram(dir, "broken",
                     "#version 410 core\nout vec4 c;\nvoid main() {\n    float x = 0.0;\n"
                     "    for (int i = 0; i < 10; ++i) x += 1.0;\n    while (x) x -= 1.0;\n"
                     "    c = vec4(x, notDeclared, 0.0, 1.0);\n}\n");
    const std::string message = inputError(scene, p);
    EXPECT_NE(message.find(p.frag + ":6:"), std::string::npos) << message;
    EXPECT_NE(message.find(p.frag + ":7:"), std::string::npos) << message;
    EXPECT_EQ(message.find("plumb_"), std::string::npos) << message;
}

// ---- The command line -----------------------------------------------------------------

int run(const std::string &args, std::string *err) {
    // One file per test: ctest runs the tests of this file in parallel processes.
    const std::string errFile = caseDir("cli") + "/stderr-" +
                                ::testing::UnitTest::GetInstance()->current_test_info()->name() +
                                ".txt";
    const int status =
        std::system((std::string(PLUMB_EXE) + " " + args + " >/dev/null 2>" + errFile).c_str());
    std::ifstream in(errFile);
    std::stringstream s;
    s << in.rdbuf();
    *err = s.str();
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TEST(LoopGuardCli, EveryCommandFailsAProgramThatDidNotFinish) {
    const std::string dir = caseDir("cli");
    sphereScene(dir);
    const Program p = writeProgram(dir, "endless",
                                   "#version 410 core\nuniform vec4 baseColorFactor;\n"
                                   "out vec4 c;\nvoid main() {\n    float x = 0.0;\n"
                                   "    while (true) x += 1.0;\n"
                                   "    c = baseColorFactor * x;\n}\n");
    const std::string expected =
        "the program did not finish: a loop ran past 65000 iterations (" + p.frag + ")";
    const std::string program = " --vert " + p.vert + " --frag " + p.frag;
    const std::string scene = dir + "/scene.json";
    struct Case {
        std::string name, args, output;
    };
    const Case cases[] = {
        {"raster", "raster " + scene + " -o " + dir + "/out.exr --ssaa 1" + program,
         dir + "/out.exr"},
        {"check", "check " + scene + " -o " + dir + "/check --ssaa 1 --no-path" + program,
         dir + "/check"},
        {"diagnose", "diagnose " + scene + " -o " + dir + "/diagnose" + program, dir + "/diagnose"},
    };
    for (const Case &c : cases) {
        fs::remove_all(c.output);
        std::string err;
        EXPECT_EQ(run(c.args, &err), 1) << c.name << ": " << err;
        EXPECT_NE(err.find(expected), std::string::npos) << c.name << ": " << err;
        EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << c.name << ": " << err;
        EXPECT_FALSE(fs::exists(c.output)) << c.name << " left " << c.output;
    }
}

}  // namespace
}  // namespace plumb
