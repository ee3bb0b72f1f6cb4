// plumb capture (src/capture): the readers of apitrace's output, the judges of texture content
// and of cube map seams on real images, and the command end to end on the course-style
// application of examples/capture, once clean and once per planted application-side mistake.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "capture/app_findings.h"
#include "capture/capture_session.h"
#include "capture/cube_seams.h"
#include "capture/normal_map_fit.h"
#include "capture/process.h"
#include "capture/program_uniforms.h"
#include "capture/scene_export.h"
#include "capture/state_dump.h"
#include "capture/trace_calls.h"
#include "core/error.h"
#include "env/cubemap.h"
#include "env/env_loader.h"
#include "image/image_io.h"
#include "scene/scene.h"
#include "scene/scene_file.h"

#include <glm/gtc/matrix_transform.hpp>
#include "test_util.h"

namespace plumb {
namespace {

namespace fs = std::filesystem;

std::string slurp(const std::string &p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// A draw of fragment shader `frag` (its declarations read) at trace line `call`.
CapturedDraw drawOf(const std::string &frag, const char *call) {
    CapturedDraw d;
    EXPECT_TRUE(parseTraceCall(call, d.call)) << call;
    d.fragmentSource = frag;
    d.declarations = uniformDeclarations(frag);
    return d;
}

// Applies trace lines, as `apitrace dump` writes them, to `state`.
void applyTrace(TraceState &state, std::initializer_list<const char *> lines) {
    for (const char *line : lines) {
        TraceCall c;
        ASSERT_TRUE(parseTraceCall(line, c)) << line;
        state.apply(c);
    }
}

// ---- Reading apitrace's output ------------------------------------------------------------

TEST(TraceCalls, ParsesDumpLines) {
    TraceCall c;
    ASSERT_TRUE(
        parseTraceCall("11984 glGetUniformLocation(program = 1, name = \"colorTexture\") = 4", c));
    EXPECT_EQ(c.number, 11984u);
    EXPECT_EQ(c.name, "glGetUniformLocation");
    EXPECT_EQ(c.integer("program"), 1);
    EXPECT_EQ(c.text("name"), "colorTexture");
    EXPECT_EQ(c.result, "4");
    // Arrays, nested braces and strings holding the separators stay one argument each.
    ASSERT_TRUE(parseTraceCall(
        "12066 glUniformMatrix4fv(location = 0, count = 1, transpose = GL_FALSE, "
        "value = {1.81066, 0, 0, 0, 0, 2.414213, 0, 0, 0, 0, -1.002002, -1, 0, 0, -0.2002002, 0})",
        c));
    ASSERT_EQ(c.args.size(), 4u);
    EXPECT_EQ(printedNumbers(*c.arg("value")).size(), 16u);
    EXPECT_DOUBLE_EQ(printedNumbers(*c.arg("value"))[10], -1.002002);
    ASSERT_TRUE(parseTraceCall(
        "5 glShaderSource(shader = 2, count = 1, string = &\"a, (b) = {c}\", length = NULL)", c));
    EXPECT_EQ(c.text("string"), "a, (b) = {c}");
    EXPECT_EQ(c.integer("length", 7), 7);  // NULL is not a number
    // A thread id, and lines that are not calls.
    ASSERT_TRUE(parseTraceCall("12042 @0 glUniform1f(location = 7, v0 = 12)", c));
    EXPECT_EQ(c.name, "glUniform1f");
    EXPECT_FALSE(parseTraceCall("apitrace: loaded into /usr/bin/apitrace", c));
    EXPECT_FALSE(parseTraceCall("", c));
}

TEST(TraceCalls, SplitsFramesAtSwaps) {
    std::istringstream dump(
        "1 glClear(mask = GL_COLOR_BUFFER_BIT)\n"
        "2 glXSwapBuffers(dpy = 0x1, drawable = 2)\n"
        "3 glClear(mask = GL_COLOR_BUFFER_BIT)\n"
        "4 glDrawArrays(mode = GL_TRIANGLES, first = 0, count = 3)\n"
        "5 glDrawElements(mode = GL_TRIANGLES, count = 6, type = GL_UNSIGNED_INT, indices = NULL)\n"
        "6 glXSwapBuffers(dpy = 0x1, drawable = 2)\n"
        "7 glDrawArrays(mode = GL_TRIANGLES, first = 0, count = 3)\n");
    const std::vector<TraceCall> calls = parseTraceDump(dump);
    ASSERT_EQ(calls.size(), 7u);
    const std::vector<TraceFrame> frames = splitFrames(calls);
    ASSERT_EQ(frames.size(), 3u);  // the trailing calls draw: a last frame
    EXPECT_TRUE(frames[0].draws.empty());
    EXPECT_EQ(frames[1].draws, (std::vector<size_t>{3, 4}));
    EXPECT_EQ(frames[2].draws, (std::vector<size_t>{6}));
    EXPECT_FALSE(writesFramebuffer("glClearColor"));
    EXPECT_TRUE(writesFramebuffer("glClear"));
}

TEST(StateDump, Base64MatchesRfc4648Vectors) {
    // RFC 4648 section 10.
    const std::pair<const char *, const char *> kVectors[] = {{"", ""},
                                                              {"Zg==", "f"},
                                                              {"Zm8=", "fo"},
                                                              {"Zm9v", "foo"},
                                                              {"Zm9vYg==", "foob"},
                                                              {"Zm9vYmE=", "fooba"},
                                                              {"Zm9v\nYmFy", "foobar"}};
    for (const auto &[encoded, decoded] : kVectors)
        EXPECT_EQ(decodeBase64(encoded).value(), decoded) << encoded;
    EXPECT_FALSE(decodeBase64("Zm9v!").has_value());
}

TEST(StateDump, ReadsTheDumpLeniently) {
    // Raw control characters inside strings (shader sources) and bare non-finite numbers,
    // as glretrace writes them.
    const std::string text =
        "{\"shaders\": {\"GL_FRAGMENT_SHADER\": \"#version 330\n\tvoid main() {}\"},"
        "\"uniforms\": {\"m\": [[NaN, 1], [Infinity, -Infinity]], \"k\": 2},"
        "\"textures\": {\"GL_TEXTURE0, GL_TEXTURE_2D, level = 0\": {\"__class__\": \"image\","
        "\"__width__\": 1, \"__height__\": 1, \"__format__\": \"GL_RGB8\", \"__data__\": "
        "\"Zm9v\"}}}";
    const StateDump d = parseStateDump(text, "dump.json");
    EXPECT_EQ(d.shaders.at("GL_FRAGMENT_SHADER"), "#version 330\n\tvoid main() {}");
    EXPECT_EQ(d.uniforms["m"][0][0], "NaN");
    EXPECT_EQ(d.uniforms["k"], 2);
    ASSERT_NE(d.texture(0, "GL_TEXTURE_2D", 0), nullptr);
    EXPECT_EQ(d.texture(0, "GL_TEXTURE_2D", 0)->encoded, "foo");
    EXPECT_TRUE(d.texture(0, "GL_TEXTURE_2D", 0)->bottomUp);
    EXPECT_EQ(d.levels(0, "GL_TEXTURE_2D"), 1);
    EXPECT_THROW(parseStateDump("{\"uniforms\": [1,", "broken.json"), InputError);
}

// ---- The program's declarations and sampler roles ------------------------------------------

// glretrace's float images (a GL_RGB32F texture, a GL_RG16F LUT, float cube faces): a PFM
// header with scale 1 over little-endian rows in the order of its PNGs, the texture's last
// uploaded row first. Decoded, row 0 is the first row the application uploaded and the
// values are the uploaded ones.
TEST(StateDump, ReadsFloatImagesAsGlretraceWritesThem) {
    const float rows[2][2][3] = {{{0.25f, 1.f, 2.5f}, {3.f, 4.f, 5.f}},    // uploaded row 1
                                 {{6.f, -7.f, 8.f}, {9.f, 10.f, 1e-3f}}};  // uploaded row 0
    DumpImage img;
    img.encoded = "PF\n2 2\n1\n";
    img.encoded.append(reinterpret_cast<const char *>(rows), sizeof rows);
    img.bottomUp = true;
    const Image decoded = img.decode("lut");
    ASSERT_EQ(decoded.width, 2);
    ASSERT_EQ(decoded.height, 2);
    ASSERT_EQ(decoded.channels, 3);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 2; ++x)
            for (int c = 0; c < 3; ++c)
                EXPECT_EQ(decoded.at(x, y)[c], rows[1 - y][x][c]) << x << "," << y << "," << c;
    DumpImage cut = img;
    cut.encoded.resize(cut.encoded.size() - 4);
    EXPECT_THROW(cut.decode("lut"), InputError);
}

TEST(ProgramUniforms, ReadsDeclarations) {
    const std::string src =
        "#version 420 core\n"
        "layout(binding = 3) uniform sampler2D albedo;\n"
        "layout (location = 7) uniform vec3 light_position;\n"
        "uniform highp float a = 0.5, b;\n"
        "uniform vec3 lights[4];\n"
        "uniform Block { mat4 hidden; } blk;\n"
        "uniform mat4 model; // uniform int notThis;\n";
    const std::vector<UniformDeclaration> d = uniformDeclarations(src);
    ASSERT_EQ(d.size(), 6u);
    EXPECT_EQ(d[0].name, "albedo");
    EXPECT_EQ(d[0].binding, 3);
    EXPECT_EQ(d[1].name, "light_position");
    EXPECT_EQ(d[1].location, 7);
    EXPECT_TRUE(d[2].initialised);
    EXPECT_EQ(d[3].name, "b");
    EXPECT_FALSE(d[3].initialised);
    EXPECT_EQ(d[3].type, "float");
    EXPECT_EQ(d[4].arraySize, 4);
    EXPECT_EQ(d[5].name, "model");
    EXPECT_EQ(d[5].location, -1);
}

// LearnOpenGL's "Lighting maps": samplers inside a struct, the course's own collision when
// neither gets its unit (both read unit 0, the diffuse map).
TEST(ProgramUniforms, StructMembersAreUniformsToo) {
    const std::string frag =
        "#version 330 core\nstruct Material {\n    sampler2D diffuse;\n    sampler2D specular;\n"
        "    float shininess;\n};\nuniform Material material;\nuniform vec3 viewPos;\nin vec2 uv; "
        "out vec4 c;\n"
        "void main() { c = texture(material.diffuse, uv) + texture(material.specular, uv); }\n";
    const std::vector<UniformDeclaration> d = uniformDeclarations(frag);
    ASSERT_EQ(d.size(), 4u);
    EXPECT_EQ(d[0].name, "material.diffuse");
    EXPECT_EQ(d[0].type, "sampler2D");
    EXPECT_EQ(d[2].name, "material.shininess");
    EXPECT_EQ(d[3].name, "viewPos");
    EXPECT_EQ(samplerRole("material.diffuse", "sampler2D", frag, {}), SamplerRole::Colour);

    CapturedDraw draw = drawOf(frag, "90 glDrawArrays(mode = GL_TRIANGLES, first = 0, count = 36)");
    draw.dump.uniforms = {{"material.diffuse", 0},
                          {"material.specular", 0},
                          {"material.shininess", 32.0},
                          {"viewPos", {0, 0, 3}}};
    applyTrace(draw.state,
               {"10 glUseProgram(program = 3)", "11 glActiveTexture(texture = GL_TEXTURE0)",
                "12 glBindTexture(target = GL_TEXTURE_2D, texture = 1)",
                "13 glActiveTexture(texture = GL_TEXTURE1)",
                "14 glBindTexture(target = GL_TEXTURE_2D, texture = 2)",
                "15 glGetUniformLocation(program = 3, name = \"material.shininess\") = 2",
                "16 glUniform1f(location = 2, v0 = 32)",
                "17 glGetUniformLocation(program = 3, name = \"viewPos\") = 3",
                "18 glUniform3fv(location = 3, count = 1, value = {0, 0, 3})"});
    const std::vector<AppFinding> f = judgeDraw(draw, {});
    ASSERT_FALSE(f.empty());
    EXPECT_EQ(f[0].id, "sampler-units-collide");
    EXPECT_NE(f[0].title.find("material.diffuse, material.specular"), std::string::npos)
        << f[0].title;
    EXPECT_NE(f[0].fix.find("glUniform1i(material.specular, 1)"), std::string::npos) << f[0].fix;
    for (const AppFinding &x : f)
        EXPECT_NE(x.id, "uniform-never-set") << x.title;  // every uniform was set
}

// LearnOpenGL's "Multiple lights": an array of structs, its size a #define. Each element's
// members are uniforms as GL names them, and one never set is found by its element.
TEST(ProgramUniforms, ArraysOfStructsAreTheirElementsMembers) {
    const std::string frag =
        "#version 330 core\n#define NR_POINT_LIGHTS 2\nstruct PointLight {\n    vec3 position;\n"
        "    float constant;\n};\nuniform PointLight pointLights[NR_POINT_LIGHTS];\nout vec4 c;\n"
        "void main() { vec3 s = vec3(0.0); for (int i = 0; i < NR_POINT_LIGHTS; ++i) s += "
        "pointLights[i].position * pointLights[i].constant; c = vec4(s, 1.0); }\n";
    const std::vector<UniformDeclaration> d = uniformDeclarations(frag);
    ASSERT_EQ(d.size(), 4u);
    EXPECT_EQ(d[0].name, "pointLights[0].position");
    EXPECT_EQ(d[1].name, "pointLights[0].constant");
    EXPECT_EQ(d[3].name, "pointLights[1].constant");
    EXPECT_EQ(d[3].type, "float");
    EXPECT_EQ(
        uniformDeclarations("const int N = 3;\nstruct L { vec3 p; };\nuniform L l[N];\n").size(),
        3u);

    CapturedDraw draw = drawOf(frag, "90 glDrawArrays(mode = GL_TRIANGLES, first = 0, count = 3)");
    draw.dump.uniforms = {{"pointLights[0].position", {1, 2, 3}},
                          {"pointLights[0].constant", 1.0},
                          {"pointLights[1].position", {0, 0, 0}},
                          {"pointLights[1].constant", 1.0}};
    applyTrace(draw.state,
               {"10 glUseProgram(program = 3)",
                "11 glGetUniformLocation(program = 3, name = \"pointLights[0].position\") = 0",
                "12 glUniform3f(location = 0, v0 = 1, v1 = 2, v2 = 3)",
                "13 glGetUniformLocation(program = 3, name = \"pointLights[0].constant\") = 1",
                "14 glUniform1f(location = 1, v0 = 1)",
                "15 glGetUniformLocation(program = 3, name = \"pointLights[1].constant\") = 3",
                "16 glUniform1f(location = 3, v0 = 1)"});
    const std::vector<AppFinding> f = judgeDraw(draw, {});
    ASSERT_EQ(f.size(), 1u);
    EXPECT_EQ(f[0].id, "uniform-never-set");
    EXPECT_EQ(f[0].uniform, "pointLights[1].position");
}

// A draw that changed no pixel is hidden only when that is shown: every vertex in view behind
// the stored depth. A model matrix of NaN shows nothing, and the draw is nothing-drawn.
TEST(AppFindings, HiddenDrawIsShownNeverAssumed) {
    CapturedDraw d = drawOf("#version 330 core\nout vec4 c; void main() { c = vec4(1.0); }\n",
                            "20 glDrawArrays(mode = GL_TRIANGLES, first = 0, count = 3)");
    d.vertexSource =
        "#version 330 core\nlayout (location = 0) in vec3 aPos;\nuniform mat4 projection, view, "
        "model;\nvoid main() { gl_Position = projection * view * model * vec4(aPos, 1.0); }\n";
    for (const UniformDeclaration &u : uniformDeclarations(d.vertexSource))
        d.declarations.push_back(u);
    applyTrace(d.state, {"10 glEnable(cap = GL_DEPTH_TEST)"});
    const nlohmann::json identity = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
    d.dump.uniforms = {{"projection", identity}, {"view", identity}, {"model", identity}};
    d.dump.buffers["vertices"] = nlohmann::json::array();
    for (const auto &p : {std::array<double, 3>{-0.5, -0.5, 0.5}, {0.5, -0.5, 0.5}, {0, 0.5, 0.5}})
        d.dump.buffers["vertices"].push_back({{"aPos", {p[0], p[1], p[2]}}});
    // The colour buffer before and after, the same; a depth of 0.5 everywhere, nearer than the
    // triangle's 0.75.
    const std::string png = test::outputDir("capture") + "/hidden-colour.png";
    writeImage8(png, Image(4, 4, 3, 0.25f));
    d.dump.framebuffer["GL_BACK"].encoded = slurp(png);
    d.before = d.dump.framebuffer["GL_BACK"].decode("before");
    const std::vector<float> depth(16, 0.5f);
    d.dump.framebuffer["GL_DEPTH_COMPONENT"].encoded =
        "Pf\n4 4\n1\n" +
        std::string(reinterpret_cast<const char *>(depth.data()), depth.size() * sizeof(float));
    const auto drawnNothing = [](const std::vector<AppFinding> &f) {
        return std::any_of(f.begin(), f.end(),
                           [](const AppFinding &x) { return x.id == "nothing-drawn"; });
    };
    EXPECT_FALSE(drawnNothing(judgeDraw(d, {}))) << "hidden behind the stored depth";
    // With the cleared depth (1) nothing nearer hides it: nothing drawn.
    CapturedDraw cleared = d;
    const std::vector<float> one(16, 1.f);
    cleared.dump.framebuffer["GL_DEPTH_COMPONENT"].encoded =
        "Pf\n4 4\n1\n" +
        std::string(reinterpret_cast<const char *>(one.data()), one.size() * sizeof(float));
    EXPECT_TRUE(drawnNothing(judgeDraw(cleared, {}))) << "nothing nearer than the cleared depth";
    d.dump.uniforms["model"] = {{"NaN", 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
    EXPECT_TRUE(drawnNothing(judgeDraw(d, {}))) << "a NaN matrix shows no hiding";
}

TEST(ProgramUniforms, SamplerRolesFromUseBeforeNames) {
    // Names that say nothing: the use decides (a read remapped by * 2 - 1 is a normal map).
    const std::string frag =
        "uniform sampler2D uTex0; uniform sampler2D uTex1; uniform samplerCube s;\n"
        "void main() { vec3 c = texture(uTex0, uv).rgb;\n"
        "  vec3 n = texture(uTex1, uv).rgb;\n  n = normalize(n * 2.0 - 1.0); }\n";
    EXPECT_EQ(samplerRole("uTex1", "sampler2D", frag, {}), SamplerRole::Normal);
    EXPECT_EQ(samplerRole("uTex0", "sampler2D", frag, {}), SamplerRole::Unknown);
    EXPECT_EQ(samplerRole("s", "samplerCube", frag, {}), SamplerRole::Environment);
    // The bindings file first; then the course's French spelling.
    EXPECT_EQ(samplerRole("uTex0", "sampler2D", frag, {{"colorTexture", "uTex0"}}),
              SamplerRole::Colour);
    EXPECT_EQ(samplerRole("texture_couleur", "sampler2D", "", {}), SamplerRole::Colour);
    EXPECT_EQ(samplerRole("carteNormale", "sampler2D", "", {}), SamplerRole::Normal);
}

TEST(ProgramUniforms, DecodedReads) {
    EXPECT_TRUE(decodesReads("vec3 c = pow(texture(albedo, uv).rgb, vec3(2.2));", "albedo"));
    EXPECT_TRUE(
        decodesReads("vec3 c = texture(albedo, uv).rgb;\nc = pow(c, vec3(2.2f));", "albedo"));
    EXPECT_TRUE(decodesReads("vec3 c = srgbToLinear(texture(albedo, uv).rgb);", "albedo"));
    EXPECT_FALSE(decodesReads("vec3 c = texture(albedo, uv).rgb;\nout = pow(c, vec3(1.0 / 2.2));",
                              "albedo"));
    EXPECT_FALSE(decodesReads("vec3 c = pow(texture(other, uv).rgb, vec3(2.2));", "albedo"));
}

// ---- Texture content on real images -------------------------------------------------------

// A glTF model's own normal and base colour textures: what each is, not what plumb wrote.
TEST(NormalMapFit, TellsRealNormalMapsFromColourImages) {
    for (const char *model : {"BoomBox/BoomBox", "WaterBottle/WaterBottle"}) {
        PLUMB_REQUIRE_SHARED_ASSET(normal, std::string("models/") + model + "_normal.png");
        const std::string colour =
            test::sharedAsset(std::string("models/") + model + "_baseColor.png");
        const NormalMapFit n = normalMapFit(readImage(normal)), c = normalMapFit(readImage(colour));
        EXPECT_GE(n.fraction, kNormalMapFraction) << normal;
        EXPECT_LT(c.fraction, kNotNormalMapFraction) << colour;
        EXPECT_GT(n.texels, 0u);
    }
}

std::array<Image, 6> facesOf(const Cubemap &cube) {
    std::array<Image, 6> faces;
    for (int f = 0; f < 6; ++f) faces[size_t(f)] = cube.face(f);
    return faces;
}

// A photographed cube map (Yokohama) and an equirect panorama converted by plumb's loader:
// correct as assembled, and each misplacement is found with the placement that undoes it
// (known by construction).
TEST(CubeSeams, FindsMisplacedFacesOfRealEnvironments) {
    PLUMB_REQUIRE_SHARED_ASSET(dir, "env/Yokohama");
    PLUMB_REQUIRE_SHARED_ASSET(venice, "env/venice_sunset_1k/venice_sunset_1k.hdr");
    const char *const kNames[6] = {"right", "left", "top", "bottom", "front", "back"};
    std::array<std::string, 6> files;
    for (int f = 0; f < 6; ++f) files[size_t(f)] = dir + "/" + kNames[f] + ".jpg";
    const std::vector<std::pair<std::string, std::array<Image, 6>>> cubes = {
        {"Yokohama", facesOf(*loadCubemapEnvironment(files, 128).cubemap)},
        {"venice_sunset_1k", facesOf(*loadEquirectEnvironment(venice, 64).cubemap)}};
    const std::vector<std::array<int, 6>> uploads = {{1, 0, 2, 3, 4, 5},   // +X and -X swapped
                                                     {0, 1, 3, 2, 4, 5},   // +Y and -Y swapped
                                                     {0, 1, 2, 3, 5, 4},   // +Z and -Z swapped
                                                     {4, 1, 2, 3, 0, 5},   // +X and +Z swapped
                                                     {1, 2, 0, 3, 4, 5}};  // three faces cycled
    for (const auto &[name, faces] : cubes) {
        const CubeSeamFit right = fitCubeFaces(faces);
        EXPECT_FALSE(right.misplaced)
            << name << ": cost " << right.uploadedCost << " best " << right.bestCost;
        EXPECT_EQ(right.best, (std::array<int, 6>{0, 1, 2, 3, 4, 5})) << name;
        for (const std::array<int, 6> &upload : uploads) {
            // upload[target] = the true face placed on `target`.
            std::array<Image, 6> placed;
            for (int t = 0; t < 6; ++t) placed[size_t(t)] = faces[size_t(upload[size_t(t)])];
            const CubeSeamFit fit = fitCubeFaces(placed);
            EXPECT_TRUE(fit.misplaced)
                << name << ": cost " << fit.uploadedCost << " best " << fit.bestCost;
            // The true face f is at target where upload[target] == f: best[f] is that target.
            for (int f = 0; f < 6; ++f) {
                const int at = int(std::find(upload.begin(), upload.end(), f) - upload.begin());
                EXPECT_EQ(fit.best[size_t(f)], at) << name << ", face " << f;
            }
        }
    }
}

// Faces turned or mirrored at upload (one face rotated, one flipped, every face flipped
// vertically as an image loader's vertical flip does): found, and the fit's placement and
// orientations, applied to the upload, give back the true faces texel for texel.
TEST(CubeSeams, FindsTurnedFacesAndTheTurnThatRestoresThem) {
    PLUMB_REQUIRE_SHARED_ASSET(dir, "env/Yokohama");
    const char *const kNames[6] = {"right", "left", "top", "bottom", "front", "back"};
    std::array<std::string, 6> files;
    for (int f = 0; f < 6; ++f) files[size_t(f)] = dir + "/" + kNames[f] + ".jpg";
    const std::array<Image, 6> faces = facesOf(*loadCubemapEnvironment(files, 64).cubemap);
    const int n = faces[0].width;
    // Forward maps, written as where each old texel goes.
    const auto clockwise = [&](const Image &img) {
        Image out = img;
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x)
                std::copy_n(img.at(x, y), img.channels, out.at(n - 1 - y, x));
        return out;
    };
    const auto upsideDown = [&](const Image &img) {
        Image out = img;
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x)
                std::copy_n(img.at(x, y), img.channels, out.at(x, n - 1 - y));
        return out;
    };
    const auto sideways = [&](const Image &img) {
        Image out = img;
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x)
                std::copy_n(img.at(x, y), img.channels, out.at(n - 1 - x, y));
        return out;
    };
    const auto restores = [&](const std::array<Image, 6> &upload, const std::array<int, 6> &placed,
                              const std::array<int, 6> &turned) {
        for (int t = 0; t < 6; ++t)
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    const std::array<int, 2> at =
                        cubeFaceOrientationSource(turned[size_t(t)], x, y, n);
                    const float *a = upload[size_t(placed[size_t(t)])].at(at[0], at[1]);
                    for (int c = 0; c < 3; ++c)
                        if (a[c] != faces[size_t(t)].at(x, y)[c]) return false;
                }
        return true;
    };
    struct Case {
        const char *what;
        std::array<Image, 6> upload;
    };
    std::vector<Case> cases(3, Case{"", faces});
    cases[0].what = "+Z rotated 90 degrees clockwise";
    cases[0].upload[4] = clockwise(faces[4]);
    cases[1].what = "+Y flipped left to right";
    cases[1].upload[2] = sideways(faces[2]);
    cases[2].what = "every face flipped vertically";
    for (Image &f : cases[2].upload) f = upsideDown(f);
    for (const Case &c : cases) {
        const CubeSeamFit fit = fitCubeFaces(c.upload);
        EXPECT_TRUE(fit.misplaced)
            << c.what << ": cost " << fit.uploadedCost << " best " << fit.bestCost;
        // The seams cannot tell the world from its mirror image upside down: one of the two
        // is the truth.
        EXPECT_TRUE(restores(c.upload, fit.best, fit.orientation) ||
                    restores(c.upload, fit.mirrored, fit.mirroredOrientation))
            << c.what << ": best " << fit.best[0] << fit.best[1] << fit.best[2] << fit.best[3]
            << fit.best[4] << fit.best[5] << " turned " << fit.orientation[0] << fit.orientation[1]
            << fit.orientation[2] << fit.orientation[3] << fit.orientation[4] << fit.orientation[5];
    }
}

