// The split-sum tables computed on the GPU, as a LearnOpenGL-style renderer computes them
// (plumb raster --gpu-precompute; docs/CONVENTIONS.md "Image-based lighting": "The GPU
// precompute that a GL renderer does ... is checked separately, table against table"). The
// reference fragment shaders are materials/glsl/precompute_{irradiance,prefilter,brdf_lut}.frag;
// the user's --irradiance, --prefilter and --brdf-lut shaders replace them one by one, with
// the same vertex stage (materials/glsl/precompute.vert) and uniforms:
//   samplerCube environmentMap  the environment's radiance (without intensity, as the CPU
//                               tables), level 0 plus box-filtered mips, trilinear, seamless
//   float resolution            its level-0 face size in texels
//   float roughness             prefilter: the level's perceptual roughness i / (levels - 1)
//   float faceSize              prefilter: the face size of the level drawn
//   int face, mipLevel          the cube face (0..5, +X -X +Y -Y +Z -Z) and level drawn
//   int profile                 LUT: 0 learnopengl (Schlick-GGX, k = alpha / 2), 1 gltf
//                               (height-correlated V)
//   int sampleCount             the reference shaders' sample count (GpuPrecomputeOptions)
// and varyings localPos / WorldPos (the texel's direction, unnormalised) and TexCoords
// ((s, t) of the texel centre; the LUT's (NoV, roughness)); output: location 0, RGB (LUT:
// RG). Each table is rendered into an RGBA32F texture of the CPU table's size and read back
// (cube face row 0 = t = 0 = Image row 0; LUT row 0 = roughness 0 = Image row 0).
#pragma once

#include <string>

#include "env/ibl_tables.h"

namespace plumb {

class GlContext;

struct GpuPrecomputeOptions {
    // The user's fragment shaders; "" = plumb's reference shader for that table.
    std::string irradianceShader, prefilterShader, brdfLutShader;
    // The tables' sizes (take them from the CPU tables the result is compared with).
    int irradianceSize = kIrradianceSize;
    int prefilterBaseSize = kPrefilterBaseSize;
    int prefilterLevels = kPrefilterLevels;
    int brdfLutSize = kBrdfLutSize;
    // The reference shaders' Hammersley sample counts (their accuracy: precompute_check.h).
    int irradianceSamples = 0;  // the reference sums texels (precompute_irradiance.frag)
    int prefilterSamples = 4096;
    int brdfLutSamples = 4096;
};

// The sizes of `cpu`'s tables (what gpuPrecomputeIblTables must produce to be compared).
GpuPrecomputeOptions precomputeOptionsLike(const IblTables &cpu);

struct GpuPrecomputeResult {
    IblTables tables;  // irradiance, prefilter (all levels), brdfLut (RG), intensity-free
    double irradianceSeconds = 0, prefilterSeconds = 0, brdfLutSeconds = 0;
    std::string programs;  // "precompute.vert + precompute_irradiance.frag, ..."
};

// Runs the three precompute programs on the environment's radiance (a Kind::Constant
// environment is a 1x1 cube of its colour). The context must exist; it is made current.
// Throws InputError naming the file and line when a user shader does not compile or link.
GpuPrecomputeResult gpuPrecomputeIblTables(const GlContext &context, const Environment &env,
                                           Profile profile, const GpuPrecomputeOptions &o,
                                           Warnings &warnings);

}  // namespace plumb
