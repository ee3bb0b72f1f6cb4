// The course's last level, `pbr-ibl`: Cook-Torrance under image-based lighting (the split
// sum on the harness's tables) plus punctual lights, for both profiles:
//   color = pbr-direct (emission + sum over lights f E NoL)
//         + iblCompose(irradiance(n), prefiltered(r, roughness x prefilterMaxLod),
//                      LUT(NoV, roughness), ao)
// docs/CONVENTIONS.md "Shading models", "Image-based lighting"; Karis 2013, "Real Shading in
// Unreal Engine 4" (split-sum approximation). C++ twin of pbr_ibl.glsl; `frame` is a
// FrameInputs (src/scene/frame_inputs.h), `m` a Mistakes policy (materials/mistakes.h).
#pragma once

#include "materials/environment_lookup.h"
#include "materials/lambert.h"
#include "materials/pbr_direct.h"

namespace plumb {

template <class Frame, class M = NoMistakes>
glm::vec3 shadePbrIbl(const Frame &frame, const ShadingPoint &sp, glm::vec3 v, const M &m = M()) {
    using Id = MistakeId;
    const glm::vec3 color = shadePbrDirect(frame, sp, v, m);
    if (!frame.hasIbl()) return color;  // C++ only: a program that reads no IBL table
    const SurfaceParams params = surfaceParams(sp);
    const glm::vec3 n = sp.n;
    const float NoV = glm::max(glm::dot(n, v), 0.f);
    const float r = sp.perceptualRoughness;
    const glm::vec3 R = reflectView(v, n, m);
    glm::vec3 irradiance = frame.irradiance(cubeLookup(n, m));
    if (m[Id::IrradianceExtraInvPi]) irradiance *= Fd_Lambert();
    if (m.irradianceScale != 1.f) irradiance *= m.irradianceScale;  // irradiance-scale
    // prefilter-lod-mapping: lod = MAX_LOD f(r), fitted as MAX_LOD r^p.
    const float lod = m[Id::PrefilterLodMapping]
                          ? m.prefilterLodMax * glm::pow(r, m.prefilterLodPower)
                          : r * frame.prefilterMaxLod;
    const glm::vec3 prefiltered = frame.prefiltered(cubeLookup(R, m), lod);
    // k-direct-under-ibl: (A, B) integrated with the lights' k (GLSL: integrateBrdfKDirect).
    const bool kDirect = m[Id::KDirectUnderIbl];
    const glm::vec2 AB =
        m[Id::LutAxesSwapped] ? frame.brdfLut(r, NoV, kDirect) : frame.brdfLut(NoV, r, kDirect);
    return color + iblCompose(frame.profile, params, NoV, irradiance, prefiltered, AB.x, AB.y,
                              sp.occlusion, m);
}

}  // namespace plumb
