#include "raster/shader_contract.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/warnings.h"
#include "scene/strict_json.h"

namespace plumb {

const std::vector<ContractUniform> &contractUniforms() {
    static const std::vector<ContractUniform> table = {
        {"model", GL_FLOAT_MAT4, 1, "the instance's model matrix (per node, not flattened)"},
        {"view", GL_FLOAT_MAT4, 1, "the camera's view matrix"},
        {"projection", GL_FLOAT_MAT4, 1, "the camera's projection (GL clip z in [-1, 1])"},
        {"normalMatrix", GL_FLOAT_MAT3, 1, "transpose(inverse(mat3(model)))"},
        {"cameraPosition", GL_FLOAT_VEC3, 1, "the camera position, world space"},
        {"lightPosition", GL_FLOAT_VEC3, 1, "the first point light's position"},
        {"lightColor", GL_FLOAT_VEC3, 1, "the first point light's colour x intensity"},
        {"lightCount", GL_INT, 1, "the number of punctual lights (at most 8)"},
        {"lightTypes", GL_INT, 8, "0 point, 1 directional, 2 spot"},
        {"lightPositions", GL_FLOAT_VEC3, 8, "position; directional: direction towards the light"},
        {"lightDirections", GL_FLOAT_VEC3, 8, "spot axis (the direction the light travels)"},
        {"lightColors", GL_FLOAT_VEC3, 8, "colour x intensity (E = lightColor / d^2)"},
        {"lightInnerCone", GL_FLOAT, 8, "spot inner cone angle, radians (plumb's extension)"},
        {"lightOuterCone", GL_FLOAT, 8, "spot outer cone angle, radians (plumb's extension)"},
        {"baseColorFactor", GL_FLOAT_VEC4, 1, "glTF baseColorFactor (x colorTexture)"},
        {"metallicFactor", GL_FLOAT, 1, "glTF metallicFactor (x texture B)"},
        {"roughnessFactor", GL_FLOAT, 1, "glTF roughnessFactor (x texture G)"},
        {"normalScale", GL_FLOAT, 1, "glTF normalTexture.scale"},
        {"occlusionStrength", GL_FLOAT, 1, "glTF occlusionTexture.strength"},
        {"specularFactor", GL_FLOAT, 1, "plumb's Fresnel knob (1 for real materials)"},
        {"alphaCutoff", GL_FLOAT, 1, "MASK: the cutoff; OPAQUE: 0"},
        {"emissiveFactor", GL_FLOAT_VEC3, 1, "glTF emissiveFactor x emissive strength"},
        {"ambientStrength", GL_FLOAT, 1, "Blinn-Phong ambient (0.1)"},
        {"specularStrength", GL_FLOAT, 1, "Blinn-Phong specular (0.2)"},
        {"shininess", GL_FLOAT, 1, "Blinn-Phong exponent (32)"},
        {"colorTexture", GL_SAMPLER_2D, 1, "baseColor texture (linear float; white if none)"},
        {"normalTexture", GL_SAMPLER_2D, 1, "normal map ((0.5, 0.5, 1) if none)"},
        {"metallicRoughnessTexture", GL_SAMPLER_2D, 1, "G roughness, B metallic (white if none)"},
        {"occlusionTexture", GL_SAMPLER_2D, 1, "R occlusion (white if none)"},
        {"emissiveTexture", GL_SAMPLER_2D, 1, "emissive texture (linear float; white if none)"},
        {"brdfLUT", GL_SAMPLER_2D, 1, "split-sum (A, B) at (NoV, roughness), RG32F, clamp"},
        {"skybox", GL_SAMPLER_CUBE, 1, "the environment, level 0"},
        {"irradianceMap", GL_SAMPLER_CUBE, 1, "(1/pi) int L max(n.l, 0) dl, 32^2"},
        {"prefilterMap", GL_SAMPLER_CUBE, 1, "prefiltered radiance, 5 levels (roughness i / 4)"},
        {"prefilterMaxLod", GL_FLOAT, 1, "4 (MAX_REFLECTION_LOD)"},
        {"profile", GL_INT, 1, "0 learnopengl, 1 gltf (plumb's reference programs)"},
        {"objectId", GL_INT, 1, "the instance's id (plumb's AOV pass)"},
        {"materialId", GL_INT, 1, "the material's index (plumb's AOV pass)"},
    };
    return table;
}

const ContractUniform *findContractUniform(const std::string &name) {
    for (const ContractUniform &u : contractUniforms())
        if (name == u.name) return &u;
    return nullptr;
}

std::map<std::string, std::string> readBindings(const std::string &path) {
    std::ifstream in(path);
    if (!in) throw InputError(path, "cannot read the bindings file");
    std::stringstream text;
    text << in.rdbuf();
    // Strict: a repeated name is an error, not the last one silently kept.
    const nlohmann::json j = parseStrictJson(path, text.str());
    if (!j.is_object())
        throw InputError(path,
                         "must be an object mapping contract names to the program's, "
                         "e.g. {\"cameraPosition\": \"viewPos\"}");
    std::map<std::string, std::string> out;
    for (auto it = j.begin(); it != j.end(); ++it) {
        // "uniforms": values for the program's uniforms outside the contract.
        if (it.key() == kBindingConstants) {
            if (!it.value().is_object())
                throw InputError(path,
                                 "'uniforms' must be an object of the program's uniform "
                                 "names and their values, e.g. {\"ao\": 1.0}");
            for (auto u = it.value().begin(); u != it.value().end(); ++u) {
                const std::function<bool(const nlohmann::json &)> numbers =
                    [&](const nlohmann::json &v) {
                        if (v.is_number()) return std::isfinite(v.get<double>());
                        if (!v.is_array() || v.empty()) return false;
                        return std::all_of(v.begin(), v.end(), numbers);
                    };
                if (!numbers(u.value()))
                    throw InputError(path,
                                     "uniforms: '" + u.key() +
                                         "' must be a finite number or an array of them, got " +
                                         u.value().dump());
                out[std::string(kBindingConstants) + "." + u.key()] = u.value().dump();
            }
            continue;
        }
        if (!findContractUniform(it.key())) {
            std::string list;
            for (const ContractUniform &u : contractUniforms())
                list += (list.empty() ? "" : ", ") + std::string(u.name);
            throw InputError(
                path,
                "'" + it.key() + "' is not a name of the shader contract (known: " + list + ")");
        }
        if (!it.value().is_string())
            throw InputError(path, "'" + it.key() +
                                       "' must map to the program's uniform name (a "
                                       "string), got " +
                                       it.value().dump());
        out[it.key()] = it.value().get<std::string>();
    }
    return out;
}

namespace {

bool isColourFactor(const std::string &name) {
    return name == "baseColorFactor" || name == "emissiveFactor" || name == "lightColor" ||
           name == "lightColors";
}

// The contract's attribute at each location: 0 position vec3, 1 normal vec3, 2 tangent
// vec4 (vec3 allowed), 3 uv0 vec2.
const char *kAttributeNames[4] = {"position (vec3)", "normal (vec3)", "tangent (vec4)",
                                  "uv0 (vec2)"};
bool attributeTypeOk(int location, GLenum type) {
    switch (location) {
        case 0:
        case 1:
            return type == GL_FLOAT_VEC3 || type == GL_FLOAT_VEC4;
        case 2:
            return type == GL_FLOAT_VEC4 || type == GL_FLOAT_VEC3;
        case 3:
            return type == GL_FLOAT_VEC2;
        default:
            return false;
    }
}

// The text with its // and /* */ comments blanked (a plain scan: std::regex recurses per
// character and a long block comment could overflow the stack).
std::string withoutComments(const std::string &text) {
    std::string out;
    out.reserve(text.size());
    for (size_t i = 0; i < text.size();) {
        if (text.compare(i, 2, "//") == 0) {
            i = text.find('\n', i);
            if (i == std::string::npos) break;
        } else if (text.compare(i, 2, "/*") == 0) {
            const size_t end = text.find("*/", i + 2);
            i = end == std::string::npos ? text.size() : end + 2;
            out += ' ';
        } else {
            out += text[i++];
        }
    }
    return out;
}

}  // namespace

bool readsFrontFacing(const std::string &fragmentText) {
    static const std::regex ff(R"(\bgl_FrontFacing\b)");
    return std::regex_search(withoutComments(fragmentText), ff);
}

ProgramInterface checkProgramInterface(GlProgram &program, const std::string &fragPath,
                                       const std::map<std::string, std::string> &bindings,
                                       Warnings &warnings) {
    program.setBindings(bindings);
    ProgramInterface pi;
    for (const auto &[contract, name] : bindings)
        if (!isBindingConstant(contract) &&
            !std::any_of(program.uniforms().begin(), program.uniforms().end(),
                         [&bound = name](const ActiveUniform &u) { return u.name == bound; }))
            warnings.add("bindings: '" + contract + "' maps to '" + name +
                         "', which the program does not read (not declared, or optimised away)");
    for (const ActiveUniform &u : program.uniforms()) {
        const std::string contract = program.contractName(u.name);
        const ContractUniform *c = contract.empty() ? nullptr : findContractUniform(contract);
        const std::string shown =
            contract == u.name ? "'" + u.name + "'" : "'" + u.name + "' (" + contract + ")";
        if (!c && program.hasConstant(u.name)) continue;  // the bindings file's value
        if (!c) {
            pi.unknown.push_back(u.name);
            warnings.add("uniform '" + u.name + "' (" + glslTypeName(u.type) +
                         ") is not in the shader contract and stays 0; map it with --bindings");
            continue;
        }
        if (u.type != c->type) {
            const bool vec34 = (u.type == GL_FLOAT_VEC3 || u.type == GL_FLOAT_VEC4) &&
                               (c->type == GL_FLOAT_VEC3 || c->type == GL_FLOAT_VEC4);
            if (vec34 && isColourFactor(contract)) {
                warnings.add("uniform " + shown + " is declared " + glslTypeName(u.type) +
                             ", the contract has " + glslTypeName(c->type) + ": adapted (" +
                             (u.type == GL_FLOAT_VEC3 ? "rgb" : "alpha = 1") + ")");
            } else {
                throw InputError(
                    fragPath,
                    "uniform " + shown + " is declared " + glslTypeName(u.type) +
                        " but the shader contract has " + glslTypeName(c->type) +
                        (c->arraySize > 1 ? "[" + std::to_string(c->arraySize) + "]" : "") +
                        " (docs/CONTRACT.md)");
            }
        }
        if (c->arraySize > 1 && u.size > c->arraySize)
            warnings.add("uniform " + shown + " has " + std::to_string(u.size) +
                         " elements; the contract fills " + std::to_string(c->arraySize));
        pi.reads.push_back(contract);
    }
    // Attributes: the contract's locations.
    std::string attrs;
    for (const ActiveUniform &a : program.attributes()) {
        const std::string at = "'" + a.name + "' (" + glslTypeName(a.type) + ") at location " +
                               std::to_string(a.location);
        attrs += (attrs.empty() ? "" : ", ") + at;
        if (a.location > 3)
            warnings.add("attribute " + at + ": the contract has no data there (locations 0-3)");
        else if (!attributeTypeOk(a.location, a.type))
            warnings.add("attribute " + at + ": the contract puts " + kAttributeNames[a.location] +
                         " there");
    }
    pi.attributes = attrs.empty() ? "none" : attrs;
    // Derivatives (docs/CONVENTIONS.md "Pixels and samples": their values depend on k).
    static const std::regex deriv(R"(\b(dFdx|dFdy|fwidth)(Fine|Coarse)?\s*\()");
    std::string text = program.fragmentText();
    text = std::regex_replace(text, std::regex(R"(//[^\n]*)"), "");
    if (std::regex_search(text, deriv)) {
        pi.usesDerivatives = true;
        warnings.add(fragPath +
                     " uses dFdx/dFdy/fwidth: its values depend on --ssaa k (a "
                     "k x k supersampled pixel is 1/k of a pixel wide)");
    }
    pi.readsFrontFacing = readsFrontFacing(program.fragmentText());
    return pi;
}

std::string explainProgram(const GlProgram &program, const ProgramInterface &pi) {
    std::ostringstream s;
    s << "program " << program.name() << "\n";
    s << "  attributes: " << pi.attributes << "\n";
    s << "  uniforms the harness sets:\n";
    int unit = 0;  // units as the renderer assigns them: every active sampler in order
    for (const ActiveUniform &u : program.uniforms()) {
        const bool sampler = u.type == GL_SAMPLER_2D || u.type == GL_SAMPLER_CUBE;
        const int myUnit = sampler ? unit++ : -1;
        const std::string contract = program.contractName(u.name);
        const ContractUniform *c = contract.empty() ? nullptr : findContractUniform(contract);
        if (!c) continue;
        s << "    " << glslTypeName(u.type) << " " << u.name;
        if (u.size > 1) s << "[" << u.size << "]";
        if (contract != u.name) s << "  = contract '" << contract << "'";
        s << ": " << c->what;
        if (sampler) s << " (unit " << myUnit << ")";
        s << "\n";
    }
    if (!pi.unknown.empty()) {
        s << "  uniforms outside the contract (left 0):";
        for (const std::string &n : pi.unknown) s << " " << n;
        s << "\n";
    }
    auto reads = [&](const char *n) { return program.reads(n); };
    const bool lights = reads("lightCount") || reads("lightPositions") || reads("lightColors") ||
                        reads("lightPosition") || reads("lightColor");
    const bool diffuse = reads("irradianceMap"), specular = reads("prefilterMap");
    const bool mirror = reads("skybox") && !diffuse && !specular && !lights;
    s << "  the reference shades with: " << (lights ? "punctual lights" : "no punctual lights")
      << ", " << (diffuse ? "diffuse IBL" : "no diffuse IBL") << ", "
      << (specular ? "specular IBL" : "no specular IBL")
      << (mirror ? ", the mirror model (reads only skybox)" : "") << "; textures:";
    bool any = false;
    for (const char *t : {"colorTexture", "normalTexture", "metallicRoughnessTexture",
                          "occlusionTexture", "emissiveTexture"})
        if (reads(t)) s << " " << t, any = true;
    if (!any) s << " none";
    s << "\n";
    if (pi.usesDerivatives) s << "  uses dFdx/dFdy/fwidth (values depend on --ssaa)\n";
    s << (pi.readsFrontFacing
              ? "  reads gl_FrontFacing: back faces are held to the thresholds\n"
              : "  does not read gl_FrontFacing: back faces (double-sided materials) are "
                "reported apart and left out of pass/fail\n");
    return s.str();
}

}  // namespace plumb
