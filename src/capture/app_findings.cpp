#include "capture/app_findings.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include <glm/glm.hpp>

#include "capture/cube_seams.h"
#include "capture/normal_map_fit.h"
#include "capture/scene_export.h"
#include "diagnose/glsl_edit.h"

namespace plumb {

const std::vector<std::string> &appFindingIds() {
    static const std::vector<std::string> kIds = {"gl-error",
                                                  "sampler-units-collide",
                                                  "uniform-never-set",
                                                  "matrix-not-invertible",
                                                  "normal-matrix-inconsistent",
                                                  "texture-not-bound",
                                                  "texture-incomplete",
                                                  "texture-role-mismatch",
                                                  "texture-colour-space",
                                                  "cubemap-faces-misplaced",
                                                  "output-encoded-twice",
                                                  "nothing-drawn"};
    return kIds;
}

void rankAppFindings(std::vector<AppFinding> &findings) {
    const auto rank = [](const AppFinding &f) {
        const auto &ids = appFindingIds();
        return size_t(std::find(ids.begin(), ids.end(), f.id) - ids.begin());
    };
    std::stable_sort(findings.begin(), findings.end(),
                     [&](const AppFinding &a, const AppFinding &b) { return rank(a) < rank(b); });
}

void mergeRepeatedFindings(std::vector<AppFinding> &findings) {
    std::vector<AppFinding> out;
    std::vector<std::vector<uint64_t>> draws;
    for (AppFinding &f : findings) {
        auto same = std::find_if(out.begin(), out.end(), [&](const AppFinding &o) {
            return o.id == f.id && o.title == f.title && o.uniform == f.uniform &&
                   o.unit == f.unit && o.texture == f.texture;
        });
        if (same == out.end()) {
            out.push_back(f);
            draws.push_back({f.draw});
            continue;
        }
        draws[size_t(same - out.begin())].push_back(f.draw);
        for (uint64_t c : f.calls)
            if (std::find(same->calls.begin(), same->calls.end(), c) == same->calls.end())
                same->calls.push_back(c);
    }
    for (size_t i = 0; i < out.size(); ++i) {
        if (draws[i].size() < 2) continue;
        out[i].detail +=
            " The same holds at " + std::to_string(draws[i].size() - 1) + " more draw call" +
            (draws[i].size() > 2 ? "s" : "") + " (" + std::to_string(draws[i][1]) +
            (draws[i].size() > 2 ? " to " + std::to_string(draws[i].back()) : "") + ").";
    }
    findings = std::move(out);
}

namespace {

std::string callRef(uint64_t n) {
    return "call " + std::to_string(n);
}

std::string fixed(double v, int digits = 3) {
    std::ostringstream s;
    s.setf(std::ios::fixed);
    s.precision(digits);
    s << v;
    return s.str();
}

std::string percent(double fraction) {
    return fixed(100.0 * fraction, 1) + "%";
}

// The GL target a sampler type reads.
std::string samplerTarget(const std::string &type) {
    if (type.find("Cube") != std::string::npos) return "GL_TEXTURE_CUBE_MAP";
    if (type.find("2DArray") != std::string::npos) return "GL_TEXTURE_2D_ARRAY";
    if (type.find("3D") != std::string::npos) return "GL_TEXTURE_3D";
    if (type.find("1D") != std::string::npos) return "GL_TEXTURE_1D";
    return "GL_TEXTURE_2D";
}

bool finite(const glm::dmat3 &m) {
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

// |det| relative to the product of the columns' lengths (Hadamard's bound): 1 for an
// orthogonal matrix, 0 for a singular one, whatever the scale.
double relativeDeterminant(const glm::dmat3 &m) {
    const double bound = glm::length(m[0]) * glm::length(m[1]) * glm::length(m[2]);
    return bound > 0 ? std::fabs(glm::determinant(m)) / bound : 0.0;
}
double relativeDeterminant(const glm::dmat4 &m) {
    double bound = 1;
    for (int c = 0; c < 4; ++c) bound *= glm::length(m[c]);
    return bound > 0 ? std::fabs(glm::determinant(m)) / bound : 0.0;
}
constexpr double kSingular = 1e-6;

// a = s b for some s > 0, to a relative 1e-3 (normal matrices are often normalised).
bool proportional(const glm::dmat3 &a, const glm::dmat3 &b) {
    double ab = 0, bb = 0, aa = 0;
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r)
            ab += a[c][r] * b[c][r], bb += b[c][r] * b[c][r], aa += a[c][r] * a[c][r];
    if (bb <= 0 || aa <= 0 || ab <= 0) return false;
    const double s = ab / bb;
    double err = 0;
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) err += (a[c][r] - s * b[c][r]) * (a[c][r] - s * b[c][r]);
    return std::sqrt(err / aa) < 1e-3;
}

bool isLinear8(const std::string &format) {
    static const std::set<std::string> kFormats = {"GL_RGB8", "GL_RGBA8", "GL_RGB",     "GL_RGBA",
                                                   "GL_RGB4", "GL_RGB5",  "GL_RGB5_A1", "GL_RGBA4"};
    return kFormats.count(format) > 0;
}
bool isSrgb(const std::string &format) {
    return format.find("SRGB") != std::string::npos;
}

// The judge of one draw call.
struct DrawJudge {
    const CapturedDraw &d;
    const std::map<std::string, std::string> &bindings;
    std::vector<AppFinding> out;
    const ProgramRecord *program = nullptr;
    uint64_t useCall = 0;

