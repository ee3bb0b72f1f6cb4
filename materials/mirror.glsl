// The course's "Cubemaps" reflection level, `mirror`: env(reflect(I, normalize(N_interp)))
// from the source cube map at level 0 (docs/CONVENTIONS.md "Shading models": `mirror`), with I
// the view ray towards the point and N_interp the interpolated vertex normal (no normal map;
// flipped on back faces of double-sided materials). GLSL twin of mirror.h.
#ifndef PLUMB_MIRROR_GLSL
#define PLUMB_MIRROR_GLSL

#include "environment_lookup.glsl"
#include "shading_point.glsl"

uniform samplerCube skybox;  // the environment, times intensity

vec3 shadeMirror(ShadingPoint sp, vec3 v) {
    vec3 r = reflectView(v, sp.nInterp);
    return textureLod(skybox, cubeLookup(r), 0.0).rgb;
}

#endif  // PLUMB_MIRROR_GLSL
