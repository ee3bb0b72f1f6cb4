// The vertex stage on its own (issue 13 item 2; docs/DIAGNOSIS.md "The vertex stage").
//  - VertexCapture.*: transform feedback of a vertex shader (plain outputs and a block's
//    members) returns what glm computes from the same vertices and uniforms; what the
//    fragment stage does not read is not captured, what cannot be captured is listed.
//  - VertexStage.*: every reference program's vertex stage equals the reference's forms, with
//    no finding; each wrong form of gl_Position and of the varyings, written here as a user
//    would, is named by its catalogue id, and the consistent view-space program (lights
//    brought to view space in the fragment shader) and LearnOpenGL's tangent-space program
//    are not.
//  - VertexEdit.*: the assignment an edit targets is found by its tokens (a plain varying, a
//    block's member; not `+=`, `==` or another struct's member), the last first, with the
//    uniforms it needs declared after #version only when the file does not name them.
//  - VertexFixCli.*: `plumb diagnose --json --sarif` on a program with a vertex-stage bug
//    gives the line (found here by searching the file), an edit verified by diagnosing the
//    edited copy, the same line in SARIF 2.1.0, and leaves the user's file as it was.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <glm/gtc/matrix_transform.hpp>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <sstream>

#include "diagnose/glsl_edit.h"
#include "diagnose/vertex_stage.h"
#include "gl_util.h"
#include "raster/raster_renderer.h"
#include "raster/vertex_capture.h"
#include "test_util.h"

