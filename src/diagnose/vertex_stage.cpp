#include "diagnose/vertex_stage.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <glm/gtc/matrix_transform.hpp>
#include <sstream>

#include "core/error.h"
#include "core/rng.h"
#include "materials/mistakes.h"
#include "raster/gl_program.h"
#include "raster/vertex_capture.h"

namespace plumb {

namespace {

// A varying equals a form when their relative RMS difference is below this: float rounding
// of the same expression leaves ~1e-7, a different matrix leaves percents.
constexpr double kSameForm = 2e-3;
constexpr int kVertices = 64;

// The frame of the capture: every matrix general enough that no two forms coincide (a model
// matrix with an uneven scale, so that mat3(model) is not the normal matrix; a camera off
// the axes, so that view space is not world space translated).
struct Frame {
    std::vector<CaptureVertex> vertices;
    glm::mat4 model, view, projection;
    glm::mat3 normalMatrix;
    glm::vec3 eye, light;
};

Frame makeFrame() {
    Frame f;
    f.model = glm::translate(glm::mat4(1.f), glm::vec3(0.3f, -0.4f, 0.5f)) *
              glm::rotate(glm::mat4(1.f), 0.7f, glm::normalize(glm::vec3(1.f, 2.f, 3.f))) *
              glm::scale(glm::mat4(1.f), glm::vec3(1.4f, 0.6f, 1.1f));
    f.normalMatrix = glm::transpose(glm::inverse(glm::mat3(f.model)));
    f.eye = glm::vec3(2.1f, 1.3f, 3.4f);
    f.view = glm::lookAt(f.eye, glm::vec3(0.1f, -0.2f, 0.2f), glm::vec3(0.f, 1.f, 0.f));
    f.projection = glm::perspective(0.9f, 1.25f, 0.1f, 50.f);
    f.light = glm::vec3(1.9f, 3.1f, -1.2f);
    Rng rng(12, 34);
    auto u = [&] { return 2.f * rng.uniform() - 1.f; };
    for (int i = 0; i < kVertices; ++i) {
        CaptureVertex v;
        v.position = glm::vec3(u(), u(), u());
        glm::vec3 n;
        do n = glm::vec3(u(), u(), u());
        while (glm::length(n) < 0.2f);
        v.normal = glm::normalize(n);
        glm::vec3 t;
        do t = glm::vec3(u(), u(), u());
        while (glm::length(glm::cross(t, v.normal)) < 0.2f);
        t = glm::normalize(t - v.normal * glm::dot(v.normal, t));
        v.tangent = glm::vec4(t, i % 2 ? -1.f : 1.f);  // both handednesses
        v.uv = glm::vec2(rng.uniform(), rng.uniform());
        f.vertices.push_back(v);
    }
    return f;
}

// What a varying can be: the reference's quantities and their known wrong forms.
enum class Q {
    WorldPosition,
    ObjectPosition,
    ViewPosition,
    WorldPosition4,
    ObjectPosition4,
    ViewPosition4,
    WorldNormal,
    ObjectNormal,
    ModelNormal,
    ViewNormal,
    WorldTangent,
    ObjectTangent,
    NormalMatrixTangent,
    ViewTangent,
    Tangent4,
    Tangent4NoW,
    ObjectTangent4,
    Bitangent,
    BitangentNoW,
    BitangentNegated,
    Uv,
    UvFlipped,
    LightVector,
    LightVectorFlipped,
    ViewVector,
    ViewVectorFromOrigin,
    ViewSpaceViewVector,
    TangentLight,
    TangentLightTransposed,
    TangentCamera,
    TangentCameraTransposed,
    TangentPosition,
    TangentPositionTransposed,
    Tbn,
    TbnTransposed,
    Handedness,
};

struct Form {
    Q q;
    const char *what;
    int components;
    bool direction;  // compared after normalising each 3-vector (the fragment normalises)
};

const std::vector<Form> &forms() {
    static const std::vector<Form> f = {
        {Q::WorldPosition, "the world position (model * position)", 3, false},
        {Q::ObjectPosition, "the object-space position (position, no model matrix)", 3, false},
        {Q::ViewPosition, "the view-space position (view * model * position)", 3, false},
        {Q::WorldPosition4, "model * vec4(position, 1)", 4, false},
        {Q::ObjectPosition4, "vec4(position, 1), no model matrix", 4, false},
        {Q::ViewPosition4, "view * model * vec4(position, 1)", 4, false},
        {Q::WorldNormal, "the world normal (normalMatrix * normal)", 3, true},
        {Q::ObjectNormal, "the normal untransformed", 3, true},
        {Q::ModelNormal, "mat3(model) * normal", 3, true},
        {Q::ViewNormal, "a view-space normal (mat3(view) * normalMatrix * normal)", 3, true},
        {Q::WorldTangent, "the world tangent (mat3(model) * tangent.xyz)", 3, true},
        {Q::ObjectTangent, "the tangent untransformed", 3, true},
        {Q::NormalMatrixTangent, "normalMatrix * tangent.xyz", 3, true},
        {Q::ViewTangent, "a view-space tangent (mat3(view * model) * tangent.xyz)", 3, true},
        {Q::Tangent4, "vec4(mat3(model) * tangent.xyz, tangent.w)", 4, true},
        {Q::Tangent4NoW, "vec4(mat3(model) * tangent.xyz, 1): the handedness dropped", 4, true},
        {Q::ObjectTangent4, "the tangent untransformed", 4, true},
        {Q::Bitangent, "the bitangent (tangent.w * cross(N, T))", 3, true},
        {Q::BitangentNoW, "cross(N, T): the tangent's w ignored", 3, true},
        {Q::BitangentNegated, "cross(T, N) * tangent.w: the bitangent negated", 3, true},
        {Q::Uv, "the uv as given", 2, false},
        {Q::UvFlipped, "vec2(uv.x, 1 - uv.y)", 2, false},
        {Q::LightVector, "the direction to the light (lightPosition - worldPosition)", 3, true},
        {Q::LightVectorFlipped, "worldPosition - lightPosition: away from the light", 3, true},
        {Q::ViewVector, "the direction to the camera (cameraPosition - worldPosition)", 3, true},
        {Q::ViewVectorFromOrigin, "-worldPosition: the camera taken at the origin", 3, true},
        {Q::ViewSpaceViewVector, "-viewPosition (the view-space direction to the camera)", 3, true},
        {Q::TangentLight, "transpose(TBN) * lightPosition (the light in tangent space)", 3, false},
        {Q::TangentLightTransposed, "TBN * lightPosition", 3, false},
        {Q::TangentCamera, "transpose(TBN) * cameraPosition (the camera in tangent space)", 3,
         false},
        {Q::TangentCameraTransposed, "TBN * cameraPosition", 3, false},
        {Q::TangentPosition, "transpose(TBN) * worldPosition (the position in tangent space)", 3,
         false},
        {Q::TangentPositionTransposed, "TBN * worldPosition", 3, false},
        {Q::Handedness, "the tangent's handedness (tangent.w)", 1, false},
        {Q::Tbn, "mat3(T, B, N) (tangent space to world)", 9, true},
        {Q::TbnTransposed, "transpose(mat3(T, B, N)) (world to tangent space)", 9, true},
    };
    return f;
}

const Form &formOf(Q q) {
    for (const Form &f : forms())
        if (f.q == q) return f;
    throw std::logic_error("vertex stage: a form without a description");
}

// The quantity of form `q` at every vertex of the frame, its components one after another.
std::vector<float> valuesOf(Q q, const Frame &f) {
    std::vector<float> out;
    auto push = [&](const float *v, int n) { out.insert(out.end(), v, v + n); };
    const glm::mat3 m3(f.model), v3(f.view);
    for (const CaptureVertex &v : f.vertices) {
        const glm::vec4 world4 = f.model * glm::vec4(v.position, 1.f);
        const glm::vec3 world(world4), object = v.position;
        const glm::vec4 view4 = f.view * world4;
        const glm::vec3 N = glm::normalize(f.normalMatrix * v.normal);
        const glm::vec3 T = glm::normalize(m3 * glm::vec3(v.tangent));
        const glm::vec3 B = v.tangent.w * glm::cross(N, T);
        const glm::mat3 tbn(T, B, N), toTangent = glm::transpose(tbn);
        glm::vec4 r4(0.f);
        glm::vec3 r(0.f);
        glm::vec2 r2(0.f);
        glm::mat3 rm(1.f);
        int n = 3;
        switch (q) {
            case Q::WorldPosition:
                r = world;
                break;
            case Q::ObjectPosition:
                r = object;
                break;
            case Q::ViewPosition:
                r = glm::vec3(view4);
                break;
            case Q::WorldPosition4:
                r4 = world4, n = 4;
                break;
            case Q::ObjectPosition4:
                r4 = glm::vec4(object, 1.f), n = 4;
                break;
            case Q::ViewPosition4:
                r4 = view4, n = 4;
                break;
            case Q::WorldNormal:
                r = N;
                break;
            case Q::ObjectNormal:
                r = v.normal;
                break;
            case Q::ModelNormal:
                r = m3 * v.normal;
                break;
            case Q::ViewNormal:
                r = v3 * N;
                break;
            case Q::WorldTangent:
                r = T;
                break;
            case Q::ObjectTangent:
                r = glm::vec3(v.tangent);
                break;
            case Q::NormalMatrixTangent:
                r = f.normalMatrix * glm::vec3(v.tangent);
                break;
            case Q::ViewTangent:
                r = v3 * T;
                break;
            case Q::Tangent4:
                r4 = glm::vec4(T, v.tangent.w), n = 4;
                break;
            case Q::Tangent4NoW:
                r4 = glm::vec4(T, 1.f), n = 4;
                break;
            case Q::ObjectTangent4:
                r4 = v.tangent, n = 4;
                break;
            case Q::Bitangent:
                r = B;
                break;
            case Q::BitangentNoW:
                r = glm::cross(N, T);
                break;
            case Q::BitangentNegated:
                r = -B;
                break;
            case Q::Uv:
                r2 = v.uv, n = 2;
                break;
            case Q::UvFlipped:
                r2 = glm::vec2(v.uv.x, 1.f - v.uv.y), n = 2;
                break;
            case Q::LightVector:
                r = f.light - world;
                break;
            case Q::LightVectorFlipped:
                r = world - f.light;
                break;
            case Q::ViewVector:
                r = f.eye - world;
                break;
            case Q::ViewVectorFromOrigin:
                r = -world;
                break;
            case Q::ViewSpaceViewVector:
                r = -glm::vec3(view4);
                break;
            case Q::TangentLight:
                r = toTangent * f.light;
                break;
            case Q::TangentLightTransposed:
                r = tbn * f.light;
                break;
            case Q::TangentCamera:
                r = toTangent * f.eye;
                break;
            case Q::TangentCameraTransposed:
                r = tbn * f.eye;
                break;
            case Q::TangentPosition:
                r = toTangent * world;
                break;
            case Q::TangentPositionTransposed:
                r = tbn * world;
                break;
            case Q::Handedness:
                r.x = v.tangent.w, n = 1;
                break;
            case Q::Tbn:
                rm = tbn, n = 9;
                break;
            case Q::TbnTransposed:
                rm = toTangent, n = 9;
                break;
        }
        if (n == 1) push(&r.x, 1);
        if (n == 2) push(&r2.x, 2);
        if (n == 3) push(&r.x, 3);
        if (n == 4) push(&r4.x, 4);
        if (n == 9) push(&rm[0][0], 9);
    }
    return out;
}

// Each 3-vector of a record normalised (a direction's length is the fragment's business);
// a 4th component (a tangent's w) kept.
std::vector<float> directions(std::vector<float> v, int components) {
    for (size_t i = 0; i + size_t(components) <= v.size(); i += size_t(components))
        for (int c = 0; c + 3 <= components; c += 3) {
            float *p = &v[i + size_t(c)];
            const float len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
            if (len > 0.f)
                for (int k = 0; k < 3; ++k) p[k] /= len;
        }
    return v;
}

// The relative RMS difference of `a` from `b`.
double difference(const std::vector<float> &a, const std::vector<float> &b) {
    double d = 0, n = 0;
    for (size_t i = 0; i < a.size() && i < b.size(); ++i) {
        d += double(a[i] - b[i]) * double(a[i] - b[i]);
        n += double(b[i]) * double(b[i]);
    }
    if (!std::isfinite(d)) return INFINITY;
    return std::sqrt(d / std::max(n, 1e-30));
}

double formDifference(const CapturedVarying &v, const Form &form, const Frame &f) {
    const std::vector<float> ref = valuesOf(form.q, f);
    if (!form.direction) return difference(v.values, ref);
    return difference(directions(v.values, v.components), directions(ref, form.components));
}

// gl_Position's forms: the product projection * view * model with any of them left out,
// compared after the perspective divide (a program may scale the whole clip vector).
struct PositionForm {
    bool p, v, m;
    std::string text() const {
        std::string s;
        if (p) s += "projection * ";
        if (v) s += "view * ";
        if (m) s += "model * ";
        return s + "position";
    }
};

std::vector<float> normalisedDeviceCoordinates(const std::vector<glm::vec4> &clip) {
    std::vector<float> out;
    for (const glm::vec4 &c : clip) {
        const float w = std::abs(c.w) > 1e-6f ? c.w : 1.f;
        out.insert(out.end(), {c.x / w, c.y / w, c.z / w, c.w > 0.f ? 1.f : -1.f});
    }
    return out;
}

// "exactly" or "to 6.6e-08": how closely a varying equals a form.
std::string closeness(double x) {
    if (x == 0) return "exactly";
    std::ostringstream s;
    s.precision(2);
    s << "to " << x;
    return s.str();
}

std::string percent(double x) {
    std::ostringstream s;
    s.precision(x < 0.1 ? 2 : 3);
    s << 100 * x << "%";
    return s.str();
}

// The vertex shader's name of a contract uniform: its own when it reads it, else the bindings'
// (or the contract's), which the edit then declares.
std::string uniformName(VertexStage::Edit &e, const char *contract, const char *type,
                        const VertexCapture &c, const RasterOptions &o) {
    if (auto it = c.vertexUniforms.find(contract); it != c.vertexUniforms.end()) return it->second;
    auto b = o.bindings.find(contract);
    const std::string name = b != o.bindings.end() ? b->second : contract;
    e.declare.push_back(std::string("uniform ") + type + " " + name + ";");
    return name;
}

// The edit that writes form `right` in place of `wrong`, in the vertex shader's own names.
VertexStage::Edit editFor(const std::string &varying, Q wrong, Q right, const VertexCapture &c,
                          const RasterOptions &o) {
    VertexStage::Edit e;
    e.target = varying.substr(varying.rfind('.') + 1);
    auto uniform = [&](const char *contract, const char *type) {
        return uniformName(e, contract, type, c, o);
    };
    const std::string &P = c.attribute[0], &N = c.attribute[1], &T = c.attribute[2],
                      &UV = c.attribute[3];
    const bool tangent4 = c.attributeType[2] == GL_FLOAT_VEC4;
    auto model = [&] { return uniform("model", "mat4"); };
    auto worldPosition = [&] { return model() + " * vec4(" + P + ", 1.0)"; };
    switch (right) {
        case Q::WorldPosition:
            if (!P.empty()) e.replacement = "vec3(" + worldPosition() + ")";
            break;
        case Q::WorldPosition4:
            if (!P.empty()) e.replacement = worldPosition();
            break;
        case Q::WorldNormal:
            if (N.empty()) break;
            if (c.vertexUniforms.count("normalMatrix"))
                e.replacement = c.vertexUniforms.at("normalMatrix") + " * " + N;
            else
                e.replacement = "transpose(inverse(mat3(" + model() + "))) * " + N;
            break;
        case Q::WorldTangent:
            if (!T.empty())
                e.replacement = "mat3(" + model() + ") * " + T + (tangent4 ? ".xyz" : "");
            break;
        case Q::Tangent4:
            if (!T.empty() && tangent4)
                e.replacement = "vec4(mat3(" + model() + ") * " + T + ".xyz, " + T + ".w)";
            break;
        case Q::Uv:
            e.replacement = UV;
            break;
        case Q::Bitangent:
            if (wrong == Q::BitangentNegated) e.replacement = "-($)";
            if (wrong == Q::BitangentNoW && tangent4) e.replacement = "($) * " + T + ".w";
            break;
        case Q::LightVector:
            e.replacement = "-($)";
            break;
        case Q::ViewVector:  // from -worldPosition: cameraPosition - worldPosition
            e.replacement = uniform("cameraPosition", "vec3") + " + ($)";
            break;
        default:
            break;
    }
    if (e.replacement.empty()) e.target.clear();
    return e;
}

struct Label {
    const CapturedVarying *varying;
    const Form *form;  // null: no form
    double error;
};

}  // namespace

VertexStage judgeVertexStage(const GlContext &gl, const RasterOptions &o) {
    VertexStage out;
    std::string vert = o.vertPath, frag = o.fragPath;
    if (vert.empty()) {
        if (!rasterShaderDrawsObjects(o.shader)) return out;  // a skybox: nothing to judge
        vert = materialsDir() + "/glsl/surface.vert";
        frag = materialsDir() + "/glsl/" + o.shader + ".frag";
    }
    const Frame f = makeFrame();
    CaptureUniforms u;
    u.model = f.model;
    u.view = f.view;
    u.projection = f.projection;
    u.normalMatrix = f.normalMatrix;
    u.cameraPosition = f.eye;
    FrameLight light;
    light.position = f.light;
    light.color = glm::vec3(3.f, 2.5f, 2.f);
    u.lights = {light};
    u.singleLight = 0;
    // The program already compiled and linked whole for its images; a GL that cannot link
    // one of its stages alone (or capture a varying) leaves the stage unjudged, with the
    // reason, rather than the program refused.
    VertexCapture c;
    try {
        c = captureVertexStage(gl, vert, frag, o.bindings, f.vertices, u);
    } catch (const std::exception &e) {
        out.note = std::string("the vertex stage could not be captured: ") + e.what();
        return out;
    }
    if (c.loopsCut) {
        out.note = "a loop of the vertex shader did not finish on the capture's vertices";
        return out;
    }
    out.judged = true;

    // gl_Position.
    {
        const std::vector<float> ndc = normalisedDeviceCoordinates(c.position);
        double best = INFINITY;
        PositionForm bestForm{true, true, true};
        for (int bits = 7; bits >= 0; --bits) {
            const PositionForm pf{bool(bits & 4), bool(bits & 2), bool(bits & 1)};
            std::vector<glm::vec4> ref;
            for (const CaptureVertex &v : f.vertices) {
                glm::mat4 m(1.f);
                if (pf.p) m = m * f.projection;
                if (pf.v) m = m * f.view;
                if (pf.m) m = m * f.model;
                ref.push_back(m * glm::vec4(v.position, 1.f));
            }
            const double e = difference(ndc, normalisedDeviceCoordinates(ref));
            if (e < best) best = e, bestForm = pf;
        }
        if (best > kSameForm) {
            out.positionWrong = true;
            out.position =
                "no form plumb knows (it differs from projection * view * model * "
                "position)";
        } else {
            out.position = bestForm.text();
            out.positionWrong = !(bestForm.p && bestForm.v && bestForm.m);
        }
        if (out.positionWrong && best <= kSameForm) {
            Finding fd;
            fd.vertexStage = true;
            const bool vp = !(bestForm.p && bestForm.v);
            fd.id = vp ? "view-projection-missing" : "model-matrix-missing";
            std::string left;
            for (const auto &[on, name] : {std::pair<bool, const char *>{bestForm.p, "projection"},
                                           {bestForm.v, "view"},
                                           {bestForm.m, "model"}})
                if (!on) left += std::string(left.empty() ? "" : " and ") + name;
            fd.detail = "gl_Position = " + bestForm.text() + ": " + left + " left out";
            fd.evidence = "Your vertex shader, run on its own, puts every vertex at " +
                          bestForm.text() + " (" + closeness(best) +
                          "): the surfaces land elsewhere than the reference's, so the "
                          "shading cannot be judged until gl_Position = projection * view * "
                          "model * position.";
            out.findings.push_back(fd);
            VertexStage::Edit e;
            if (!c.attribute[0].empty()) {
                e.target = "gl_Position";
                const std::string projection = uniformName(e, "projection", "mat4", c, o);
                const std::string view = uniformName(e, "view", "mat4", c, o);
                const std::string model = uniformName(e, "model", "mat4", c, o);
                e.replacement = projection + " * " + view + " * " + model + " * vec4(" +
                                c.attribute[0] + ", 1.0)";
            }
            out.edits.push_back(e);
        }
    }

    // The varyings.
    std::vector<Label> labels;
    for (const CapturedVarying &v : c.varyings) {
        Label l{&v, nullptr, INFINITY};
        for (const Form &form : forms()) {
            if (form.components != v.components) continue;
            const double e = formDifference(v, form, f);
            if (e < l.error) l.error = e, l.form = &form;
        }
        if (l.error > kSameForm) l.form = nullptr;
        labels.push_back(l);
        out.varyings.push_back(
            "`" + v.name + "` = " + (l.form ? std::string(l.form->what) : "no form plumb knows"));
    }
    for (const std::string &s : c.notCaptured) out.varyings.push_back("`" + s + "` not captured");
    auto has = [&](std::initializer_list<Q> qs) {
        for (const Label &l : labels)
            if (l.form && std::find(qs.begin(), qs.end(), l.form->q) != qs.end()) return true;
        return false;
    };
    auto reads = [&](const char *name) { return c.fragmentUniforms.count(name) > 0; };
    const bool readsModel = reads("model") || reads("normalMatrix");
    const bool readsView = reads("view");
    const bool worldPosition = has({Q::WorldPosition, Q::WorldPosition4});
    const bool worldNormal = has({Q::WorldNormal});
    for (const Label &l : labels) {
        if (!l.form) continue;
        std::string id;
        Q right = l.form->q;
        switch (l.form->q) {
            case Q::ObjectPosition:
            case Q::ObjectPosition4:
                if (!readsModel && !worldPosition && !has({Q::ViewPosition, Q::ViewPosition4}))
                    id = "model-matrix-missing";
                right = l.form->components == 4 ? Q::WorldPosition4 : Q::WorldPosition;
                break;
            case Q::ViewPosition:
            case Q::ViewPosition4:
                if (!readsView) id = "view-space-mixed";
                right = l.form->components == 4 ? Q::WorldPosition4 : Q::WorldPosition;
                break;
            case Q::ViewVectorFromOrigin:
                id = "view-space-mixed";
                right = Q::ViewVector;
                break;
            case Q::ObjectNormal:
            case Q::ModelNormal:
                if (!readsModel && !worldNormal) id = "normal-matrix-missing";
                right = Q::WorldNormal;
                break;
            case Q::ViewNormal:
                if (!readsView && !worldNormal) id = "normal-matrix-missing";
                right = Q::WorldNormal;
                break;
            case Q::ObjectTangent:
            case Q::ObjectTangent4:
                if (!readsModel && !has({Q::WorldTangent, Q::Tangent4}))
                    id = "normal-matrix-missing";
                right = l.form->components == 4 ? Q::Tangent4 : Q::WorldTangent;
                break;
            case Q::Tangent4NoW:
                if (!has({Q::Bitangent})) id = "tangent-handedness-ignored";
                right = Q::Tangent4;
                break;
            case Q::BitangentNoW:
                id = "tangent-handedness-ignored";
                right = Q::Bitangent;
                break;
            case Q::BitangentNegated:
                id = "normal-green-flipped";
                right = Q::Bitangent;
                break;
            case Q::UvFlipped:
                if (!has({Q::Uv})) id = "uv-v-flipped";
                right = Q::Uv;
                break;
            case Q::LightVectorFlipped:
                id = "light-direction-flipped";
                right = Q::LightVector;
                break;
            case Q::TangentLightTransposed:
                id = "tbn-transposed";
                right = Q::TangentLight;
                break;
            case Q::TangentCameraTransposed:
                id = "tbn-transposed";
                right = Q::TangentCamera;
                break;
            case Q::TangentPositionTransposed:
                id = "tbn-transposed";
                right = Q::TangentPosition;
                break;
            default:
                break;
        }
        if (id.empty()) continue;
        const bool already = std::any_of(out.findings.begin(), out.findings.end(),
                                         [&](const Finding &x) { return x.id == id; });
        const double rightError = formDifference(*l.varying, formOf(right), f);
        std::string why;
        if (id == "view-space-mixed" && right != Q::ViewVector)
            why =
                " while the fragment shader lights with the world-space lightPosition and "
                "cameraPosition (it never reads `view`)";
        if (id == "normal-matrix-missing" && l.form->q == Q::ViewNormal)
            why = ", lit with world-space lights (the fragment shader never reads `view`)";
        const std::string sentence = "`" + l.varying->name + "` = " + l.form->what + why + " (" +
                                     closeness(l.error) + "; " + formOf(right).what +
                                     " differs by " + percent(rightError) + ")";
        if (already) {
            for (Finding &x : out.findings)
                if (x.id == id) x.evidence += " Also " + sentence + ".";
            continue;
        }
        out.edits.push_back(editFor(l.varying->name, l.form->q, right, c, o));
        Finding fd;
        fd.id = id;
        fd.vertexStage = true;
        fd.detail = "`" + l.varying->name + "` = " + l.form->what;
        fd.evidence = "Your vertex shader, run on its own on " + std::to_string(kVertices) +
                      " vertices under a model matrix that rotates, translates and scales "
                      "unevenly: " +
                      sentence + ". This is in the program whatever the scene shows.";
        out.findings.push_back(fd);
    }
    if (worldNormal) out.measuredRight.push_back("normal-matrix-missing");
    for (Finding &fd : out.findings) {
        const MistakeInfo *info = findMistake(fd.id);
        fd.stage = info ? mistakeStageName(info->stage) : "vertex stage";
    }
    return out;
}

}  // namespace plumb