    AppFinding make(const std::string &id) const {
        AppFinding f;
        f.id = id;
        f.draw = d.call.number;
        return f;
    }

    // "`glUseProgram(1)` (call 12002)", where a fix says what to call after.
    std::string afterUse() const {
        return "after `glUseProgram(" + std::to_string(d.state.currentProgram) + ")`" +
               (useCall ? " (" + callRef(useCall) + ")" : "");
    }

    std::string programRef() const {
        return "program " + std::to_string(d.state.currentProgram) +
               (useCall ? " (glUseProgram at " + callRef(useCall) + ")" : "");
    }

    // The last write to uniform `name`, 0 when the trace has none.
    uint64_t writeOf(const UniformDeclaration &u) const {
        if (!program) return 0;
        int location = u.location;
        if (const auto l = program->locations.find(u.name); l != program->locations.end())
            location = l->second;
        if (location < 0) return 0;
        const auto w = program->writes.find(location);
        return w == program->writes.end() ? 0 : w->second;
    }

    std::vector<const UniformDeclaration *> samplers() const {
        std::vector<const UniformDeclaration *> s;
        for (const UniformDeclaration &u : d.declarations)
            if (u.type.rfind("sampler", 0) == 0 && d.dump.uniform(u.name)) s.push_back(&u);
        return s;
    }

    int unitOf(const UniformDeclaration &u) const {
        const nlohmann::json *v = d.dump.uniform(u.name);
        return v && v->is_number() ? v->get<int>() : (u.binding >= 0 ? u.binding : 0);
    }

    SamplerRole roleOf(const UniformDeclaration &u, std::string *why = nullptr) const {
        return samplerRole(u.name, u.type, d.fragmentSource + "\n" + d.vertexSource, bindings, why);
    }

    // The normal-map fit of the 2D texture on `unit` (level 0), none when the dump has no image.
    std::optional<NormalMapFit> fitAt(int unit) const {
        const DumpImage *img = d.dump.texture(unit, "GL_TEXTURE_2D", 0);
        if (!img) return std::nullopt;
        try {
            return normalMapFit(img->decode("texture unit " + std::to_string(unit)));
        } catch (const std::exception &) {
            return std::nullopt;
        }
    }

    void samplerUnits() {
        std::map<int, std::vector<const UniformDeclaration *>> byUnit;
        for (const UniformDeclaration *s : samplers()) byUnit[unitOf(*s)].push_back(s);
        for (const auto &[unit, group] : byUnit) {
            if (group.size() < 2) continue;
            AppFinding f = make("sampler-units-collide");
            f.unit = unit;
            f.uniform = group[0]->name;
            std::string names, missing;
            for (const UniformDeclaration *s : group) {
                names += (names.empty() ? "" : ", ") + s->name;
                if (!writeOf(*s)) missing += (missing.empty() ? "" : ", ") + s->name;
            }
            f.title = "samplers " + names + " all read texture unit " + std::to_string(unit);
            std::string bound;
            for (const UniformDeclaration *s : group) {
                const UnitBinding *b = nullptr;
                if (const TextureObject *t = d.state.bound(unit, samplerTarget(s->type), &b)) {
                    (void)t;
                    bound = "texture " + std::to_string(b->texture) + " (bound at " +
                            callRef(b->call) + ")";
                    f.texture = b->texture;
                    f.calls.push_back(b->call);
                    break;
                }
            }
            f.detail = "At draw " + callRef(d.call.number) + ", " + programRef() + " reads unit " +
                       std::to_string(unit) + " through every one of " + names + ", so each sees " +
                       (bound.empty() ? "the same texture" : bound) + ". " +
                       (missing.empty() ? "Each was set with glUniform1i, to the same unit."
                                        : "No glUniform1i was ever made for " + missing +
                                              ": a sampler left unset reads unit 0.");
            // The fix: a unit for each sampler, the one whose texture fits its role.
            std::map<int, unsigned> units2D;  // units holding a texture for the group's target
            for (const auto &[u, targets] : d.state.units)
                for (const auto &[target, b] : targets)
                    if (target == samplerTarget(group[0]->type) && b.texture)
                        units2D[u] = b.texture;
            std::vector<std::pair<std::string, int>> assignment;
            std::set<int> taken;
            for (const UniformDeclaration *s : group) {
                const SamplerRole role = roleOf(*s);
                int best = -1;
                for (const auto &[u, texture] : units2D) {
                    if (taken.count(u)) continue;
                    const auto fit = fitAt(u);
                    const bool looksNormal = fit && fit->fraction >= kNormalMapFraction;
                    const bool fits = role == SamplerRole::Normal   ? looksNormal
                                      : role == SamplerRole::Colour ? (fit && !looksNormal)
                                                                    : false;
                    if (fits) {
                        best = u;
                        break;
                    }
                }
                if (best < 0)
                    for (const auto &[u, texture] : units2D)
                        if (!taken.count(u)) {
                            best = u;
                            break;
                        }
                if (best < 0) best = int(taken.size());
                taken.insert(best);
                assignment.emplace_back(s->name, best);
            }
            std::string calls;
            for (size_t i = 0; i < assignment.size(); ++i)
                calls += std::string(i == 0                       ? ""
                                     : i + 1 == assignment.size() ? " and "
                                                                  : ", ") +
                         "`glUniform1i(" + assignment[i].first + ", " +
                         std::to_string(assignment[i].second) + ")`";
            f.fix = "call " + calls + " " + afterUse() +
                    ", each sampler on the unit its texture is bound to";
            if (useCall) f.calls.insert(f.calls.begin(), useCall);
            out.push_back(f);
        }
    }