namespace plumb {
namespace {

namespace fs = std::filesystem;
using test::gl;

std::string writeText(const std::string &path, const std::string &text) {
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

std::string caseDir(const std::string &name) {
    return test::outputDir("vertex_stage/" + name);
}

double relativeDifference(const std::vector<float> &a, const std::vector<float> &b) {
    double d = 0, n = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        d += double(a[i] - b[i]) * double(a[i] - b[i]);
        n += double(b[i]) * double(b[i]);
    }
    return std::sqrt(d / std::max(n, 1e-30));
}

TEST(VertexCapture, RecordsWhatTheShaderComputes) {
    const std::string dir = caseDir("capture");
    const std::string vert = writeText(dir + "/c.vert", R"(#version 410 core
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec4 aTangent;
layout(location = 3) in vec2 aUv;
uniform mat4 model, view, projection;
uniform mat3 normalMatrix;
out vec3 worldNormal;
out vec3 unread;
flat out int objectIndex;
out Block { vec2 uv; float handedness; } vs;
void main() {
    worldNormal = normalMatrix * aNormal;
    unread = aPos;
    objectIndex = 3;
    vs.uv = aUv * 2.0;
    vs.handedness = aTangent.w;
    gl_Position = projection * view * model * vec4(aPos, 1.0);
}
)");
    const std::string frag = writeText(dir + "/c.frag", R"(#version 410 core
in vec3 worldNormal;
in vec3 unread;
flat in int objectIndex;
in Block { vec2 uv; float handedness; } fs;
layout(location = 0) out vec4 color;
void main() { color = vec4(worldNormal + vec3(fs.uv, fs.handedness) + float(objectIndex), 1.0); }
)");
    std::vector<CaptureVertex> vertices(5);
    for (size_t i = 0; i < vertices.size(); ++i) {
        const float t = float(i);
        vertices[i].position = glm::vec3(0.1f * t, 1.f - 0.3f * t, 0.2f + 0.05f * t * t);
        vertices[i].normal = glm::normalize(glm::vec3(1.f, t, 2.f));
        vertices[i].tangent = glm::vec4(0.f, 0.f, 1.f, i % 2 ? -1.f : 1.f);
        vertices[i].uv = glm::vec2(0.25f * t, 1.f - 0.2f * t);
    }
    CaptureUniforms u;
    u.model = glm::translate(glm::mat4(1.f), glm::vec3(1.f, 2.f, 3.f)) *
              glm::scale(glm::mat4(1.f), glm::vec3(2.f, 1.f, 0.5f));
    u.normalMatrix = glm::transpose(glm::inverse(glm::mat3(u.model)));
    u.view = glm::lookAt(glm::vec3(4.f, 3.f, 5.f), glm::vec3(0.f), glm::vec3(0.f, 1.f, 0.f));
    u.projection = glm::perspective(0.8f, 1.5f, 0.1f, 20.f);
    const VertexCapture c = captureVertexStage(gl(), vert, frag, {}, vertices, u);

    ASSERT_EQ(c.position.size(), vertices.size());
    std::vector<float> position, expected;
    for (size_t i = 0; i < vertices.size(); ++i) {
        const glm::vec4 p = u.projection * u.view * u.model * glm::vec4(vertices[i].position, 1.f);
        for (int k = 0; k < 4; ++k) position.push_back(c.position[i][k]), expected.push_back(p[k]);
    }
    EXPECT_LT(relativeDifference(position, expected), 1e-6) << "gl_Position";

    // The fragment stage's order: the block's members by "Block.member"; `unread` is not read.
    std::vector<std::string> names;
    for (const CapturedVarying &v : c.varyings) names.push_back(v.name);
    ASSERT_EQ(names.size(), 3u) << testing::PrintToString(names);
    for (const CapturedVarying &v : c.varyings) {
        std::vector<float> want;
        for (const CaptureVertex &x : vertices) {
            if (v.name == "worldNormal") {
                const glm::vec3 n = u.normalMatrix * x.normal;
                want.insert(want.end(), {n.x, n.y, n.z});
            } else if (v.name == "Block.uv") {
                want.insert(want.end(), {2.f * x.uv.x, 2.f * x.uv.y});
            } else if (v.name == "Block.handedness") {
                want.push_back(x.tangent.w);
            } else {
                ADD_FAILURE() << "captured " << v.name << ", which the fragment stage reads not";
            }
        }
        ASSERT_EQ(v.values.size(), want.size()) << v.name;
        EXPECT_LT(relativeDifference(v.values, want), 1e-6) << v.name;
    }
    ASSERT_EQ(c.notCaptured.size(), 1u) << testing::PrintToString(c.notCaptured);
    EXPECT_NE(c.notCaptured[0].find("objectIndex"), std::string::npos) << c.notCaptured[0];
}

TEST(VertexStage, ReferenceProgramsHaveNoFinding) {
    for (const std::string &shader : rasterShaderNames()) {
        if (!rasterShaderDrawsObjects(shader)) continue;
        RasterOptions o;
        o.shader = shader;
        const VertexStage v = judgeVertexStage(gl(), o);
        ASSERT_TRUE(v.judged) << shader << ": " << v.note;
        EXPECT_FALSE(v.positionWrong) << shader << ": gl_Position = " << v.position;
        EXPECT_EQ(v.position, "projection * view * model * position") << shader;
        EXPECT_TRUE(v.findings.empty())
            << shader << ": " << (v.findings.empty() ? "" : v.findings[0].id);
        for (const std::string &s : v.varyings)
            EXPECT_EQ(s.find("no form"), std::string::npos) << shader << ": " << s;
    }
}

// A course-style program: the body of main() given, the fragment shader using every varying
// (and `extra`, lines of its own).
struct Program {
    std::string vertBody;
    std::string fragExtra = "";
    std::string fragUse = "vec3(0.0)";
};

VertexStage judge(const std::string &name, const Program &p) {
    const std::string dir = caseDir(name);
    const std::string vert = writeText(dir + "/v.vert", R"(#version 410 core
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec4 aTangent;
layout(location = 3) in vec2 aTexCoords;
uniform mat4 model;
uniform mat4 view;
uniform mat4 projection;
uniform mat3 normalMatrix;
uniform vec3 lightPosition;
uniform vec3 cameraPosition;
out VS_OUT {
    vec3 FragPos;
    vec3 Normal;
    vec4 Tangent;
    vec2 TexCoords;
} vs_out;
void main() {
    vs_out.FragPos = vec3(model * vec4(aPos, 1.0));
    vs_out.Normal = normalMatrix * aNormal;
    vs_out.Tangent = vec4(mat3(model) * aTangent.xyz, aTangent.w);
    vs_out.TexCoords = aTexCoords;
    gl_Position = projection * view * model * vec4(aPos, 1.0);
)" + p.vertBody + "\n}\n");
    const std::string frag = writeText(dir + "/v.frag", R"(#version 410 core
in VS_OUT {
    vec3 FragPos;
    vec3 Normal;
    vec4 Tangent;
    vec2 TexCoords;
} fs_in;
uniform vec3 lightPosition;
uniform vec3 cameraPosition;
)" + p.fragExtra + R"(
layout(location = 0) out vec4 FragColor;
void main() {
    vec3 N = normalize(fs_in.Normal);
    vec3 L = normalize(lightPosition - fs_in.FragPos);
    vec3 V = normalize(cameraPosition - fs_in.FragPos);
    float d = max(dot(N, L), 0.0) + pow(max(dot(N, normalize(L + V)), 0.0), 32.0);
    FragColor = vec4(vec3(d) * fs_in.Tangent.w + vec3(fs_in.TexCoords, 0.0) + )" +
                                                            p.fragUse + R"(, 1.0);
}
)");
    RasterOptions o;
    o.vertPath = vert;
    o.fragPath = frag;
    return judgeVertexStage(gl(), o);
}

std::string ids(const VertexStage &v) {
    std::string s;
    for (const Finding &f : v.findings) s += f.id + " [" + f.detail + "] ";
    return s.empty() ? "no finding" : s;
}

TEST(VertexStage, TheCourseProgramHasNoFinding) {
    const VertexStage v = judge("clean", {""});
    EXPECT_FALSE(v.positionWrong) << v.position;
    EXPECT_TRUE(v.findings.empty()) << ids(v);
}

TEST(VertexStage, EachWrongFormIsNamed) {
    struct Case {
        const char *name, *body, *id;
        bool positionWrong;
    };
    const Case cases[] = {
        {"no_model", "gl_Position = projection * view * vec4(aPos, 1.0);", "model-matrix-missing",
         true},
        {"no_view", "gl_Position = projection * model * vec4(aPos, 1.0);",
         "view-projection-missing", true},
        {"no_projection", "gl_Position = view * model * vec4(aPos, 1.0);",
         "view-projection-missing", true},
        {"none", "gl_Position = vec4(aPos, 1.0);", "view-projection-missing", true},
        {"fragpos_object", "vs_out.FragPos = aPos;", "model-matrix-missing", false},
        {"fragpos_view", "vs_out.FragPos = vec3(view * model * vec4(aPos, 1.0));",
         "view-space-mixed", false},
        {"normal_raw", "vs_out.Normal = aNormal;", "normal-matrix-missing", false},
        {"normal_model3", "vs_out.Normal = mat3(model) * aNormal;", "normal-matrix-missing", false},
        {"normal_view", "vs_out.Normal = mat3(view) * normalMatrix * aNormal;",
         "normal-matrix-missing", false},
        {"tangent_raw", "vs_out.Tangent = aTangent;", "normal-matrix-missing", false},
        {"tangent_w_dropped", "vs_out.Tangent = vec4(mat3(model) * aTangent.xyz, 1.0);",
         "tangent-handedness-ignored", false},
        {"uv_flipped", "vs_out.TexCoords = vec2(aTexCoords.x, 1.0 - aTexCoords.y);", "uv-v-flipped",
         false},
    };
    for (const Case &c : cases) {
        const VertexStage v = judge(c.name, {c.body});
        EXPECT_EQ(v.positionWrong, c.positionWrong) << c.name << ": gl_Position = " << v.position;
        ASSERT_FALSE(v.findings.empty()) << c.name << ": expected " << c.id << ", saw no finding";
        EXPECT_EQ(v.findings[0].id, c.id) << c.name << ": " << ids(v);
        EXPECT_TRUE(v.findings[0].vertexStage) << c.name;
        EXPECT_FALSE(v.findings[0].evidence.empty()) << c.name;
    }
}

// View-space lighting done consistently: the position and normal in view space, the light
// brought there by the fragment shader (it reads `view`). No space is mixed.
TEST(VertexStage, ConsistentViewSpaceLightingIsNotMixed) {
    Program p;
    p.vertBody =
        "vs_out.FragPos = vec3(view * model * vec4(aPos, 1.0));\n"
        "vs_out.Normal = mat3(view) * normalMatrix * aNormal;";
    p.fragExtra = "uniform mat4 view;";
    p.fragUse = "vec3(view * vec4(lightPosition, 1.0))";
    const VertexStage v = judge("view_space", p);
    EXPECT_TRUE(v.findings.empty()) << ids(v);
}

// LearnOpenGL "Normal Mapping", second method: the light brought to tangent space in the
// vertex shader with transpose(TBN) is right; with TBN itself it is tbn-transposed.
TEST(VertexStage, TangentSpaceLightIsJudgedByItsMatrix) {
    for (const bool transposed : {true, false}) {
        const std::string dir = caseDir(transposed ? "tangent_space_right" : "tangent_space_wrong");
        const std::string vert = writeText(
            dir + "/v.vert", std::string(R"(#version 410 core
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec4 aTangent;
uniform mat4 model, view, projection;
uniform mat3 normalMatrix;
uniform vec3 lightPosition;
out vec3 TangentLightPos;
void main() {
    gl_Position = projection * view * model * vec4(aPos, 1.0);
    vec3 T = normalize(mat3(model) * aTangent.xyz);
    vec3 N = normalize(normalMatrix * aNormal);
    T = normalize(T - dot(T, N) * N);
    vec3 B = cross(N, T) * aTangent.w;
)") +
                                 (transposed ? "    mat3 TBN = transpose(mat3(T, B, N));\n"
                                             : "    mat3 TBN = mat3(T, B, N);\n") +
                                 "    TangentLightPos = TBN * lightPosition;\n}\n");
        const std::string frag = writeText(dir + "/v.frag", R"(#version 410 core
in vec3 TangentLightPos;
layout(location = 0) out vec4 FragColor;
void main() { FragColor = vec4(normalize(TangentLightPos), 1.0); }
)");
        RasterOptions o;
        o.vertPath = vert;
        o.fragPath = frag;
        const VertexStage v = judgeVertexStage(gl(), o);
        if (transposed) {
            EXPECT_TRUE(v.findings.empty()) << ids(v);
        } else {
            ASSERT_FALSE(v.findings.empty()) << "TBN * lightPosition: expected tbn-transposed";
            EXPECT_EQ(v.findings[0].id, "tbn-transposed") << ids(v);
        }
    }
}

TEST(VertexEdit, FindsTheAssignmentByItsTokens) {
    const std::string source =
        "#version 410 core\n"
        "out VS_OUT { vec3 Normal; } vs_out;\n"
        "out vec3 other;\n"
        "void main() {\n"
        "    vs_out.Normal = aNormal;\n"
        "    other = vec3(vs_out.Normal == vec3(0.0));\n"
        "    vs_out.Normal += vec3(0.0);\n"
        "    vs_out.Normal =\n"
        "        mat3(model) * aNormal;\n"
        "    s.Normal = aNormal;\n"
        "}\n";
    VertexStage::Edit e{"Normal", "normalMatrix * aNormal", {"uniform mat3 normalMatrix;"}};
    const std::vector<AppliedEdit> edits = applyVertexEdit(source, e);
    // The last first: `s.Normal` (line 10: the tokens cannot tell a block instance from another
    // struct, so it is a candidate too, which the verification rejects), the assignment over
    // two lines (8), then line 5; `==` and `+=` are not assignments.
    ASSERT_GE(edits.size(), 2u);
    EXPECT_EQ(edits[0].line, 10) << edits[0].text;
    EXPECT_EQ(edits[1].line, 8) << edits[1].text;
    EXPECT_EQ(edits[1].text, "vs_out.Normal = mat3(model) * aNormal;");
    EXPECT_EQ(edits[1].replacement, "vs_out.Normal = normalMatrix * aNormal;");
    EXPECT_EQ(edits[1].column, 5);
    ASSERT_EQ(edits.size(), 3u);
    EXPECT_EQ(edits[2].line, 5);
    // The declaration after #version, the rest of the file as it was around the edit.
    EXPECT_EQ(edits[2].editedSource.find("#version 410 core\nuniform mat3 normalMatrix;\n"), 0u)
        << edits[2].editedSource;
    EXPECT_NE(edits[2].editedSource.find("vs_out.Normal = normalMatrix * aNormal;\n    other"),
              std::string::npos)
        << edits[2].editedSource;
    // A name the file has is not declared again; "$" is the old right-hand side.
    VertexStage::Edit negate{"other", "-($)", {"uniform vec3 other;"}};
    const std::vector<AppliedEdit> n = applyVertexEdit(source, negate);
    ASSERT_EQ(n.size(), 1u);
    EXPECT_EQ(n[0].replacement, "other = -(vec3(vs_out.Normal == vec3(0.0)));");
    EXPECT_EQ(n[0].editedSource.find("uniform vec3 other;"), std::string::npos);
    EXPECT_TRUE(applyVertexEdit(source, {"", "x", {}}).empty());
}

// constantValue reads constant scalar expressions as GLSL writes them, and nothing else;
// replaceCalls rewrites whole calls ("$") and their arguments ("$0", "$1"), from the end.
TEST(GlslEdit, ConstantsAndCallReplacement) {
    auto value = [](const std::string &e) { return constantValue(e).value_or(-999.0); };
    EXPECT_DOUBLE_EQ(value("vec3(1.0 / 2.2)"), 1.0 / 2.2);
    EXPECT_DOUBLE_EQ(value("2.2f"), 2.2);
    EXPECT_DOUBLE_EQ(value("-(1.0 + 1.0) * 0.5"), -1.0);
    EXPECT_DOUBLE_EQ(value("vec4(0.5, 0.5, 0.5, 0.5)"), 0.5);
    EXPECT_DOUBLE_EQ(value("float(1) / 4.0 - 0.25 * 2.0"), -0.25);
    for (const char *e : {"vec3(1.0, 2.0, 1.0)", "gamma", "1.0 / gamma", "pow(2.0, 1.0)",
                          "1.0 / 0.0", "(1.0", "1.0 2.0", ""})
        EXPECT_FALSE(constantValue(e).has_value()) << e;

    const std::string source =
        "vec3 c = pow(texture(albedo, uv).rgb, vec3(2.2));\n"
        "vec3 o = pow(c, vec3(1.0 / 2.2)) + pow(c, vec3(0.5));\n";
    const std::vector<CallSite> pows = findCalls(source, "pow");
    ASSERT_EQ(pows.size(), 3u);
    EXPECT_EQ(argumentText(source, pows[0], 0), "texture(albedo, uv).rgb");
    EXPECT_EQ(argumentText(source, pows[2], 1), "vec3(0.5)");
    const AppliedEdit first = replaceCalls(source, {pows[0]}, "$0");
    EXPECT_EQ(first.line, 1);
    EXPECT_EQ(first.text, "pow(texture(albedo, uv).rgb, vec3(2.2))");
    EXPECT_EQ(first.replacement, "texture(albedo, uv).rgb");
    EXPECT_EQ(first.editedSource.substr(0, first.editedSource.find('\n')),
              "vec3 c = texture(albedo, uv).rgb;");
    // Two calls on one line, given in any order, each rewritten from its own text.
    const AppliedEdit both = replaceCalls(source, {pows[2], pows[1]}, "f($, $1)");
    EXPECT_EQ(both.line, 2);
    EXPECT_NE(both.editedSource.find("vec3 o = f(pow(c, vec3(1.0 / 2.2)), vec3(1.0 / 2.2)) + "
                                     "f(pow(c, vec3(0.5)), vec3(0.5));"),
              std::string::npos)
        << both.editedSource;
}

int runPlumb(const std::string &args, const std::string &dir) {
    const int status = std::system(
        (std::string(PLUMB_EXE) + " " + args + " >" + dir + "/out.txt 2>" + dir + "/err.txt")
            .c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

std::string readFile(const std::string &path) {
    std::stringstream s;
    s << std::ifstream(path).rdbuf();
    return s.str();
}

// The 1-based line of the first line of `text` that contains `needle`.
int lineOf(const std::string &text, const std::string &needle) {
    std::istringstream in(text);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n)
        if (line.find(needle) != std::string::npos) return n;
    return 0;
}

// A course program (LearnOpenGL's lighting chapter, written as a student would): its vertex
// shader passes the normal on untransformed (normal-matrix-missing); the tests below plant
// or fix one thing each.
const char *kCourseVert = R"(#version 410 core
layout(location = 0) in vec3 aPos;
layout(location = 1) in vec3 aNormal;
layout(location = 3) in vec2 aTexCoords;

uniform mat4 model;
uniform mat4 view;
uniform mat4 projection;

out vec3 FragPos;
out vec3 Normal;
out vec2 TexCoords;

void main() {
    FragPos = vec3(model * vec4(aPos, 1.0));
    Normal = aNormal;
    TexCoords = aTexCoords;
    gl_Position = projection * view * vec4(FragPos, 1.0);
}
)";

const char *kCourseFrag = R"(#version 410 core
in vec3 FragPos;
in vec3 Normal;
in vec2 TexCoords;
uniform vec3 lightPosition;
uniform vec3 lightColor;
uniform vec3 cameraPosition;
uniform vec4 baseColorFactor;
uniform float ambientStrength;
uniform float specularStrength;
uniform float shininess;
layout(location = 0) out vec4 FragColor;
void main() {
    vec3 n = normalize(Normal);
    vec3 toLight = lightPosition - FragPos;
    float d2 = dot(toLight, toLight);
    vec3 l = toLight / sqrt(d2);
    vec3 v = normalize(cameraPosition - FragPos);
    vec3 h = normalize(l + v);
    vec3 E = lightColor / d2;
    vec3 albedo = baseColorFactor.rgb;
    vec3 c = albedo * (ambientStrength + max(dot(n, l), 0.0) * E) +
             specularStrength * pow(max(dot(n, h), 0.0), shininess) * E;
    FragColor = vec4(c, 1.0);
}
)";

TEST(VertexFixCli, LocatesAndVerifiesTheEdit) {
    const std::string dir = caseDir("fix_cli");
    const std::string vertText = kCourseVert;
    const std::string vert = writeText(dir + "/course.vert", vertText);
    const std::string frag = writeText(dir + "/course.frag", kCourseFrag);

    const std::string json = dir + "/d.json", sarif = dir + "/d.sarif";
    const int code = runPlumb("diagnose " + std::string(PLUMB_SOURCE_DIR) +
                                  "/scenes/diagnose/lights.json --vert " + vert + " --frag " +
                                  frag + " --width 48 -q --no-cache -o " + dir + "/report --json " +
                                  json + " --sarif " + sarif,
                              dir);
    EXPECT_EQ(code, 1) << readFile(dir + "/err.txt") << readFile(dir + "/out.txt");
    EXPECT_EQ(readFile(vert), vertText) << "the user's file was written";
    const nlohmann::json d = nlohmann::json::parse(readFile(json));
    ASSERT_FALSE(d["findings"].empty()) << readFile(dir + "/out.txt");
    const nlohmann::json &f = d["findings"][0];
    EXPECT_EQ(f["id"], "normal-matrix-missing") << f.dump(2);
    EXPECT_EQ(f["measuredOn"], "vertex stage");
    ASSERT_TRUE(f["location"].is_object()) << f.dump(2);
    EXPECT_EQ(f["location"]["line"], lineOf(vertText, "Normal = aNormal")) << f.dump(2);
    EXPECT_EQ(f["location"]["text"], "Normal = aNormal;");
    ASSERT_TRUE(f["fix"].is_object()) << f.dump(2);
    EXPECT_TRUE(f["fix"]["verified"].get<bool>()) << f.dump(2);
    EXPECT_TRUE(f["fix"]["matches"].get<bool>()) << f.dump(2);
    EXPECT_LT(f["fix"]["errorAfter"].get<double>(), d["budget"].get<double>()) << f.dump(2);
    EXPECT_NE(readFile(dir + "/out.txt")
                  .find("Fix: line " + std::to_string(lineOf(vertText, "Normal = aNormal"))),
              std::string::npos)
        << readFile(dir + "/out.txt");

    const nlohmann::json s = nlohmann::json::parse(readFile(sarif));
    EXPECT_EQ(s["version"], "2.1.0");
    const nlohmann::json &r = s["runs"][0]["results"][0];
    EXPECT_EQ(r["ruleId"], "normal-matrix-missing");
    const nlohmann::json &region = r["locations"][0]["physicalLocation"]["region"];
    EXPECT_EQ(region["startLine"], lineOf(vertText, "Normal = aNormal")) << r.dump(2);
    EXPECT_EQ(r["locations"][0]["physicalLocation"]["artifactLocation"]["uri"], vert);
    EXPECT_EQ(r["fixes"][0]["artifactChanges"][0]["replacements"][0]["insertedContent"]["text"],
              f["fix"]["replacement"]);
}

// An image finding located in the fragment shader by its constant: the pow() that encodes
// once too often (1 / 2.2), not the decoy square root beside it, and the edit verified.
TEST(FragmentFixCli, GammaEncodedTwiceIsLocatedAndVerified) {
    const std::string dir = caseDir("fix_cli_gamma");
    // The normal transformed (the vertex stage right), the output encoded with a pow(), and
    // a decoy pow() of exponent 0.5 (a square root) in the highlight.
    auto replaced = [](std::string text, const std::string &from, const std::string &to) {
        const size_t at = text.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return at == std::string::npos ? text : text.replace(at, from.size(), to);
    };
    const std::string vert = writeText(
        dir + "/course.vert", replaced(kCourseVert, "Normal = aNormal;",
                                       "Normal = mat3(transpose(inverse(model))) * aNormal;"));
    const std::string fragText =
        replaced(replaced(kCourseFrag, "FragColor = vec4(c, 1.0);",
                          "FragColor = vec4(pow(c, vec3(1.0 / 2.2)), 1.0);"),
                 "pow(max(dot(n, h), 0.0), shininess)",
                 "pow(pow(max(dot(n, h), 0.0), 0.5), 2.0 * shininess)");
    const std::string frag = writeText(dir + "/course.frag", fragText);
    const std::string json = dir + "/d.json";
    const int code = runPlumb("diagnose " + std::string(PLUMB_SOURCE_DIR) +
                                  "/scenes/diagnose/lights.json --vert " + vert + " --frag " +
                                  frag + " --output-encoding linear --width 48 -q --no-cache -o " +
                                  dir + "/report --json " + json,
                              dir);
    EXPECT_EQ(code, 1) << readFile(dir + "/err.txt") << readFile(dir + "/out.txt");
    EXPECT_EQ(readFile(frag), fragText) << "the user's file was written";
    const nlohmann::json d = nlohmann::json::parse(readFile(json));
    ASSERT_FALSE(d["findings"].empty()) << readFile(dir + "/out.txt");
    const nlohmann::json &f = d["findings"][0];
    EXPECT_EQ(f["id"], "double-gamma") << f.dump(2);
    ASSERT_TRUE(f["location"].is_object()) << f.dump(2);
    EXPECT_EQ(f["location"]["line"], lineOf(fragText, "FragColor = vec4(pow(")) << f.dump(2);
    EXPECT_EQ(f["location"]["text"], "pow(c, vec3(1.0 / 2.2))");
    ASSERT_TRUE(f["fix"].is_object()) << f.dump(2);
    EXPECT_EQ(f["fix"]["replacement"], "c");
    EXPECT_TRUE(f["fix"]["verified"].get<bool>()) << f.dump(2);
    EXPECT_TRUE(f["fix"]["matches"].get<bool>()) << f.dump(2);
}

// A swap in the bindings file, not in the GLSL: the course's Blinn-Phong program (written
// outside plumb, tests/data/variants/phong) with its colour and normal samplers given to each
// other's contract names. The file's own names say so ("colorTexture": "u_normalMap"), so the
// edit is there, both entries, and verified; the user's file is not written.
TEST(FragmentFixCli, SwappedBindingsAreFixedInTheBindingsFile) {
    const std::string dir = caseDir("fix_cli_bindings");
    const std::string v = std::string(PLUMB_SOURCE_DIR) + "/tests/data/variants/phong";
    std::string text = readFile(v + "/phong_bindings.json");
    const size_t colour = text.find("\"colorTexture\": \"u_diffuseMap\"");
    const size_t normal = text.find("\"normalTexture\": \"u_normalMap\"");
    ASSERT_NE(colour, std::string::npos) << text;
    ASSERT_NE(normal, std::string::npos) << text;
    text.replace(normal, 30, "\"normalTexture\": \"u_diffuseMap\"");
    text.replace(colour, 30, "\"colorTexture\": \"u_normalMap\"");
    const std::string bindings = writeText(dir + "/bindings.json", text);
    const std::string json = dir + "/d.json";
    const int code = runPlumb("diagnose " + std::string(PLUMB_SOURCE_DIR) +
                                  "/scenes/diagnose/tangent.json --vert " + v +
                                  "/phong.vert --frag " + v + "/phong.frag --bindings " + bindings +
                                  " --output-encoding gamma2.2 --width 48 -q --no-cache -o " + dir +
                                  "/report --json " + json,
                              dir);
    EXPECT_EQ(code, 1) << readFile(dir + "/err.txt") << readFile(dir + "/out.txt");
    EXPECT_EQ(readFile(bindings), text) << "the user's file was written";
    const nlohmann::json d = nlohmann::json::parse(readFile(json));
    ASSERT_FALSE(d["findings"].empty()) << readFile(dir + "/out.txt");
    const nlohmann::json &f = d["findings"][0];
    EXPECT_EQ(f["id"], "texture-units-swapped") << f.dump(2);
    ASSERT_TRUE(f["location"].is_object()) << f.dump(2);
    EXPECT_EQ(f["location"]["file"], bindings) << f.dump(2);
    EXPECT_EQ(f["location"]["line"], lineOf(text, "\"colorTexture\"")) << f.dump(2);
    EXPECT_EQ(f["location"]["text"], "\"colorTexture\": \"u_normalMap\"");
    ASSERT_TRUE(f["fix"].is_object()) << f.dump(2);
    EXPECT_EQ(f["fix"]["replacement"], "\"colorTexture\": \"u_diffuseMap\"");
    EXPECT_EQ(f["fix"]["together"], "`\"normalTexture\": \"u_normalMap\"`");
    EXPECT_TRUE(f["fix"]["verified"].get<bool>()) << f.dump(2);
    EXPECT_TRUE(f["fix"]["matches"].get<bool>()) << f.dump(2);
}

// The sampler names a course or an engine gives, read for the role they say they hold.
TEST(GlslEdit, SamplerNamesSayTheirRole) {
    using R = TextureRole;
    const std::vector<std::pair<std::string, std::optional<R>>> cases = {
        {"uAlbedoTex", R::BaseColor},
        {"texture_diffuse1", R::BaseColor},
        {"u_BaseColorSampler", R::BaseColor},
        {"texture_couleur", R::BaseColor},
        {"u_normalMap", R::Normal},
        {"texture_normale", R::Normal},
        {"uMetalRoughTex", R::MetallicRoughness},
        {"ormMap", R::MetallicRoughness},
        {"uAOTex", R::Occlusion},
        {"u_OcclusionSampler", R::Occlusion},
        {"emissiveTexture", R::Emissive},
        {"uGlowMap", R::Emissive},
        {"tex0", std::nullopt},
        {"uAlbedoNormal", std::nullopt},
        {"aoTexture", R::Occlusion},
        {"radioTex", std::nullopt}};
    for (const auto &[name, role] : cases) EXPECT_EQ(roleNamedBy(name), role) << name;
}

// Bad input: an unwritable --sarif path is refused before any work, with one line naming it,
// and nothing is written.
TEST(VertexFixCli, UnwritableSarifPathIsRefused) {
    const std::string dir = caseDir("sarif_unwritable");
    fs::remove_all(dir + "/report");
    const int code =
        runPlumb("diagnose " + std::string(PLUMB_SOURCE_DIR) +
                     "/scenes/diagnose/lights.json --shader pbr-ibl --width 32 -q -o " + dir +
                     "/report --sarif /dev/null/plumb.sarif",
                 dir);
    const std::string err = readFile(dir + "/err.txt");
    EXPECT_EQ(code, 2) << err;
    EXPECT_NE(err.find("/dev/null/plumb.sarif"), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_FALSE(fs::exists(dir + "/report")) << "a report was written";
}

}  // namespace
}  // namespace plumb
