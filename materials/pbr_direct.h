// The course's "PBR/Lighting" level, `pbr-direct`: Cook-Torrance under punctual lights only,
// for both profiles, plus emission (docs/CONVENTIONS.md "Shading models"):
//   color = emission + sum over lights f(n, v, l) E NoL
// with no occlusion on direct light (glTF 2.0 section 3.9.3). C++ twin of pbr_direct.glsl;
// `frame` is a FrameInputs (src/scene/frame_inputs.h), `m` a Mistakes policy
// (materials/mistakes.h). The local integrator's direct light is this kernel too.
#pragma once

#include "materials/brdf.h"
#include "materials/half_vector.h"
#include "materials/lights.h"
#include "materials/shading_point.h"

namespace plumb {

template <class Frame, class M = NoMistakes>
glm::vec3 shadePbrDirect(const Frame &frame, const ShadingPoint &sp, glm::vec3 v,
                         const M &m = M()) {
    using Id = MistakeId;
    const SurfaceParams params = surfaceParams(sp);
    const glm::vec3 n = sp.n;
    const float NoV = glm::max(glm::dot(n, v), 0.f);
    glm::vec3 color = m[Id::EmissiveMissing] ? glm::vec3(0.f) : sp.emission;
    // f E NoL, exact; the dot products clamped at 0 (docs/CONVENTIONS.md "Below the horizon").
    const LightKind kind = m[Id::KIblForLights] ? LightKind::Environment : LightKind::Punctual;
    const float directAo = m[Id::OcclusionAppliedToDirect] ? sp.occlusion : 1.f;
    for (const FrameLight &light : frame.lights) {
        const LightSample ls = illuminate(light, sp.p, m);
        const glm::vec3 h = halfVector(v, ls.l, n);
        const float NoL = glm::max(glm::dot(n, ls.l), 0.f);
        const float NoH = glm::max(glm::dot(n, h), 0.f);
        const float VoH = glm::max(glm::dot(v, h), 0.f);
        // missing-ndotl: no NoL on either lobe, or on the diffuse only; specular-missing-ndotl:
        // none on the specular. A lobe without it is added at cosine 1 (the specular:
        // specularWithoutCosine).
        const bool diffuseNoCos = m[Id::MissingNdotL];
        const bool specularNoCos =
            (m[Id::MissingNdotL] && !m.ndotlDiffuseOnly) || m[Id::SpecularMissingNdotL];
        const float cosD = diffuseNoCos ? 1.f : NoL;
        const float cosS =
            specularNoCos ? specularWithoutCosine(frame.profile, NoL, m.ndotlVisibilityForm) : NoL;
        if ((diffuseNoCos || specularNoCos) && cosD != cosS) {
            const glm::vec3 fd =
                evalBrdf(frame.profile, params, NoV, NoL, NoH, VoH, kind, m, Lobes::Diffuse);
            const glm::vec3 fs =
                evalBrdf(frame.profile, params, NoV, NoL, NoH, VoH, kind, m, Lobes::Specular);
            color += (fd * cosD + fs * cosS) * ls.E * directAo;
            continue;
        }
        color +=
            evalBrdf(frame.profile, params, NoV, NoL, NoH, VoH, kind, m) * ls.E * cosD * directAo;
    }
    if (m[Id::AmbientConstantTerm]) color += glm::vec3(m.ambient) * sp.baseColor * sp.occlusion;
    return color;
}

}  // namespace plumb
