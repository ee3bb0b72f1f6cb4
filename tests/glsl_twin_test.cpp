// Term-level twin tests (issue 12, section 5): every GLSL function of materials/ against
// its C++ twin, evaluated at exactly the same float inputs.
//
// The whole-image tests (raster_test.cpp) hold the twins together only on average (a mean
// bound, once 2e-3, now a few 1e-6): a 0.5% drift planted in one GLSL term passed the old
// bound. Here each function
// is evaluated alone on a grid of inputs (grazing angles, roughness at 0, at the delta
// threshold and at 1, metallic 0, 1 and between, both profiles, both light kinds): a
// fragment shader reads its point's inputs from an RGBA32F texture with texelFetch (no
// filtering, no conversion: the shader sees the very floats the C++ side is called with),
// calls the GLSL function and writes its result into RGBA32F colour attachments, one grid
// point per pixel (float targets are not clamped). The C++ twin is then called on the
// same floats and every output is compared:
//     error = |seen (GL) - expected (C++)| / max(|expected|, floor).
//
// Bounds. Both sides run the same float operations in the same order. GLSL 4.10 section
// 4.7.1 ("Range and Precision") makes + - * correctly rounded, as in C++, so those agree
// exactly; what may differ is
//   - a / b and 1.0 / b: 2.5 ULP;
//   - inversesqrt: 2 ULP; sqrt: inherited from 1.0 / inversesqrt, 4.5 ULP; normalize,
//     like every builtin defined by an equation, inherits the errors of its equation;
//   - exp2(x): (3 + 2|x|) ULP; log2: 3 ULP, or 2^-21 absolute inside [0.5, 2]; pow(x, y):
//     inherited from exp2(y log2(x)) (so up to ~1e-5 relative: see Spec_BlinnPhong);
//   - the trigonometric functions: undefined precision (see spotAttenuation);
//   - denormals may be flushed to 0 (hence a floor of 1e-30 on every comparison);
//   - without `precise` (GLSL 4.10, "The precise Qualifier") a compiler may contract
//     a * b + c into one fma and reassociate: about 1 ULP per site where no cancellation
//     follows.
// Each function's bound is the sum of its allowances, in ULP (1 ULP <= 2^-23 of the
// value), stated where its test is. Where an output is a difference of larger terms
// (1 - F, a unit vector's components, the spot cone's falloff) its floor is the size of
// those terms: the error there is absolute on that scale, which is what the allowances
// bound.
//
// A planted 0.1% drift (a GLSL function's result times 1.001) must fail its test: every
// bound is under 1e-4 (most under 4e-6) wherever the values are above the floor, except
// the spot cone's falloff near its 0.001 guard, and each grid has points above the floor
// (for the cone: the points inside the inner cone, where the falloff is exactly 1).
//
// The kernels (the course levels' shade* functions, at the end) are twins too: each is
// called on both sides with the same ShadingPoint, view and lights (the renderer's own
// upload); their bounds are the sums of the budgets of the terms they compose (below),
// and a 1.001x planted on the C++ side fails each of them (checked when they were
// written).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "chi2.h"  // Pcg32
#include "gl_util.h"
#include "materials/blinn_phong.h"
#include "materials/brdf.h"
#include "materials/fresnel.h"
#include "materials/ggx.h"
#include "materials/half_vector.h"
#include "materials/lambert.h"
#include "materials/lights.h"
#include "materials/mirror.h"
#include "materials/normal_map.h"
#include "materials/pbr_direct.h"
#include "materials/pbr_ibl.h"
#include "materials/phong_normalmap.h"
#include "materials/punctual_light.h"
#include "materials/shading_point.h"
#include "materials/unlit_texture.h"
#include "raster/gl_errors.h"
#include "raster/gl_program.h"
#include "raster/raster_renderer.h"
#include "scene/frame_inputs.h"
#include "test_util.h"

