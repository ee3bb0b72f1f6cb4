// The course's levels (docs/CONVENTIONS.md "Shading models"), each a kernel written once in
// C++ beside its GLSL twin, the reference program materials/glsl/<level>.frag being a thin
// main around it:
//   unlit-texture    unlit_texture.{h,glsl}     the texture as it is
//   phong-normalmap  phong_normalmap.{h,glsl}   Blinn-Phong with the normal map, one light
//   mirror           mirror.{h,glsl}            the environment in the mirror direction
//   pbr-direct       pbr_direct.{h,glsl}        Cook-Torrance, punctual lights
//   pbr-ibl          pbr_ibl.{h,glsl}           pbr-direct + split-sum image-based lighting
// Every kernel takes the frame (FrameInputs, src/scene/frame_inputs.h), the shading point, the
// view direction and a Mistakes policy: NoMistakes for the reference (raster-equivalent, the
// local integrator), Mistakes for the diagnosis's hypotheses.
#pragma once

#include "materials/mirror.h"
#include "materials/pbr_ibl.h"
#include "materials/phong_normalmap.h"
#include "materials/unlit_texture.h"

namespace plumb {

// The shading model a comparison integrator evaluates: a course level. `Pbr` is pbr-ibl, or
// pbr-direct for a program that reads no IBL table (FrameInputs::hasIbl).
enum class ShadingModel { Pbr, BlinnPhong, Unlit, Mirror };

// The colour the program of `model` computes at `sp`, seen from `v`.
template <class Frame, class M = NoMistakes>
glm::vec3 shadeProgram(ShadingModel model, const Frame &frame, const ShadingPoint &sp, glm::vec3 v,
                       const M &m = M()) {
    switch (model) {
        case ShadingModel::Unlit:
            return shadeUnlitTexture(sp);
        case ShadingModel::Mirror:
            return shadeMirror(frame, sp, v, m);
        case ShadingModel::BlinnPhong:
            return shadePhongNormalmap(frame, sp, v, m);
        case ShadingModel::Pbr:
            break;
    }
    return shadePbrIbl(frame, sp, v, m);
}

}  // namespace plumb