    void uniformsSet() {
        for (const UniformDeclaration &u : d.declarations) {
            if (u.type.rfind("sampler", 0) == 0 || u.initialised || !d.dump.uniform(u.name))
                continue;
            if (writeOf(u)) {
                elementsSet(u);
                continue;
            }
            AppFinding f = make("uniform-never-set");
            f.uniform = u.name;
            const std::vector<double> v = uniformNumbers(*d.dump.uniform(u.name));
            const bool zero = std::all_of(v.begin(), v.end(), [](double x) { return x == 0; });
            f.title = "uniform " + u.type + " " + u.name + " is never set";
            const bool asked = program && program->locations.count(u.name);
            f.detail = "The trace has no glUniform* call for " + u.name + " (" + u.type + ") of " +
                       programRef() + " before draw " + callRef(d.call.number) +
                       (asked ? " (its location was asked for at " +
                                    callRef(program->locationCalls.at(u.name)) + ", then unused)"
                              : "") +
                       ", so the shader reads its default" + (zero ? ", all zeros" : "") + ".";
            f.fix = "upload " + u.name + " with glUniform* " + afterUse() +
                    " and before the draw (" + callRef(d.call.number) + ")";
            if (useCall) f.calls.push_back(useCall);
            out.push_back(f);
        }
    }

    // An array written in part (glUniform3fv(location, 1, ...) where the shader reads four):
    // the elements never written read their default. Element k's location is the one the
    // application asked for as "name[k]", else the array's plus k (GL 4.6 section 7.6: an
    // array's elements have consecutive locations from the first's, which glUniform*v with
    // a count relies on).
    void elementsSet(const UniformDeclaration &u) {
        const nlohmann::json *v = d.dump.uniform(u.name);
        if (!program || u.arraySize < 2 || !v || !v->is_array()) return;
        int base = u.location;
        for (const std::string &key : {u.name, u.name + "[0]"})
            if (const auto l = program->locations.find(key); l != program->locations.end())
                base = l->second;
        if (base < 0) return;
        std::vector<size_t> missing;
        for (size_t k = 1; k < v->size(); ++k) {
            int location = base + int(k);
            const auto asked = program->locations.find(u.name + "[" + std::to_string(k) + "]");
            if (asked != program->locations.end()) location = asked->second;
            if (!program->writes.count(location)) missing.push_back(k);
        }
        if (missing.empty()) return;
        std::string list;
        for (size_t i = 0; i < missing.size(); ++i)
            list += std::string(i == 0                    ? ""
                                : i + 1 == missing.size() ? " and "
                                                          : ", ") +
                    u.name + "[" + std::to_string(missing[i]) + "]";
        const uint64_t first = writeOf(u);
        AppFinding f = make("uniform-never-set");
        f.uniform = u.name;
        f.title = "elements of uniform " + u.type + " " + u.name + "[" + std::to_string(v->size()) +
                  "] are never set: " + list;
        f.detail = "The trace's glUniform* calls for " + u.name + " of " + programRef() +
                   " (the last at " + callRef(first) + ") write " +
                   std::to_string(v->size() - missing.size()) + " of its " +
                   std::to_string(v->size()) + " elements before draw " + callRef(d.call.number) +
                   "; " + list +
                   " keep their default, all zeros (a count of 1 where the array has more?).";
        f.fix = "upload all " + std::to_string(v->size()) + " elements, e.g. glUniform*v(" +
                u.name + ", " + std::to_string(v->size()) + ", ...) at " + callRef(first) +
                ", before the draw (" + callRef(d.call.number) + ")";
        f.calls.push_back(first);
        out.push_back(f);
    }

