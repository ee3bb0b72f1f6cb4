// What a captured program's sources say about its uniforms: each declaration (type, name,
// explicit location or binding, initialiser), the role each sampler plays, and whether the
// shader decodes a colour texture's reads itself. The roles come from the bindings file
// first, then from how the shader uses the sampler (a read remapped by * 2 - 1 is a normal
// map; a samplerCube is an environment), and only then from its name's words, so that a
// course's own spelling (`texture_couleur`, `u_NormalSampler`) is understood.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace plumb {

struct UniformDeclaration {
    std::string type, name;           // "sampler2D", "colorTexture"
    int arraySize = 0;                // 0: not an array
    int location = -1, binding = -1;  // from layout(...), -1 when not given
    bool initialised = false;         // `uniform float k = 0.5;`
};

// The uniform declarations of one shader stage's source (interface blocks are skipped); a
// uniform of a struct type is listed as its members, named as GL names them
// ("material.diffuse", LearnOpenGL's "Lighting maps"), an array of structs as each
// element's members ("pointLights[2].position"), its size a number, a #define or a
// `const int`.
std::vector<UniformDeclaration> uniformDeclarations(const std::string &source);

// `s` in lower case (ASCII), for matching the words of a program's names.
std::string lowerCase(std::string s);

enum class SamplerRole { Colour, Normal, Data, Environment, Unknown };
const char *samplerRoleName(SamplerRole r);  // "colour", "normal map", ...

// The role of sampler `name` (declared `type`) in `fragmentSource`; `bindings` maps contract
// names onto the program's (docs/CONTRACT.md), and may be empty. `why` (optional) says which
// evidence decided.
SamplerRole samplerRole(const std::string &name, const std::string &type,
                        const std::string &fragmentSource,
                        const std::map<std::string, std::string> &bindings,
                        std::string *why = nullptr);

// True when the shader decodes what it reads from `sampler` from sRGB (or gamma 2.2) to
// linear itself: the read, or the variable it is stored in, goes through pow(x, e) with
// e in [1.8, 2.6], or through a function whose name says so (srgbToLinear, toLinear, ...).
bool decodesReads(const std::string &source, const std::string &sampler);

}  // namespace plumb
