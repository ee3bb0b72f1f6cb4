#include "capture/program_uniforms.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>

#include "diagnose/glsl_edit.h"
#include "raster/glsl_tokens.h"

namespace plumb {

namespace {

struct Tokens {
    const std::string &text;
    std::vector<GlslToken> t;
    explicit Tokens(const std::string &s) : text(s), t(tokenizeGlsl(s)) {}
    std::string at(size_t i) const { return i < t.size() ? tokenText(text, t[i]) : ""; }
    size_t size() const { return t.size(); }
};

bool isQualifier(const std::string &w) {
    static const char *kWords[] = {"highp",    "mediump",  "lowp",          "precise",
                                   "flat",     "smooth",   "noperspective", "coherent",
                                   "volatile", "restrict", "readonly",      "writeonly"};
    return std::find(std::begin(kWords), std::end(kWords), w) != std::end(kWords);
}

}  // namespace

namespace {

// The members of each `struct Name { type a; type b, c; ... };` of the source.
std::map<std::string, std::vector<std::pair<std::string, std::string>>> structMembers(
    const Tokens &k) {
    std::map<std::string, std::vector<std::pair<std::string, std::string>>> out;
    for (size_t i = 0; i + 2 < k.size(); ++i) {
        if (k.at(i) != "struct" || k.at(i + 2) != "{") continue;
        auto &members = out[k.at(i + 1)];
        size_t j = i + 3;
        while (j < k.size() && k.at(j) != "}") {
            while (isQualifier(k.at(j))) ++j;
            const std::string type = k.at(j++);
            while (j < k.size() && k.at(j) != ";") {
                members.emplace_back(type, k.at(j++));
                while (j < k.size() && k.at(j) != "," && k.at(j) != ";") ++j;  // [N]
                if (k.at(j) == ",") ++j;
            }
            ++j;
        }
        i = j;
    }
    return out;
}

// The integer constants an array size may name: `#define N 4` and `const int N = 4;`.
std::map<std::string, int> integerConstants(const Tokens &k) {
    std::map<std::string, int> out;
    for (size_t i = 0; i < k.size(); ++i) {
        if (k.t[i].kind == GlslToken::Kind::Directive) {
            const GlslDirective d = parseDirective(k.text, k.t[i]);
            const size_t space = d.rest.find_first_of(" \t");
            if (d.name != "define" || space == std::string::npos) continue;
            const std::string value = d.rest.substr(d.rest.find_first_not_of(" \t", space));
            if (!value.empty() && std::all_of(value.begin(), value.end(), ::isdigit))
                out[d.rest.substr(0, space)] = std::atoi(value.c_str());
        } else if (k.at(i) == "const" && k.at(i + 1) == "int" && k.at(i + 3) == "=" &&
                   !k.at(i + 4).empty() &&
                   std::isdigit(static_cast<unsigned char>(k.at(i + 4)[0]))) {
            out[k.at(i + 2)] = std::atoi(k.at(i + 4).c_str());
        }
    }
    return out;
}

}  // namespace

std::string lowerCase(std::string s) {
    for (char &c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::vector<UniformDeclaration> uniformDeclarations(const std::string &source) {
    const Tokens k(source);
    const auto structs = structMembers(k);
    const std::map<std::string, int> constants = integerConstants(k);
    std::vector<UniformDeclaration> out;
    int location = -1, binding = -1;  // the pending layout(...)'s
    for (size_t i = 0; i < k.size(); ++i) {
        const std::string w = k.at(i);
        if (w == "layout" && k.at(i + 1) == "(") {
            size_t j = i + 2;
            for (; j < k.size() && k.at(j) != ")"; ++j) {
                const std::string key = k.at(j);
                if ((key == "location" || key == "binding") && k.at(j + 1) == "=") {
                    const int v = std::atoi(k.at(j + 2).c_str());
                    (key == "location" ? location : binding) = v;
                }
            }
            i = j;
            continue;
        }
        if (w == ";" || w == "}") location = binding = -1;
        if (w != "uniform") continue;
        size_t j = i + 1;
        while (isQualifier(k.at(j))) ++j;
        const std::string type = k.at(j);
        if (k.at(j + 1) == "{") {  // an interface block: skip it
            int depth = 0;
            for (; j < k.size(); ++j) {
                if (k.at(j) == "{") ++depth;
                if (k.at(j) == "}" && --depth == 0) break;
            }
            i = j;
            location = binding = -1;
            continue;
        }
        ++j;
        while (j < k.size() && k.at(j) != ";") {
            UniformDeclaration d;
            d.type = type;
            d.name = k.at(j++);
            d.location = location;
            d.binding = binding;
            if (k.at(j) == "[") {
                const auto named = constants.find(k.at(j + 1));
                d.arraySize =
                    named != constants.end() ? named->second : std::atoi(k.at(j + 1).c_str());
                while (j < k.size() && k.at(j) != "]") ++j;
                ++j;
            }
            if (k.at(j) == "=") {
                d.initialised = true;
                int depth = 0;
                for (; j < k.size(); ++j) {
                    const std::string x = k.at(j);
                    if (x == "(" || x == "[" || x == "{") ++depth;
                    if (x == ")" || x == "]" || x == "}") --depth;
                    if (depth == 0 && (x == "," || x == ";")) break;
                }
            }
            // A struct uniform is its members, as GL names them ("material.diffuse"); an
            // array of structs, each element's ("pointLights[2].position", LearnOpenGL's
            // "Multiple lights"). GL 4.6 section 7.3.1.
            if (const auto st = structs.find(type); st != structs.end()) {
                const int elements = std::max(1, d.arraySize);
                for (int e = 0; e < elements; ++e)
                    for (const auto &[memberType, member] : st->second) {
                        UniformDeclaration m = d;
                        m.type = memberType;
                        m.name = d.name + (d.arraySize > 0 ? "[" + std::to_string(e) + "]" : "") +
                                 "." + member;
                        m.location = -1;
                        m.arraySize = 0;
                        out.push_back(m);
                    }
            } else {
                out.push_back(d);
            }
            if (k.at(j) == ",") ++j;
        }
        i = j;
        location = binding = -1;
    }
    return out;
}

const char *samplerRoleName(SamplerRole r) {
    switch (r) {
        case SamplerRole::Colour:
            return "colour";
        case SamplerRole::Normal:
            return "normal map";
        case SamplerRole::Data:
            return "data";
        case SamplerRole::Environment:
            return "environment";
        default:
            return "unknown";
    }
}

namespace {

// The statement (from the previous ';', '{' or '}' to the next ';') around source offset `at`.
std::pair<size_t, size_t> statementAround(const std::string &s, size_t at) {
    size_t b = s.find_last_of(";{}", at);
    b = b == std::string::npos ? 0 : b + 1;
    size_t e = s.find(';', at);
    return {b, e == std::string::npos ? s.size() : e};
}

// The variable a statement `[type] name = ...` or `name = ...` assigns, "" when none.
std::string assignedName(const std::string &statement) {
    const Tokens k(statement);
    for (size_t i = 0; i + 1 < k.size(); ++i)
        if (k.at(i + 1) == "=" && k.t[i].kind == GlslToken::Kind::Identifier) return k.at(i);
    return "";
}

// The statements after offset `from` that read identifier `name`.
std::vector<std::pair<size_t, size_t>> statementsReading(const std::string &s, size_t from,
                                                         const std::string &name) {
    std::vector<std::pair<size_t, size_t>> out;
    const Tokens k(s);
    for (size_t i = 0; i < k.size(); ++i)
        if (k.t[i].begin >= from && k.t[i].kind == GlslToken::Kind::Identifier && k.at(i) == name) {
            const auto st = statementAround(s, k.t[i].begin);
            if (out.empty() || out.back() != st) out.push_back(st);
        }
    return out;
}

// The statements where `sampler`'s reads are used: each read's own, and those reading the
// variable it is stored in (one step).
std::vector<std::string> readStatements(const std::string &source, const std::string &sampler) {
    std::vector<std::string> out;
    for (const char *fn :
         {"texture", "texture2D", "textureLod", "textureCube", "texelFetch", "textureGrad"})
        for (const CallSite &c : findCalls(source, fn, {sampler})) {
            const auto st = statementAround(source, c.begin);
            const std::string text = source.substr(st.first, st.second - st.first);
            out.push_back(text);
            const std::string var = assignedName(text);
            if (!var.empty())
                for (const auto &[b, e] : statementsReading(source, st.second, var))
                    out.push_back(source.substr(b, e - b));
        }
    return out;
}

}  // namespace

bool decodesReads(const std::string &source, const std::string &sampler) {
    for (const std::string &st : readStatements(source, sampler)) {
        for (const CallSite &p : findCalls(st, "pow"))
            if (p.args.size() == 2)
                if (const auto e = constantValue(argumentText(st, p, 1));
                    e && *e >= 1.8 && *e <= 2.6)
                    return true;
        const Tokens k(st);
        for (size_t i = 0; i + 1 < k.size(); ++i) {
            const std::string w = lowerCase(k.at(i));
            if (k.at(i + 1) == "(" &&
                (w.find("linear") != std::string::npos || w.find("srgbto") != std::string::npos ||
                 w.find("degamma") != std::string::npos || w.find("decode") != std::string::npos))
                return true;
        }
    }
    return false;
}

namespace {

// A read remapped from [0, 1] to [-1, 1]: `x * 2.0 - 1.0`, `2.0 * x - 1.0`, `(x - 0.5) * 2.0`.
bool remapsToSigned(const std::string &statement) {
    std::string s;
    for (const char c : statement)
        if (!std::isspace(static_cast<unsigned char>(c))) s += c;
    for (const char *pattern : {"*2.0-1.0", "*2.-1.", "*2-1", "*2.0f-1.0f", "*2.0-vec3(1.0)",
                                "*vec3(2.0)-vec3(1.0)", "-0.5)*2.0", "*2.0-1.0)"})
        if (s.find(pattern) != std::string::npos) return true;
    return s.rfind("2.0*", 0) == 0 || s.find("=2.0*") != std::string::npos ||
           s.find("(2.0*") != std::string::npos;
}

}  // namespace

SamplerRole samplerRole(const std::string &name, const std::string &type,
                        const std::string &fragmentSource,
                        const std::map<std::string, std::string> &bindings, std::string *why) {
    const auto say = [&](SamplerRole r, const std::string &because) {
        if (why) *why = because;
        return r;
    };
    static const std::map<std::string, SamplerRole> kContract = {
        {"colorTexture", SamplerRole::Colour},     {"emissiveTexture", SamplerRole::Colour},
        {"normalTexture", SamplerRole::Normal},    {"metallicRoughnessTexture", SamplerRole::Data},
        {"occlusionTexture", SamplerRole::Data},   {"brdfLUT", SamplerRole::Data},
        {"skybox", SamplerRole::Environment},      {"irradianceMap", SamplerRole::Environment},
        {"prefilterMap", SamplerRole::Environment}};
    for (const auto &[contract, programName] : bindings)
        if (programName == name)
            if (const auto r = kContract.find(contract); r != kContract.end())
                return say(r->second, "the bindings file maps " + contract + " onto it");
    if (type.find("Cube") != std::string::npos)
        return say(SamplerRole::Environment, "it is a " + type);
    for (const std::string &st : readStatements(fragmentSource, name))
        if (remapsToSigned(st))
            return say(SamplerRole::Normal, "its reads are remapped by * 2 - 1");
    if (const auto r = roleNamedBy(name)) {
        switch (*r) {
            case TextureRole::BaseColor:
            case TextureRole::Emissive:
                return say(SamplerRole::Colour, "its name says so");
            case TextureRole::Normal:
                return say(SamplerRole::Normal, "its name says so");
            default:
                return say(SamplerRole::Data, "its name says so");
        }
    }
    if (kContract.count(name)) return say(kContract.at(name), "it has the contract's name");
    return say(SamplerRole::Unknown, "nothing says what it holds");
}

}  // namespace plumb