namespace plumb {
namespace {

using test::gl;
using test::Pcg32;

// ---- The harness ----------------------------------------------------------------------

constexpr int kMaxInputs = 24;   // floats per grid point: six RGBA32F texels
constexpr int kMaxOutputs = 16;  // floats per grid point: four RGBA32F colour attachments
constexpr int kGridWidth = 128;  // grid points per row of the render target

// One ULP of a normal float is at most 2^-23 of its value.
constexpr double kUlp = 1.0 / 8388608.0;
constexpr double ulps(double n) {
    return n * kUlp;
}
// Below this an expected value counts as 0: GLSL may flush denormals (GLSL 4.10 section
// 4.7.1), and a flushed 1e-38 then costs 1e-8 of error, not 100%.
constexpr double kTinyFloor = 1e-30;

// One grid point: the inputs x[0..] that both twins are called with.
using Point = std::array<float, kMaxInputs>;

struct Tolerance {
    double bound = 0;           // the largest error allowed
    double floor = kTinyFloor;  // error = |seen - expected| / max(|expected|, floor),
                                // never below kTinyFloor
};
// The tolerance of output `output` at a point (most functions: one for all).
using ToleranceAt = std::function<Tolerance(const float *x, int output)>;

ToleranceAt everywhere(double bound, double floor = kTinyFloor) {
    return [=](const float *, int) { return Tolerance{bound, floor}; };
}

// A GLSL function and its C++ twin. `glsl` and `cpp` read the point's inputs x[i] and
// write its outputs y[i] (GLSL: globals float x[], y[]; vec3At(i) reads x[i..i+2],
// put(i, v) writes y[i..i+2]; C++: the same with x, y passed), so that the two read
// alike.
struct Twin {
    std::string function;                // in messages: "D_GGX (ggx.glsl)"
    std::vector<std::string> glslFiles;  // the files #included, in order
    std::vector<std::string> inputs;     // names of x[0..], for messages
    std::vector<std::string> outputs;    // names of y[0..]
    std::string glslHelpers;             // GLSL definitions placed before the body
    std::string glsl;                    // GLSL statements
    std::function<void(const float *x, float *y)> cpp;
    ToleranceAt tolerance;
    std::function<void(const GlProgram &)> uniforms;  // uniforms the files read, if any
};

glm::vec3 vec3At(const float *x, int i) {
    return glm::vec3(x[i], x[i + 1], x[i + 2]);
}
void put(float *y, int i, glm::vec3 v) {
    y[i] = v.x;
    y[i + 1] = v.y;
    y[i + 2] = v.z;
}

int slotsOf(const Twin &t) {
    return (int(t.inputs.size()) + 3) / 4;
}
int targetsOf(const Twin &t) {
    return (int(t.outputs.size()) + 3) / 4;
}

// One triangle that covers the viewport (gl_VertexID 0..2): fragment (x, y) is pixel
// (x, y).
// It also writes surface.vert's outputs (unread by the twins: the kernel twins build their
// ShadingPoint from x[], not with makeShadingPoint), so that shading_point.glsl's inputs
// link whatever the driver counts as used.
constexpr const char *kVertexShader = R"(#version 410 core
out vec3 vWorldPos;
out vec3 vNormal;
out vec4 vTangent;
out vec2 vUv;
void main() {
    const vec2 corners[3] = vec2[3](vec2(-1.0, -1.0), vec2(3.0, -1.0), vec2(-1.0, 3.0));
    gl_Position = vec4(corners[gl_VertexID], 0.0, 1.0);
    vWorldPos = vec3(0.0);
    vNormal = vec3(0.0, 0.0, 1.0);
    vTangent = vec4(1.0, 0.0, 0.0, 1.0);
    vUv = vec2(0.0);
}
)";

std::string fragmentShader(const Twin &t) {
    const int slots = slotsOf(t), targets = targetsOf(t);
    std::ostringstream s;
    s << "#version 410 core\n"
      << "// tests/glsl_twin_test.cpp: " << t.function << " at one grid point per pixel.\n";
    for (const std::string &f : t.glslFiles) s << "#include \"" << f << "\"\n";
    s << "uniform sampler2D twinInputs;  // texel (px * " << slots
      << " + j, py) = x[4j..4j+3] of pixel (px, py)\n";
    for (int i = 0; i < targets; ++i)
        s << "layout(location = " << i << ") out vec4 twinOut" << i << ";\n";
    s << "float x[" << slots * 4 << "];\nfloat y[" << targets * 4 << "];\n"
      << "vec3 vec3At(int i) { return vec3(x[i], x[i + 1], x[i + 2]); }\n"
      << "void put(int i, vec3 v) { y[i] = v.x; y[i + 1] = v.y; y[i + 2] = v.z; }\n"
      << t.glslHelpers << "\n"
      << "void twin() {\n"
      << t.glsl << "\n}\n"
      << "void main() {\n"
      << "    ivec2 px = ivec2(gl_FragCoord.xy);\n"
      << "    for (int j = 0; j < " << slots << "; ++j) {\n"
      << "        vec4 v = texelFetch(twinInputs, ivec2(px.x * " << slots << " + j, px.y), 0);\n"
      << "        x[4 * j] = v.x; x[4 * j + 1] = v.y; x[4 * j + 2] = v.z; x[4 * j + 3] = "
         "v.w;\n"
      << "    }\n"
      << "    for (int i = 0; i < " << targets * 4 << "; ++i) y[i] = 0.0;\n"
      << "    twin();\n";
    for (int i = 0; i < targets; ++i)
        s << "    twinOut" << i << " = vec4(y[" << 4 * i << "], y[" << 4 * i + 1 << "], y["
          << 4 * i + 2 << "], y[" << 4 * i + 3 << "]);\n";
    s << "}\n";
    return s.str();
}

// The GL side: outputs.size() floats per point, point-major.
std::vector<float> evaluateGl(const Twin &t, const std::vector<Point> &points) {
    gl();
    // One folder per test: ctest runs tests in parallel processes.
    const std::string dir =
        test::outputDir(std::string("glsl_twin/") +
                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::ofstream(dir + "/twin.vert", std::ios::binary) << kVertexShader;
    std::ofstream(dir + "/twin.frag", std::ios::binary) << fragmentShader(t);
    const GlProgram program(dir + "/twin.vert", dir + "/twin.frag");

    const int n = int(points.size()), slots = slotsOf(t), targets = targetsOf(t);
    const int w = std::min(n, kGridWidth), h = (n + w - 1) / w;
    // Texel (px * slots + j, py) holds x[4j..4j+3] of point py * w + px; the padding of
    // the last row repeats point 0.
    std::vector<float> texels(size_t(w) * size_t(h) * size_t(slots) * 4);
    for (int i = 0; i < w * h; ++i) {
        const Point &p = points[size_t(i < n ? i : 0)];
        std::copy(p.begin(), p.begin() + slots * 4, texels.begin() + size_t(i) * slots * 4);
    }
    GLuint input = 0, fbo = 0, vao = 0;
    GLuint outputs[kMaxOutputs / 4] = {};
    glActiveTexture(GL_TEXTURE0);
    glGenTextures(1, &input);
    glBindTexture(GL_TEXTURE_2D, input);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, w * slots, h, 0, GL_RGBA, GL_FLOAT, texels.data());
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    GLenum buffers[kMaxOutputs / 4];
    glGenTextures(targets, outputs);
    for (int i = 0; i < targets; ++i) {
        glBindTexture(GL_TEXTURE_2D, outputs[i]);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, w, h, 0, GL_RGBA, GL_FLOAT, nullptr);
        buffers[i] = GLenum(GL_COLOR_ATTACHMENT0 + i);
        glFramebufferTexture2D(GL_FRAMEBUFFER, buffers[i], GL_TEXTURE_2D, outputs[i], 0);
    }
    glBindTexture(GL_TEXTURE_2D, input);
    glDrawBuffers(targets, buffers);
    checkFramebufferComplete("the twin harness's targets");
    glViewport(0, 0, w, h);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    glDisable(GL_CULL_FACE);
    glDisable(GL_SCISSOR_TEST);
    program.use();
    program.set("twinInputs", 0);
    if (t.uniforms) t.uniforms(program);
    glGenVertexArrays(1, &vao);  // core profile draws need one, even without attributes
    glBindVertexArray(vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    checkGlErrors("evaluating " + t.function);

    const size_t m = t.outputs.size();
    std::vector<float> out(size_t(n) * m), px(size_t(w) * size_t(h) * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    for (int i = 0; i < targets; ++i) {
        glReadBuffer(buffers[i]);
        glReadPixels(0, 0, w, h, GL_RGBA, GL_FLOAT, px.data());
        for (int p = 0; p < n; ++p)
            for (int c = 0; c < 4 && size_t(4 * i + c) < m; ++c)
                out[size_t(p) * m + size_t(4 * i + c)] = px[size_t(p) * 4 + size_t(c)];
    }
    checkGlErrors("reading back " + t.function);
    glBindVertexArray(0);
    glDeleteVertexArrays(1, &vao);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteFramebuffers(1, &fbo);
    glDeleteTextures(targets, outputs);
    glDeleteTextures(1, &input);
    glUseProgram(0);
    return out;
}

std::string describe(const Twin &t, const Point &p) {
    std::ostringstream s;
    s.precision(9);
    for (size_t i = 0; i < t.inputs.size(); ++i)
        if (!t.inputs[i].empty()) s << (s.tellp() > 0 ? ", " : "") << t.inputs[i] << " = " << p[i];
    return s.str();
}

struct Miss {
    double error = 0, bound = 0;
    size_t point = 0, output = 0;
    float expected = 0, seen = 0;
};

// Evaluates `t` on both sides at every point and fails, naming the function, the points,
// the expected (C++) and seen (GL) values, when an error exceeds its bound. Prints the
// worst error relative to its bound either way (the measurements of the report).
void expectTwins(const Twin &t, const std::vector<Point> &points) {
    ASSERT_FALSE(points.empty());
    ASSERT_LE(t.inputs.size(), size_t(kMaxInputs));
    ASSERT_LE(t.outputs.size(), size_t(kMaxOutputs));
    const std::vector<float> seen = evaluateGl(t, points);
    const size_t m = t.outputs.size();
    std::vector<Miss> misses;
    Miss worst;
    double worstRatio = -1, largest = 0;
    float expected[kMaxOutputs];
    for (size_t p = 0; p < points.size(); ++p) {
        std::fill(expected, expected + kMaxOutputs, 0.f);
        t.cpp(points[p].data(), expected);
        for (size_t o = 0; o < m; ++o) {
            const float e = expected[o], g = seen[p * m + o];
            const Tolerance tol = t.tolerance(points[p].data(), int(o));
            double error;
            if (std::isfinite(e) && std::isfinite(g))
                error = std::abs(double(g) - double(e)) /
                        std::max({std::abs(double(e)), tol.floor, kTinyFloor});
            else  // the same infinity, or both NaN, is agreement
                error = (e == g || (std::isnan(e) && std::isnan(g)))
                            ? 0
                            : std::numeric_limits<double>::infinity();
            const Miss miss{error, tol.bound, p, o, e, g};
            largest = std::max(largest, error);
            const double ratio = error / tol.bound;
            if (ratio > worstRatio) worstRatio = ratio, worst = miss;
            if (!(error <= tol.bound)) misses.push_back(miss);
        }
    }
    std::printf(
        "[ twin     ] %s: %zu points, worst error %.3g (bound %.3g) at %s: %s; largest "
        "error %.3g\n",
        t.function.c_str(), points.size(), worst.error, worst.bound,
        describe(t, points[worst.point]).c_str(), t.outputs[worst.output].c_str(), largest);
    if (misses.empty()) return;
    std::sort(misses.begin(), misses.end(),
              [](const Miss &a, const Miss &b) { return a.error / a.bound > b.error / b.bound; });
    std::ostringstream s;
    s.precision(9);
    s << t.function << " differs from its C++ twin at " << misses.size() << " of "
      << points.size() * m << " outputs (" << points.size() << " points); the worst:\n";
    for (size_t i = 0; i < std::min<size_t>(misses.size(), 8); ++i) {
        const Miss &x = misses[i];
        s << "  point " << x.point << " (" << describe(t, points[x.point])
          << "): " << t.outputs[x.output] << " expected (C++) " << x.expected << ", seen (GL) "
          << x.seen << ", error " << x.error << " > bound " << x.bound << "\n";
    }
    ADD_FAILURE() << s.str();
}

// ---- Grids ----------------------------------------------------------------------------

// Cosines from grazing (0) to normal incidence (1), dense at both ends.
const std::vector<float> &cosines() {
    static const std::vector<float> v = {0.f,   1e-6f, 1e-5f,  1e-4f,  1e-3f,   0.005f,   0.01f,
                                         0.02f, 0.05f, 0.1f,   0.15f,  0.2f,    0.3f,     0.4f,
                                         0.5f,  0.6f,  0.7f,   0.8f,   0.85f,   0.9f,     0.95f,
                                         0.98f, 0.99f, 0.995f, 0.999f, 0.9999f, 0.99999f, 1.f};
    return v;
}

// Perceptual roughness: 0, both sides of the delta threshold 1e-3, D_GGX's float limit
// (~0.013), and up to 1.
const std::vector<float> &roughnesses() {
    static const std::vector<float> v = {
        0.f,  5e-4f, 9.99e-4f, 1e-3f, 1.001e-3f, 2e-3f, 5e-3f, 0.01f, 0.013f, 0.02f, 0.05f,  0.1f,
        0.2f, 0.3f,  0.4f,     0.5f,  0.6f,      0.7f,  0.8f,  0.9f,  0.95f,  0.99f, 0.999f, 1.f};
    return v;
}

// Roughness above the delta threshold, where D_GGX is defined.
std::vector<float> lobeRoughnesses() {
    std::vector<float> v;
    for (float r : roughnesses())
        if (!isDeltaLobe(r)) v.push_back(r);
    return v;
}

// The cartesian product of the lists: point i of the result has x[k] from lists[k].
std::vector<Point> grid(const std::vector<std::vector<float>> &lists) {
    std::vector<Point> points(1, Point{});
    for (size_t k = 0; k < lists.size(); ++k) {
        std::vector<Point> next;
        for (const Point &p : points)
            for (float v : lists[k]) {
                Point q = p;
                q[k] = v;
                next.push_back(q);
            }
        points.swap(next);
    }
    return points;
}

// The four clamped dot products of a pair of directions v, l around n = +z, formed as the
// programs form them (brdf.h's evalBrdf(n, v, l): the half-vector guard, clamps at 0).
struct Dots {
    float NoV, NoL, NoH, VoH;
};

glm::vec3 direction(float thetaDeg, float phiDeg) {
    const float t = glm::radians(thetaDeg), p = glm::radians(phiDeg);
    return glm::vec3(std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t));
}

Dots dotsOf(glm::vec3 v, glm::vec3 l) {
    const glm::vec3 n(0.f, 0.f, 1.f);
    const glm::vec3 vl = v + l;
    const float len2 = glm::dot(vl, vl);
    const glm::vec3 h = len2 > 1e-12f ? vl / std::sqrt(len2) : n;
    return {std::max(glm::dot(n, v), 0.f), std::max(glm::dot(n, l), 0.f),
            std::max(glm::dot(n, h), 0.f), std::max(glm::dot(v, h), 0.f)};
}

// Pairs of directions from normal incidence to grazing and below the horizon, at azimuth
// differences from 0 (l = v when the polar angles agree) to 180 degrees
// (l = reflect(-v, n), NoH = 1; and l = -v at the horizon, where the guard picks h = n).
std::vector<Dots> configurations() {
    const float thetas[] = {0.f,  5.f,  20.f, 35.f,  45.f,   60.f, 70.f,
                            80.f, 85.f, 89.f, 89.9f, 89.99f, 90.f, 100.f};
    const float phis[] = {0.f, 30.f, 90.f, 150.f, 180.f};
    std::vector<Dots> out;
    for (float tv : thetas)
        for (float tl : thetas)
            for (float phi : phis) out.push_back(dotsOf(direction(tv, 0.f), direction(tl, phi)));
    return out;
}

// A pseudo-random material: metallic 0, 1 or between, colours from black to white,
// specularFactor 1, between and 0. (Braced lists: their elements are drawn in order, so
// the grid is the same with every compiler.)
struct Material {
    glm::vec3 baseColor;
    float metallic, specularFactor;
};

Material material(Pcg32 &rng) {
    Material m;
    const float u = rng.uniform();
    m.baseColor = u < 0.1f   ? glm::vec3(1.f)
                  : u < 0.2f ? glm::vec3(0.f)
                             : glm::vec3{rng.uniform(), rng.uniform(), rng.uniform()};
    const float metals[] = {0.f, 1.f, 0.5f, rng.uniform()};
    m.metallic = metals[rng.next() % 4];
    const float s[] = {1.f, 1.f, 0.5f, 0.f};
    m.specularFactor = s[rng.next() % 4];
    return m;
}

// The inputs of the BRDF functions: x[0..3] = NoV NoL NoH VoH, x[4..6] = baseColor,
// x[7] = metallic, x[8] = perceptualRoughness, x[9] = specularFactor, x[10] = profile,
// x[11] = light kind. Every configuration at every roughness, for each (profile, kind).
const std::vector<std::string> kBrdfInputs = {"NoV",
                                              "NoL",
                                              "NoH",
                                              "VoH",
                                              "baseColor.r",
                                              "baseColor.g",
                                              "baseColor.b",
                                              "metallic",
                                              "perceptualRoughness",
                                              "specularFactor",
                                              "profile",
                                              "kind"};

// A direction uniform on the sphere (z uniform in [-1, 1], phi uniform: Archimedes).
glm::vec3 uniformUnitVector(Pcg32 &rng) {
    const float z = 2.f * rng.uniform() - 1.f, phi = 6.2831853f * rng.uniform();
    const float r = std::sqrt(std::max(0.f, 1.f - z * z));
    return glm::vec3(r * std::cos(phi), r * std::sin(phi), z);
}

std::vector<Point> brdfPoints(Profile profile, const std::vector<LightKind> &kinds) {
    Pcg32 rng(12);
    std::vector<Point> points;
    for (LightKind kind : kinds)
        for (const Dots &d : configurations())
            for (float r : roughnesses()) {
                const Material m = material(rng);
                Point p{};
                p[0] = d.NoV, p[1] = d.NoL, p[2] = d.NoH, p[3] = d.VoH;
                p[4] = m.baseColor.r, p[5] = m.baseColor.g, p[6] = m.baseColor.b;
                p[7] = m.metallic, p[8] = r, p[9] = m.specularFactor;
                p[10] = float(int(profile)), p[11] = float(int(kind));
                points.push_back(p);
            }
    return points;
}

// SurfaceParams from x[i..i+5] (baseColor, metallic, perceptualRoughness,
// specularFactor).
constexpr const char *kSurfaceAtGlsl = R"(
SurfaceParams surfaceAt(int i) {
    return SurfaceParams(vec3At(i), x[i + 3], x[i + 4], x[i + 5]);
}
)";
SurfaceParams surfaceAt(const float *x, int i) {
    SurfaceParams p;
    p.baseColor = vec3At(x, i);
    p.metallic = x[i + 3];
    p.perceptualRoughness = x[i + 4];
    p.specularFactor = x[i + 5];
    return p;
}

const std::vector<std::string> kBrdfFiles = {"ggx.glsl", "fresnel.glsl", "lambert.glsl",
                                             "brdf.glsl"};

// ---- ggx.glsl -------------------------------------------------------------------------

