#include "capture/scene_export.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <tuple>

#include <glm/glm.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

#include "image/image_io.h"
#include "raster/glsl_tokens.h"
#include "raster/shader_contract.h"

namespace plumb {

namespace fs = std::filesystem;

std::optional<std::vector<uint32_t>> readIndices(const std::string &blob, const std::string &type,
                                                 long long count, long long offset,
                                                 std::string *reason) {
    const size_t size = type == "GL_UNSIGNED_INT"     ? 4
                        : type == "GL_UNSIGNED_SHORT" ? 2
                        : type == "GL_UNSIGNED_BYTE"  ? 1
                                                      : 0;
    if (size == 0) return *reason = "index type " + type + " is not one plumb reads", std::nullopt;
    if (count < 0 || offset < 0 || size_t(offset) + size_t(count) * size > blob.size())
        return *reason = "the element buffer holds " + std::to_string(blob.size()) +
                         " bytes, fewer than the draw reads",
               std::nullopt;
    std::vector<uint32_t> out(static_cast<size_t>(count));
    for (size_t i = 0; i < out.size(); ++i) {
        uint32_t v = 0;
        std::memcpy(&v, blob.data() + offset + i * size,
                    size);  // little-endian, as x86 and ARM store it
        out[i] = v;
    }
    return out;
}

namespace {

// One input of the vertex shader: its name, its explicit location (-1 when none) and where the
// declaration sits in the token list (for rewriting the location).
struct VertexInput {
    std::string name;
    int location = -1;
    size_t inToken = 0;        // the `in` (or `attribute`) token
    size_t layoutToken = 0;    // the `layout` token, when there is one
    size_t locationToken = 0;  // the location's number token, 0 when none
};

std::vector<VertexInput> vertexInputs(const std::string &source, const std::vector<GlslToken> &t) {
    const auto at = [&](size_t i) {
        return i < t.size() ? tokenText(source, t[i]) : std::string();
    };
    std::vector<VertexInput> out;
    VertexInput pending;
    bool inLayout = false;
    for (size_t i = 0; i < t.size(); ++i) {
        const std::string w = at(i);
        if (t[i].kind == GlslToken::Kind::Directive) continue;
        if (w == "layout" && at(i + 1) == "(") {
            pending = {};
            pending.layoutToken = i;
            inLayout = true;
            size_t j = i + 2;
            for (; j < t.size() && at(j) != ")"; ++j)
                if (at(j) == "location" && at(j + 1) == "=") {
                    pending.location = std::atoi(at(j + 2).c_str());
                    pending.locationToken = j + 2;
                }
            i = j;
            continue;
        }
        if ((w == "in" || w == "attribute") && i + 2 < t.size() && at(i + 2) != "{") {
            VertexInput v = inLayout ? pending : VertexInput{};
            v.name = at(i + 2);
            v.inToken = i;
            out.push_back(v);
            i += 2;
        }
        if (w == ";" || w == "{" || w == "}") inLayout = false, pending = {};
    }
    return out;
}

// The contract's locations (docs/CONTRACT.md "Shader contract").
const std::map<std::string, int> kContractLocation = {
    {"position", 0}, {"normal", 1}, {"tangent", 2}, {"uv", 3}};

// The role a vertex input's name states, nullptr when it states none.
const char *roleByName(const std::string &name) {
    const std::string n = lowerCase(name);
    const auto has = [&](const char *w) { return n.find(w) != std::string::npos; };
    if (has("bitangent") || has("binormal")) return nullptr;  // no contract data for these
    if (has("tangent")) return "tangent";
    if (has("normal")) return "normal";
    if (has("pos") || n == "vertex") return "position";
    if (has("uv") || has("tex") || has("coord")) return "uv";
    return nullptr;
}

// Role -> input: the names first (LearnOpenGL puts uvs at location 2, where the contract has
// the tangent), then the contract's locations for the inputs no name claims.
std::map<std::string, std::string> attributeRoles(const std::vector<VertexInput> &inputs) {
    std::map<std::string, std::string> roles;
    std::set<std::string> assigned;
    for (const VertexInput &v : inputs)
        if (const char *r = roleByName(v.name); r && !roles.count(r))
            roles[r] = v.name, assigned.insert(v.name);
    static const char *kByLocation[4] = {"position", "normal", "tangent", "uv"};
    for (const VertexInput &v : inputs)
        if (!assigned.count(v.name) && v.location >= 0 && v.location < 4 &&
            !roles.count(kByLocation[v.location]))
            roles[kByLocation[v.location]] = v.name, assigned.insert(v.name);
    return roles;
}

// The vertex shader with its inputs moved to the contract's locations, so that plumb's
// harness feeds each the attribute of its role; an input of no role that sat on a contract
// location moves past them (it reads the constant 0, as it would in the harness anyway).
std::string contractVertexSource(const std::string &source,
                                 const std::map<std::string, std::string> &roles) {
    const std::vector<GlslToken> t = tokenizeGlsl(source);
    const std::vector<VertexInput> inputs = vertexInputs(source, t);
    struct Edit {
        size_t begin, end;
        std::string text;
    };
    std::vector<Edit> edits;
    int spare = 8;
    for (const VertexInput &v : inputs) {
        int location = -1;
        for (const auto &[role, name] : roles)
            if (name == v.name) location = kContractLocation.at(role);
        if (location < 0) {
            if (v.location < 0 || v.location > 3) continue;
            location = spare++;
        }
        if (location == v.location) continue;
        if (v.locationToken)
            edits.push_back(
                {t[v.locationToken].begin, t[v.locationToken].end, std::to_string(location)});
        else if (v.layoutToken)  // layout(...) without a location: one more qualifier
            edits.push_back({t[v.layoutToken + 1].end, t[v.layoutToken + 1].end,
                             "location = " + std::to_string(location) + ", "});
        else
            edits.push_back({t[v.inToken].begin, t[v.inToken].begin,
                             "layout(location = " + std::to_string(location) + ") "});
    }
    std::string out = source;
    for (auto e = edits.rbegin(); e != edits.rend(); ++e)
        out.replace(e->begin, e->end - e->begin, e->text);
    return out;
}

// The triangles a draw's vertices make (OpenGL 4.6 core, section 10.1: strip triangle i is
// (i, i+1, i+2) for even i and (i+1, i, i+2) for odd i, which keeps one winding; fan
// triangle i is (0, i+1, i+2)); degenerate ones, a strip's row joins, are dropped.
std::optional<std::vector<uint32_t>> triangleList(const std::string &mode,
                                                  const std::vector<uint32_t> &v,
                                                  std::string *why) {
    std::vector<uint32_t> out;
    const auto add = [&](uint32_t a, uint32_t b, uint32_t c) {
        if (a != b && b != c && a != c) out.insert(out.end(), {a, b, c});
    };
    if (mode == "GL_TRIANGLES") {
        if (v.size() % 3)
            return *why = "it draws " + std::to_string(v.size()) + " indices, not whole triangles",
                   std::nullopt;
        for (size_t i = 0; i + 2 < v.size(); i += 3) add(v[i], v[i + 1], v[i + 2]);
    } else if (mode == "GL_TRIANGLE_STRIP") {
        for (size_t i = 0; i + 2 < v.size(); ++i)
            i % 2 ? add(v[i + 1], v[i], v[i + 2]) : add(v[i], v[i + 1], v[i + 2]);
    } else if (mode == "GL_TRIANGLE_FAN") {
        for (size_t i = 1; i + 1 < v.size(); ++i) add(v[0], v[i], v[i + 1]);
    } else {
        return *why = "it draws " + mode + ", not triangles", std::nullopt;
    }
    if (out.empty()) return *why = "it draws no triangle", std::nullopt;
    return out;
}

// The triangles wound as glTF's front faces (counter-clockwise, glTF 2.0 section 3.7.2.1)
// for the faces the application shows. With GL_CULL_FACE on, the faces its glFrontFace and
// glCullFace keep; with it off (GL's default) it shows both sides and shades them with the
// vertex normals as they are, so each triangle is wound to face where its vertex normals
// point (LearnOpenGL's sphere strip winds clockwise seen from outside, which the course never
// notices without culling).
void orientTriangles(const CapturedDraw &d, const nlohmann::json &vertices, uint32_t base,
                     const std::map<std::string, std::string> &roles,
                     std::vector<uint32_t> &triangles) {
    const auto set = [&](const std::string &key, const std::string &arg) {
        const auto c = d.state.lastSet.find(key);
        return c == d.state.lastSet.end() ? std::string() : c->second.text(arg);
    };
    const auto cull = d.state.lastSet.find("GL_CULL_FACE");
    const auto flip = [&](size_t t) { std::swap(triangles[t + 1], triangles[t + 2]); };
    if (cull != d.state.lastSet.end() && cull->second.name == "glEnable") {
        if ((set("glFrontFace", "mode") == "GL_CW") != (set("glCullFace", "mode") == "GL_FRONT"))
            for (size_t t = 0; t + 2 < triangles.size(); t += 3) flip(t);
        return;
    }
    const auto value = [&](const std::string &role, uint32_t i) {
        const auto r = roles.find(role);
        const nlohmann::json &v = vertices[i - base];
        std::vector<double> f = r != roles.end() && v.contains(r->second)
                                    ? uniformNumbers(v[r->second])
                                    : std::vector<double>{};
        f.resize(3, 0.0);
        return glm::dvec3(f[0], f[1], f[2]);
    };
    for (size_t t = 0; t + 2 < triangles.size(); t += 3) {
        const glm::dvec3 p0 = value("position", triangles[t]),
                         p1 = value("position", triangles[t + 1]),
                         p2 = value("position", triangles[t + 2]);
        const glm::dvec3 n = value("normal", triangles[t]) + value("normal", triangles[t + 1]) +
                             value("normal", triangles[t + 2]);
        if (glm::dot(glm::cross(p1 - p0, p2 - p0), n) < 0) flip(t);
    }
}

// Finds the program's uniform for each contract name: the bindings file's name, the
// contract's own, then a declared one (of one of `types`, with a value in the dump) whose
// name holds every word of one of `words` and none of `not`. A name is given to one
// contract name only.
class UniformNames {
  public:
    UniformNames(const CapturedDraw &d, const std::map<std::string, std::string> &bindings)
        : d_(d), bindings_(bindings) {}