    void matrices() {
        std::map<std::string, glm::dmat4> mat4s;
        for (const UniformDeclaration &u : d.declarations) {
            const nlohmann::json *v = d.dump.uniform(u.name);
            if (!v || !writeOf(u)) continue;
            if (u.type == "mat4")
                if (const auto m = uniformMat4(*v)) mat4s[u.name] = *m;
        }
        // A matrix computed from a singular one (its inverse) is not finite: a consequence,
        // said in the singular matrix's finding.
        std::vector<std::string> notFinite;
        size_t singular = out.size();
        for (const UniformDeclaration &u : d.declarations) {
            const nlohmann::json *v = d.dump.uniform(u.name);
            if (v && writeOf(u) && (u.type == "mat4" || u.type == "mat3") &&
                !finite(glm::dmat3(*uniformMat3(*v))))
                notFinite.push_back(u.name);
        }
        for (const UniformDeclaration &u : d.declarations) {
            const nlohmann::json *v = d.dump.uniform(u.name);
            const uint64_t set = writeOf(u);
            if (!v || !set || (u.type != "mat4" && u.type != "mat3")) continue;
            if (std::find(notFinite.begin(), notFinite.end(), u.name) != notFinite.end()) continue;
            const double rel = u.type == "mat4" ? relativeDeterminant(*uniformMat4(*v))
                                                : relativeDeterminant(*uniformMat3(*v));
            if (rel < kSingular) {
                AppFinding f = make("matrix-not-invertible");
                f.uniform = u.name;
                f.measure = rel;
                f.title = "matrix " + u.name + " is not invertible";
                f.detail = u.type + " " + u.name + ", set at " + callRef(set) +
                           ", has determinant " + fixed(rel, 8) +
                           " relative to its columns' lengths: it flattens space along one "
                           "direction, so normals and positions lose a dimension.";
                f.fix = "check the matrix uploaded at " + callRef(set) +
                        " (a scale of 0 on one axis, or a column left unset)";
                f.calls.push_back(set);
                if (!notFinite.empty()) {
                    std::string names;
                    for (const std::string &n : notFinite) names += (names.empty() ? "" : ", ") + n;
                    f.detail +=
                        " " + names + ", computed from it, holds values that are not finite.";
                }
                out.push_back(f);
            }
        }
        const bool explained = out.size() > singular;
        for (const std::string &name : notFinite) {
            if (explained) break;
            AppFinding f = make("matrix-not-invertible");
            f.uniform = name;
            f.title = "matrix " + name + " holds values that are not finite";
            f.detail = name + " holds NaN or infinite values: the inverse of a singular matrix.";
            f.fix = "check the matrix it is computed from";
            out.push_back(f);
        }
        // The normal matrix: a mat3 the program names as one.
        for (const UniformDeclaration &u : d.declarations) {
            const nlohmann::json *v = d.dump.uniform(u.name);
            const uint64_t set = writeOf(u);
            if (!v || !set || u.type != "mat3" ||
                lowerCase(u.name).find("normal") == std::string::npos)
                continue;
            const glm::dmat3 n = *uniformMat3(*v);
            if (!finite(n)) continue;  // said above
            std::vector<std::pair<std::string, glm::dmat4>> candidates(mat4s.begin(), mat4s.end());
            for (const auto &[a, ma] : mat4s)
                for (const auto &[b, mb] : mat4s)
                    if (a != b) candidates.emplace_back(a + " * " + b, ma * mb);
            bool consistent = false;
            std::string equalsMat3Of;
            for (const auto &[name, m] : candidates) {
                const glm::dmat3 m3(m);
                if (relativeDeterminant(m3) < kSingular) continue;
                const glm::dmat3 expected = glm::transpose(glm::inverse(m3));
                if (finite(n) && proportional(n, expected))
                    consistent = true;
                else if (equalsMat3Of.empty() && finite(n) && proportional(n, m3))
                    equalsMat3Of = name;
            }
            if (consistent || mat4s.empty()) continue;
            AppFinding f = make("normal-matrix-inconsistent");
            f.uniform = u.name;
            f.calls.push_back(set);
            f.title = "normal matrix " + u.name + " does not match the model matrix";
            std::string model;
            for (const auto &[name, m] : mat4s)
                if (lowerCase(name).find("model") != std::string::npos) model = name;
            if (model.empty()) model = mat4s.begin()->first;
            f.detail =
                "mat3 " + u.name + ", set at " + callRef(set) +
                ", is not transpose(inverse(mat3(M))) for any matrix M the program has (" +
                [&] {
                    std::string s;
                    for (const auto &[name, m] : mat4s) s += (s.empty() ? "" : ", ") + name;
                    return s;
                }() +
                ")" +
                (equalsMat3Of.empty()
                     ? (finite(n) ? "." : ": it holds values that are not finite.")
                     : ": it equals mat3(" + equalsMat3Of + "), which bends normals wherever " +
                           equalsMat3Of + " scales unevenly.");
            f.fix = "upload transpose(inverse(mat3(" + model + "))) as " + u.name + " (" +
                    callRef(set) + ")";
            out.push_back(f);
        }
    }

    void textures() {
        for (const UniformDeclaration *s : samplers()) {
            const int unit = unitOf(*s);
            const std::string target = samplerTarget(s->type);
            const UnitBinding *b = nullptr;
            const TextureObject *t = d.state.bound(unit, target, &b);
            std::string why;
            const SamplerRole role = roleOf(*s, &why);
            if (!t) {
                AppFinding f = make("texture-not-bound");
                f.uniform = s->name;
                f.unit = unit;
                f.title =
                    "no texture bound for " + s->name + " (unit " + std::to_string(unit) + ")";
                f.detail = s->name + " (" + s->type + ") reads unit " + std::to_string(unit) +
                           ", which has no " + target + " bound at draw " + callRef(d.call.number) +
                           ": it reads black.";
                f.fix = "bind the texture with glActiveTexture(GL_TEXTURE" + std::to_string(unit) +
                        ") and glBindTexture(" + target + ", ...) before the draw";
                if (useCall) f.calls.push_back(useCall);
                out.push_back(f);
                continue;
            }
            completeness(*s, unit, target, *t, *b);
            if (target == "GL_TEXTURE_2D") roleAndSpace(*s, role, why, unit, *t, *b);
            if (target == "GL_TEXTURE_CUBE_MAP") cubeFaces(*s, unit, *t, *b);
        }
    }