// Budget: + - * (correctly rounded on both sides), one division (2.5 ULP), up to one
// contraction in the denominator's base d (both of its terms positive: 1 ULP on d, 2 on
// d^2) and a reassociation of pi d d (1): 5.5, and 0.5 for the final rounding: 6 ULP
// (7e-7).
TEST(GlslTwin, DGgx) {
    std::vector<float> alphas;
    for (float r : lobeRoughnesses()) alphas.push_back(r * r);
    Twin t;
    t.function = "D_GGX (ggx.glsl)";
    t.glslFiles = {"ggx.glsl"};
    t.inputs = {"NoH", "alpha"};
    t.outputs = {"D"};
    t.glsl = "y[0] = D_GGX(x[0], x[1]);";
    t.cpp = [](const float *x, float *y) { y[0] = D_GGX(x[0], x[1]); };
    t.tolerance = everywhere(ulps(6));
    expectTwins(t, grid({cosines(), alphas}));
}

// alpha = r^2: one multiplication, correctly rounded on both sides: exact (0 ULP).
TEST(GlslTwin, AlphaFromRoughness) {
    Twin t;
    t.function = "alphaFromRoughness (ggx.glsl)";
    t.glslFiles = {"ggx.glsl"};
    t.inputs = {"perceptualRoughness"};
    t.outputs = {"alpha"};
    t.glsl = "y[0] = alphaFromRoughness(x[0]);";
    t.cpp = [](const float *x, float *y) { y[0] = alphaFromRoughness(x[0]); };
    t.tolerance = everywhere(ulps(0));
    expectTwins(t, grid({roughnesses()}));
}

// Budget: one division (2.5 ULP) and one contraction in the denominator (1 ULP, positive
// terms): 3.5, and 0.5 for rounding: 4 ULP. k_Direct and k_IBL: + * and a division by a
// power of two (exact): 1 ULP.
TEST(GlslTwin, GSchlickGgxAndItsK) {
    std::vector<float> ks;
    for (float r : roughnesses()) ks.push_back(k_Direct(r)), ks.push_back(k_IBL(r * r));
    ks.push_back(1.f);
    Twin t;
    t.function = "G_SchlickGGX, k_Direct, k_IBL (ggx.glsl)";
    t.glslFiles = {"ggx.glsl"};
    t.inputs = {"NoX", "k"};
    t.outputs = {"G_SchlickGGX", "k_Direct(NoX)", "k_IBL(NoX)"};
    t.glsl = "y[0] = G_SchlickGGX(x[0], x[1]); y[1] = k_Direct(x[0]); y[2] = k_IBL(x[0]);";
    t.cpp = [](const float *x, float *y) {
        y[0] = G_SchlickGGX(x[0], x[1]);
        y[1] = k_Direct(x[0]);
        y[2] = k_IBL(x[0]);
    };
    t.tolerance = [](const float *, int o) { return Tolerance{ulps(o == 0 ? 4 : 1)}; };
    expectTwins(t, grid({cosines(), ks}));
}

// The learnopengl profile's G. Budget: two G_SchlickGGX (4 ULP each) and their product
// (0.5): 8.5 ULP (1e-6).
TEST(GlslTwin, GSmithSchlick) {
    std::vector<float> ks;
    for (float r : {0.f, 1e-3f, 0.05f, 0.3f, 0.7f, 1.f})
        ks.push_back(k_Direct(r)), ks.push_back(k_IBL(r * r));
    Twin t;
    t.function = "G_Smith_Schlick (ggx.glsl)";
    t.glslFiles = {"ggx.glsl"};
    t.inputs = {"NoV", "NoL", "k"};
    t.outputs = {"G"};
    t.glsl = "y[0] = G_Smith_Schlick(x[0], x[1], x[2]);";
    t.cpp = [](const float *x, float *y) { y[0] = G_Smith_Schlick(x[0], x[1], x[2]); };
    t.tolerance = everywhere(ulps(8.5));
    expectTwins(t, grid({cosines(), cosines(), ks}));
}

// The gltf profile's V. Budget: two sqrt (4.5 ULP each, of positive terms: the sum GGX
// carries at most 4.5 of them), two contractions under the roots (0.5 ULP each on the
// root), the products and the sum (1.5), one division (2.5): 4.5 + 1 + 1.5 + 2.5 = 9.5,
// and 0.5 for rounding: 10 ULP (1.2e-6).
TEST(GlslTwin, VSmithGgxCorrelated) {
    std::vector<float> alphas;
    for (float r : roughnesses()) alphas.push_back(r * r);
    Twin t;
    t.function = "V_SmithGGXCorrelated (ggx.glsl)";
    t.glslFiles = {"ggx.glsl"};
    t.inputs = {"NoV", "NoL", "alpha"};
    t.outputs = {"V"};
    t.glsl = "y[0] = V_SmithGGXCorrelated(x[0], x[1], x[2]);";
    t.cpp = [](const float *x, float *y) { y[0] = V_SmithGGXCorrelated(x[0], x[1], x[2]); };
    t.tolerance = everywhere(ulps(10));
    expectTwins(t, grid({cosines(), cosines(), alphas}));
}

// Budget, Lambda_GGX: sqrt (4.5 ULP), a contraction under it (0.5), a division (2.5):
// 7.5 ULP of sqrt(..) / NoX >= 1, from which 1 is subtracted: the floor is 1 (the error
// is absolute where Lambda < 1), and 8 ULP. G1_Smith: sqrt (4.5), a contraction (0.5),
// the sum (0.5, positive terms), a division (2.5): 8 ULP.
TEST(GlslTwin, LambdaGgxAndG1Smith) {
    std::vector<float> alphas;
    for (float r : roughnesses()) alphas.push_back(r * r);
    Twin t;
    t.function = "Lambda_GGX, G1_Smith (ggx.glsl)";
    t.glslFiles = {"ggx.glsl"};
    t.inputs = {"NoX", "alpha"};
    t.outputs = {"Lambda_GGX", "G1_Smith"};
    t.glsl = "y[0] = Lambda_GGX(x[0], x[1]); y[1] = G1_Smith(x[0], x[1]);";
    t.cpp = [](const float *x, float *y) {
        y[0] = Lambda_GGX(x[0], x[1]);
        y[1] = G1_Smith(x[0], x[1]);
    };
    t.tolerance = [](const float *, int o) {
        return o == 0 ? Tolerance{ulps(8), 1.0} : Tolerance{ulps(8)};
    };
    expectTwins(t, grid({cosines(), alphas}));
}

// ---- fresnel.glsl ---------------------------------------------------------------------

// x from a rounding below 0 (VoH a rounding above 1) to 1.
std::vector<float> oneMinusCosines() {
    std::vector<float> v = {-2.4e-7f, -1.2e-7f, -6e-8f};
    for (float c : cosines()) v.push_back(1.f - c);
    return v;
}

// Budget: pow5 is three products (a compiler may reassociate them: 1 ULP), 1.5 ULP.
// F_Schlick and F_SchlickRoughness add one product and one sum of positive terms, which
// may be contracted: 1.5 + 1.5 = 3, and 1 for rounding: 4 ULP. (max and the subtraction
// of f0 in F_SchlickRoughness are exact on both sides: the same operands.)
TEST(GlslTwin, Pow5) {
    Twin t;
    t.function = "pow5 (fresnel.glsl)";
    t.glslFiles = {"fresnel.glsl"};
    t.inputs = {"x"};
    t.outputs = {"pow5"};
    t.glsl = "y[0] = pow5(x[0]);";
    t.cpp = [](const float *x, float *y) { y[0] = pow5(x[0]); };
    t.tolerance = everywhere(ulps(1.5));
    expectTwins(t, grid({oneMinusCosines()}));
}

// F0: the dielectric's 0.04, black, white, colours and metals' F0 in between.
const std::vector<float> &reflectances() {
    static const std::vector<float> v = {0.f, 0.02f, 0.04f, 0.1f, 0.3f, 0.56f, 0.9f, 0.97f, 1.f};
    return v;
}

TEST(GlslTwin, FSchlick) {
    Twin t;
    t.function = "F_Schlick (fresnel.glsl, vec3 and float)";
    t.glslFiles = {"fresnel.glsl"};
    t.inputs = {"f0.r", "f0.g", "f0.b", "VoH"};
    t.outputs = {"F.r", "F.g", "F.b", "F(scalar f0 = f0.r)"};
    t.glsl = "put(0, F_Schlick(vec3At(0), x[3])); y[3] = F_Schlick(x[0], x[3]);";
    t.cpp = [](const float *x, float *y) {
        put(y, 0, F_Schlick(vec3At(x, 0), x[3]));
        y[3] = F_Schlick(x[0], x[3]);
    };
    t.tolerance = everywhere(ulps(4));
    std::vector<float> beyond = cosines();
    beyond.push_back(1.f + 1.2e-7f);  // VoH a rounding above 1
    expectTwins(t, grid({reflectances(), {0.04f, 0.5f}, {1.f, 0.2f}, beyond}));
}

TEST(GlslTwin, FSchlickRoughness) {
    Twin t;
    t.function = "F_SchlickRoughness (fresnel.glsl, vec3 and float)";
    t.glslFiles = {"fresnel.glsl"};
    t.inputs = {"f0.r", "f0.g", "f0.b", "NoV", "perceptualRoughness"};
    t.outputs = {"F.r", "F.g", "F.b", "F(scalar f0 = f0.r)"};
    t.glsl =
        "put(0, F_SchlickRoughness(vec3At(0), x[3], x[4]));"
        " y[3] = F_SchlickRoughness(x[0], x[3], x[4]);";
    t.cpp = [](const float *x, float *y) {
        put(y, 0, F_SchlickRoughness(vec3At(x, 0), x[3], x[4]));
        y[3] = F_SchlickRoughness(x[0], x[3], x[4]);
    };
    t.tolerance = everywhere(ulps(4));
    expectTwins(t, grid({reflectances(), {0.04f}, {0.7f}, cosines(), roughnesses()}));
}

// ---- lambert.glsl ---------------------------------------------------------------------

// Budget: 1 / pi, a division (2.5 ULP) of the literal pi converted to float (correctly
// rounded on both sides): 2.5, and 0.5 for glm's constant, which is 1 / pi rounded once:
// 3 ULP. Evaluated at one point per pixel of a small grid (the function has no input).
TEST(GlslTwin, FdLambert) {
    Twin t;
    t.function = "Fd_Lambert (lambert.glsl)";
    t.glslFiles = {"lambert.glsl"};
    t.inputs = {"pixel"};
    t.outputs = {"Fd_Lambert"};
    t.glsl = "y[0] = Fd_Lambert();";
    t.cpp = [](const float *, float *y) { y[0] = Fd_Lambert(); };
    t.tolerance = everywhere(ulps(3));
    std::vector<float> pixels;
    for (int i = 0; i < 256; ++i) pixels.push_back(float(i));
    expectTwins(t, grid({pixels}));
}

// ---- brdf.glsl ------------------------------------------------------------------------

// The mix of F0_Metallic: GLSL defines mix(x, y, a) as x (1 - a) + y a (GLSL 4.10 section
// 8.3), which glm computes as written; without `precise` a compiler may contract it or
// rewrite it as x + a (y - x), whose rounding is on the scale of the larger of x and y
// (it cancels towards a dark metal's F0). So the F0 of each channel is compared with the
// floor max(0.04, baseColor), with 2 ULP.
double mixFloor(const float *x, int baseColorIndex, int channel) {
    return std::max(double(kDielectricF0), double(x[baseColorIndex + channel]));
}

