// Lambertian diffuse term. C++ twin of lambert.glsl (docs/CODE_STYLE.md 2: same names,
// argument order and doc lines; keep the two files side by side when editing either).
#pragma once

#include <glm/gtc/constants.hpp>

namespace plumb {

// Lambert 1760, "Photometria": the diffuse BRDF of an ideal matte surface is albedo / pi;
// this returns the 1 / pi factor (Filament's Fd_Lambert), multiplied by the diffuse colour by
// the caller.
inline float Fd_Lambert() {
    return glm::one_over_pi<float>();
}

}  // namespace plumb