    void completeness(const UniformDeclaration &s, int unit, const std::string &target,
                      const TextureObject &t, const UnitBinding &b) {
        std::vector<std::string> images;
        if (target == "GL_TEXTURE_CUBE_MAP")
            images.assign(kCubeFaceTargets, kCubeFaceTargets + 6);
        else
            images.push_back(target);
        const auto level0 = [&](const std::string &image) -> const TextureLevel * {
            const auto i = t.images.find(image);
            if (i == t.images.end()) return nullptr;
            const auto l = i->second.find(t.baseLevel);
            return l == i->second.end() ? nullptr : &l->second;
        };
        AppFinding f = make("texture-incomplete");
        f.uniform = s.name;
        f.unit = unit;
        f.texture = b.texture;
        f.calls.push_back(b.call);
        const TextureLevel *first = level0(images[0]);
        std::string problem;
        if (target == "GL_TEXTURE_CUBE_MAP") {
            for (size_t i = 0; i < images.size() && problem.empty(); ++i) {
                const TextureLevel *l = level0(images[i]);
                if (!l)
                    problem = images[i] + " was never uploaded";
                else if (l->width != l->height)
                    problem = images[i] + " is not square (" + std::to_string(l->width) + "x" +
                              std::to_string(l->height) + ", " + callRef(l->call) + ")";
                else if (first && l->width != first->width) {
                    problem = "its faces differ in size: " + images[0] + " is " +
                              std::to_string(first->width) + " texels, " + images[i] + " " +
                              std::to_string(l->width) + " (" + callRef(l->call) + ")";
                    f.calls.push_back(l->call);
                }
            }
        } else if (!first) {
            problem = "level " + std::to_string(t.baseLevel) + " was never uploaded";
        }
        if (problem.empty() && first && t.minFilter.find("MIPMAP") != std::string::npos &&
            !t.mipmapCall) {
            const int size = std::max(first->width, first->height);
            int needed = t.baseLevel;
            for (int n = size; n > 1; n /= 2) ++needed;
            needed = std::min(needed, t.maxLevel);
            for (const std::string &image : images) {
                const auto i = t.images.find(image);
                for (int l = t.baseLevel; l <= needed && problem.empty(); ++l)
                    if (i == t.images.end() || !i->second.count(l))
                        problem = "GL_TEXTURE_MIN_FILTER is " + t.minFilter +
                                  (t.minFilterCall ? " (" + callRef(t.minFilterCall) + ")"
                                                   : " (the default)") +
                                  ", which needs levels " + std::to_string(t.baseLevel) + " to " +
                                  std::to_string(needed) + ", but only level " +
                                  std::to_string(t.baseLevel) + " was uploaded (" +
                                  callRef(first->call) + ") and glGenerateMipmap was never called";
                if (!problem.empty()) break;
            }
            if (!problem.empty()) {
                if (t.minFilterCall) f.calls.push_back(t.minFilterCall);
                f.calls.insert(f.calls.begin(), first->call);
                f.fix = "call glGenerateMipmap(" + target + ") after the upload (" +
                        callRef(first->call) + "), or set GL_TEXTURE_MIN_FILTER to GL_LINEAR";
            }
        }
        if (problem.empty()) return;
        if (f.fix.empty())
            f.fix =
                "upload every face of texture " + std::to_string(b.texture) + " at one square size";
        f.title = "texture " + std::to_string(b.texture) + " on unit " + std::to_string(unit) +
                  " (" + s.name + ") is incomplete";
        f.detail = "Texture " + std::to_string(b.texture) + ", read by " + s.name +
                   " through unit " + std::to_string(unit) + " (bound at " + callRef(b.call) +
                   "): " + problem +
                   ". An incomplete texture samples as black (GL 4.6 section 8.17).";
        out.push_back(f);
    }

