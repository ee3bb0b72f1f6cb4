// `unused-input` findings (docs/DIAGNOSIS.md "Diagnosis", step 4): what the scene has that
// the program reads no uniform for (lights, an environment, a texture). The reference
// leaves such inputs out too, so they are reported as such, never scored as a formula.
#pragma once

#include <vector>

#include "diagnose/finding.h"
#include "diagnose/program_reading.h"
#include "scene/scene.h"

namespace plumb::diagnose_detail {

std::vector<Finding> unusedInputs(const Scene &scene, const ProgramReading &reading);

}  // namespace plumb::diagnose_detail
