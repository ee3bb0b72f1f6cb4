// The surface as a fragment sees it, the input of every kernel (materials/*.h). GLSL twin:
// shading_point.glsl (struct ShadingPoint, makeShadingPoint from the vertex outputs). The C++
// side fills it from a ray hit (integrators/shading_point.cpp: the interpolation that GL does
// between the vertex and fragment stages, then the same material reads).
#pragma once

#include <glm/glm.hpp>

#include "materials/brdf.h"

namespace plumb {

// Which of the scene's inputs shading uses: docs/CONTRACT.md "The reference shades with exactly
// the inputs the program reads". The path tracer uses them all.
struct ShadeInputs {
    bool punctualLights = true;
    bool diffuseIBL = true;
    bool specularIBL = true;
    bool emission = true;
    bool baseColorTexture = true;
    bool metallicRoughnessTexture = true;
    bool normalTexture = true;
    bool occlusionTexture = true;
    bool emissiveTexture = true;
};

// Whether a program reading `in` samples the texture of role `t` (its sampler is active).
inline bool readsTexture(const ShadeInputs &in, TextureRole t) {
    switch (t) {
        case TextureRole::BaseColor:
            return in.baseColorTexture;
        case TextureRole::MetallicRoughness:
            return in.metallicRoughnessTexture;
        case TextureRole::Normal:
            return in.normalTexture;
        case TextureRole::Occlusion:
            return in.occlusionTexture;
        case TextureRole::Emissive:
            return in.emissiveTexture;
    }
    return false;
}

struct ShadingPoint {
    glm::vec3 p;        // world position
    glm::vec3 ng;       // unit geometric normal, on the side the ray came from
    glm::vec3 nInterp;  // unit interpolated vertex normal (flipped on back faces)
    glm::vec3 n;        // unit shading normal (normal-mapped, flipped on back faces)
    glm::vec4 tangent;  // unit interpolated tangent (flipped on back faces), w
    glm::vec2 uv;
    bool frontFacing = true;
    int instance = -1, mesh = -1, material = -1, objectId = -1;

    // Material values at the point (glTF 2.0 section 3.9.2: factors x textures).
    glm::vec3 baseColor{1.f};
    float alpha = 1.f;
    float metallic = 1.f;
    float perceptualRoughness = 1.f;
    float occlusion = 1.f;    // 1 + strength (texel.r - 1)
    glm::vec3 emission{0.f};  // factor x texture x emissive strength
    float specularFactor = 1.f;
};

// C++ twin: surfaceParams(sp) in shading_point.glsl. The material inputs of a shading point
// as the BRDF functions take them.
inline SurfaceParams surfaceParams(const ShadingPoint &sp) {
    SurfaceParams p;
    p.baseColor = sp.baseColor;
    p.metallic = sp.metallic;
    p.perceptualRoughness = sp.perceptualRoughness;
    p.specularFactor = sp.specularFactor;
    return p;
}

}  // namespace plumb