    void roleAndSpace(const UniformDeclaration &s, SamplerRole role, const std::string &why,
                      int unit, const TextureObject &t, const UnitBinding &b) {
        bool collides = false;
        for (const UniformDeclaration *o : samplers())
            collides = collides || (o->name != s.name && unitOf(*o) == unit);
        const std::optional<NormalMapFit> fit = fitAt(unit);
        if (!collides && fit && fit->texels > 0 &&
            ((role == SamplerRole::Colour && fit->fraction >= kNormalMapFraction) ||
             (role == SamplerRole::Normal && fit->fraction < kNotNormalMapFraction))) {
            AppFinding f = make("texture-role-mismatch");
            f.uniform = s.name;
            f.unit = unit;
            f.texture = b.texture;
            f.measure = fit->fraction;
            f.calls.push_back(b.call);
            const bool normalOnColour = role == SamplerRole::Colour;
            f.title = normalOnColour ? "a normal map on colour sampler " + s.name
                                     : "a colour image on normal-map sampler " + s.name;
            f.detail = "Texture " + std::to_string(b.texture) + " (bound to unit " +
                       std::to_string(unit) + " at " + callRef(b.call) + ") is read by " + s.name +
                       ", a " + samplerRoleName(role) + " sampler (" + why + "); " +
                       percent(fit->fraction) + " of its " + std::to_string(fit->texels) +
                       " texels decode to unit-length normals with z > 0 (" +
                       (normalOnColour ? "a normal map" : "a normal map has nearly all") + ").";
            // Where the right texture is: another unit whose content fits the role.
            for (const auto &[u, targets] : d.state.units) {
                if (u == unit) continue;
                const auto other = targets.find("GL_TEXTURE_2D");
                if (other == targets.end() || !other->second.texture) continue;
                const auto otherFit = fitAt(u);
                if (!otherFit) continue;
                const bool fitsRole = normalOnColour ? otherFit->fraction < kNotNormalMapFraction
                                                     : otherFit->fraction >= kNormalMapFraction;
                if (fitsRole) {
                    f.fix = "bind texture " + std::to_string(other->second.texture) +
                            " (now on unit " + std::to_string(u) + ", " +
                            callRef(other->second.call) + ") to unit " + std::to_string(unit) +
                            " and texture " + std::to_string(b.texture) + " to unit " +
                            std::to_string(u) + ": the glBindTexture calls at " + callRef(b.call) +
                            " and " + callRef(other->second.call) + " are swapped";
                    f.calls.push_back(other->second.call);
                    break;
                }
            }
            if (f.fix.empty())
                f.fix = "bind the " + std::string(normalOnColour ? "colour" : "normal-map") +
                        " texture to unit " + std::to_string(unit);
            // Two textures swapped make two mismatches with one fix: the first says it.
            bool same = false;
            for (const AppFinding &o : out)
                same =
                    same || (o.id == f.id && std::is_permutation(o.calls.begin(), o.calls.end(),
                                                                 f.calls.begin(), f.calls.end()));
            if (!same) out.push_back(f);
            return;  // the colour space of the wrong texture is not the question
        }
        if (collides) return;  // sampler-units-collide says what it reads
        // Colour space: the format it was uploaded in against what the shader does with it.
        const auto image = t.images.find("GL_TEXTURE_2D");
        if (image == t.images.end() || !image->second.count(t.baseLevel)) return;
        const TextureLevel &level = image->second.at(t.baseLevel);
        const bool decodes =
            decodesReads(d.fragmentSource, s.name) || decodesReads(d.vertexSource, s.name);
        std::string problem, fix;
        if (role == SamplerRole::Colour && isLinear8(level.internalFormat) && !decodes) {
            problem = "uploaded as linear " + level.internalFormat + " and read by " + s.name +
                      " without decoding, so the shader lights sRGB-encoded values as if they were "
                      "linear (too bright in the mid-tones)";
            fix = "upload it as GL_SRGB8" +
                  std::string(level.internalFormat.find('A') != std::string::npos &&
                                      level.internalFormat != "GL_RGB"
                                  ? "_ALPHA8"
                                  : "") +
                  " (" + callRef(level.call) + "), or decode the read with pow(c, vec3(2.2))";
        } else if (role == SamplerRole::Colour && isSrgb(level.internalFormat) && decodes) {
            problem = "uploaded as " + level.internalFormat +
                      ", which GL decodes, and decoded again in the shader, so it is too dark";
            fix = "remove the shader's pow(c, 2.2) on " + s.name +
                  ", or upload the texture as GL_RGB8 (" + callRef(level.call) + ")";
        } else if ((role == SamplerRole::Normal || role == SamplerRole::Data) &&
                   isSrgb(level.internalFormat)) {
            problem = "holds " + std::string(role == SamplerRole::Normal ? "normals" : "data") +
                      " but was uploaded as " + level.internalFormat +
                      ", so GL decodes it as a colour and bends its values";
            fix = "upload it as GL_RGB8 (" + callRef(level.call) + ")";
        }
        if (problem.empty()) return;
        AppFinding f = make("texture-colour-space");
        f.uniform = s.name;
        f.unit = unit;
        f.texture = b.texture;
        f.calls = {level.call, b.call};
        f.title = "texture " + std::to_string(b.texture) + " (" + s.name +
                  ") is in the wrong colour space";
        f.detail = "Texture " + std::to_string(b.texture) + " on unit " + std::to_string(unit) +
                   " (" + samplerRoleName(role) + ", " + why + ") was " + problem + ".";
        f.fix = fix;
        out.push_back(f);
    }