// ---- The draw rebuilt as a plumb scene -----------------------------------------------------

// A quad drawn with the course report's spellings (light_position, light_colour) and names
// that are none of the contract's (uModel, matView, projectionMatrix), rebuilt and loaded by
// plumb's own scene loader: the camera, the light and the mesh's world bounds are those the
// matrices and uniforms say, computed here with glm from the same inputs.
TEST(SceneExport, RebuildsTheDrawFromItsUniforms) {
    const glm::vec3 eye(0.5f, 1.0f, 4.0f), target(0.f, 0.2f, 0.f), lightPos(1.f, 3.f, 2.f);
    const glm::mat4 view = glm::lookAt(eye, target, glm::vec3(0, 1, 0));
    const float fov = glm::radians(50.f), aspect = 320.f / 200.f;
    const glm::mat4 proj = glm::perspective(fov, aspect, 0.2f, 50.f);
    const glm::mat4 model = glm::scale(glm::translate(glm::mat4(1.f), glm::vec3(0.f, 0.5f, -1.f)),
                                       glm::vec3(2.f, 1.f, 1.f));
    const auto columns = [](const auto &m, int n) {
        nlohmann::json j = nlohmann::json::array();
        for (int c = 0; c < n; ++c) {
            nlohmann::json col = nlohmann::json::array();
            for (int r = 0; r < n; ++r) col.push_back(m[c][r]);
            j.push_back(col);
        }
        return j;
    };
    CapturedDraw d;
    ASSERT_TRUE(parseTraceCall(
        "40 glDrawElements(mode = GL_TRIANGLES, count = 6, type = GL_UNSIGNED_INT, indices = NULL)",
        d.call));
    d.vertexSource =
        "#version 330 core\nlayout (location = 0) in vec3 inPosition;\nin vec3 inNormal;\nin vec2 "
        "inUv;\n"
        "uniform mat4 uModel, matView, projectionMatrix;\nvoid main() { gl_Position = "
        "projectionMatrix * matView * uModel * vec4(inPosition, 1.0); }\n";
    d.fragmentSource =
        "#version 330 core\nuniform vec3 light_position; uniform vec3 light_colour;\nout vec4 c; "
        "void main() { c = vec4(light_colour, 1.0); }\n";
    for (const std::string *src : {&d.vertexSource, &d.fragmentSource})
        for (const UniformDeclaration &u : uniformDeclarations(*src)) d.declarations.push_back(u);
    d.dump.uniforms = {{"uModel", columns(model, 4)},
                       {"matView", columns(view, 4)},
                       {"projectionMatrix", columns(proj, 4)},
                       {"light_position", {lightPos.x, lightPos.y, lightPos.z}},
                       {"light_colour", {6.0, 3.0, 1.5}}};
    const float quad[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    d.dump.buffers["vertices"] = nlohmann::json::array();
    for (const auto &q : quad)
        d.dump.buffers["vertices"].push_back({{"inPosition", {q[0], q[1], 0.0}},
                                              {"inNormal", {0.0, 0.0, 1.0}},
                                              {"inUv", {(q[0] + 1) / 2, (q[1] + 1) / 2}}});
    DumpImage fb;
    fb.width = 320, fb.height = 200;
    d.dump.framebuffer["GL_BACK"] = fb;
    const std::string dir = test::outputDir("capture") + "/scene-export";
    const DrawScene s = exportDrawScene({&d}, {{std::vector<uint32_t>{0, 1, 2, 0, 2, 3}, nullptr}},
                                        {}, std::nullopt, dir);
    ASSERT_TRUE(s.ok) << s.reason;
    const Scene scene = loadScene(s.scene);
    const glm::vec3 position(scene.camera.cameraToWorld[3]);
    EXPECT_LT(glm::length(position - eye), 1e-4f) << s.scene;
    const glm::vec3 forward = -glm::vec3(scene.camera.cameraToWorld[2]);
    EXPECT_LT(glm::length(forward - glm::normalize(target - eye)), 1e-4f);
    EXPECT_NEAR(scene.camera.yfov, fov, 1e-5f);
    EXPECT_NEAR(scene.camera.znear, 0.2f, 1e-4f);
    EXPECT_NEAR(scene.camera.zfar, 50.f, 1e-2f);
    EXPECT_EQ(scene.width, 320);
    EXPECT_EQ(scene.height, 200);
    ASSERT_EQ(scene.lights.size(), 1u);
    EXPECT_LT(glm::length(scene.lights[0].position - lightPos), 1e-5f);
    EXPECT_LT(
        glm::length(scene.lights[0].color * scene.lights[0].intensity - glm::vec3(6.f, 3.f, 1.5f)),
        1e-5f);
    EXPECT_EQ(scene.triangleCount(), 2u);
    const Bounds b = scene.worldBounds();
    const glm::vec3 lo(model * glm::vec4(-1, -1, 0, 1)), hi(model * glm::vec4(1, 1, 0, 1));
    EXPECT_LT(glm::length(b.lo - lo), 1e-5f)
        << "bounds " << b.lo.x << " " << b.lo.y << " " << b.lo.z;
    EXPECT_LT(glm::length(b.hi - hi), 1e-5f);
    EXPECT_NE(s.uniformsUsed.find("light = light_position"), std::string::npos) << s.uniformsUsed;
    // A draw it cannot rebuild says why.
    CapturedDraw lines = d;
    ASSERT_TRUE(
        parseTraceCall("41 glDrawArrays(mode = GL_LINES, first = 0, count = 4)", lines.call));
    const DrawScene no =
        exportDrawScene({&lines}, {DrawGeometry{}}, {}, std::nullopt, dir + "-lines");
    EXPECT_FALSE(no.ok);
    EXPECT_NE(no.reason.find("GL_LINES"), std::string::npos) << no.reason;
}

TEST(SceneExport, ReadsIndicesOfEachType) {
    std::string reason;
    const std::string blob("\x01\x00\x02\x00\x03\x00\x04\x00", 8);
    EXPECT_EQ(readIndices(blob, "GL_UNSIGNED_SHORT", 3, 2, &reason).value(),
              (std::vector<uint32_t>{2, 3, 4}));
    EXPECT_EQ(readIndices(blob, "GL_UNSIGNED_INT", 2, 0, &reason).value(),
              (std::vector<uint32_t>{0x20001, 0x40003}));
    EXPECT_EQ(readIndices(blob, "GL_UNSIGNED_BYTE", 2, 0, &reason).value(),
              (std::vector<uint32_t>{1, 0}));
    EXPECT_FALSE(readIndices(blob, "GL_UNSIGNED_INT", 3, 0, &reason).has_value());
    EXPECT_NE(reason.find("8 bytes"), std::string::npos) << reason;
}

// A run of two draws in LearnOpenGL's style: the uvs at location 2 (where the contract has the
// tangent), a clockwise triangle strip, four lights in arrays, the material in uniforms named
// albedo / metallic / roughness, the camera in camPos. One scene, one node and one material
// per draw, each as its draw's uniforms say.
TEST(SceneExport, RebuildsARunOfDrawsInLearnOpenGLStyle) {
    const glm::vec3 eye(0.f, 0.f, 6.f);
    const glm::mat4 view = glm::lookAt(eye, glm::vec3(0.f), glm::vec3(0, 1, 0));
    const glm::mat4 proj = glm::perspective(glm::radians(45.f), 4.f / 3.f, 0.1f, 100.f);
    const auto columns = [](const auto &m, int n) {
        nlohmann::json j = nlohmann::json::array();
        for (int c = 0; c < n; ++c) {
            nlohmann::json col = nlohmann::json::array();
            for (int r = 0; r < n; ++r) col.push_back(m[c][r]);
            j.push_back(col);
        }
        return j;
    };
    CapturedDraw base;
    base.vertexSource =
        "#version 330 core\nlayout (location = 0) in vec3 aPos;\nlayout (location = 1) in vec3 "
        "aNormal;\nlayout (location = 2) in vec2 aTexCoords;\nout vec2 uv;\nuniform mat4 "
        "projection, view, model;\nvoid main() { uv = aTexCoords; gl_Position = projection * "
        "view * model * vec4(aPos, 1.0); }\n";
    base.fragmentSource =
        "#version 330 core\nin vec2 uv;\nuniform vec3 albedo; uniform float metallic; uniform "
        "float roughness;\nuniform vec3 lightPositions[4]; uniform vec3 lightColors[4]; uniform "
        "vec3 camPos;\nout vec4 c; void main() { c = vec4(albedo * metallic * roughness + "
        "lightPositions[0] + lightColors[0] + camPos, 1.0); }\n";
    for (const std::string *src : {&base.vertexSource, &base.fragmentSource})
        for (const UniformDeclaration &u : uniformDeclarations(*src))
            base.declarations.push_back(u);
    // A strip over the quad (-1..1)^2 at z = 0 whose first triangle (0, 1, 2) is clockwise
    // seen from +z, where its normals point.
    const float quad[4][2] = {{-1, 1}, {1, 1}, {-1, -1}, {1, -1}};
    base.dump.buffers["vertices"] = nlohmann::json::array();
    for (const auto &q : quad)
        base.dump.buffers["vertices"].push_back({{"aPos", {q[0], q[1], 0.0}},
                                                 {"aNormal", {0.0, 0.0, 1.0}},
                                                 {"aTexCoords", {(q[0] + 1) / 2, (q[1] + 1) / 2}}});
    DumpImage fb;
    fb.width = 320, fb.height = 240;
    base.dump.framebuffer["GL_BACK"] = fb;
    base.dump.uniforms = {{"projection", columns(proj, 4)},
                          {"view", columns(view, 4)},
                          {"albedo", {0.5, 0.25, 0.0}},
                          {"camPos", {eye.x, eye.y, eye.z}},
                          {"lightPositions", {{-3, 3, 5}, {3, 3, 5}, {0, 0, 0}, {0, 0, 0}}},
                          {"lightColors", {{300, 300, 300}, {0, 150, 300}, {0, 0, 0}, {0, 0, 0}}}};
    std::vector<CapturedDraw> draws(2, base);
    const float metallic[2] = {0.f, 0.75f}, roughness[2] = {0.3f, 0.9f}, x[2] = {-1.5f, 1.5f};
    for (int k = 0; k < 2; ++k) {
        ASSERT_TRUE(parseTraceCall("5" + std::to_string(k) +
                                       " glDrawArrays(mode = GL_TRIANGLE_STRIP, first = 0, "
                                       "count = 4)",
                                   draws[size_t(k)].call));
        nlohmann::json &u = draws[size_t(k)].dump.uniforms;
        u["metallic"] = metallic[k];
        u["roughness"] = roughness[k];
        u["model"] = columns(glm::translate(glm::mat4(1.f), glm::vec3(x[k], 0.f, 0.f)), 4);
    }
    // The per-object uniforms differ, the frame's do not: one run.
    EXPECT_EQ(frameSetupKey(draws[0], {}), frameSetupKey(draws[1], {}));
    CapturedDraw moved = draws[1];
    moved.dump.uniforms["camPos"] = {1.0, 0.0, 6.0};
    EXPECT_NE(frameSetupKey(draws[0], {}), frameSetupKey(moved, {}));

    const std::string dir = test::outputDir("capture") + "/scene-export-run";
    const DrawScene s = exportDrawScene({&draws[0], &draws[1]}, {DrawGeometry{}, DrawGeometry{}},
                                        {}, std::nullopt, dir);
    ASSERT_TRUE(s.ok) << s.reason;
    const Scene scene = loadScene(s.scene);
    ASSERT_EQ(scene.instances.size(), 2u) << s.scene;
    for (int k = 0; k < 2; ++k) {
        const Instance &inst = scene.instances[size_t(k)];
        EXPECT_NEAR(inst.model[3].x, x[k], 1e-6f);
        const Mesh &mesh = scene.meshes[size_t(inst.mesh)];
        const Material &m = scene.materials[size_t(mesh.material)];
        EXPECT_NEAR(m.metallicFactor, metallic[k], 1e-6f);
        EXPECT_NEAR(m.roughnessFactor, roughness[k], 1e-6f);
        EXPECT_LT(glm::length(glm::vec3(m.baseColorFactor) - glm::vec3(0.5f, 0.25f, 0.f)), 1e-6f);
        // The strip's two triangles, each wound to face +z, where the normals point.
        ASSERT_EQ(mesh.triangleCount(), 2u);
        for (size_t t = 0; t < 2; ++t) {
            const glm::vec3 &a = mesh.positions[mesh.indices[3 * t]],
                            &b = mesh.positions[mesh.indices[3 * t + 1]],
                            &c = mesh.positions[mesh.indices[3 * t + 2]];
            EXPECT_GT(glm::cross(b - a, c - a).z, 0.f) << "triangle " << t << " of draw " << k;
        }
        // The uvs are the uvs (TEXCOORD_0), not a tangent.
        ASSERT_EQ(mesh.uv0.size(), mesh.positions.size());
        for (size_t v = 0; v < mesh.positions.size(); ++v)
            EXPECT_LT(glm::length(mesh.uv0[v] - (glm::vec2(mesh.positions[v]) + 1.f) / 2.f), 1e-6f)
                << "vertex " << v;
    }
    // The two lit lights of the arrays, colour x intensity as uploaded.
    ASSERT_EQ(scene.lights.size(), 2u);
    EXPECT_LT(glm::length(scene.lights[1].position - glm::vec3(3, 3, 5)), 1e-6f);
    EXPECT_LT(
        glm::length(scene.lights[1].color * scene.lights[1].intensity - glm::vec3(0, 150, 300)),
        1e-4f);
    // The program's names bound to the contract's, and its uv input moved to the contract's
    // uv location (3), the others kept.
    const nlohmann::json b = nlohmann::json::parse(slurp(s.bindings));
    EXPECT_EQ(b.value("cameraPosition", ""), "camPos") << b.dump();
    EXPECT_EQ(b.value("baseColorFactor", ""), "albedo") << b.dump();
    EXPECT_EQ(b.value("metallicFactor", ""), "metallic") << b.dump();
    EXPECT_EQ(b.value("roughnessFactor", ""), "roughness") << b.dump();
    EXPECT_FALSE(b.contains("lightPositions")) << "the contract's own name needs no binding";
    const std::string vert = slurp(s.vert);
    EXPECT_NE(vert.find("layout (location = 3) in vec2 aTexCoords"), std::string::npos) << vert;
    EXPECT_NE(vert.find("layout (location = 1) in vec3 aNormal"), std::string::npos) << vert;
}

// Vertices the dump does not list, read from the array buffer's contents: each input matched
// to the attribute array that holds its values, whatever its index.
TEST(SceneExport, ReadsVerticesFromTheArrayBuffer) {
    CapturedDraw d;
    // Interleaved: uv (2 floats) then position (3), 20 bytes a vertex, 6 vertices.
    std::vector<float> data;
    for (int v = 0; v < 6; ++v)
        data.insert(data.end(), {v * 0.1f, 1.f - v * 0.1f, float(v), 2.f * v, -1.f});
    const std::string blob(reinterpret_cast<const char *>(data.data()), data.size() * 4);
    d.state.currentVao = 3;
    d.state.buffers[7] = {40, static_cast<long long>(blob.size())};
    d.state.vaoAttributes[3][0] = {7, 3, "GL_FLOAT", false, 20, 8, true, 30};
    d.state.vaoAttributes[3][5] = {7, 2, "GL_FLOAT", false, 20, 0, true, 31};
    d.dump.buffers["vertices"] = nlohmann::json::array();
    for (int v = 0; v < 2; ++v)  // the dump lists the first two only
        d.dump.buffers["vertices"].push_back(
            {{"inUv", {v * 0.1f, 1.f - v * 0.1f}}, {"inPos", {float(v), 2.f * v, -1.f}}});
    const auto blobOf = [&](uint64_t call) { return call == 40 ? &blob : nullptr; };
    std::string why;
    const std::optional<nlohmann::json> all = verticesFromBuffers(d, 0, 6, blobOf, &why);
    ASSERT_TRUE(all) << why;
    ASSERT_EQ(all->size(), 6u);
    for (int v = 0; v < 6; ++v) {
        EXPECT_EQ(uniformNumbers((*all)[size_t(v)]["inPos"]),
                  (std::vector<double>{float(v), 2.f * v, -1.f}));
        EXPECT_EQ(uniformNumbers((*all)[size_t(v)]["inUv"]),
                  (std::vector<double>{v * 0.1f, 1.f - v * 0.1f}));
    }
    // More than the buffer holds: said, not read past its end.
    EXPECT_FALSE(verticesFromBuffers(d, 0, 7, blobOf, &why));
    EXPECT_NE(why.find("bytes"), std::string::npos) << why;
}

TEST(AppFindings, RepeatedFindingsAreMergedWithTheirDraws) {
    std::vector<AppFinding> f(3);
    for (int i = 0; i < 3; ++i) {
        f[size_t(i)].id = "uniform-never-set";
        f[size_t(i)].title = "uniform vec3 camPos is never set";
        f[size_t(i)].uniform = "camPos";
        f[size_t(i)].draw = uint64_t(100 + i);
        f[size_t(i)].calls = {9, uint64_t(100 + i)};
    }
    f.push_back(f[0]);
    f.back().uniform = f.back().title = "another";
    mergeRepeatedFindings(f);
    ASSERT_EQ(f.size(), 2u);
    EXPECT_EQ(f[0].draw, 100u);
    EXPECT_EQ(f[0].calls, (std::vector<uint64_t>{9, 100, 101, 102}));
    EXPECT_NE(f[0].detail.find("2 more draw calls (101 to 102)"), std::string::npos) << f[0].detail;
    EXPECT_EQ(f[1].uniform, "another");
}

// ---- plumb capture end to end -------------------------------------------------------------

struct CaptureRun {
    int code = -1;
    std::string out, err;
    nlohmann::json report;
};

CaptureRun capture(const std::string &dir, const std::string &args) {
    fs::remove_all(dir);
    const std::string log = dir + ".log";
    const std::string cmd = std::string(PLUMB_EXE) + " -q capture -o " + dir + " " + args + " >" +
                            log + ".out 2>" + log + ".err";
    const int status = std::system(cmd.c_str());
    CaptureRun r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = slurp(log + ".out");
    r.err = slurp(log + ".err");
    if (fs::exists(dir + "/capture.json"))
        r.report = nlohmann::json::parse(slurp(dir + "/capture.json"));
    return r;
}

std::string example(const std::string &name) {
    return std::string(PLUMB_EXAMPLES_DIR) + "/" + name;
}

bool captureTools(std::string *missing) {
    for (const char *t : {"apitrace", "glretrace", "Xvfb"})
        if (findOnPath(t).empty()) return *missing = t, false;
    for (const char *app : {"tp8", "tp9"})
        if (!fs::exists(example(app)))
            return *missing = "examples/" + std::string(app) + " (GLFW)", false;
    return true;
}

#define PLUMB_REQUIRE_CAPTURE_TOOLS()                                                         \
    if (std::string missing; !captureTools(&missing))                                         \
    GTEST_SKIP() << missing                                                                   \
                 << " is not installed (tools/setup.sh installs apitrace, apitrace-tracers, " \
                    "xvfb and libglfw3-dev); CI has them"

// The course program's own options: its bindings file and what it writes.
const std::string kCourse = std::string("--bindings ") + PLUMB_SOURCE_DIR +
                            "/examples/course/bindings.json --output-encoding gamma2.2 ";

TEST(CaptureCli, CleanApplicationHasNoFinding) {
    PLUMB_REQUIRE_CAPTURE_TOOLS();
    const std::string dir = test::outputDir("capture") + "/clean";
    const CaptureRun r = capture(dir, kCourse + "-- " + example("tp8"));
    ASSERT_EQ(r.code, 0) << r.out << r.err << "\nreport: " << dir << "/index.html";
    EXPECT_TRUE(r.report["findings"].empty()) << r.report["findings"].dump(2);
    EXPECT_EQ(r.report["frame"], 1);          // frame 0 draws nothing
    ASSERT_EQ(r.report["draws"].size(), 2u);  // the sphere and the skybox
    EXPECT_EQ(r.report["draws"][0]["function"], "glDrawElements");
    EXPECT_TRUE(fs::exists(dir + "/" + r.report["frame_image"].get<std::string>()));
    EXPECT_TRUE(fs::exists(dir + "/index.html"));
    // The sphere's shader, judged on the application's own inputs, matches plumb's reference;
    // the skybox (no normals) is judged for its state only, saying why.
    const nlohmann::json &sphere = r.report["draws"][0]["shader"],
                         &sky = r.report["draws"][1]["shader"];
    EXPECT_TRUE(sphere["judged"].get<bool>()) << sphere.dump(2);
    EXPECT_EQ(sphere.value("verdict", ""), "match")
        << sphere.dump(2) << "\nreport: " << dir << "/index.html";
    EXPECT_FALSE(sky["judged"].get<bool>());
    EXPECT_NE(sky.value("notRebuilt", ""), "") << sky.dump(2);
    EXPECT_TRUE(fs::exists(dir + "/" + sphere.value("scene", std::string("none"))));
    // Its own pixels are those of plumb's reference of the same inputs, within the limits.
    const nlohmann::json &frame = sphere["frame"];
    EXPECT_GT(frame.value("pixels", 0), 10000) << sphere.dump(2);
    EXPECT_LE(frame.value("meanDifference", 1.0), kFrameMeanLimit) << sphere.dump(2);
    EXPECT_LE(frame.value("farShare", 1.0), kFrameFarShare) << sphere.dump(2);
    // The trace it recorded, judged again as a user's own recording, says the same.
    const CaptureRun again = capture(dir + "-trace", "--state-only --trace " + dir + "/app.trace");
    EXPECT_EQ(again.code, 0) << again.out << again.err;
    EXPECT_EQ(again.report["draws"].size(), 2u);
}

struct Planted {
    const char *program, *finding;
    std::vector<std::string> inFix;  // what the fix must say
    std::string appArgs = "";        // the application's own arguments
};

// The test's name in ctest's list: the program, not the parameter's bytes.
void PrintTo(const Planted &p, std::ostream *os) {
    *os << p.program;
}

class CapturePlanted : public ::testing::TestWithParam<Planted> {};

TEST_P(CapturePlanted, IsFoundFirstWithItsCalls) {
    PLUMB_REQUIRE_CAPTURE_TOOLS();
    const Planted &p = GetParam();
    const std::string dir = test::outputDir("capture") + "/" + p.program;
    const CaptureRun r = capture(dir, "--state-only -- " + example(p.program) + " " + p.appArgs);
    ASSERT_EQ(r.code, 1) << r.out << r.err;
    ASSERT_FALSE(r.report["findings"].empty());
    const nlohmann::json &first = r.report["findings"][0];
    EXPECT_EQ(first["id"], p.finding)
        << "expected " << p.finding << " first; saw " << r.report["findings"].dump(2)
        << "\nreport: " << dir << "/index.html";
    EXPECT_FALSE(first["calls"].empty()) << first.dump(2);
    for (const std::string &s : p.inFix)
        EXPECT_NE(first["fix"].get<std::string>().find(s), std::string::npos)
            << "fix lacks \"" << s << "\": " << first.dump(2);
    // Every call it names is a call of the trace (within the frame's reach).
    for (const auto &c : first["calls"]) EXPECT_GT(c.get<uint64_t>(), 0u);
}

INSTANTIATE_TEST_SUITE_P(
    Tp8, CapturePlanted,
    ::testing::Values(
        Planted{"tp8-sampler-units-collide",
                "sampler-units-collide",
                {"glUniform1i(colorTexture, 0)", "glUniform1i(normalTexture, 1)", "glUseProgram"}},
        Planted{"tp8-texture-role-mismatch", "texture-role-mismatch", {"swapped"}},
        Planted{"tp8-uniform-never-set", "uniform-never-set", {"lightPos"}},
        Planted{"tp8-matrix-not-invertible", "matrix-not-invertible", {}},
        Planted{"tp8-normal-matrix-inconsistent",
                "normal-matrix-inconsistent",
                {"transpose(inverse(mat3(model)))"}},
        Planted{"tp8-texture-colour-space", "texture-colour-space", {"GL_SRGB8"}},
        Planted{"tp8-texture-incomplete", "texture-incomplete", {"glGenerateMipmap"}},
        Planted{"tp8-cubemap-faces-misplaced",
                "cubemap-faces-misplaced",
                {"GL_TEXTURE_CUBE_MAP_POSITIVE_X", "GL_TEXTURE_CUBE_MAP_NEGATIVE_X"}},
        Planted{"tp8-cubemap-face-sizes", "texture-incomplete", {"every face"}},
        Planted{"tp8-cubemap-faces-flipped",
                "cubemap-faces-misplaced",
                {"flipped vertically", "stbi_set_flip_vertically_on_load"}},
        Planted{"tp8-gl-error", "gl-error", {}},
        Planted{"tp8-framebuffer-srgb", "output-encoded-twice", {"glEnable(GL_FRAMEBUFFER_SRGB)"}},
        Planted{"tp8-nothing-drawn", "nothing-drawn", {}}),
    [](const ::testing::TestParamInfo<Planted> &i) {
        std::string s = std::string(i.param.program).substr(4);  // "tp8-"
        for (char &c : s)
            if (c == '-') c = '_';
        return s;
    });

INSTANTIATE_TEST_SUITE_P(
    Tp9, CapturePlanted,
    ::testing::Values(Planted{"tp9-uniform-never-set", "uniform-never-set", {"camPos"}, "--grid 3"},
                      Planted{"tp9-lights-count-one",
                              "uniform-never-set",
                              {"all 4 elements", "lightColors"},
                              "--grid 3"}),
    [](const ::testing::TestParamInfo<Planted> &i) {
        std::string s = std::string(i.param.program).substr(4);  // "tp9-"
        for (char &c : s)
            if (c == '-') c = '_';
        return s;
    });

// TP9's sphere grid (LearnOpenGL's PBR "Lighting"), with no bindings file: the names are
// found from the program (albedo, metallic, roughness, camPos, the light arrays), the nine
// draws are one scene whose nodes carry each draw's own uniforms, and the application's
// pixels are those of plumb's reference of that scene.
TEST(CaptureCli, PbrSphereGridIsOneSceneOfItsOwnUniforms) {
    PLUMB_REQUIRE_CAPTURE_TOOLS();
    const std::string dir = test::outputDir("capture") + "/tp9";
    const CaptureRun r =
        capture(dir, "--output-encoding reinhard-gamma2.2 -- " + example("tp9") + " --grid 3");
    ASSERT_EQ(r.code, 0) << r.out << r.err << "\nreport: " << dir << "/index.html";
    EXPECT_TRUE(r.report["findings"].empty()) << r.report["findings"].dump(2);
    const nlohmann::json &draws = r.report["draws"];
    ASSERT_EQ(draws.size(), 9u);
    const nlohmann::json &shader = draws[0]["shader"];
    EXPECT_EQ(shader.value("verdict", ""), "match") << shader.dump(2);
    EXPECT_EQ(shader["run"], nlohmann::json({draws[0]["call"], draws[8]["call"]}));
    for (size_t k = 1; k < 9; ++k) EXPECT_EQ(draws[k]["shader"]["judgedWith"], draws[0]["call"]);
    const nlohmann::json &frame = shader["frame"];
    EXPECT_GT(frame.value("pixels", 0), 9 * 1000) << shader.dump(2);
    EXPECT_LE(frame.value("meanDifference", 1.0), kFrameMeanLimit) << shader.dump(2);
    EXPECT_LE(frame.value("farShare", 1.0), kFrameFarShare) << shader.dump(2);
    // Each node of the rebuilt scene holds its draw's own material and place, as the state
    // dump of that draw reports them.
    const Scene scene = loadScene(dir + "/" + shader["scene"].get<std::string>());
    ASSERT_EQ(scene.instances.size(), 9u);
    ASSERT_EQ(scene.lights.size(), 4u);
    for (size_t k = 0; k < 9; ++k) {
        const nlohmann::json &u = draws[k]["uniforms"];
        const Instance &inst = scene.instances[k];
        const Material &m = scene.materials[size_t(scene.meshes[size_t(inst.mesh)].material)];
        EXPECT_NEAR(m.metallicFactor, u["metallic"].get<double>(), 1e-6) << "draw " << k;
        EXPECT_NEAR(m.roughnessFactor, u["roughness"].get<double>(), 1e-6) << "draw " << k;
        EXPECT_NEAR(inst.model[3].x, u["model"][3][0].get<double>(), 1e-5) << "draw " << k;
        EXPECT_NEAR(inst.model[3].y, u["model"][3][1].get<double>(), 1e-5) << "draw " << k;
    }
}

// A program whose only bug is in its GLSL gets, from its captured frame, the finding plumb
// diagnose gives on the same shaders on one of plumb's own scenes.
TEST(CaptureCli, ShaderBugGetsTheFindingOfPlumbDiagnose) {
    PLUMB_REQUIRE_CAPTURE_TOOLS();
    const std::string dir = test::outputDir("capture") + "/shader-bug";
    const std::string course = std::string(PLUMB_SOURCE_DIR) + "/examples/course";
    std::string frag = slurp(course + "/normal_mapping.frag");
    const std::string remap = "texture(normalTexture, fs_in.TexCoords).rgb * 2.0 - 1.0";
    const size_t at = frag.find(remap);
    ASSERT_NE(at, std::string::npos)
        << "examples/course/normal_mapping.frag no longer reads its normal map as " << remap;
    frag.replace(at, remap.size(),
                 "texture(normalTexture, fs_in.TexCoords).rgb");  // the * 2 - 1 forgotten
    const std::string bug = test::outputDir("capture") + "/normal_not_remapped.frag";
    std::ofstream(bug) << frag;
    const CaptureRun r = capture(dir, kCourse + "-- " + example("tp8") + " --frag " + bug);
    ASSERT_EQ(r.code, 1) << r.out << r.err;
    const std::string json = dir + "-diagnose.json";
    const std::string cmd =
        std::string(PLUMB_EXE) + " -q diagnose " + PLUMB_SOURCE_DIR +
        "/scenes/default/default.json --vert " + course + "/normal_mapping.vert --frag " + bug +
        " " + kCourse + "--width 160 -o " + dir + "-diagnose --json " + json + " >/dev/null 2>&1";
    ASSERT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 1) << cmd;
    const nlohmann::json d = nlohmann::json::parse(slurp(json));
    ASSERT_FALSE(d["findings"].empty()) << d.dump(2);
    ASSERT_FALSE(r.report["findings"].empty());
    const nlohmann::json &first = r.report["findings"][0];
    EXPECT_EQ(first["id"], d["findings"][0]["id"])
        << "capture: " << r.report["findings"].dump(2) << "\nreport: " << dir << "/index.html";
    EXPECT_EQ(first["draw"], r.report["draws"][0]["call"]);
    EXPECT_NE(first["fix"].get<std::string>().find("line "), std::string::npos) << first.dump(2);
}

