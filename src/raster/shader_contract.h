// The shader contract of docs/CONTRACT.md "Shader contract", checked against a linked program:
// which contract inputs it reads (its active uniforms, through an optional bindings file
// that maps the contract's names onto the user's), which it declares with the wrong type,
// which uniforms are unknown, which attributes it reads, and whether it uses derivatives.
//
// Extensions of the contract (docs/CONVENTIONS.md): `float lightInnerCone[8],
// lightOuterCone[8]` (spot cone angles, radians); `int profile` (0 learnopengl, 1 gltf),
// read by plumb's reference programs; `int objectId, materialId` (the harness's AOV
// pass).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "raster/gl_program.h"

namespace plumb {

class Warnings;

struct ContractUniform {
    const char *name;
    GLenum type;
    int arraySize;     // 1 for non-arrays
    const char *what;  // one line, for --explain
};

// Every uniform of the contract (and plumb's extensions).
const std::vector<ContractUniform> &contractUniforms();
const ContractUniform *findContractUniform(const std::string &name);

// A bindings file: {"cameraPosition": "viewPos", ...} maps contract names onto the
// program's. Unknown contract names and non-string values are InputErrors naming the
// file. Its "uniforms" object gives values to the program's uniforms outside the contract
// ({"uniforms": {"ao": 1.0, "exposure": 2.0}}: the harness would leave them 0); they come
// back as entries "uniforms.NAME" -> the value as JSON, which GlProgram::setBindings takes.
inline constexpr const char *kBindingConstants = "uniforms";
std::map<std::string, std::string> readBindings(const std::string &path);
inline bool isBindingConstant(const std::string &key) {
    return key.rfind(std::string(kBindingConstants) + ".", 0) == 0;
}

struct ProgramInterface {
    std::vector<std::string> reads;    // contract names the program reads (active)
    std::vector<std::string> unknown;  // active uniforms outside the contract
    bool usesDerivatives = false;      // dFdx / dFdy / fwidth in the fragment shader
    // gl_FrontFacing in the fragment shader: without it, back faces of double-sided
    // materials are left out of pass/fail (docs/CONVENTIONS.md "Faces"; src/compare/regions.h).
    bool readsFrontFacing = false;
    std::string attributes;  // one line: what it reads at locations 0-3
};

// Applies `bindings` to `program` (its set() and reads() then take contract names) and
// checks it: a vec3/vec4 mismatch of a colour factor is adapted with a warning; any other
// type mismatch throws InputError naming the program's file, the uniform, its type and
// the contract's; unknown uniforms, attribute mismatches and derivatives are warned.
ProgramInterface checkProgramInterface(GlProgram &program, const std::string &fragPath,
                                       const std::map<std::string, std::string> &bindings,
                                       Warnings &warnings);

// Whether preprocessed fragment shader text reads gl_FrontFacing (outside comments).
bool readsFrontFacing(const std::string &fragmentText);

// What the program consumes, for --explain: uniforms and what the harness binds to them,
// samplers and their texture units, attributes, and the reference inputs it implies
// (docs/CONTRACT.md "The reference shades with exactly the inputs the program reads").
std::string explainProgram(const GlProgram &program, const ProgramInterface &interface);

}  // namespace plumb