    void cubeFaces(const UniformDeclaration &s, int unit, const TextureObject &t,
                   const UnitBinding &b) {
        std::array<Image, 6> faces;
        for (int i = 0; i < 6; ++i) {
            const DumpImage *img = d.dump.texture(unit, kCubeFaceTargets[i], 0);
            if (!img) return;
            try {
                faces[size_t(i)] = img->decode(kCubeFaceTargets[i]);
            } catch (const std::exception &) {
                return;
            }
            if (faces[size_t(i)].width != faces[0].width ||
                faces[size_t(i)].height != faces[0].width)
                return;
        }
        const CubeSeamFit fit = fitCubeFaces(faces);
        if (!fit.misplaced) return;
        AppFinding f = make("cubemap-faces-misplaced");
        f.uniform = s.name;
        f.unit = unit;
        f.texture = b.texture;
        f.measure = fit.uploadedCost;
        const auto moves = [&](const std::array<int, 6> &placed, const std::array<int, 6> &turned,
                               bool collect) {
            const bool allTurned = std::all_of(turned.begin(), turned.end(),
                                               [&](int o) { return o == turned[0] && o != 0; });
            if (allTurned && placed == std::array<int, 6>{0, 1, 2, 3, 4, 5})
                return std::string("every face belongs on the target it was uploaded to, ") +
                       cubeFaceOrientationName(turned[0]);
            std::string m;
            for (int target = 0; target < 6; ++target) {
                const int from = placed[size_t(target)], o = turned[size_t(target)];
                if (from == target && o == 0) continue;
                uint64_t call = 0;
                if (const auto i = t.images.find(kCubeFaceTargets[from]);
                    i != t.images.end() && i->second.count(0))
                    call = i->second.at(0).call;
                if (call && collect) f.calls.push_back(call);
                m += (m.empty() ? "" : "; ") + std::string("the image uploaded to ") +
                     kCubeFaceTargets[from] + (call ? " (" + callRef(call) + ")" : "") +
                     (from == target ? std::string(" belongs there")
                                     : " belongs on " + std::string(kCubeFaceTargets[target])) +
                     (o ? std::string(", ") + cubeFaceOrientationName(o) : "");
            }
            return m;
        };
        const std::string best = moves(fit.best, fit.orientation, true);
        const std::string mirror = moves(fit.mirrored, fit.mirroredOrientation, false);
        // The seams cannot tell a world from its mirror image upside down; where the best
        // placement trades the +Y and -Y faces, the mirror image (every face flipped
        // vertically instead: what an image loader's vertical flip does) is said too.
        const bool tradesY = fit.best[2] == 3 && fit.best[3] == 2;
        const std::string first = best, second = tradesY ? mirror : std::string();
        f.title = "the faces of cube map " + std::to_string(b.texture) + " (" + s.name +
                  ") are on the wrong targets";
        f.detail = "The faces of texture " + std::to_string(b.texture) + " (unit " +
                   std::to_string(unit) + ") do not meet at their edges: the colour jumps by " +
                   fixed(fit.uploadedCost, 4) + " on average across the seams as uploaded, " +
                   fixed(fit.bestCost, 4) + " with the faces placed as follows. " + first + "." +
                   (second.empty() ? std::string()
                                   : " The seams are as continuous with the same sky upside down "
                                     "(+Y and -Y traded, every face flipped vertically): " +
                                         second + ".");
        f.fix = "upload each face to its target: " + first +
                (second.empty() ? std::string()
                                : " (or, if the sky should be the other way up: " + second +
                                      "; an image loader that flips every face vertically, "
                                      "stbi_set_flip_vertically_on_load(true), gives one from "
                                      "the other)");
        out.push_back(f);
    }

    // GL_FRAMEBUFFER_SRGB encodes every write to an sRGB-capable framebuffer (GL 4.6 section
    // 17.3.7); a shader that also writes pow(c, 1 / 2.2) has its output encoded twice.
    void outputEncoding() {
        const auto param = [&](const char *key) -> std::string {
            return d.dump.parameters.contains(key) && d.dump.parameters[key].is_string()
                       ? d.dump.parameters[key].get<std::string>()
                       : "";
        };
        if (param("GL_FRAMEBUFFER_SRGB") != "GL_TRUE" ||
            param("GL_FRAMEBUFFER_SRGB_CAPABLE_EXT") == "GL_FALSE")
            return;
        std::string encode;
        for (const CallSite &p : findCalls(d.fragmentSource, "pow"))
            if (p.args.size() == 2)
                if (const auto e = constantValue(argumentText(d.fragmentSource, p, 1));
                    e && *e >= 0.38 && *e <= 0.5)
                    encode = "pow(..., " + argumentText(d.fragmentSource, p, 1) + ") at line " +
                             std::to_string(p.line);
        if (encode.empty()) return;
        AppFinding f = make("output-encoded-twice");
        const auto set = d.state.lastSet.find("GL_FRAMEBUFFER_SRGB");
        if (set != d.state.lastSet.end()) f.calls.push_back(set->second.number);
        f.title = "the output is encoded twice: GL_FRAMEBUFFER_SRGB and the shader's " + encode;
        f.detail =
            "GL_FRAMEBUFFER_SRGB is enabled" +
            std::string(set != d.state.lastSet.end() ? " (" + callRef(set->second.number) + ")"
                                                     : "") +
            " on an sRGB-capable framebuffer, so GL encodes every colour the fragment shader "
            "writes, and the shader already encodes its own with " +
            encode + ": the frame is too bright and washed out.";
        f.fix = set != d.state.lastSet.end()
                    ? "remove glEnable(GL_FRAMEBUFFER_SRGB) (" + callRef(set->second.number) +
                          "), or the shader's " + encode
                    : "disable GL_FRAMEBUFFER_SRGB, or remove the shader's " + encode;
        out.push_back(f);
    }

    // Under a standard depth test (GL_LESS, GL's default, or GL_LEQUAL), a draw whose every
    // vertex lands inside the view behind what the depth buffer already holds there
    // (geometry drawn before it, nearer than the cleared depth) was hidden by that geometry:
    // an object behind another, no mistake of the application's. The depth after the draw
    // is the depth before it, since no fragment passed. Window depth is glDepthRange's
    // default [0, 1] (GL 4.6 section 13.8.1).
    bool hiddenByNearerGeometry() const {
        const auto test = d.state.lastSet.find("GL_DEPTH_TEST");
        if (test == d.state.lastSet.end() || test->second.name != "glEnable") return false;
        const auto func = d.state.lastSet.find("glDepthFunc");
        const std::string f = func == d.state.lastSet.end() ? "GL_LESS" : func->second.text("func");
        if (f != "GL_LESS" && f != "GL_LEQUAL") return false;
        const auto depthImage = d.dump.framebuffer.find("GL_DEPTH_COMPONENT");
        if (depthImage == d.dump.framebuffer.end()) return false;
        Image depth;
        try {
            depth = depthImage->second.decode("depth");
        } catch (const std::exception &) {
            return false;
        }
        const std::optional<std::vector<glm::dvec4>> clip = clipPositions(d, bindings);
        if (!clip || clip->empty() || depth.empty()) return false;
        // Every test is written so that a NaN (a matrix or a depth that is not finite) fails
        // it: "hidden" must be shown, never assumed.
        for (const glm::dvec4 &c : *clip) {
            if (!(c.w > 0)) return false;
            const glm::dvec3 ndc = glm::dvec3(c) / c.w;
            if (!(std::fabs(ndc.x) <= 1 && std::fabs(ndc.y) <= 1 && std::fabs(ndc.z) <= 1))
                return false;
            const int x = std::clamp(int((ndc.x * 0.5 + 0.5) * depth.width), 0, depth.width - 1);
            const int y = std::clamp(int((0.5 - ndc.y * 0.5) * depth.height), 0, depth.height - 1);
            const double stored = depth.at(x, y)[0], z = ndc.z * 0.5 + 0.5;
            if (!(stored < 1.0) || !(f == "GL_LESS" ? z >= stored : z > stored)) return false;
        }
        return true;
    }