// The same for TP9's PBR program: the IBL's k = alpha / 2 used for the point lights (the
// course's TP9 bug class), found from the capture as plumb diagnose finds it on plumb's own
// lights scene with the course's bindings.
TEST(CaptureCli, PbrShaderBugGetsTheFindingOfPlumbDiagnose) {
    PLUMB_REQUIRE_CAPTURE_TOOLS();
    const std::string dir = test::outputDir("capture") + "/tp9-shader-bug";
    const std::string course = std::string(PLUMB_SOURCE_DIR) + "/examples/course";
    std::string frag = slurp(course + "/pbr_lighting.frag");
    const std::string k = "float k = (r * r) / 8.0;";
    const size_t at = frag.find(k);
    ASSERT_NE(at, std::string::npos) << "examples/course/pbr_lighting.frag no longer has " << k;
    frag.replace(at, k.size(), "float k = (rugosite * rugosite) / 2.0;");
    const std::string bug = test::outputDir("capture") + "/k_ibl_for_lights.frag";
    std::ofstream(bug) << frag;
    const CaptureRun r = capture(dir, "--output-encoding reinhard-gamma2.2 -- " + example("tp9") +
                                          " --grid 3 --frag " + bug);
    ASSERT_EQ(r.code, 1) << r.out << r.err;
    const std::string json = dir + "-diagnose.json";
    const std::string cmd = std::string(PLUMB_EXE) + " -q diagnose " + PLUMB_SOURCE_DIR +
                            "/scenes/diagnose/lights.json --vert " + course +
                            "/pbr_lighting.vert --frag " + bug + " --bindings " + course +
                            "/pbr_lighting_bindings.json --output-encoding reinhard-gamma2.2 "
                            "--width 160 -o " +
                            dir + "-diagnose --json " + json + " >/dev/null 2>&1";
    ASSERT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 1) << cmd;
    const nlohmann::json d = nlohmann::json::parse(slurp(json));
    ASSERT_FALSE(d["findings"].empty()) << d.dump(2);
    ASSERT_FALSE(r.report["findings"].empty());
    EXPECT_EQ(r.report["findings"][0]["id"], d["findings"][0]["id"])
        << "capture: " << r.report["findings"].dump(2) << "\nreport: " << dir << "/index.html";
    EXPECT_EQ(r.report["findings"].size(), 1u) << r.report["findings"].dump(2);
}

