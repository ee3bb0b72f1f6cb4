// The course's first level, `unlit-texture`: the texture as it is, baseColor = factor x
// texture (docs/CONVENTIONS.md "Shading models": `unlit`). C++ twin of unlit_texture.glsl.
#pragma once

#include "materials/shading_point.h"

namespace plumb {

inline glm::vec3 shadeUnlitTexture(const ShadingPoint &sp) {
    return sp.baseColor;
}

}  // namespace plumb
