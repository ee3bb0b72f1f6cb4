// Mutations of plumb's reference GLSL programs: each catalogue entry (materials/mistakes.h)
// planted in a reference program, as a user would write it. They test the diagnosis (every
// entry must be diagnosed first on the scene chosen for it: tests/diagnose_test.cpp) and show
// it (`plumb diagnose --plant ID`). The C++ switch (Mistakes) and the mutation implement the
// same MistakeInfo::wrong.
#pragma once

#include <string>
#include <vector>

namespace plumb {

struct Mutation {
    std::string id;           // catalogue id ("lut-axes-swapped" twice: surface and precompute)
    bool precompute = false;  // a --irradiance / --prefilter / --brdf-lut shader's mistake
    std::string variant;      // "" or the variant planted ("NormalAsBaseColor", permutation "5")
    std::string shader;       // the reference program it mutates: "pbr-ibl", "pbr-direct", ...,
                              // or "precompute_irradiance" / "precompute_prefilter" /
                              // "precompute_brdf_lut"
    std::string scene;        // the scene, relative to the source tree, chosen to show it
    std::string outputEncoding = "linear";  // what the mutated program declares
};

// Every mutation: at least one per catalogue entry except unused-input.
const std::vector<Mutation> &mutations();
const Mutation *findMutation(const std::string &id, bool precompute = false,
                             const std::string &variant = "");

// A mutated program written to files.
struct PlantedProgram {
    std::string vert, frag;                      // surface programs
    std::string irradiance, prefilter, brdfLut;  // precompute shaders ("" = reference)
    std::string outputEncoding;                  // the declared --output-encoding
};

// Writes the mutation's program(s) into `dir` (created), flattened (#includes inlined):
// the mutated shader and, for surface programs, the vertex shader it pairs with. Throws
// InputError when the reference text to patch is not found exactly once (the reference
// changed: the mutation must follow).
PlantedProgram plantMutation(const Mutation &m, const std::string &dir);

}  // namespace plumb