    void drew() {
        if (!d.before) return;
        const DumpImage *after = d.dump.colourBuffer();
        if (!after) return;
        Image a;
        try {
            a = after->decode("framebuffer");
        } catch (const std::exception &) {
            return;
        }
        const Image &b = *d.before;
        if (a.width != b.width || a.height != b.height || a.channels != b.channels) return;
        if (a.pixels != b.pixels || hiddenByNearerGeometry()) return;
        AppFinding f = make("nothing-drawn");
        f.title = "draw " + callRef(d.call.number) + " changed no pixel";
        std::string state;
        for (const char *key : {"GL_DEPTH_TEST", "glDepthFunc", "glDepthMask", "glColorMask",
                                "GL_CULL_FACE", "glCullFace", "glFrontFace", "glViewport",
                                "GL_SCISSOR_TEST", "GL_STENCIL_TEST", "GL_RASTERIZER_DISCARD"}) {
            const auto s = d.state.lastSet.find(key);
            if (s == d.state.lastSet.end()) continue;
            state += (state.empty() ? "" : "; ") + describeCall(s->second) + " at " +
                     callRef(s->second.number);
            f.calls.push_back(s->second.number);
        }
        f.detail = d.call.name + " at " + callRef(d.call.number) + " (" + programRef() +
                   ") left the colour buffer exactly as it was. The state it drew under: " +
                   (state.empty() ? "the defaults" : state) + ".";
        f.fix =
            "check the state above (a depth function that rejects the cleared depth, a colour "
            "mask, "
            "culling, the viewport) and that gl_Position lands inside the view";
        f.calls.insert(f.calls.begin(), d.call.number);
        out.push_back(f);
    }
};

}  // namespace

std::vector<AppFinding> judgeDraw(const CapturedDraw &draw,
                                  const std::map<std::string, std::string> &bindings) {
    DrawJudge j{draw, bindings, {}, nullptr, 0};
    if (const auto p = draw.state.programs.find(draw.state.currentProgram);
        p != draw.state.programs.end()) {
        j.program = &p->second;
        j.useCall = p->second.useCall;
    }
    j.samplerUnits();
    j.uniformsSet();
    j.matrices();
    j.textures();
    j.outputEncoding();
    j.drew();
    rankAppFindings(j.out);
    return j.out;
}

std::vector<AppFinding> glErrorFindings(const std::string &log, uint64_t lastCall) {
    std::vector<AppFinding> out;
    std::istringstream in(log);
    std::string line, message;
    uint64_t messageCall = 0;
    std::map<std::string, size_t> byError;  // "glUniform1f GL_INVALID_OPERATION" -> index in out
    while (std::getline(in, line)) {
        const size_t colon = line.find(": ");
        if (colon == std::string::npos || colon == 0) continue;
        const std::string number = line.substr(0, colon);
        if (number.find_first_not_of("0123456789") != std::string::npos) continue;
        const uint64_t call = std::stoull(number);
        const std::string rest = line.substr(colon + 2);
        if (rest.rfind("message: ", 0) == 0) {
            message = rest.substr(9), messageCall = call;
            continue;
        }
        const std::string tag = "warning: glGetError(";
        if (rest.rfind(tag, 0) != 0 || call > lastCall) continue;
        const size_t close = rest.find(") = ");
        if (close == std::string::npos) continue;
        const std::string function = rest.substr(tag.size(), close - tag.size());
        const std::string error = rest.substr(close + 4);
        // One finding per function and error, with every call that raised it.
        if (const auto seen = byError.find(function + " " + error); seen != byError.end()) {
            out[seen->second].calls.push_back(call);
            continue;
        }
        byError[function + " " + error] = out.size();
        AppFinding f;
        f.id = "gl-error";
        f.calls.push_back(call);
        f.title = function + " raised " + error + " at " + callRef(call);
        f.detail =
            function + " at " + callRef(call) + " raised " + error +
            (messageCall == call && !message.empty() ? " (the driver: \"" + message + "\")" : "") +
            "; the call had no effect.";
        f.fix = "correct the call at " + callRef(call) + " (its arguments or the state it needs)";
        out.push_back(f);
    }
    for (AppFinding &f : out) {
        if (f.calls.size() > 1)
            f.detail += " It happened " + std::to_string(f.calls.size()) + " times, the first at " +
                        callRef(f.calls.front()) + ".";
    }
    return out;
}

}  // namespace plumb
