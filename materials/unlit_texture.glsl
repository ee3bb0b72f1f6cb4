// The course's first level, `unlit-texture`: the texture as it is, baseColor = factor x
// texture (docs/CONVENTIONS.md "Shading models": `unlit`). GLSL twin of unlit_texture.h.
#ifndef PLUMB_UNLIT_TEXTURE_GLSL
#define PLUMB_UNLIT_TEXTURE_GLSL

#include "shading_point.glsl"

vec3 shadeUnlitTexture(ShadingPoint sp) { return sp.baseColor; }

#endif  // PLUMB_UNLIT_TEXTURE_GLSL
