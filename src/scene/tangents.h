// Normals and tangents for meshes that do not supply them.
#pragma once

#include "scene/scene.h"

namespace plumb {

// Smooth vertex normals: each triangle adds its unit face normal to its three corners,
// weighted by its area and by the corner angle; vertices that share a position (within
// an epsilon of the mesh's size) share the result.
void generateNormals(Mesh &mesh);

// MikkTSpace-equivalent tangents (Mikkelsen 2008, "Simulation of wrinkled surfaces
// revisited"), plumb's own implementation: per-corner tangent and bitangent from the UV
// derivatives, accumulated over the corners that share position, normal and UV and whose
// UV orientation agrees (so mirrored UV islands get their own frame), orthogonalised
// against the normal (Gram-Schmidt), with handedness w such that B = w cross(N, T)
// points along -dP/dv (docs/CONVENTIONS.md "Transforms, normals, tangents": MikkTSpace run
// on (u, 1 - v)). Corners of triangles with degenerate UVs take the frame of their
// neighbours, else any unit T perpendicular to N with w = 1. A mesh without UVs gets
// uv0 = (0, 0), such a T and w = 1.
// Vertices are split where corners sharing a vertex need different tangents.
void generateTangents(Mesh &mesh);

}  // namespace plumb