// A uniform outside the contract keeps the application's value in plumb's harness (the
// rebuilt scene's bindings file gives it under "uniforms"): with LearnOpenGL's
// `vec3(0.03) * albedo * ao` put back into TP9's shader and the application's ao = 1, the
// capture names the ambient term as plumb diagnose names it given the same value.
TEST(CaptureCli, UniformsOutsideTheContractKeepTheApplicationsValues) {
    PLUMB_REQUIRE_CAPTURE_TOOLS();
    const std::string dir = test::outputDir("capture") + "/tp9-ambient";
    const std::string course = std::string(PLUMB_SOURCE_DIR) + "/examples/course";
    std::string frag = slurp(course + "/pbr_lighting.frag");
    for (const auto &[from, to] :
         {std::pair<std::string, std::string>{"uniform float roughness;\n",
                                              "uniform float roughness;\nuniform float ao;\n"},
          {"vec3 color = Lo;", "vec3 color = vec3(0.03) * albedo * ao + Lo;"}}) {
        const size_t at = frag.find(from);
        ASSERT_NE(at, std::string::npos) << "examples/course/pbr_lighting.frag lacks " << from;
        frag.replace(at, from.size(), to);
    }
    const std::string ambient = test::outputDir("capture") + "/ambient_ao.frag";
    std::ofstream(ambient) << frag;
    const CaptureRun r = capture(dir, "--output-encoding reinhard-gamma2.2 -- " + example("tp9") +
                                          " --grid 3 --frag " + ambient);
    ASSERT_EQ(r.code, 1) << r.out << r.err;
    const nlohmann::json &shader = r.report["draws"][0]["shader"];
    ASSERT_TRUE(shader.contains("scene")) << shader.dump(2);
    const std::string sceneDir =
        dir + "/" + fs::path(shader["scene"].get<std::string>()).parent_path().string();
    const nlohmann::json bound = nlohmann::json::parse(slurp(sceneDir + "/bindings.json"));
    EXPECT_EQ(bound["uniforms"]["ao"], r.report["draws"][0]["uniforms"]["ao"]) << bound.dump(2);
    EXPECT_EQ(shader["constants"], nlohmann::json({"ao"})) << shader.dump(2);
    // plumb diagnose on its own lights scene, told the same value.
    nlohmann::json b = nlohmann::json::parse(slurp(course + "/pbr_lighting_bindings.json"));
    b["uniforms"]["ao"] = r.report["draws"][0]["uniforms"]["ao"];
    const std::string bindings = test::outputDir("capture") + "/ambient_bindings.json";
    std::ofstream(bindings) << b.dump(2);
    const std::string json = dir + "-diagnose.json";
    const std::string cmd = std::string(PLUMB_EXE) + " -q diagnose " + PLUMB_SOURCE_DIR +
                            "/scenes/diagnose/lights.json --vert " + course +
                            "/pbr_lighting.vert --frag " + ambient + " --bindings " + bindings +
                            " --output-encoding reinhard-gamma2.2 --width 160 -o " + dir +
                            "-diagnose --json " + json + " >/dev/null 2>&1";
    ASSERT_EQ(WEXITSTATUS(std::system(cmd.c_str())), 1) << cmd;
    const nlohmann::json d = nlohmann::json::parse(slurp(json));
    ASSERT_FALSE(d["findings"].empty()) << d.dump(2);
    ASSERT_FALSE(r.report["findings"].empty());
    EXPECT_EQ(r.report["findings"][0]["id"], d["findings"][0]["id"])
        << "capture: " << r.report["findings"].dump(2) << "\nreport: " << dir << "/index.html";
    EXPECT_EQ(d["findings"][0]["id"], "ambient-constant-term") << d.dump(2);
}

