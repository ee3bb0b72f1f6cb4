// The reference's formula with the catalogue's switches on (materials/mistakes.h): what a
// program with those mistakes draws, for `plumb diagnose` (docs/DIAGNOSIS.md "Diagnosis", step 3).
// shadeHypothesis is RasterEquivalentIntegrator::shadeModel (raster_equivalent.cpp) term for
// term, with the lookups' and the light loop's switches here and the BRDF's in
// materials/mistaken_brdf.h; with Mistakes{} it returns exactly shadeModel's colour
// (tests/diagnose_test.cpp). The output's mistakes (gamma, tone mapping, exposure) are
// applied to the whole image afterwards by applyOutputMistakes: they act on the colour a
// program writes, whatever computed it.
#pragma once

#include "integrators/integrator.h"
#include "materials/mistakes.h"

namespace plumb {

class Image;

// What the switches read besides the scene's tables: k-direct-under-ibl's (A, B), integrated
// with Schlick-GGX k = (r + 1)^2 / 8 (same layout as IblTables::brdfLut).
struct HypothesisTables {
    const Image *brdfLutKDirect = nullptr;
};

// The colour of one shading point under `o.model`, the program's inputs `o.inputs`, with
// `m` switched on. `sp` comes from makeShadingPoint(..., &m) (the texture and tangent-space
// switches act there).
glm::vec3 shadeHypothesis(const RenderContext &ctx, const ShadingPoint &sp, glm::vec3 v,
                          const RenderOptions &o, const Mistakes &m,
                          const HypothesisTables &extra);

// The output switches on one linear colour: double-gamma (c^(1/2.2)), gamma-2.2-vs-srgb
// (sRGB-decode of c^(1/2.2)), tonemap-not-disabled (c / (1 + c)), then exposure and
// outputPower. Negative channels are clamped at 0 first where a power is taken.
glm::vec3 applyOutputMistakes(glm::vec3 c, const Mistakes &m);
// Whether `m` switches on an output mistake (then applyOutputMistakes changes colours).
bool hasOutputMistakes(const Mistakes &m);

// When this build's shading code was compiled: part of the diagnosis cache's keys, so that
// renders cached by another build of the shading are never reused.
const char *hypothesisBuildStamp();

}  // namespace plumb
