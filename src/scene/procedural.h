// Procedural objects of the scene file (README.md "Scenes"): analytic normals,
// tangents and UVs, tessellated finely enough that interpolated shading normals are
// smooth (see procedural.cpp for the figures).
#pragma once

#include <cstdint>
#include <glm/glm.hpp>

#include "scene/scene.h"

namespace plumb {

// A UV sphere of `radius` about the origin, `rings` latitude bands, 2 x rings longitude
// segments. u = phi / (2 pi) runs east, v = theta / pi runs from the north pole (v = 0,
// +Y) to the south pole.
Mesh makeSphere(float radius, int rings = 128);

// A square-gridded plane through the origin with unit normal `normal`, extent size.x
// along its tangent and size.y along its bitangent, `cells` x `cells` quads, UVs [0, 1]
// over the whole plane (uvScale repeats them).
Mesh makePlane(glm::vec3 normal, glm::vec2 size, int cells = 16, glm::vec2 uvScale = {1, 1});

// The bytes makeSphere(rings) and makePlane(cells) allocate (the mesh's arrays), what the
// memory budget is held to (core/memory_budget.h) before one is made.
uint64_t sphereBytes(int rings);
uint64_t planeBytes(int cells);

// The tangent frame used by makePlane for a plane of normal n: T = normalize(cross(Y, n))
// (or +X when n is along Y), and the v direction -B = -cross(n, T), so that a plane
// facing +Z shows its texture upright to a camera looking down -Z.
void planeFrame(glm::vec3 n, glm::vec3 &t, glm::vec3 &b);

}  // namespace plumb