// A draw hidden behind nearer geometry under GL_LESS changes no pixel, as tp8-nothing-drawn's
// does under GL_GREATER, but is no mistake: no finding.
TEST(CaptureCli, DrawHiddenBehindNearerGeometryIsNotNothingDrawn) {
    PLUMB_REQUIRE_CAPTURE_TOOLS();
    const std::string dir = test::outputDir("capture") + "/hidden-draw";
    const CaptureRun r = capture(dir, "--state-only -- " + example("tp8-hidden-draw"));
    ASSERT_EQ(r.code, 0) << r.out << r.err << "\nreport: " << dir << "/index.html";
    EXPECT_TRUE(r.report["findings"].empty()) << r.report["findings"].dump(2);
    ASSERT_EQ(r.report["draws"].size(), 3u);  // the sphere, the hidden sphere, the skybox
    // The case is real: the second draw left the colour buffer as the first did.
    EXPECT_EQ(slurp(dir + "/" + r.report["draws"][0]["framebuffer"].get<std::string>()),
              slurp(dir + "/" + r.report["draws"][1]["framebuffer"].get<std::string>()));
}

// A colour texture uploaded as GL_SRGB8 (GL decodes it) and decoded again by the shader.
TEST(CaptureCli, ColourTextureDecodedTwice) {
    PLUMB_REQUIRE_CAPTURE_TOOLS();
    std::string frag =
        slurp(std::string(PLUMB_SOURCE_DIR) + "/examples/course/normal_mapping.frag");
    const std::string read = "vec3 color = texture(colorTexture, fs_in.TexCoords).rgb;";
    const size_t at = frag.find(read);
    ASSERT_NE(at, std::string::npos)
        << "examples/course/normal_mapping.frag no longer reads its colour as " << read;
    frag.replace(at, read.size(),
                 "vec3 color = pow(texture(colorTexture, fs_in.TexCoords).rgb, vec3(2.2));");
    const std::string bug = test::outputDir("capture") + "/decoded_twice.frag";
    std::ofstream(bug) << frag;
    const std::string dir = test::outputDir("capture") + "/decoded-twice";
    const CaptureRun r = capture(dir, "--state-only -- " + example("tp8") + " --frag " + bug);
    ASSERT_EQ(r.code, 1) << r.out << r.err;
    const nlohmann::json &first = r.report["findings"][0];
    EXPECT_EQ(first["id"], "texture-colour-space") << r.report["findings"].dump(2);
    EXPECT_NE(first["detail"].get<std::string>().find("decoded again"), std::string::npos)
        << first.dump(2);
    EXPECT_EQ(first["uniform"], "colorTexture");
}

