// The course's "Normal Mapping" level, `phong-normalmap`: Blinn-Phong (blinn_phong.h) with the
// normal map, lit by the course's single light (the scene's first point light,
// E = lightColor / d^2):
//   color = albedo (ambientStrength + NoL E) + specularStrength pow(NoH, shininess) E.
// C++ twin of phong_normalmap.glsl; `frame` is a FrameInputs (src/scene/frame_inputs.h), `m`
// a Mistakes policy (materials/mistakes.h).
#pragma once

#include "materials/blinn_phong.h"
#include "materials/half_vector.h"
#include "materials/lights.h"
#include "materials/shading_point.h"

namespace plumb {

template <class Frame, class M = NoMistakes>
glm::vec3 shadePhongNormalmap(const Frame &frame, const ShadingPoint &sp, glm::vec3 v,
                              const M &m = M()) {
    // ambient-constant-term: a constant where ambientStrength belongs.
    const float ambient = m[MistakeId::AmbientConstantTerm] ? m.ambient : frame.ambientStrength;
    // C++ only: without a point light GLSL's black light (lightColor = 0) leaves the ambient.
    if (frame.singleLight < 0) return sp.baseColor * ambient;
    const LightSample ls = illuminate(frame.lights[size_t(frame.singleLight)], sp.p, m);
    const glm::vec3 n = sp.n;
    const glm::vec3 h = halfVector(v, ls.l, n);
    const float NoL = m[MistakeId::MissingNdotL] ? 1.f : glm::max(glm::dot(n, ls.l), 0.f);
    const float NoH = glm::max(glm::dot(n, h), 0.f);
    return shadeBlinnPhong(sp.baseColor, NoL, NoH, ls.E, ambient, frame.specularStrength,
                           frame.shininess);
}

}  // namespace plumb