    std::string find(const std::vector<std::string> &contracts,
                     const std::vector<std::string> &types,
                     const std::vector<std::vector<std::string>> &words,
                     const std::vector<std::string> &excluded = {}) {
        for (const std::string &contract : contracts)
            if (const auto b = bindings_.find(contract);
                b != bindings_.end() && declared(b->second, types))
                return claim(b->second);
        for (const std::string &contract : contracts)
            if (declared(contract, types)) return claim(contract);
        for (const std::vector<std::string> &all : words)
            for (const UniformDeclaration &u : d_.declarations) {
                if (!declared(u.name, types)) continue;
                const std::string n = lowerCase(u.name);
                const auto has = [&](const std::string &w) {
                    return n.find(w) != std::string::npos;
                };
                if (std::all_of(all.begin(), all.end(), has) &&
                    std::none_of(excluded.begin(), excluded.end(), has))
                    return claim(u.name);
            }
        return "";
    }

    const UniformDeclaration *declaration(const std::string &name) const {
        for (const UniformDeclaration &u : d_.declarations)
            if (u.name == name) return &u;
        return nullptr;
    }

  private:
    bool declared(const std::string &name, const std::vector<std::string> &types) const {
        if (claimed_.count(name) || !d_.dump.uniform(name)) return false;
        const UniformDeclaration *u = declaration(name);
        return u && std::find(types.begin(), types.end(), u->type) != types.end();
    }
    std::string claim(const std::string &name) {
        claimed_.insert(name);
        return name;
    }
    const CapturedDraw &d_;
    const std::map<std::string, std::string> &bindings_;
    std::set<std::string> claimed_;
};

// The uniforms of a program that plumb's scene models, by role.
struct ProgramNames {
    std::string model, view, projection, normalMatrix, camera;
    std::string lightPositions, lightColors, lightCount;
    std::string baseColor, metallic, roughness;
    std::map<std::string, SamplerRole> samplers;  // sampler2D / samplerCube name -> role
};

ProgramNames programNames(const CapturedDraw &d,
                          const std::map<std::string, std::string> &bindings) {
    UniformNames u(d, bindings);
    ProgramNames n;
    n.model = u.find({"model"}, {"mat4"}, {{"model"}, {"world"}}, {"view", "proj"});
    n.view = u.find({"view"}, {"mat4"}, {{"view"}, {"camera"}}, {"proj", "model"});
    n.projection = u.find({"projection"}, {"mat4"}, {{"proj"}, {"persp"}}, {"view", "model"});
    n.normalMatrix = u.find({"normalMatrix"}, {"mat3", "mat4"}, {{"normal", "mat"}});
    n.camera = u.find({"cameraPosition"}, {"vec3"}, {{"cam", "pos"}, {"view", "pos"}, {"eye"}},
                      {"light", "lamp"});
    n.lightPositions =
        u.find({"lightPositions", "lightPosition"}, {"vec3"}, {{"light", "pos"}, {"lamp", "pos"}});
    n.lightColors =
        u.find({"lightColors", "lightColor"}, {"vec3"}, {{"light", "col"}, {"lamp", "col"}});
    n.lightCount =
        u.find({"lightCount"}, {"int"}, {{"light", "count"}, {"nr", "light"}, {"num", "light"}});
    n.baseColor = u.find({"baseColorFactor"}, {"vec3", "vec4"},
                         {{"albedo"},
                          {"base", "col"},
                          {"diffuse"},
                          {"object", "col"},
                          {"material", "col"},
                          {"surface", "col"}},
                         {"light", "lamp", "ambient", "spec", "emiss", "sky", "clear", "fog"});
    n.metallic = u.find({"metallicFactor"}, {"float"}, {{"metal"}});
    n.roughness = u.find({"roughnessFactor"}, {"float"}, {{"rough"}});
    for (const UniformDeclaration &s : d.declarations)
        if ((s.type == "sampler2D" || s.type == "samplerCube") && d.dump.uniform(s.name) &&
            d.dump.uniform(s.name)->is_number())
            n.samplers[s.name] =
                samplerRole(s.name, s.type, d.fragmentSource + "\n" + d.vertexSource, bindings);
    return n;
}

std::optional<glm::dmat4> mat4(const CapturedDraw &d, const std::string &name) {
    return name.empty() ? std::nullopt : uniformMat4(*d.dump.uniform(name));
}

std::vector<double> numbers(const CapturedDraw &d, const std::string &name) {
    return name.empty() ? std::vector<double>{} : uniformNumbers(*d.dump.uniform(name));
}

nlohmann::json array3(glm::dvec3 v) {
    return {v.x, v.y, v.z};
}

bool isArray(const UniformNames &u, const std::string &name) {
    const UniformDeclaration *decl = name.empty() ? nullptr : u.declaration(name);
    return decl && decl->arraySize > 0;
}

// The per-object uniforms: what each node of a run of draws may set differently.
std::set<std::string> perObject(const ProgramNames &n) {
    std::set<std::string> s = {n.model, n.normalMatrix, n.baseColor, n.metallic, n.roughness};
    for (const auto &[name, role] : n.samplers)
        if (role == SamplerRole::Colour || role == SamplerRole::Normal) s.insert(name);
    s.erase("");
    return s;
}

}  // namespace

std::string frameSetupKey(const CapturedDraw &d,
                          const std::map<std::string, std::string> &bindings) {
    const std::set<std::string> own = perObject(programNames(d, bindings));
    nlohmann::json key = {{"vert", d.vertexSource}, {"frag", d.fragmentSource}};
    for (auto it = d.dump.uniforms.begin(); it != d.dump.uniforms.end(); ++it) {
        std::string base = it.key();
        if (const size_t bracket = base.find('['); bracket != std::string::npos)
            base.resize(bracket);
        if (!own.count(base)) key["uniforms"][it.key()] = it.value();
    }
    if (const DumpImage *fb = d.dump.colourBuffer()) key["size"] = {fb->width, fb->height};
    return key.dump();
}

std::optional<std::vector<glm::dvec4>> clipPositions(
    const CapturedDraw &d, const std::map<std::string, std::string> &bindings) {
    const std::map<std::string, std::string> roles =
        attributeRoles(vertexInputs(d.vertexSource, tokenizeGlsl(d.vertexSource)));
    const ProgramNames n = programNames(d, bindings);
    const auto position = roles.find("position");
    if (position == roles.end() || n.view.empty() || n.projection.empty() ||
        !d.dump.buffers.contains("vertices") || !d.dump.buffers["vertices"].is_array())
        return std::nullopt;
    // gl_Position's expression names the matrices and the position (a skybox's
    // mat4(mat3(view)) and .xyww would too, but then it also names other functions).
    const std::string source = d.vertexSource;
    const size_t at = source.find("gl_Position");
    if (at == std::string::npos) return std::nullopt;
    const std::string expression = source.substr(at, source.find(';', at) - at);
    for (const std::string &name : {n.projection, n.view})
        if (expression.find(name) == std::string::npos) return std::nullopt;
    if (expression.find("mat3") != std::string::npos ||
        expression.find(".xyww") != std::string::npos)
        return std::nullopt;
    const std::optional<glm::dmat4> model = mat4(d, n.model), view = mat4(d, n.view),
                                    proj = mat4(d, n.projection);
    if (!view || !proj) return std::nullopt;
    const glm::dmat4 m = *proj * *view * model.value_or(glm::dmat4(1.0));
    std::vector<glm::dvec4> out;
    for (const nlohmann::json &v : d.dump.buffers["vertices"]) {
        if (!v.contains(position->second)) return std::nullopt;
        std::vector<double> p = uniformNumbers(v[position->second]);
        if (p.size() < 3) return std::nullopt;
        out.push_back(m * glm::dvec4(p[0], p[1], p[2], 1.0));
    }
    return out;
}

std::optional<nlohmann::json> verticesFromBuffers(
    const CapturedDraw &d, uint32_t base, size_t count,
    const std::function<const std::string *(uint64_t)> &blob, std::string *why) {
    if (!d.dump.buffers.contains("vertices") || !d.dump.buffers["vertices"].is_array() ||
        d.dump.buffers["vertices"].empty())
        return *why = "the state dump holds no vertex buffer", std::nullopt;
    const nlohmann::json &dumped = d.dump.buffers["vertices"];
    const auto arrays = d.state.vaoAttributes.find(d.state.currentVao);
    if (arrays == d.state.vaoAttributes.end())
        return *why = "the trace sets no vertex attribute array for vertex array " +
                      std::to_string(d.state.currentVao),
               std::nullopt;
    // Attribute array `a`'s component `c` of vertex `v`, nullopt past its buffer's data.
    const auto component = [&](const VertexAttribute &a, const std::string &data, size_t v,
                               int c) -> std::optional<double> {
        const size_t stride = a.stride ? size_t(a.stride) : size_t(a.size) * 4;
        const size_t at = size_t(a.offset) + v * stride + size_t(c) * 4;
        if (at + 4 > data.size()) return std::nullopt;
        float f;
        std::memcpy(&f, data.data() + at, 4);  // little-endian, as x86 and ARM store it
        return double(f);
    };
    nlohmann::json out = nlohmann::json::array();
    for (size_t v = 0; v < count; ++v) out.push_back(nlohmann::json::object());
    std::set<int> used;
    for (auto input = dumped[0].begin(); input != dumped[0].end(); ++input) {
        const std::string &name = input.key();
        int match = -1;
        for (const auto &[index, a] : arrays->second) {
            if (!a.enabled || a.type != "GL_FLOAT" || used.count(index)) continue;
            const auto b = d.state.buffers.find(a.buffer);
            const std::string *data =
                b == d.state.buffers.end() ? nullptr : blob(b->second.dataCall);
            if (!data) continue;
            bool same = true;
            for (size_t v = 0; v < std::min<size_t>(dumped.size(), 64) && same; ++v) {
                const std::vector<double> want = dumped[v].contains(name)
                                                     ? uniformNumbers(dumped[v][name])
                                                     : std::vector<double>{};
                same = !want.empty();
                for (size_t c = 0; c < want.size() && c < size_t(a.size) && same; ++c) {
                    const std::optional<double> got = component(a, *data, base + v, int(c));
                    same = got &&
                           std::fabs(*got - want[c]) <= 1e-6 * std::max(1.0, std::fabs(want[c]));
                }
            }
            if (same) {
                match = index;
                break;
            }
        }
        if (match < 0)
            return *why = "no GL_FLOAT attribute array of the vertex array holds input " + name,
                   std::nullopt;
        used.insert(match);
        const VertexAttribute &a = arrays->second.at(match);
        const std::string &data = *blob(d.state.buffers.at(a.buffer).dataCall);
        for (size_t v = 0; v < count; ++v) {
            nlohmann::json value = nlohmann::json::array();
            for (int c = 0; c < a.size; ++c) {
                const std::optional<double> f = component(a, data, base + v, c);
                if (!f)
                    return *why = "the array buffer of input " + name + " holds " +
                                  std::to_string(data.size()) + " bytes, fewer than the draw reads",
                           std::nullopt;
                value.push_back(*f);
            }
            out[v][name] = value;
        }
    }
    return out;
}

DrawScene exportDrawScene(const std::vector<const CapturedDraw *> &draws,
                          const std::vector<DrawGeometry> &geometry,
                          const std::map<std::string, std::string> &bindings,
                          const std::optional<std::array<Image, 6>> &sky, const std::string &dir) {
    DrawScene out;
    const auto fail = [&](const CapturedDraw &d, const std::string &why) {
        out.reason =
            (draws.size() > 1 ? "draw call " + std::to_string(d.call.number) + ": " : "") + why;
        return out;
    };
    if (draws.empty() || draws.size() != geometry.size()) {
        out.reason = "no draw";
        return out;
    }
    const CapturedDraw &first = *draws[0];
    const std::vector<GlslToken> tokens = tokenizeGlsl(first.vertexSource);
    const std::map<std::string, std::string> roles =
        attributeRoles(vertexInputs(first.vertexSource, tokens));
    if (!roles.count("position"))
        return fail(first, "no vertex input of the vertex shader is a position");
    const UniformNames declarations(first, bindings);
    const ProgramNames names = programNames(first, bindings);
    // The camera, from the first draw (the run shares it).
    const std::optional<glm::dmat4> view = mat4(first, names.view),
                                    proj = mat4(first, names.projection);
    if (!view || !proj)
        return fail(first,
                    "no view and projection matrices found among the uniforms (name them in the "
                    "bindings file: \"view\", \"projection\")");
    const glm::dmat4 &p = *proj;
    // A symmetric perspective (glm::perspective, gluPerspective): p[2][3] = -1, no skew.
    if (std::fabs(p[2][3] + 1.0) > 1e-6 || std::fabs(p[3][3]) > 1e-6 || std::fabs(p[2][0]) > 1e-6 ||
        std::fabs(p[2][1]) > 1e-6)
        return fail(first,
                    "the projection " + names.projection + " is not a symmetric perspective");
    const DumpImage *fb = first.dump.colourBuffer();
    if (!fb) return fail(first, "the dump holds no colour buffer");
    out.width = fb->width, out.height = fb->height;
    const double aspect = p[1][1] / p[0][0];
    if (std::fabs(aspect - double(out.width) / out.height) > 0.01 * aspect)
        return fail(first, "the projection's aspect (" + std::to_string(aspect) +
                               ") is not the framebuffer's");
    const glm::dmat4 cameraToWorld = glm::inverse(*view);
    const glm::dvec3 eye(cameraToWorld[3]), forward = -glm::dvec3(cameraToWorld[2]),
                                            up(cameraToWorld[1]);
    const double yfov = 2.0 * std::atan(1.0 / p[1][1]);
    const double znear = p[3][2] / (p[2][2] - 1.0), zfar = p[3][2] / (p[2][2] + 1.0);

    fs::create_directories(dir);
    std::string bin;
    nlohmann::json accessors = nlohmann::json::array(), views = nlohmann::json::array(),
                   meshes = nlohmann::json::array(), materials = nlohmann::json::array(),
                   images = nlohmann::json::array(), textures = nlohmann::json::array(),
                   nodes = nlohmann::json::array();
    std::vector<std::pair<std::string, nlohmann::json>> geometries;  // bytes -> primitive
    std::map<std::string, size_t> imageOf;                           // encoded -> texture
    std::map<std::string, size_t> meshOf;                            // primitive -> mesh
    const auto addView = [&](const std::string &bytes) {
        views.push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes.size()}});
        bin += bytes;
        return views.size() - 1;
    };
    for (size_t k = 0; k < draws.size(); ++k) {
        const CapturedDraw &d = *draws[k];
        // The mesh.
        const std::optional<std::vector<uint32_t>> &indices = geometry[k].indices;
        if (!geometry[k].vertices &&
            (!d.dump.buffers.contains("vertices") || !d.dump.buffers["vertices"].is_array()))
            return fail(d, "the state dump holds no vertex buffer");
        const nlohmann::json &vertices =
            geometry[k].vertices ? *geometry[k].vertices : d.dump.buffers["vertices"];
        if (vertices.empty()) return fail(d, "the state dump holds no vertex");
        std::vector<uint32_t> drawn;
        if (indices)
            drawn = *indices;
        else
            for (long long i = 0; i < d.call.integer("count", 0); ++i)
                drawn.push_back(uint32_t(d.call.integer("first", 0) + i));
        std::string why;
        std::optional<std::vector<uint32_t>> index = triangleList(d.call.text("mode"), drawn, &why);
        if (!index) return fail(d, why);
        const uint32_t maxIndex = *std::max_element(index->begin(), index->end());
        const uint32_t base = indices ? 0 : uint32_t(d.call.integer("first", 0));
        if (maxIndex - base >= vertices.size())
            return fail(d, "the dump holds " + std::to_string(vertices.size()) +
                               " vertices, the draw reads index " + std::to_string(maxIndex));
        orientTriangles(d, vertices, base, roles, *index);
        const uint32_t used = maxIndex - base + 1;
        struct Stream {
            const char *gltf, *type;
            size_t n;
            std::string bytes;
            glm::vec3 lo{INFINITY}, hi{-INFINITY};
        };
        std::vector<Stream> streams;
        for (const auto &[role, gltf, n, type] :
             {std::tuple{"position", "POSITION", size_t(3), "VEC3"},
              std::tuple{"normal", "NORMAL", size_t(3), "VEC3"},
              std::tuple{"tangent", "TANGENT", size_t(4), "VEC4"},
              std::tuple{"uv", "TEXCOORD_0", size_t(2), "VEC2"}}) {
            const auto r = roles.find(role);
            if (r == roles.end() || !vertices[0].contains(r->second)) continue;
            Stream s{gltf, type, n, {}};
            for (uint32_t i = base; i < base + used; ++i) {
                std::vector<double> f;
                if (vertices[i - base].contains(r->second))
                    f = uniformNumbers(vertices[i - base][r->second]);
                f.resize(n, n == 4 ? 1.0 : 0.0);  // a vec3 tangent has handedness +1
                std::vector<float> v(f.begin(), f.end());
                s.bytes.append(reinterpret_cast<const char *>(v.data()), n * 4);
                if (n == 3)
                    s.lo = glm::min(s.lo, glm::make_vec3(v.data())),
                    s.hi = glm::max(s.hi, glm::make_vec3(v.data()));
            }
            streams.push_back(std::move(s));
        }
        if (std::none_of(streams.begin(), streams.end(),
                         [](const Stream &s) { return std::string(s.gltf) == "NORMAL"; }))
            return fail(d, "no vertex input is a normal");
        std::string indexBytes;
        for (uint32_t i : *index) {
            const uint32_t local = i - base;
            indexBytes.append(reinterpret_cast<const char *>(&local), 4);
        }
        std::string key = indexBytes;
        for (const Stream &s : streams) key += std::string(s.gltf) + s.bytes;
        nlohmann::json primitive;
        for (const auto &[bytes, known] : geometries)
            if (bytes == key) primitive = known;
        if (primitive.is_null()) {
            for (const Stream &s : streams) {
                nlohmann::json a = {{"bufferView", addView(s.bytes)},
                                    {"componentType", 5126},
                                    {"count", used},
                                    {"type", s.type}};
                if (std::string(s.gltf) == "POSITION")
                    a["min"] = {s.lo.x, s.lo.y, s.lo.z}, a["max"] = {s.hi.x, s.hi.y, s.hi.z};
                accessors.push_back(a);
                primitive["attributes"][s.gltf] = accessors.size() - 1;
            }
            accessors.push_back({{"bufferView", addView(indexBytes)},
                                 {"componentType", 5125},
                                 {"count", index->size()},
                                 {"type", "SCALAR"}});
            primitive["indices"] = accessors.size() - 1;
            geometries.emplace_back(key, primitive);
        }
        // The material: the factors from the uniforms (glTF 2.0 section 3.9.2), the
        // textures from their units.
        const ProgramNames n = programNames(d, bindings);
        nlohmann::json material = {
            {"pbrMetallicRoughness", {{"metallicFactor", 0.0}, {"roughnessFactor", 0.5}}}};
        if (const std::vector<double> c = numbers(d, n.baseColor); c.size() >= 3)
            material["pbrMetallicRoughness"]["baseColorFactor"] = {
                std::clamp(c[0], 0.0, 1.0), std::clamp(c[1], 0.0, 1.0), std::clamp(c[2], 0.0, 1.0),
                c.size() > 3 ? std::clamp(c[3], 0.0, 1.0) : 1.0};
        if (const std::vector<double> m = numbers(d, n.metallic); m.size() == 1)
            material["pbrMetallicRoughness"]["metallicFactor"] = std::clamp(m[0], 0.0, 1.0);
        if (const std::vector<double> r = numbers(d, n.roughness); r.size() == 1)
            material["pbrMetallicRoughness"]["roughnessFactor"] = std::clamp(r[0], 0.0, 1.0);
        for (const auto &[sampler, role] : n.samplers) {
            const UniformDeclaration *decl = declarations.declaration(sampler);
            if (!decl || decl->type != "sampler2D" ||
                (role != SamplerRole::Colour && role != SamplerRole::Normal))
                continue;
            const DumpImage *img =
                d.dump.texture(d.dump.uniform(sampler)->get<int>(), "GL_TEXTURE_2D", 0);
            if (!img) continue;
            auto [at, added] = imageOf.emplace(img->encoded, textures.size());
            if (added) {
                const std::string file = "texture-" + std::to_string(textures.size()) + ".png";
                writeImage8(dir + "/" + file, img->decode(sampler));
                images.push_back({{"uri", file}});
                textures.push_back({{"source", images.size() - 1}});
            }
            if (role == SamplerRole::Colour)
                material["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", at->second}};
            else
                material["normalTexture"] = {{"index", at->second}};
        }
        size_t materialIndex = materials.size();
        for (size_t i = 0; i < materials.size(); ++i)
            if (materials[i] == material) materialIndex = i;
        if (materialIndex == materials.size()) materials.push_back(material);
        primitive["material"] = materialIndex;
        auto [mesh, newMesh] = meshOf.emplace(primitive.dump(), meshes.size());
        if (newMesh) meshes.push_back({{"primitives", {primitive}}});
        // The node: the model matrix (glTF 2.0 section 3.7.3, column-major).
        const glm::dmat4 m = mat4(d, n.model).value_or(glm::dmat4(1.0));
        if (std::fabs(glm::determinant(m)) < 1e-12)
            return fail(d, "the model matrix " + n.model + " is not invertible");
        nlohmann::json node = {{"mesh", mesh->second},
                               {"name", "draw " + std::to_string(d.call.number)}};
        node["matrix"] = nlohmann::json::array();
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) node["matrix"].push_back(m[c][r]);
        nodes.push_back(node);
    }
    for (nlohmann::json &m : materials)
        m["name"] = "captured " + std::to_string(&m - &materials[0]);
    std::ofstream(dir + "/mesh.bin", std::ios::binary) << bin;
    nlohmann::json sceneNodes = nlohmann::json::array();
    for (size_t i = 0; i < nodes.size(); ++i) sceneNodes.push_back(i);
    nlohmann::json gltf = {{"asset", {{"version", "2.0"}, {"generator", "plumb capture"}}},
                           {"scene", 0},
                           {"scenes", {{{"nodes", sceneNodes}}}},
                           {"nodes", nodes},
                           {"meshes", meshes},
                           {"materials", materials},
                           {"buffers", {{{"uri", "mesh.bin"}, {"byteLength", bin.size()}}}},
                           {"bufferViews", views},
                           {"accessors", accessors}};
    if (!images.empty()) gltf["images"] = images, gltf["textures"] = textures;
    std::ofstream(dir + "/mesh.gltf") << gltf.dump(1) << "\n";
    // The scene: camera, lights, environment, image size.
    const std::string calls = draws.size() == 1
                                  ? "draw call " + std::to_string(first.call.number)
                                  : "draw calls " + std::to_string(first.call.number) + " to " +
                                        std::to_string(draws.back()->call.number);
    nlohmann::json scene = {
        {"description", calls + " of a captured frame, rebuilt by plumb capture"},
        {"gltf", "mesh.gltf"},
        {"camera",
         {{"position", array3(eye)},
          {"target", array3(eye + forward)},
          {"up", array3(up)},
          {"yfovDeg", yfov * 180.0 / M_PI},
          {"znear", znear},
          {"zfar", zfar}}},
        {"image", {{"width", out.width}, {"height", out.height}}},
        {"profile", "learnopengl"}};
    // The point lights: positions and colours element by element (one light, or an array of
    // them), as many as the count uniform says where there is one; a black light adds
    // nothing and is left out.
    const std::vector<double> positions = numbers(first, names.lightPositions),
                              colours = numbers(first, names.lightColors);
    size_t lightCount = positions.size() / 3;
    if (const std::vector<double> c = numbers(first, names.lightCount); c.size() == 1)
        lightCount = std::min(lightCount, size_t(std::max(0.0, c[0])));
    scene["lights"] = nlohmann::json::array();
    for (size_t i = 0; i < lightCount; ++i) {
        const glm::dvec3 position(positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]);
        const glm::dvec3 colour =
            names.lightColors.empty() ? glm::dvec3(1.0)
            : 3 * i + 2 < colours.size()
                ? glm::dvec3(colours[3 * i], colours[3 * i + 1], colours[3 * i + 2])
                : glm::dvec3(0.0);
        const double intensity = std::max({colour.x, colour.y, colour.z});
        if (intensity <= 0) continue;
        scene["lights"].push_back({{"type", "point"},
                                   {"position", array3(position)},
                                   {"color", array3(colour / intensity)},
                                   {"intensity", intensity}});
    }
    if (sky) {
        static const char *kNames[6] = {"px", "nx", "py", "ny", "pz", "nz"};
        nlohmann::json faces = nlohmann::json::array();
        for (int f = 0; f < 6; ++f) {
            const std::string file = std::string("sky-") + kNames[f] + ".png";
            writeImage8(dir + "/" + file, (*sky)[size_t(f)]);
            faces.push_back(file);
        }
        scene["environment"] = {{"cubemap", faces}};
    } else {
        scene["environment"] = {{"constant", {0, 0, 0}}};
    }
    out.scene = dir + "/scene.json";
    std::ofstream(out.scene) << scene.dump(2) << "\n";
    // The program, its inputs at the contract's locations, and the bindings that tell the
    // harness which of its uniforms plays which contract role: the user's, then the names
    // found here.
    out.vert = dir + "/shader.vert";
    out.frag = dir + "/shader.frag";
    std::ofstream(out.vert) << contractVertexSource(first.vertexSource, roles);
    std::ofstream(out.frag) << first.fragmentSource;
    nlohmann::json bound = nlohmann::json::object(), constants = nlohmann::json::object();
    for (const auto &[contract, name] : bindings)
        if (isBindingConstant(contract))
            constants[contract.substr(std::string(kBindingConstants).size() + 1)] =
                nlohmann::json::parse(name, nullptr, false);
        else
            bound[contract] = name;
    const auto bind = [&](const std::string &contract, const std::string &name) {
        if (!name.empty() && name != contract && !bound.contains(contract)) bound[contract] = name;
    };
    bind("model", names.model);
    bind("view", names.view);
    bind("projection", names.projection);
    bind("normalMatrix", names.normalMatrix);
    bind("cameraPosition", names.camera);
    const bool lightArrays = isArray(declarations, names.lightPositions);
    bind(lightArrays ? "lightPositions" : "lightPosition", names.lightPositions);
    bind(isArray(declarations, names.lightColors) ? "lightColors" : "lightColor",
         names.lightColors);
    bind("lightCount", names.lightCount);
    bind("baseColorFactor", names.baseColor);
    bind("metallicFactor", names.metallic);
    bind("roughnessFactor", names.roughness);
    for (const auto &[sampler, role] : names.samplers)
        bind(role == SamplerRole::Colour        ? "colorTexture"
             : role == SamplerRole::Normal      ? "normalTexture"
             : role == SamplerRole::Environment ? "skybox"
                                                : "",
             sampler);
    bound.erase("");
    // The uniforms no contract role takes keep the application's values (the bindings
    // file's "uniforms"): the harness would leave them 0 (LearnOpenGL's `ao`, an exposure).
    for (auto it = first.dump.uniforms.begin(); it != first.dump.uniforms.end(); ++it) {
        std::string base = it.key();
        if (const size_t bracket = base.find('['); bracket != std::string::npos)
            base.resize(bracket);
        bool mapped = findContractUniform(base) && !bound.contains(base);
        for (auto b = bound.begin(); b != bound.end(); ++b) mapped = mapped || b.value() == base;
        if (mapped || constants.contains(base)) continue;
        const UniformDeclaration *decl = declarations.declaration(base);
        const std::vector<double> v = uniformNumbers(it.value());
        if ((decl && decl->type.rfind("sampler", 0) == 0) || v.empty() ||
            !std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); })) {
            out.unmodelled.push_back(base);
            continue;
        }
        constants[base] = it.value();
        out.constants.push_back(base);
    }
    if (!constants.empty()) bound[kBindingConstants] = constants;
    out.bindings = dir + "/bindings.json";
    std::ofstream(out.bindings) << bound.dump(2) << "\n";
    const auto said = [](const char *what, const std::string &name) {
        return name.empty() ? std::string() : std::string(", ") + what + " = " + name;
    };
    std::string passed;
    for (const std::string &c : out.constants) passed += (passed.empty() ? "" : ", ") + c;
    out.uniformsUsed = "model = " + (names.model.empty() ? std::string("identity") : names.model) +
                       ", view = " + names.view + ", projection = " + names.projection +
                       said("camera", names.camera) + said("light", names.lightPositions) +
                       said("light colour", names.lightColors) +
                       said("base colour", names.baseColor) + said("metallic", names.metallic) +
                       said("roughness", names.roughness) +
                       said("the application's values for", passed);
    out.ok = true;
    return out;
}

}  // namespace plumb
