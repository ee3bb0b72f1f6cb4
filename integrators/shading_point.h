// What every integrator knows about a camera or path hit: the surface as a GL fragment
// shader would see it. Vertex data are carried to world space per vertex (M p, M^-T N,
// M T) and interpolated barycentrically unnormalised, exactly as GL interpolates a
// vertex shader's outputs (perspective-correct interpolation of a world-space attribute
// is the world-space barycentric blend); normals and tangents are normalised per sample
// (docs/CONVENTIONS.md "Transforms, normals, tangents").
#pragma once

#include <glm/glm.hpp>

#include "accel/embree_scene.h"
#include "materials/mistakes.h"
#include "scene/scene.h"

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

struct ShadingPoint {
    glm::vec3 p;            // world position
    glm::vec3 ng;           // unit geometric normal, on the side the ray came from
    glm::vec3 nInterp;      // unit interpolated vertex normal (flipped on back faces)
    glm::vec3 n;            // unit shading normal (normal-mapped, flipped on back faces)
    glm::vec4 tangent;      // unit interpolated tangent (flipped on back faces), w
    glm::vec2 uv;
    bool frontFacing = true;
    int instance = -1, mesh = -1, material = -1, objectId = -1;

    // Material values at the point (glTF 2.0 section 3.9.2: factors x textures).
    glm::vec3 baseColor{1.f};
    float alpha = 1.f;
    float metallic = 1.f;
    float perceptualRoughness = 1.f;
    float occlusion = 1.f;     // 1 + strength (texel.r - 1)
    glm::vec3 emission{0.f};   // factor x texture x emissive strength
    float specularFactor = 1.f;
};

// The shading point of `hit`, seen along ray direction `dir` (from the eye towards it).
// `mistakes` (the diagnosis's hypotheses, materials/mistakes.h) switches on the catalogue's
// texture and tangent-space mistakes; null is the reference.
ShadingPoint makeShadingPoint(const Scene &scene, const Hit &hit, glm::vec3 dir,
                              const ShadeInputs &inputs = {},
                              const Mistakes *mistakes = nullptr);

}  // namespace plumb