// F0_Metallic: the mix (above). k_LearnOpenGL: k_Direct or k_IBL (1 ULP). isDeltaLobe:
// exact.
TEST(GlslTwin, BrdfHelpers) {
    Twin t;
    t.function = "F0_Metallic, k_LearnOpenGL, isDeltaLobe (brdf.glsl)";
    t.glslFiles = kBrdfFiles;
    t.inputs = {"baseColor.r", "baseColor.g",         "baseColor.b",
                "metallic",    "perceptualRoughness", "kind"};
    t.outputs = {"F0.r", "F0.g", "F0.b", "k_LearnOpenGL", "isDeltaLobe"};
    t.glsl =
        "put(0, F0_Metallic(vec3At(0), x[3]));\n"
        "y[3] = k_LearnOpenGL(x[4], int(x[5]));\n"
        "y[4] = isDeltaLobe(x[4]) ? 1.0 : 0.0;";
    t.cpp = [](const float *x, float *y) {
        put(y, 0, F0_Metallic(vec3At(x, 0), x[3]));
        y[3] = k_LearnOpenGL(x[4], LightKind(int(x[5])));
        y[4] = isDeltaLobe(x[4]) ? 1.f : 0.f;
    };
    t.tolerance = [](const float *x, int o) {
        if (o < 3) return Tolerance{ulps(2), mixFloor(x, 0, o)};
        return Tolerance{o == 3 ? ulps(1) : 0.0};
    };
    expectTwins(t, grid({reflectances(),
                         {0.3f},
                         {0.9f},
                         {0.f, 0.25f, 0.5f, 0.9f, 1.f},
                         roughnesses(),
                         {0.f, 1.f}}));
}

// evalBrdf, per profile and light kind. Budget, learnopengl: D 6 ULP, F 4 (F_Schlick),
// the denominator's two contractions 2, its products 1, the division 2.5, the products of
// s, D and F 1.5, the sum with the diffuse part 0.5: 17.5. gltf: D 6, V 10, Fd 4 and its
// s 0.5, the products D V, Fd D V, metallic Fm D V and (1 - metallic) (...) 2, the sums
// 1: 23.5. Bound: 24 ULP (2.9e-6) relative to f, or to the size of f's terms where they
// cancel: the diffuse part (1 - s F)(1 - metallic) baseColor / pi subtracts s F from 1
// (its error is absolute on the scale of baseColor / pi), and learnopengl's F0 is a mix
// (mixFloor: its error is on the scale of s D V max(0.04, baseColor)). The floor is the
// sum of the two.
double brdfFloor(const float *x, int channel) {
    const SurfaceParams p = surfaceAt(x, 4);
    const BrdfTerms b =
        evalBrdfTerms(Profile(int(x[10])), p, x[0], x[1], x[2], x[3], LightKind(int(x[11])));
    return double(p.baseColor[channel]) * double(Fd_Lambert()) +
           double(p.specularFactor) * double(b.D) * double(b.V) * mixFloor(x, 4, channel);
}

// `cases`: the profiles and light kinds of the points, for messages.
Twin evalBrdfTwin(const std::string &cases) {
    Twin t;
    t.function = "evalBrdf (brdf.glsl, " + cases + ")";
    t.glslFiles = kBrdfFiles;
    t.inputs = kBrdfInputs;
    t.outputs = {"f.r", "f.g", "f.b"};
    t.glslHelpers = kSurfaceAtGlsl;
    t.glsl = "put(0, evalBrdf(int(x[10]), surfaceAt(4), x[0], x[1], x[2], x[3], int(x[11])));";
    t.cpp = [](const float *x, float *y) {
        put(y, 0,
            evalBrdf(Profile(int(x[10])), surfaceAt(x, 4), x[0], x[1], x[2], x[3],
                     LightKind(int(x[11]))));
    };
    t.tolerance = [](const float *x, int o) { return Tolerance{ulps(24), brdfFloor(x, o)}; };
    return t;
}

TEST(GlslTwin, EvalBrdfLearnOpenGlPunctual) {
    expectTwins(evalBrdfTwin("learnopengl, punctual"),
                brdfPoints(Profile::LearnOpenGL, {LightKind::Punctual}));
}

TEST(GlslTwin, EvalBrdfLearnOpenGlEnvironment) {
    expectTwins(evalBrdfTwin("learnopengl, environment"),
                brdfPoints(Profile::LearnOpenGL, {LightKind::Environment}));
}

TEST(GlslTwin, EvalBrdfGltf) {
    expectTwins(evalBrdfTwin("gltf, both light kinds"),
                brdfPoints(Profile::Gltf, {LightKind::Punctual, LightKind::Environment}));
}

// evalBrdfTerms. Budget: D 6 ULP; learnopengl's G 8.5 (G_Smith_Schlick) and V = 1 / (4
// (..)
// (..)) 6 (two contractions, two products, a division, rounding); gltf's V 10 and
// G = 4 NoV NoL V 11; F: F_Schlick 4, s 0.5, gltf's (1 - metallic) Fd + metallic Fm 1.5:
// 6. Bound: the largest, 11 ULP (1.3e-6). Floors: kD = (1 - F)(1 - metallic)
// (learnopengl) or (1 - metallic)(1 - Fd) (gltf) is a difference from 1: floor 1;
// learnopengl's F has a mix in its F0: floor s max(0.04, baseColor) (mixFloor).
// `cases`: the profiles and light kinds of the points, for messages.
Twin evalBrdfTermsTwin(const std::string &cases) {
    Twin t;
    t.function = "evalBrdfTerms (brdf.glsl, " + cases + ")";
    t.glslFiles = kBrdfFiles;
    t.inputs = kBrdfInputs;
    t.outputs = {"D", "G", "V", "F.r", "F.g", "F.b", "kD.r", "kD.g", "kD.b"};
    t.glslHelpers = kSurfaceAtGlsl;
    t.glsl =
        "BrdfTerms b = evalBrdfTerms(int(x[10]), surfaceAt(4), x[0], x[1], x[2], x[3],\n"
        "                            int(x[11]));\n"
        "y[0] = b.D; y[1] = b.G; y[2] = b.V; put(3, b.F); put(6, b.kD);";
    t.cpp = [](const float *x, float *y) {
        const BrdfTerms b = evalBrdfTerms(Profile(int(x[10])), surfaceAt(x, 4), x[0], x[1], x[2],
                                          x[3], LightKind(int(x[11])));
        y[0] = b.D, y[1] = b.G, y[2] = b.V;
        put(y, 3, b.F);
        put(y, 6, b.kD);
    };
    t.tolerance = [](const float *x, int o) {
        if (o >= 6) return Tolerance{ulps(11), 1.0};
        if (o >= 3) return Tolerance{ulps(11), double(x[9]) * mixFloor(x, 4, o - 3)};
        return Tolerance{ulps(11)};
    };
    return t;
}

TEST(GlslTwin, EvalBrdfTermsLearnOpenGl) {
    expectTwins(evalBrdfTermsTwin("learnopengl, both light kinds"),
                brdfPoints(Profile::LearnOpenGL, {LightKind::Punctual, LightKind::Environment}));
}

TEST(GlslTwin, EvalBrdfTermsGltf) {
    expectTwins(evalBrdfTermsTwin("gltf"), brdfPoints(Profile::Gltf, {LightKind::Punctual}));
}

// deltaLobeWeight. Budget: F_Schlick 4 ULP, gltf's (1 - metallic) F + metallic F 1.5, the
// product by s 0.5: 6 ULP; learnopengl's F0 is a mix: floor s max(0.04, baseColor)
// (mixFloor). NoV <= 0 gives 0 on both sides.
// `cases`: the profiles and light kinds of the points, for messages.
Twin deltaLobeWeightTwin(const std::string &cases) {
    Twin t;
    t.function = "deltaLobeWeight (brdf.glsl, " + cases + ")";
    t.glslFiles = kBrdfFiles;
    t.inputs = kBrdfInputs;
    t.outputs = {"W.r", "W.g", "W.b"};
    t.glslHelpers = kSurfaceAtGlsl;
    t.glsl = "put(0, deltaLobeWeight(int(x[10]), surfaceAt(4), x[0]));";
    t.cpp = [](const float *x, float *y) {
        put(y, 0, deltaLobeWeight(Profile(int(x[10])), surfaceAt(x, 4), x[0]));
    };
    t.tolerance = [](const float *x, int o) {
        return Tolerance{ulps(6), double(x[9]) * mixFloor(x, 4, o)};
    };
    return t;
}

std::vector<Point> deltaLobePoints(Profile profile) {
    std::vector<Point> points = brdfPoints(profile, {LightKind::Environment});
    for (size_t i = 0; i < points.size(); i += 7) points[i][0] = -points[i][0];  // NoV < 0
    return points;
}

TEST(GlslTwin, DeltaLobeWeightLearnOpenGl) {
    expectTwins(deltaLobeWeightTwin("learnopengl"), deltaLobePoints(Profile::LearnOpenGL));
}

TEST(GlslTwin, DeltaLobeWeightGltf) {
    expectTwins(deltaLobeWeightTwin("gltf"), deltaLobePoints(Profile::Gltf));
}

// iblCompose: x[0] = NoV, x[1..2] = (A, B), x[3] = ao, x[4..9] = the surface, x[10] =
// profile, x[12..14] = irradiance, x[16..18] = prefiltered. Budget: F_SchlickRoughness
// (4 ULP), F0_Metallic or kS(0.04) (2), the products and sums of the composition (6) and
// gltf's final mix (2): 14 ULP. kD = 1 - s Fr (learnopengl) and 1 - Ed (gltf) subtract
// from 1, and mix may be computed as x + a (y - x): their errors are absolute on the
// scale of the terms, irradiance baseColor and prefiltered, so the floor is the point's
// largest irradiance plus its largest prefiltered radiance.
// `cases`: the profiles and light kinds of the points, for messages.
Twin iblComposeTwin(const std::string &cases) {
    Twin t;
    t.function = "iblCompose (brdf.glsl, " + cases + ")";
    t.glslFiles = kBrdfFiles;
    t.inputs = {"NoV",
                "A",
                "B",
                "ao",
                "baseColor.r",
                "baseColor.g",
                "baseColor.b",
                "metallic",
                "perceptualRoughness",
                "specularFactor",
                "profile",
                "",
                "irradiance.r",
                "irradiance.g",
                "irradiance.b",
                "",
                "prefiltered.r",
                "prefiltered.g",
                "prefiltered.b"};
    t.outputs = {"color.r", "color.g", "color.b"};
    t.glslHelpers = kSurfaceAtGlsl;
    t.glsl =
        "put(0, iblCompose(int(x[10]), surfaceAt(4), x[0], vec3At(12), vec3At(16), x[1], "
        "x[2],\n"
        "                  x[3]));";
    t.cpp = [](const float *x, float *y) {
        put(y, 0,
            iblCompose(Profile(int(x[10])), surfaceAt(x, 4), x[0], vec3At(x, 12), vec3At(x, 16),
                       x[1], x[2], x[3]));
    };
    t.tolerance = [](const float *x, int) {
        const float irradiance = std::max({x[12], x[13], x[14]});
        const float prefiltered = std::max({x[16], x[17], x[18]});
        return Tolerance{ulps(14), double(irradiance) + double(prefiltered)};
    };
    return t;
}

std::vector<Point> iblPoints(Profile profile) {
    Pcg32 rng(5);
    std::vector<Point> points;
    for (float NoV : cosines())
        for (float r : roughnesses())
            for (int j = 0; j < 6; ++j) {
                const Material m = material(rng);
                Point p{};
                p[0] = NoV;
                // The LUT's (A, B): A + B <= 1, B small (Karis 2013, figure 3).
                p[1] = rng.uniform();
                p[2] = 0.2f * rng.uniform() * (1.f - p[1]);
                p[3] = j == 0 ? 1.f : rng.uniform();
                p[4] = m.baseColor.r, p[5] = m.baseColor.g, p[6] = m.baseColor.b;
                p[7] = m.metallic, p[8] = r, p[9] = m.specularFactor;
                p[10] = float(int(profile));
                for (int c = 0; c < 3; ++c) {
                    p[size_t(12 + c)] = 4.f * rng.uniform();
                    p[size_t(16 + c)] = 4.f * rng.uniform();
                }
                points.push_back(p);
            }
    return points;
}

