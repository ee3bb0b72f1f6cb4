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
#include "materials/shading_point.h"
#include "scene/scene.h"

namespace plumb {

// The shading point of `hit`, seen along ray direction `dir` (from the eye towards it).
// `mistakes` (the diagnosis's hypotheses, materials/mistakes.h) switches on the catalogue's
// texture and tangent-space mistakes; null is the reference.
ShadingPoint makeShadingPoint(const Scene &scene, const Hit &hit, glm::vec3 dir,
                              const ShadeInputs &inputs = {}, const Mistakes *mistakes = nullptr);

}  // namespace plumb
