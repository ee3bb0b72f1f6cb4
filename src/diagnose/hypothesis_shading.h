// What a program with the catalogue's mistakes draws (docs/DIAGNOSIS.md "Diagnosis", step 3):
// the course level's C++ kernel (materials/programs.h) instantiated with a run-time Mistakes,
// the very code that raster-equivalent instantiates with NoMistakes. With Mistakes{} it returns
// exactly raster-equivalent's colour (tests/diagnose_test.cpp). The output's mistakes (gamma,
// tone mapping, exposure) are applied to the whole image afterwards by applyOutputMistakes:
// they act on the colour a program writes, whatever computed it.
#pragma once

#include "integrators/integrator.h"
#include "materials/mistakes.h"

namespace plumb {

// The colour of one shading point under `model` with `m` switched on. `sp` comes from
// makeShadingPoint(..., &m) (the texture and tangent-space switches act there); `frame` is
// the program's frame, with FrameInputs::brdfLutKDirect set for k-direct-under-ibl.
glm::vec3 shadeHypothesis(ShadingModel model, const FrameInputs &frame, const ShadingPoint &sp,
                          glm::vec3 v, const Mistakes &m);

// The output switches on one linear colour, as plumb reads the program's output back: the
// GLSL side is programOutput (materials/output.glsl), followed by the declared decoding.
// double-gamma (c^(1/2.2) read as linear), gamma-2.2-vs-srgb (c^(1/2.2) read as sRGB: the
// sRGB decode of it), tonemap-not-disabled (c / (1 + c)), then exposure and outputPower.
// Negative channels are clamped at 0 first where a power is taken.
glm::vec3 applyOutputMistakes(glm::vec3 c, const Mistakes &m);
// Whether `m` switches on an output mistake (then applyOutputMistakes changes colours).
bool hasOutputMistakes(const Mistakes &m);

// When this build's shading code was compiled: part of the diagnosis cache's keys, so that
// renders cached by another build of the shading are never reused.
const char *hypothesisBuildStamp();

}  // namespace plumb