TEST(GlslTwin, IblComposeLearnOpenGl) {
    expectTwins(iblComposeTwin("learnopengl"), iblPoints(Profile::LearnOpenGL));
}

TEST(GlslTwin, IblComposeGltf) {
    expectTwins(iblComposeTwin("gltf"), iblPoints(Profile::Gltf));
}

// ---- normal_map.glsl ------------------------------------------------------------------

// perturbNormal: the result is a unit vector, compared absolutely (floor 1). Budget: each
// normalize is x inversesqrt(dot(x, x)) (2 ULP, the dot's contractions 1, the product
// 0.5: 3.5 ULP of 1); the Gram-Schmidt step T - N dot(N, T) amplifies N's error by at
// most 1 / sin(angle(N, T)) <= 4 (the grid keeps N and T 15 degrees or more apart, as a
// mesh's tangent frame is); cross and the final combination 3; the last normalize 3.5:
// 3.5 + 3.5 + 4 x 3.5 + 3.5 + 3 + 3.5 = 31 ULP, 32 ULP (3.8e-6).
TEST(GlslTwin, PerturbNormal) {
    Twin t;
    t.function = "perturbNormal (normal_map.glsl)";
    t.glslFiles = {"normal_map.glsl"};
    t.inputs = {"texel.r", "texel.g", "texel.b", "normalScale", "N.x", "N.y",
                "N.z",     "w",       "T.x",     "T.y",         "T.z"};
    t.outputs = {"n.x", "n.y", "n.z"};
    t.glsl = "put(0, perturbNormal(vec3At(0), x[3], vec3At(4), vec3At(8), x[7]));";
    t.cpp = [](const float *x, float *y) {
        put(y, 0, perturbNormal(vec3At(x, 0), x[3], vec3At(x, 4), vec3At(x, 8), x[7]));
    };
    t.tolerance = everywhere(ulps(32), 1.0);
    Pcg32 rng(3);
    auto unit = [&]() { return uniformUnitVector(rng); };
    std::vector<Point> points;
    const float scales[] = {1.f, 0.f, 0.5f, 2.f};
    for (int i = 0; i < 2048; ++i) {
        // The default texel (no normal map) and texels whose n_ts is well defined.
        glm::vec3 texel(0.5f, 0.5f, 1.f);
        if (i % 16 != 0) do
                texel = glm::vec3{rng.uniform(), rng.uniform(), rng.uniform()};
            while (glm::length(texel * 2.f - 1.f) < 0.1f);
        const glm::vec3 N = unit() * (0.3f + 2.7f * rng.uniform());  // unnormalised
        glm::vec3 T;
        do T = unit() * (0.3f + 2.7f * rng.uniform());
        while (std::abs(glm::dot(glm::normalize(N), glm::normalize(T))) > 0.96f);
        Point p{};
        p[0] = texel.x, p[1] = texel.y, p[2] = texel.z, p[3] = scales[i % 4];
        p[4] = N.x, p[5] = N.y, p[6] = N.z, p[7] = (i / 4) % 2 ? -1.f : 1.f;
        p[8] = T.x, p[9] = T.y, p[10] = T.z;
        points.push_back(p);
    }
    expectTwins(t, points);
}

// ---- half_vector.glsl -----------------------------------------------------------------

// halfVector: a unit vector (or the fallback), compared absolutely (floor 1). Budget: the
// sum (0.5 ULP a component), the dot's contractions (1), sqrt (correctly rounded in C++,
// inherited from inversesqrt as 1 / inversesqrt(x) in GLSL: 2 + 2.5) and the division
// (2.5): 9 ULP (1.1e-6). The grid includes l = -v exactly and near it (the guard's two
// sides) and l = v.
TEST(GlslTwin, HalfVector) {
    Twin t;
    t.function = "halfVector (half_vector.glsl)";
    t.glslFiles = {"half_vector.glsl"};
    t.inputs = {"v.x", "v.y", "v.z", "l.x", "l.y", "l.z", "n.x", "n.y", "n.z"};
    t.outputs = {"h.x", "h.y", "h.z"};
    t.glsl = "put(0, halfVector(vec3At(0), vec3At(3), vec3At(6)));";
    t.cpp = [](const float *x, float *y) {
        put(y, 0, halfVector(vec3At(x, 0), vec3At(x, 3), vec3At(x, 6)));
    };
    t.tolerance = everywhere(ulps(9), 1.0);
    Pcg32 rng(5);
    auto unit = [&]() { return uniformUnitVector(rng); };
    std::vector<Point> points;
    for (int i = 0; i < 1024; ++i) {
        const glm::vec3 v = unit(), n = unit();
        glm::vec3 l = unit();
        if (i % 8 == 1) l = -v;                                   // v + l = 0: fallback
        if (i % 8 == 2) l = glm::normalize(-v + 1e-3f * unit());  // just past the guard
        if (i % 8 == 3) l = v;
        Point p{};
        for (int k = 0; k < 3; ++k) p[k] = v[k], p[3 + k] = l[k], p[6 + k] = n[k];
        points.push_back(p);
    }
    expectTwins(t, points);
}

// ---- blinn_phong.glsl -----------------------------------------------------------------

// pow(x, y) inherits exp2(y log2(x)) (GLSL 4.10 section 4.7.1): log2 is within 2^-21
// absolute inside [0.5, 2] and 3 ULP outside, the product y log2(x) adds 0.5 ULP, exp2(a)
// is within (3 + 2|a|) ULP. An absolute error e on a = y log2(x) is a relative error
// ln(2) e on the result. The bound at (x, y), with 1 ULP for glm's pow (C++):
double powBound(double x, double y) {
    if (x <= 0) return ulps(1);  // pow(0, y > 0) = 0 on both sides
    const double l = std::log2(x), a = y * l;
    const double log2Error = (x >= 0.5 && x <= 2) ? std::ldexp(1.0, -21) : ulps(3) * std::abs(l);
    const double aError = std::abs(y) * log2Error + ulps(0.5) * std::abs(a);
    return std::log(2.0) * aError + ulps(3 + 2 * std::abs(a)) + ulps(1);
}

const std::vector<float> &shininesses() {
    static const std::vector<float> v = {1.f, 2.f, 5.f, 8.f, 16.f, 32.f, 64.f, 100.f, 128.f};
    return v;
}

// Budget: powBound (7e-5 at most where the result is a normal float: shininess 128,
// NoH = 0.6).
TEST(GlslTwin, SpecBlinnPhong) {
    Twin t;
    t.function = "Spec_BlinnPhong (blinn_phong.glsl)";
    t.glslFiles = {"blinn_phong.glsl"};
    t.inputs = {"NoH", "shininess"};
    t.outputs = {"spec"};
    t.glsl = "y[0] = Spec_BlinnPhong(x[0], x[1]);";
    t.cpp = [](const float *x, float *y) { y[0] = Spec_BlinnPhong(x[0], x[1]); };
    t.tolerance = [](const float *x, int) { return Tolerance{powBound(x[0], x[1])}; };
    expectTwins(t, grid({cosines(), shininesses()}));
}

// Budget: Spec_BlinnPhong's powBound, and 4 ULP for the products and sums (positive
// terms, which may be contracted) that compose the colour.
TEST(GlslTwin, ShadeBlinnPhong) {
    Twin t;
    t.function = "shadeBlinnPhong (blinn_phong.glsl)";
    t.glslFiles = {"blinn_phong.glsl"};
    t.inputs = {"albedo.r", "albedo.g",        "albedo.b",         "NoL",      "E.r", "E.g", "E.b",
                "NoH",      "ambientStrength", "specularStrength", "shininess"};
    t.outputs = {"color.r", "color.g", "color.b"};
    t.glsl = "put(0, shadeBlinnPhong(vec3At(0), x[3], x[7], vec3At(4), x[8], x[9], x[10]));";
    t.cpp = [](const float *x, float *y) {
        put(y, 0, shadeBlinnPhong(vec3At(x, 0), x[3], x[7], vec3At(x, 4), x[8], x[9], x[10]));
    };
    t.tolerance = [](const float *x, int) { return Tolerance{powBound(x[7], x[10]) + ulps(4)}; };
    Pcg32 rng(7);
    std::vector<Point> points;
    for (float NoL : cosines())
        for (float NoH : cosines())
            for (float shininess : {kBlinnPhongShininess, 8.f, 100.f}) {
                Point p{};
                p[0] = rng.uniform(), p[1] = rng.uniform(), p[2] = rng.uniform();
                p[3] = NoL;
                p[4] = 10.f * rng.uniform(), p[5] = 10.f * rng.uniform();
                p[6] = 10.f * rng.uniform();
                p[7] = NoH;
                const bool defaults = rng.uniform() < 0.5f;
                p[8] = defaults ? kBlinnPhongAmbientStrength : rng.uniform();
                p[9] = defaults ? kBlinnPhongSpecularStrength : rng.uniform();
                p[10] = shininess;
                points.push_back(p);
            }
    expectTwins(t, points);
}

// ---- punctual_light.glsl and lights.glsl -----------------------------------------

// GLSL leaves the precision of cos undefined (GLSL 4.10 section 4.7.1: "the trigonometric
// functions"), and Vulkan's minimum for SPIR-V (2^-11 absolute) would hide a 0.1% drift
// of the cone falloff. The spot tests therefore assume cos within kCosError = 2^-20
// absolute on [0, pi/2], which admits hardware cosines (CUDA's __cosf: 2^-21.19 on
// [-pi, pi], CUDA C Programming Guide, "Intrinsic Functions"; llvmpipe measures 0.5
// ULP), and this test checks the assumption on the driver at hand, so that a driver with
// a coarser cos fails here, saying so, rather than in spotAttenuation.
constexpr double kCosError = 1.0 / 1048576.0;

std::vector<float> coneAngles() {
    std::vector<float> v;
    for (int i = 0; i <= 400; ++i) v.push_back(1.5707963f * float(i) / 400.f);
    return v;
}

TEST(GlslTwin, CosineIsAsPreciseAsTheSpotBoundsAssume) {
    Twin t;
    t.function = "cos (GLSL builtin, as spotAttenuation uses it)";
    t.inputs = {"angle"};
    t.outputs = {"cos"};
    t.glsl = "y[0] = cos(x[0]);";
    t.cpp = [](const float *x, float *y) { y[0] = glm::cos(x[0]); };
    t.tolerance = everywhere(kCosError, 1.0);
    expectTwins(t, grid({coneAngles()}));
}

// spotAttenuation's a = (c - cos(outer)) / (cos(inner) - cos(outer)), clamped, squared,
// with c = dot(spotAxis, -l) and Delta = max(0.001, cos(inner) - cos(outer)). The
// cosines' errors (kCosError each, both sides' functions: 2 kCosError) move a by at most
// 2 kCosError (|a - 1| + |a|) / Delta <= 2 kCosError (1 + 2 |a|) / Delta; the division
// (2.5 ULP of scale) and the products and sum of c scale + offset (which cancel to a, so
// their rounding is absolute on the scale of |c| scale: 2 ULP of it, contraction
// included) add (2.5 + 2) ULP (1 + |c|) scale. a^2 doubles a's error (2 a, a <= 1) and
// adds 0.5 ULP. The attenuation is in [0, 1]: compared absolutely (floor 1).
double spotBound(float innerConeAngle, float outerConeAngle) {
    const double cosInner = std::cos(double(innerConeAngle));
    const double cosOuter = std::cos(double(outerConeAngle));
    const double scale = 1.0 / std::max(0.001, cosInner - cosOuter);
    const double aError = 2 * kCosError * 3 * scale + ulps(4.5) * 2 * scale;
    return 2 * aError + ulps(0.5);
}

