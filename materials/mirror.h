// The course's "Cubemaps" reflection level, `mirror`: env(reflect(I, normalize(N_interp)))
// from the source cube map at level 0 (docs/CONVENTIONS.md "Shading models": `mirror`), with I
// the view ray towards the point and N_interp the interpolated vertex normal (no normal map;
// flipped on back faces of double-sided materials). C++ twin of mirror.glsl; `frame` is a
// FrameInputs (src/scene/frame_inputs.h), `m` a Mistakes policy (materials/mistakes.h).
#pragma once

#include "materials/environment_lookup.h"
#include "materials/shading_point.h"

namespace plumb {

template <class Frame, class M = NoMistakes>
glm::vec3 shadeMirror(const Frame &frame, const ShadingPoint &sp, glm::vec3 v, const M &m = M()) {
    const glm::vec3 r = reflectView(v, sp.nInterp, m);
    return frame.skybox(cubeLookup(r, m));
}

}  // namespace plumb