// A mistake no state finding names (the sphere drawn with a colour mask): the application's
// pixels against plumb's reference of its inputs fail closed.
TEST(CaptureCli, FrameUnlikeItsInputsIsAnUnexplainedDifference) {
    PLUMB_REQUIRE_CAPTURE_TOOLS();
    const std::string dir = test::outputDir("capture") + "/colour-mask";
    const CaptureRun r = capture(dir, kCourse + "-- " + example("tp8-colour-mask"));
    ASSERT_EQ(r.code, 1) << r.out << r.err;
    ASSERT_FALSE(r.report["findings"].empty());
    const nlohmann::json &first = r.report["findings"][0];
    EXPECT_EQ(first["id"], "unexplained-difference")
        << r.report["findings"].dump(2) << "\nreport: " << dir << "/index.html";
    const nlohmann::json &frame = r.report["draws"][0]["shader"]["frame"];
    EXPECT_GT(frame["meanDifference"].get<double>(), kFrameMeanLimit) << frame.dump(2);
    // The clean program's frame is within the limits (CleanApplicationHasNoFinding).
}

TEST(CaptureCli, CannotJudgeSaysWhyAndLeavesNoReport) {
    PLUMB_REQUIRE_CAPTURE_TOOLS();
    const std::string base = test::outputDir("capture");
    const auto expectCannotJudge = [&](const std::string &name, const std::string &args,
                                       const std::string &needle) {
        const std::string dir = base + "/" + name;
        const CaptureRun r = capture(dir, args);
        EXPECT_EQ(r.code, 2) << name << ": " << r.out << r.err;
        EXPECT_NE(r.err.find(needle), std::string::npos)
            << name << ": expected \"" << needle << "\" in: " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << name << ": " << r.err;
        EXPECT_FALSE(fs::exists(dir)) << name << ": a report was left at " << dir;
    };
    expectCannotJudge("app-fails", "-- " + example("tp8") + " --no-such-option",
                      "exited with code 1");
    expectCannotJudge("app-missing", "-- /nonexistent/app", "/nonexistent/app");
    const std::string garbage = base + "/garbage.trace";
    std::ofstream(garbage) << "not a trace";
    expectCannotJudge("trace-garbage", "--trace " + garbage, garbage);
    expectCannotJudge("trace-missing", "--trace " + base + "/none.trace", "no such trace file");
    // Frame 0 of tp8 ends at GLFW's first swap, before anything is drawn.
    const CaptureRun clean = capture(base + "/for-frames", "--state-only -- " + example("tp8"));
    ASSERT_EQ(clean.code, 0) << clean.err;
    expectCannotJudge("frame-without-draw", "--frame 0 --trace " + base + "/for-frames/app.trace",
                      "frame 0 has no draw call");
    expectCannotJudge("frame-out-of-range", "--frame 99 --trace " + base + "/for-frames/app.trace",
                      "--frame 99");
    // A sphere whose vertex shader takes its normals from the positions: plumb cannot rebuild
    // a mesh without normals, so no shader is judged, and the state alone does not pass it.
    std::string vert = slurp(std::string(PLUMB_SOURCE_DIR) + "/examples/course/pbr_lighting.vert");
    for (const std::string &from : {std::string("layout (location = 1) in vec3 aNormal;\n"),
                                    std::string("normalMatrix * aNormal")}) {
        const size_t at = vert.find(from);
        ASSERT_NE(at, std::string::npos) << "examples/course/pbr_lighting.vert lacks " << from;
        vert.replace(at, from.size(), from[0] == 'l' ? "" : "normalMatrix * aPos");
    }
    const std::string noNormals = base + "/normals_from_positions.vert";
    std::ofstream(noNormals) << vert;
    expectCannotJudge("no-draw-rebuilt", "-- " + example("tp9") + " --grid 2 --vert " + noNormals,
                      "no shader was judged");
}

}  // namespace
}  // namespace plumb