TEST(GlslTwin, SpotAttenuation) {
    Twin t;
    t.function = "spotAttenuation (punctual_light.glsl)";
    t.glslFiles = {"punctual_light.glsl"};
    t.inputs = {"spotAxis.x", "spotAxis.y", "spotAxis.z", "innerConeAngle",
                "l.x",        "l.y",        "l.z",        "outerConeAngle"};
    t.outputs = {"attenuation"};
    t.glsl = "y[0] = spotAttenuation(vec3At(0), vec3At(4), x[3], x[7]);";
    t.cpp = [](const float *x, float *y) {
        y[0] = spotAttenuation(vec3At(x, 0), vec3At(x, 4), x[3], x[7]);
    };
    t.tolerance = [](const float *x, int) { return Tolerance{spotBound(x[3], x[7]), 1.0}; };
    Pcg32 rng(9);
    std::vector<Point> points;
    for (float inner : {0.f, 0.1f, 0.3f, 0.5f, 0.785398f, 1.2f})
        for (float width : {0.f, 0.0005f, 0.01f, 0.1f, 0.3f, 0.6f})
            for (int i = 0; i < 24; ++i) {
                const float outer = std::min(inner + width, 1.5707963f);
                // The axis, and l at an angle to -axis from 0 to past the outer cone.
                const glm::vec3 axis = glm::normalize(
                    glm::vec3{rng.uniform() - 0.5f, rng.uniform() - 0.5f, rng.uniform() - 0.5f});
                const glm::vec3 side = glm::normalize(glm::cross(axis, glm::vec3(0.3f, 1.f, 0.2f)));
                const float angle = (outer + 0.2f) * float(i) / 23.f;
                const glm::vec3 l = -(std::cos(angle) * axis + std::sin(angle) * side);
                Point p{};
                p[0] = axis.x, p[1] = axis.y, p[2] = axis.z, p[3] = inner;
                p[4] = l.x, p[5] = l.y, p[6] = l.z, p[7] = outer;
                points.push_back(p);
            }
    expectTwins(t, points);
}

// Budget: one division, 2.5 ULP, and 0.5 for rounding: 3 ULP.
TEST(GlslTwin, InverseSquare) {
    Twin t;
    t.function = "inverseSquare (punctual_light.glsl)";
    t.glslFiles = {"punctual_light.glsl"};
    t.inputs = {"d2"};
    t.outputs = {"1/d2"};
    t.glsl = "y[0] = inverseSquare(x[0]);";
    t.cpp = [](const float *x, float *y) { y[0] = inverseSquare(x[0]); };
    t.tolerance = everywhere(ulps(3));
    std::vector<float> d2;
    for (int i = 0; i <= 400; ++i) d2.push_back(std::pow(10.f, -6.f + 12.f * float(i) / 400.f));
    expectTwins(t, grid({d2}));
}

// The lights of the illuminate test: each type, a spot at the cone guard (inner = outer),
// a point light among the shading points.
std::vector<Light> testLights() {
    std::vector<Light> lights(8);
    lights[0].position = {1.f, 2.f, 3.f}, lights[0].color = {1.f, 0.5f, 0.25f};
    lights[0].intensity = 10.f;
    lights[1].position = {-2.f, 0.5f, 1.f}, lights[1].intensity = 3.7f;
    lights[2].position = {0.01f, 0.02f, -0.01f}, lights[2].color = {0.2f, 0.9f, 0.4f};
    lights[2].intensity = 0.5f;
    for (int i : {3, 4}) lights[size_t(i)].type = Light::Type::Directional;
    lights[3].direction = glm::normalize(glm::vec3(1.f, -2.f, -0.5f));
    lights[3].color = {0.9f, 0.8f, 0.7f}, lights[3].intensity = 2.5f;
    lights[4].direction = {0.f, -1.f, 0.f};
    for (int i : {5, 6, 7}) lights[size_t(i)].type = Light::Type::Spot;
    lights[5].position = {0.f, 3.f, 0.f};
    lights[5].direction = glm::normalize(glm::vec3(0.f, -1.f, 0.1f));
    lights[5].innerConeAngle = 0.2f, lights[5].outerConeAngle = 0.6f;
    lights[5].intensity = 20.f;
    lights[6].position = {2.f, 2.f, 2.f};
    lights[6].direction = glm::normalize(glm::vec3(-1.f));
    lights[6].color = {0.3f, 0.6f, 1.f}, lights[6].intensity = 7.f;
    lights[7].position = {-1.f, 2.5f, -1.f};
    lights[7].direction = glm::normalize(glm::vec3(0.4f, -1.f, 0.3f));
    lights[7].innerConeAngle = 0.5f, lights[7].outerConeAngle = 0.5f;
    return lights;
}

// illuminate (lights.glsl, the contract's light uniforms, set as raster_renderer.cpp
// sets them) against illuminate (lights.h). x[0..2] = p, x[3] = the light.
// Budget: l = d / sqrt(d2), sqrt and a division, 7 ULP, 8 with the dot's contraction, on
// a unit vector (floor 1); distance: sqrt, 5 ULP; E = colour x inverseSquare (d2's dot
// contraction 1, the division 2.5, the product 0.5, rounding 0.5: 5 ULP) x the spot's
// attenuation (spotBound, absolute: floor = the unattenuated colour / d2). A directional
// light's distance is 3.4e38 in GLSL (no infinity literal) and infinity in C++: the C++
// value is mapped to 3.4e38, as lights.glsl documents.
TEST(GlslTwin, Illuminate) {
    const std::vector<Light> lights = testLights();
    int singleLight = -1;
    const std::vector<FrameLight> uploaded = frameLights(lights, singleLight);
    Twin t;
    t.function = "illuminate (lights.glsl)";
    t.glslFiles = {"lights.glsl"};
    t.inputs = {"p.x", "p.y", "p.z", "light"};
    t.outputs = {"l.x", "l.y", "l.z", "distance", "E.r", "E.g", "E.b"};
    t.glsl =
        "LightSample s = illuminate(int(x[3]), vec3At(0));\n"
        "put(0, s.l); y[3] = s.distance; put(4, s.E);";
    t.cpp = [&](const float *x, float *y) {
        const LightSample s = illuminate(uploaded[size_t(x[3])], vec3At(x, 0));
        put(y, 0, s.l);
        y[3] = std::isinf(s.distance) ? 3.4e38f : s.distance;
        put(y, 4, s.E);
    };
    t.tolerance = [&](const float *x, int o) {
        const Light &light = lights[size_t(x[3])];
        if (o < 3) return Tolerance{ulps(8), 1.0};
        if (o == 3) return Tolerance{ulps(5)};
        if (light.type == Light::Type::Directional) return Tolerance{0};
        const glm::vec3 d = light.position - vec3At(x, 0);
        const double unattenuated =
            double(light.color[o - 4] * light.intensity) / double(glm::dot(d, d));
        if (light.type == Light::Type::Point) return Tolerance{ulps(5)};
        return Tolerance{spotBound(light.innerConeAngle, light.outerConeAngle) + ulps(5),
                         unattenuated};
    };
    // The renderer's own upload (raster_renderer.h), so that the test holds the GLSL to
    // the uniforms plumb raster gives it.
    t.uniforms = [&](const GlProgram &p) { setLightUniforms(p, uploaded, singleLight); };
    std::vector<float> coords;
    for (int i = 0; i < 9; ++i) coords.push_back(-2.f + 0.5f * float(i));
    std::vector<float> indices;
    for (int i = 0; i < int(lights.size()); ++i) indices.push_back(float(i));
    expectTwins(t, grid({coords, coords, coords, indices}));
}

// ---- The kernels: unlit_texture, phong_normalmap, mirror, pbr_direct, pbr_ibl ----------
//
// Each course level's kernel against its C++ twin, with the same ShadingPoint (every
// field set from x[]), view and frame. The lights are uploaded by the renderer's own
// setLightUniforms; the environment and the LUT are CONSTANT per cube face (1x1 float
// faces, GL_NEAREST: every lookup returns a face's stored floats exactly), and the C++
// side reads the same constants through KernelFrame, so the comparison is about the
// kernels' arithmetic (the lookups' filtering is tested in cubemap_test and
// raster_test). Points whose lookup direction lies within 1e-3 of a cube edge (two
// nearly equal largest components) are left out: there a rounding may pick the other
// face.
//
// x[0..2] = p, x[3..5] = n, x[6..8] = v, x[9..11] = baseColor, x[12] = metallic, x[13] =
// perceptualRoughness, x[14] = occlusion, x[15..17] = emission, x[18] = specularFactor,
// x[19..21] = nInterp, x[22] = profile. tangent, uv, frontFacing and alpha, which no
// kernel reads, are set to the same constants on both sides.
const std::vector<std::string> kKernelInputs = {"p.x",
                                                "p.y",
                                                "p.z",
                                                "n.x",
                                                "n.y",
                                                "n.z",
                                                "v.x",
                                                "v.y",
                                                "v.z",
                                                "baseColor.r",
                                                "baseColor.g",
                                                "baseColor.b",
                                                "metallic",
                                                "perceptualRoughness",
                                                "occlusion",
                                                "emission.r",
                                                "emission.g",
                                                "emission.b",
                                                "specularFactor",
                                                "nInterp.x",
                                                "nInterp.y",
                                                "nInterp.z",
                                                "profile"};

constexpr const char *kPointAtGlsl = R"(
ShadingPoint pointAt() {
    ShadingPoint sp;
    sp.p = vec3At(0);
    sp.nInterp = vec3At(19);
    sp.n = vec3At(3);
    sp.tangent = vec4(1.0, 0.0, 0.0, -1.0);
    sp.uv = vec2(0.25, 0.75);
    sp.frontFacing = true;
    sp.baseColor = vec3At(9);
    sp.alpha = 1.0;
    sp.metallic = x[12];
    sp.perceptualRoughness = x[13];
    sp.occlusion = x[14];
    sp.emission = vec3At(15);
    sp.specularFactor = x[18];
    return sp;
}
)";

ShadingPoint pointAt(const float *x) {
    ShadingPoint sp;
    sp.p = vec3At(x, 0);
    sp.ng = sp.nInterp = vec3At(x, 19);
    sp.n = vec3At(x, 3);
    sp.tangent = glm::vec4(1.f, 0.f, 0.f, -1.f);
    sp.uv = glm::vec2(0.25f, 0.75f);
    sp.frontFacing = true;
    sp.baseColor = vec3At(x, 9);
    sp.alpha = 1.f;
    sp.metallic = x[12];
    sp.perceptualRoughness = x[13];
    sp.occlusion = x[14];
    sp.emission = vec3At(x, 15);
    sp.specularFactor = x[18];
    return sp;
}

// The face of a direction in GL's table (+X -X +Y -Y +Z -Z: the largest |component|),
// and how far it is from the next face: (largest - second largest) / largest.
int cubeFace(glm::vec3 d) {
    const glm::vec3 a = glm::abs(d);
    const int axis = a.x >= a.y && a.x >= a.z ? 0 : a.y >= a.z ? 1 : 2;
    return 2 * axis + (d[axis] < 0.f ? 1 : 0);
}
double faceMargin(glm::vec3 d) {
    float a[3] = {std::abs(d.x), std::abs(d.y), std::abs(d.z)};
    std::sort(a, a + 3);
    return a[2] > 0.f ? double(a[2] - a[1]) / double(a[2]) : 0.0;
}

using Faces = std::array<glm::vec3, 6>;

