#include "scene/procedural.h"

#include <cmath>

#include "core/memory_budget.h"

namespace plumb {

namespace {
constexpr float kPi = 3.14159265358979323846f;

// Position, normal, tangent and uv per vertex; 3 indices per triangle (scene.h Mesh).
constexpr uint64_t kVertexBytes = sizeof(glm::vec3) * 2 + sizeof(glm::vec4) + sizeof(glm::vec2);

uint64_t meshBytes(uint64_t vertices, uint64_t triangles) {
    return saturatingProduct({vertices, kVertexBytes}) +
           saturatingProduct({triangles, 3 * sizeof(uint32_t)});
}

void reserve(Mesh &mesh, size_t vertices, size_t triangles) {
    mesh.positions.reserve(vertices);
    mesh.normals.reserve(vertices);
    mesh.tangents.reserve(vertices);
    mesh.uv0.reserve(vertices);
    mesh.indices.reserve(3 * triangles);
}

uint64_t sphereVertices(int rings) {
    return uint64_t(rings + 1) * uint64_t(2 * rings + 1);
}
// Two per quad, except the one-triangle rows at the poles.
uint64_t sphereTriangles(int rings) {
    return uint64_t(2 * rings) * uint64_t(2 * rings - 2);
}
}  // namespace

uint64_t sphereBytes(int rings) {
    return meshBytes(sphereVertices(rings), sphereTriangles(rings));
}

uint64_t planeBytes(int cells) {
    return meshBytes(uint64_t(cells + 1) * uint64_t(cells + 1), 2 * uint64_t(cells) * cells);
}

// Tessellation: with 128 rings (256 segments) the chord of a ring spans pi/128, so a flat
// triangle lies within r (1 - cos(pi/256)) = 7.5e-5 r of the sphere and the barycentric
// blend of its unit vertex normals stays within 1.2e-4 of unit length: well below any
// shading difference plumb reports.
Mesh makeSphere(float radius, int rings) {
    Mesh mesh;
    mesh.name = "sphere";
    const int segments = 2 * rings;
    reserve(mesh, sphereVertices(rings), sphereTriangles(rings));
    for (int i = 0; i <= rings; ++i) {
        const float v = float(i) / float(rings);
        const float theta = v * kPi;  // from the north pole (+Y)
        for (int j = 0; j <= segments; ++j) {
            const float u = float(j) / float(segments);
            const float phi = u * 2.f * kPi;  // phi = 0 faces +Z, increasing towards +X
            const glm::vec3 n(std::sin(theta) * std::sin(phi), std::cos(theta),
                              std::sin(theta) * std::cos(phi));
            // T = dP/dphi / |dP/dphi|, defined at the poles too. -dP/dv = -dP/dtheta points
            // north, and cross(n, T) does as well, so w = +1 everywhere (the rule of
            // docs/CONVENTIONS.md "Transforms, normals, tangents": B = w cross(N, T) points
            // along -dP/dv).
            const glm::vec3 t(std::cos(phi), 0.f, -std::sin(phi));
            mesh.positions.push_back(radius * n);
            mesh.normals.push_back(n);
            mesh.tangents.emplace_back(t, 1.f);
            mesh.uv0.emplace_back(u, v);
        }
    }
    auto index = [&](int i, int j) { return uint32_t(i * (segments + 1) + j); };
    for (int i = 0; i < rings; ++i) {
        for (int j = 0; j < segments; ++j) {
            // a (top-left), b (bottom-left), c (bottom-right), d (top-right) in the
            // texture's orientation: counter-clockwise seen from outside.
            const uint32_t a = index(i, j), b = index(i + 1, j), c = index(i + 1, j + 1),
                           d = index(i, j + 1);
            if (i != rings - 1) mesh.indices.insert(mesh.indices.end(), {a, b, c});
            if (i != 0) mesh.indices.insert(mesh.indices.end(), {a, c, d});
        }
    }
    return mesh;
}

void planeFrame(glm::vec3 n, glm::vec3 &t, glm::vec3 &b) {
    n = glm::normalize(n);
    const glm::vec3 y(0.f, 1.f, 0.f);
    glm::vec3 c = glm::cross(y, n);
    t = glm::length(c) < 1e-6f ? glm::vec3(1.f, 0.f, 0.f) : glm::normalize(c);
    b = glm::cross(n, t);
}

Mesh makePlane(glm::vec3 normal, glm::vec2 size, int cells, glm::vec2 uvScale) {
    Mesh mesh;
    mesh.name = "plane";
    const glm::vec3 n = glm::normalize(normal);
    glm::vec3 t, b;
    planeFrame(n, t, b);
    reserve(mesh, size_t(cells + 1) * (cells + 1), 2 * size_t(cells) * cells);
    for (int i = 0; i <= cells; ++i) {
        const float v = float(i) / float(cells);
        for (int j = 0; j <= cells; ++j) {
            const float u = float(j) / float(cells);
            // u runs along T, v along -B: B = cross(N, T) = -dP/dv, so w = +1.
            mesh.positions.push_back((u - 0.5f) * size.x * t - (v - 0.5f) * size.y * b);
            mesh.normals.push_back(n);
            mesh.tangents.emplace_back(t, 1.f);
            mesh.uv0.emplace_back(u * uvScale.x, v * uvScale.y);
        }
    }
    auto index = [&](int i, int j) { return uint32_t(i * (cells + 1) + j); };
    for (int i = 0; i < cells; ++i)
        for (int j = 0; j < cells; ++j) {
            const uint32_t a = index(i, j), bl = index(i + 1, j), c = index(i + 1, j + 1),
                           d = index(i, j + 1);
            mesh.indices.insert(mesh.indices.end(), {a, bl, c, a, c, d});
        }
    return mesh;
}

}  // namespace plumb