// The frame the C++ kernels read (the members of FrameInputs they use), with the
// environment tables constant per face and the LUT constant.
struct KernelFrame {
    Profile profile = Profile::LearnOpenGL;
    std::vector<FrameLight> lights;
    int singleLight = -1;
    float prefilterMaxLod = 4.f;
    float ambientStrength = 0.15f, specularStrength = 0.35f, shininess = 24.f;
    Faces sky{}, irr{}, pre{};
    glm::vec2 lut{0.f};
    glm::vec3 skybox(glm::vec3 d) const { return sky[size_t(cubeFace(d))]; }
    glm::vec3 irradiance(glm::vec3 n) const { return irr[size_t(cubeFace(n))]; }
    glm::vec3 prefiltered(glm::vec3 r, float) const { return pre[size_t(cubeFace(r))]; }
    glm::vec2 brdfLut(float, float, bool) const { return lut; }
    bool hasIbl() const { return true; }
};

// Distinct face values (so that a wrong face shows), every one a float stored exactly.
KernelFrame kernelFrame(Profile profile) {
    KernelFrame f;
    f.profile = profile;
    f.lights = frameLights(
        [] {
            // Two of each kind, around the points' box [-1, 1]^3 (at 2 or more from it);
            // the spots' cones (0.2..0.6 and 0.3..0.8 rad) cut through the box.
            std::vector<Light> l(6);
            l[0].position = {2.5f, 3.f, 1.5f}, l[0].color = {1.f, 0.9f, 0.8f};
            l[0].intensity = 30.f;
            l[1].position = {-3.f, 1.f, -2.f}, l[1].color = {0.4f, 0.6f, 1.f};
            l[1].intensity = 20.f;
            for (int i : {2, 3}) l[size_t(i)].type = Light::Type::Directional;
            l[2].direction = glm::normalize(glm::vec3(1.f, -2.f, -0.5f));
            l[2].color = {0.9f, 0.8f, 0.7f}, l[2].intensity = 2.5f;
            l[3].direction = glm::normalize(glm::vec3(-0.3f, 0.2f, -1.f));
            l[3].intensity = 1.5f;
            for (int i : {4, 5}) l[size_t(i)].type = Light::Type::Spot;
            l[4].position = {0.f, 3.5f, 0.f};
            l[4].direction = glm::normalize(glm::vec3(0.f, -1.f, 0.1f));
            l[4].innerConeAngle = 0.2f, l[4].outerConeAngle = 0.6f, l[4].intensity = 40.f;
            l[5].position = {3.f, -2.f, 2.f};
            l[5].direction = glm::normalize(glm::vec3(-3.f, 2.f, -2.f));
            l[5].innerConeAngle = 0.3f, l[5].outerConeAngle = 0.8f;
            l[5].color = {0.3f, 0.6f, 1.f}, l[5].intensity = 25.f;
            return l;
        }(),
        f.singleLight);
    for (int i = 0; i < 6; ++i) {
        const float k = float(i);
        f.sky[size_t(i)] = {0.125f + 0.125f * k, 1.f - 0.125f * k, 0.5f + 0.25f * k};
        f.irr[size_t(i)] = {0.25f + 0.0625f * k, 0.75f - 0.0625f * k, 0.375f + 0.03125f * k};
        f.pre[size_t(i)] = {2.f - 0.25f * k, 0.5f + 0.375f * k, 1.25f};
    }
    f.lut = {0.71875f, 0.0546875f};  // a LUT's (A, B): A + B <= 1, B small
    return f;
}

// The GL side of a KernelFrame's tables: 1x1 RGB32F cube faces and a 1x1 RG32F LUT,
// GL_NEAREST, on units 1 (irradianceMap), 2 (prefilterMap), 3 (brdfLUT), 4 (skybox).
struct KernelTextures {
    GLuint irr = 0, pre = 0, lut = 0, sky = 0;
    explicit KernelTextures(const KernelFrame &f) {
        gl();
        irr = cube(f.irr), pre = cube(f.pre), sky = cube(f.sky);
        glGenTextures(1, &lut);
        glBindTexture(GL_TEXTURE_2D, lut);
        nearest(GL_TEXTURE_2D);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RG32F, 1, 1, 0, GL_RG, GL_FLOAT, &f.lut.x);
        glBindTexture(GL_TEXTURE_2D, 0);
        checkGlErrors("the kernel twins' constant tables");
    }
    ~KernelTextures() {
        gl();
        const GLuint all[4] = {irr, pre, lut, sky};
        glDeleteTextures(4, all);
    }
    KernelTextures(const KernelTextures &) = delete;
    KernelTextures &operator=(const KernelTextures &) = delete;
    static void nearest(GLenum target) {
        glTexParameteri(target, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(target, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
        glTexParameteri(target, GL_TEXTURE_BASE_LEVEL, 0);
        glTexParameteri(target, GL_TEXTURE_MAX_LEVEL, 0);
        glTexParameteri(target, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTexParameteri(target, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    }
    static GLuint cube(const Faces &faces) {
        GLuint t = 0;
        glGenTextures(1, &t);
        glBindTexture(GL_TEXTURE_CUBE_MAP, t);
        nearest(GL_TEXTURE_CUBE_MAP);
        glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        for (int i = 0; i < 6; ++i)
            glTexImage2D(GLenum(GL_TEXTURE_CUBE_MAP_POSITIVE_X + i), 0, GL_RGB32F, 1, 1, 0, GL_RGB,
                         GL_FLOAT, &faces[size_t(i)].x);
        glBindTexture(GL_TEXTURE_CUBE_MAP, 0);
        return t;
    }
    // The uniforms of a kernel's frame: lights, profile, Blinn-Phong constants, tables.
    void bind(const GlProgram &p, const KernelFrame &f) const {
        setLightUniforms(p, f.lights, f.singleLight);
        p.set("profile", int(f.profile));
        p.set("prefilterMaxLod", f.prefilterMaxLod);
        p.set("ambientStrength", f.ambientStrength);
        p.set("specularStrength", f.specularStrength);
        p.set("shininess", f.shininess);
        const GLuint cubes[4] = {irr, pre, 0, sky};
        for (int i = 0; i < 4; ++i) {
            glActiveTexture(GLenum(GL_TEXTURE1 + i));
            if (i == 2)
                glBindTexture(GL_TEXTURE_2D, lut);
            else
                glBindTexture(GL_TEXTURE_CUBE_MAP, cubes[i]);
        }
        glActiveTexture(GL_TEXTURE0);
        p.set("irradianceMap", 1);
        p.set("prefilterMap", 2);
        p.set("brdfLUT", 3);
        p.set("skybox", 4);
    }
};

// The shading points: n uniform on the sphere, v mostly above the horizon (one in eight
// below, one in eight within 1e-3 of grazing), p in [-1, 1]^3, the pseudo-random
// materials of the BRDF grids, roughness from a delta lobe to 1, occlusion 1 or random,
// emission 0 or random, nInterp near n. Points whose n or reflect(-v, n) (or, with
// `mirror`, reflect(-v, nInterp)) lie within 1e-3 of a cube edge are left out.
const float kKernelRoughnesses[] = {0.f, 0.1f, 0.25f, 0.4f, 0.5f, 0.6f, 0.75f, 0.9f, 1.f};

std::vector<Point> kernelPoints(Profile profile, uint64_t seed, bool mirror = false) {
    Pcg32 rng(seed);
    std::vector<Point> points;
    for (int i = 0; points.size() < 2048; ++i) {
        const glm::vec3 n = uniformUnitVector(rng);
        glm::vec3 v = uniformUnitVector(rng);
        if (i % 8 != 0 && glm::dot(v, n) < 0.f) v -= 2.f * glm::dot(v, n) * n;
        if (i % 8 == 3) v = glm::normalize(v - glm::dot(v, n) * n + 1e-3f * n);
        const glm::vec3 nInterp = glm::normalize(n + 0.3f * uniformUnitVector(rng));
        const Material m = material(rng);
        Point p{};
        for (int k = 0; k < 3; ++k) {
            p[size_t(k)] = 2.f * rng.uniform() - 1.f;
            p[size_t(3 + k)] = n[k];
            p[size_t(6 + k)] = v[k];
            p[size_t(9 + k)] = m.baseColor[k];
            p[size_t(19 + k)] = nInterp[k];
        }
        p[12] = m.metallic;
        p[13] = kKernelRoughnesses[rng.next() % 9];
        p[14] = i % 4 == 0 ? 1.f : rng.uniform();
        for (int k = 0; k < 3; ++k) p[size_t(15 + k)] = i % 3 == 0 ? 0.f : 2.f * rng.uniform();
        p[18] = m.specularFactor;
        p[22] = float(int(profile));
        const glm::vec3 nl = mirror ? nInterp : n;
        if (faceMargin(n) < 1e-3 || faceMargin(reflectView(v, nl)) < 1e-3) continue;
        points.push_back(p);
    }
    return points;
}

// ---- The kernels' budgets ----
//
// A kernel forms the inputs of its terms (the dot products, l, E) on each side from the
// same floats, with the errors their own twins bound, then calls the terms. Its bound,
// per colour channel, is an absolute error A over a scale S (Tolerance{A / S, S}):
//   - each term's budget (as in its twin test) on the scale of its value: evalBrdf 24
//     ULP of brdfFloor's scale, E NoL's two products 1, iblCompose 14 ULP of (irradiance
//     + prefiltered) ao, shadeBlinnPhong powBound + 4 ULP, the sums of the kernel 1 ULP
//     each (contractible);
//   - the terms' response to their inputs' errors: the C++ term re-evaluated with its
//     dot products moved by their budgets (all 81 combinations of -d, 0, +d, clamped to
//     [0, 1] as both sides clamp), the largest change counted. The budgets d: NoV 2 ULP
//     (n and v are the same floats: the dot's contractions); l is within 8 ULP a
//     component (Illuminate), so NoL 2 + 8 sqrt(3); h is within 9 ULP (HalfVector) plus
//     l's error over |v + l|, so NoH and VoH 2 + sqrt(3) (9 + 2 sqrt(3) 8 / |v + l|).
//     This is where a sharp lobe is sensitive: D's relative slope in NoH is
//     4 NoH (1 - alpha^2) / (NoH^2 (alpha^2 - 1) + 1), up to 4 / alpha^2 at the peak;
//   - E: 5 ULP (point and spot: Illuminate), and the spot cone's spotBound (absolute, on
//     the unattenuated colour / d^2), plus l's error through the cone's slope
//     (2 x 2 scale x NoL's d); directional lights' E is the colour itself: exact.
// The re-evaluations carry the C++ side's own rounding (a few ULP of the term), which
// only widens the bound by that much. Where the values are above these budgets (rough
// lobes, away from grazing) the bounds are a few 1e-6 and a 1.001x drift fails.
struct Budget {
    glm::dvec3 abs{0.0}, scale{0.0};
    Tolerance at(int channel) const {
        const double s = scale[channel], a = abs[channel];
        if (!(s > 0)) return Tolerance{a > 0 ? a / kTinyFloor : 0.0, kTinyFloor};
        return Tolerance{a / s, s};
    }
};

struct DotBudgets {
    float NoV, NoL, NoH, VoH;
    double dV, dL, dH;
};

DotBudgets dotBudgets(glm::vec3 n, glm::vec3 v, glm::vec3 l) {
    const glm::vec3 h = halfVector(v, l, n);
    DotBudgets d;
    d.NoV = glm::max(glm::dot(n, v), 0.f);
    d.NoL = glm::max(glm::dot(n, l), 0.f);
    d.NoH = glm::max(glm::dot(n, h), 0.f);
    d.VoH = glm::max(glm::dot(v, h), 0.f);
    const double sqrt3 = std::sqrt(3.0);
    const double vl = std::max(double(glm::length(v + l)), 1e-6);
    d.dV = ulps(2);
    d.dL = ulps(2 + 8 * sqrt3);
    d.dH = ulps(2) + sqrt3 * (ulps(9) + 2 * sqrt3 * ulps(8) / vl);
    return d;
}

// The largest change of term(NoV, NoL, NoH, VoH) over the 81 moves of its inputs.
glm::dvec3 response(const DotBudgets &d,
                    const std::function<glm::vec3(float, float, float, float)> &term) {
    const glm::dvec3 at = glm::dvec3(term(d.NoV, d.NoL, d.NoH, d.VoH));
    glm::dvec3 worst(0.0);
    auto moved = [](float x, double dx, int k) {
        return float(std::clamp(double(x) + double(k - 1) * dx, 0.0, 1.0));
    };
    for (int i = 0; i < 81; ++i) {
        const glm::dvec3 t =
            glm::dvec3(term(moved(d.NoV, d.dV, i % 3), moved(d.NoL, d.dL, i / 3 % 3),
                            moved(d.NoH, d.dH, i / 9 % 3), moved(d.VoH, d.dH, i / 27 % 3)));
        worst = glm::max(worst, glm::abs(t - at));
    }
    return worst;
}

// E's error, per channel (see above).
glm::dvec3 irradianceError(const FrameLight &light, const LightSample &ls, glm::vec3 p, double dL) {
    if (light.type == LightType::Directional) return glm::dvec3(0.0);
    glm::dvec3 e = ulps(5) * glm::abs(glm::dvec3(ls.E));
    if (light.type == LightType::Spot) {
        const glm::vec3 d = light.position - p;
        const glm::dvec3 unattenuated = glm::dvec3(light.color) / double(glm::dot(d, d));
        const double scale = 1.0 / std::max(0.001, std::cos(double(light.innerCone)) -
                                                       std::cos(double(light.outerCone)));
        e += unattenuated * (spotBound(light.innerCone, light.outerCone) + 4 * scale * dL);
    }
    return e;
}

// pbr-direct: emission + sum over lights f E NoL.
void addDirect(Budget &b, const KernelFrame &f, const ShadingPoint &sp, glm::vec3 v) {
    const SurfaceParams params = surfaceParams(sp);
    b.abs += ulps(1) * glm::dvec3(sp.emission);
    b.scale += glm::dvec3(sp.emission);
    for (const FrameLight &light : f.lights) {
        const LightSample ls = illuminate(light, sp.p);
        const DotBudgets d = dotBudgets(sp.n, v, ls.l);
        auto term = [&](float NoV, float NoL, float NoH, float VoH) {
            return evalBrdf(f.profile, params, NoV, NoL, NoH, VoH, LightKind::Punctual) * ls.E *
                   NoL;
        };
        const glm::dvec3 c = glm::dvec3(term(d.NoV, d.NoL, d.NoH, d.VoH));
        const BrdfTerms t =
            evalBrdfTerms(f.profile, params, d.NoV, d.NoL, d.NoH, d.VoH, LightKind::Punctual);
        glm::dvec3 termScale;
        for (int k = 0; k < 3; ++k)
            termScale[k] = (double(sp.baseColor[k]) * double(Fd_Lambert()) +
                            double(sp.specularFactor) * double(t.D) * double(t.V) *
                                std::max(double(kDielectricF0), double(sp.baseColor[k]))) *
                           double(ls.E[k]) * double(d.NoL);
        termScale = glm::max(termScale, c);
        const glm::dvec3 f0 = glm::dvec3(
            evalBrdf(f.profile, params, d.NoV, d.NoL, d.NoH, d.VoH, LightKind::Punctual));
        b.abs += ulps(24 + 1 + 1) * termScale + response(d, term) +
                 f0 * double(d.NoL) * irradianceError(light, ls, sp.p, d.dL);
        b.scale += termScale;
    }
}

// pbr-ibl's environment part: iblCompose at the constant tables.
void addIbl(Budget &b, const KernelFrame &f, const ShadingPoint &sp, glm::vec3 v) {
    const SurfaceParams params = surfaceParams(sp);
    const glm::vec3 irr = f.irradiance(sp.n);
    const glm::vec3 pre = f.prefiltered(reflectView(v, sp.n), 0.f);
    const DotBudgets d = dotBudgets(sp.n, v, v);  // NoV and its budget
    auto term = [&](float NoV, float, float, float) {
        return iblCompose(f.profile, params, NoV, irr, pre, f.lut.x, f.lut.y, sp.occlusion);
    };
    const glm::dvec3 c = glm::dvec3(term(d.NoV, 0.f, 0.f, 0.f));
    const double s =
        (double(std::max({irr.x, irr.y, irr.z})) + double(std::max({pre.x, pre.y, pre.z}))) *
        double(sp.occlusion);
    const glm::dvec3 termScale = glm::max(glm::dvec3(s), c);
    DotBudgets onlyNoV = d;
    onlyNoV.dL = onlyNoV.dH = 0;
    b.abs += ulps(14 + 1) * termScale + response(onlyNoV, term);
    b.scale += termScale;
}

// phong-normalmap: shadeBlinnPhong at the single light.
void addPhong(Budget &b, const KernelFrame &f, const ShadingPoint &sp, glm::vec3 v) {
    const FrameLight &light = f.lights[size_t(f.singleLight)];
    const LightSample ls = illuminate(light, sp.p);
    const DotBudgets d = dotBudgets(sp.n, v, ls.l);
    auto term = [&](float, float NoL, float NoH, float) {
        return shadeBlinnPhong(sp.baseColor, NoL, NoH, ls.E, f.ambientStrength, f.specularStrength,
                               f.shininess);
    };
    const glm::dvec3 c = glm::dvec3(term(0.f, d.NoL, d.NoH, 0.f));
    const glm::dvec3 specular =
        double(f.specularStrength) * double(Spec_BlinnPhong(d.NoH, f.shininess)) * glm::dvec3(ls.E);
    DotBudgets noNoV = d;
    noNoV.dV = 0;
    const glm::dvec3 e = irradianceError(light, ls, sp.p, d.dL);
    b.abs += ulps(4) * c + powBound(d.NoH, f.shininess) * specular + response(noNoV, term) +
             e * (glm::dvec3(sp.baseColor) * double(d.NoL) +
                  double(f.specularStrength) * double(Spec_BlinnPhong(d.NoH, f.shininess)));
    b.scale += c;
}

Twin kernelTwin(const std::string &function, const std::string &glslFile, const std::string &call,
                std::function<void(const float *, float *)> cpp, ToleranceAt tolerance,
                const KernelFrame &frame, const KernelTextures &textures) {
    Twin t;
    t.function = function;
    t.glslFiles = {glslFile};
    t.inputs = kKernelInputs;
    t.outputs = {"color.r", "color.g", "color.b"};
    t.glslHelpers = kPointAtGlsl;
    t.glsl = "put(0, " + call + ");";
    t.cpp = std::move(cpp);
    t.tolerance = std::move(tolerance);
    t.uniforms = [&frame, &textures](const GlProgram &p) { textures.bind(p, frame); };
    return t;
}

// unlit-texture: the base colour as it is. Budget: 0 (a copy).
TEST(GlslTwin, ShadeUnlitTexture) {
    const KernelFrame frame = kernelFrame(Profile::LearnOpenGL);
    const KernelTextures textures(frame);
    const Twin t = kernelTwin(
        "shadeUnlitTexture (unlit_texture.glsl)", "unlit_texture.glsl",
        "shadeUnlitTexture(pointAt())",
        [](const float *x, float *y) { put(y, 0, shadeUnlitTexture(pointAt(x))); }, everywhere(0),
        frame, textures);
    expectTwins(t, kernelPoints(Profile::LearnOpenGL, 21));
}

// mirror: the skybox at reflect(-v, nInterp), level 0. Budget: 0 (the lookup returns a
// face's stored floats; points near a cube edge are left out).
TEST(GlslTwin, ShadeMirror) {
    const KernelFrame frame = kernelFrame(Profile::LearnOpenGL);
    const KernelTextures textures(frame);
    const Twin t = kernelTwin(
        "shadeMirror (mirror.glsl)", "mirror.glsl", "shadeMirror(pointAt(), vec3At(6))",
        [&](const float *x, float *y) { put(y, 0, shadeMirror(frame, pointAt(x), vec3At(x, 6))); },
        everywhere(0), frame, textures);
    expectTwins(t, kernelPoints(Profile::LearnOpenGL, 22, true));
}

// phong-normalmap: the single light (the first point light of six lights of three
// kinds), ambientStrength 0.15, specularStrength 0.35, shininess 24 (not the defaults,
// so that the uniforms are seen to be read). Budget: addPhong.
TEST(GlslTwin, ShadePhongNormalmap) {
    const KernelFrame frame = kernelFrame(Profile::LearnOpenGL);
    ASSERT_EQ(frame.singleLight, 0);
    const KernelTextures textures(frame);
    const Twin t = kernelTwin(
        "shadePhongNormalmap (phong_normalmap.glsl)", "phong_normalmap.glsl",
        "shadePhongNormalmap(pointAt(), vec3At(6))",
        [&](const float *x, float *y) {
            put(y, 0, shadePhongNormalmap(frame, pointAt(x), vec3At(x, 6)));
        },
        [&](const float *x, int o) {
            Budget b;
            addPhong(b, frame, pointAt(x), vec3At(x, 6));
            return b.at(o);
        },
        frame, textures);
    expectTwins(t, kernelPoints(Profile::LearnOpenGL, 23));
}

// pbr-direct: emission + six lights (two point, two directional, two spot). Budget:
// addDirect.
void expectPbrDirectTwins(Profile profile, const std::string &name) {
    const KernelFrame frame = kernelFrame(profile);
    const KernelTextures textures(frame);
    const Twin t = kernelTwin(
        "shadePbrDirect (pbr_direct.glsl, " + name + ")", "pbr_direct.glsl",
        "shadePbrDirect(pointAt(), vec3At(6))",
        [&](const float *x, float *y) {
            put(y, 0, shadePbrDirect(frame, pointAt(x), vec3At(x, 6)));
        },
        [&](const float *x, int o) {
            Budget b;
            addDirect(b, frame, pointAt(x), vec3At(x, 6));
            return b.at(o);
        },
        frame, textures);
    expectTwins(t, kernelPoints(profile, 24));
}

TEST(GlslTwin, ShadePbrDirectLearnOpenGl) {
    expectPbrDirectTwins(Profile::LearnOpenGL, "learnopengl");
}

TEST(GlslTwin, ShadePbrDirectGltf) {
    expectPbrDirectTwins(Profile::Gltf, "gltf");
}

// pbr-ibl: pbr-direct (as above) + iblCompose at the constant tables. Budget: addDirect
// + addIbl, and 1 ULP for their sum.
void expectPbrIblTwins(Profile profile, const std::string &name) {
    const KernelFrame frame = kernelFrame(profile);
    const KernelTextures textures(frame);
    const Twin t = kernelTwin(
        "shadePbrIbl (pbr_ibl.glsl, " + name + ")", "pbr_ibl.glsl",
        "shadePbrIbl(pointAt(), vec3At(6))",
        [&](const float *x, float *y) { put(y, 0, shadePbrIbl(frame, pointAt(x), vec3At(x, 6))); },
        [&](const float *x, int o) {
            const ShadingPoint sp = pointAt(x);
            Budget b;
            addDirect(b, frame, sp, vec3At(x, 6));
            addIbl(b, frame, sp, vec3At(x, 6));
            b.abs += ulps(1) * b.scale;
            return b.at(o);
        },
        frame, textures);
    expectTwins(t, kernelPoints(profile, 25));
}

TEST(GlslTwin, ShadePbrIblLearnOpenGl) {
    expectPbrIblTwins(Profile::LearnOpenGL, "learnopengl");
}

TEST(GlslTwin, ShadePbrIblGltf) {
    expectPbrIblTwins(Profile::Gltf, "gltf");
}

}  // namespace
}  // namespace plumb
