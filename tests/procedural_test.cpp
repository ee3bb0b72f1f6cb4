// Procedural objects: analytic frames that satisfy the handedness rule of docs/CONVENTIONS.md
// "Transforms, normals, tangents", outward winding, smooth enough tessellation.
#include "scene/procedural.h"
#include "test_util.h"

namespace plumb {
namespace {

// For every triangle: the face normal (from the winding) agrees with the vertex normals,
// and per vertex, B = w cross(N, T) points along -dP/dv, where dP/dv is solved from the
// triangle's position and UV edges.
void checkFrames(const Mesh &m, const char *what) {
    int wrongWinding = 0, wrongHandedness = 0, checked = 0;
    for (size_t f = 0; f < m.triangleCount(); ++f) {
        uint32_t i0 = m.indices[3 * f], i1 = m.indices[3 * f + 1], i2 = m.indices[3 * f + 2];
        glm::vec3 e1 = m.positions[i1] - m.positions[i0], e2 = m.positions[i2] - m.positions[i0];
        glm::vec3 ng = glm::cross(e1, e2);
        if (glm::length(ng) < 1e-12f) continue;
        glm::vec3 navg = m.normals[i0] + m.normals[i1] + m.normals[i2];
        if (glm::dot(ng, navg) <= 0.f) ++wrongWinding;
        glm::vec2 d1 = m.uv0[i1] - m.uv0[i0], d2 = m.uv0[i2] - m.uv0[i0];
        float det = d1.x * d2.y - d2.x * d1.y;
        if (std::abs(det) < 1e-12f) continue;
        // [e1 e2] = [dPdu dPdv] [d1 d2]  =>  dPdv = (d1.x e2 - d2.x e1) / det
        glm::vec3 dPdv = (d1.x * e2 - d2.x * e1) / det;
        for (uint32_t i : {i0, i1, i2}) {
            glm::vec3 n = m.normals[i], t = glm::vec3(m.tangents[i]);
            glm::vec3 b = m.tangents[i].w * glm::cross(n, t);
            ++checked;
            if (glm::dot(b, -dPdv) <= 0.f) ++wrongHandedness;
            EXPECT_NEAR(glm::length(n), 1.f, 1e-5f);
            EXPECT_NEAR(glm::length(t), 1.f, 1e-5f);
            EXPECT_NEAR(glm::dot(n, t), 0.f, 1e-5f);
        }
    }
    EXPECT_GT(checked, 0) << what << ": no triangle with a usable UV parametrisation was checked";
    EXPECT_EQ(wrongWinding, 0) << what << ": triangles wound clockwise seen from outside";
    EXPECT_EQ(wrongHandedness, 0) << what << ": of " << checked
                                  << " corners, these have B = w cross(N, T) against -dP/dv";
}

TEST(Procedural, SphereFramesFollowHandednessRule) {
    Mesh s = makeSphere(0.7f, 16);
    checkFrames(s, "sphere");
    for (size_t i = 0; i < s.positions.size(); ++i)
        EXPECT_NEAR(glm::length(s.positions[i]), 0.7f, 1e-5f);
}

TEST(Procedural, PlaneFramesFollowHandednessRule) {
    for (glm::vec3 n :
         {glm::vec3(0, 1, 0), glm::vec3(0, -1, 0), glm::vec3(0, 0, 1), glm::vec3(1, 2, -0.5f)}) {
        Mesh p = makePlane(n, {2.f, 3.f}, 4, {2.f, 1.f});
        checkFrames(p, "plane");
        for (const glm::vec3 &pn : p.normals)
            EXPECT_NEAR(glm::dot(pn, glm::normalize(n)), 1.f, 1e-6f);
    }
}

TEST(Procedural, PlaneFacingCameraShowsTextureUpright) {
    // A plane facing +Z seen by a camera looking down -Z: uv (0, 0) (the image's top-left)
    // is at the top-left.
    Mesh p = makePlane({0, 0, 1}, {2.f, 2.f}, 1);
    int found = 0;
    for (size_t i = 0; i < p.positions.size(); ++i) {
        if (p.uv0[i] == glm::vec2(0.f, 0.f)) {
            ++found;
            EXPECT_LT(p.positions[i].x, 0.f);
            EXPECT_GT(p.positions[i].y, 0.f);
        }
    }
    EXPECT_GT(found, 0) << "no vertex has uv (0, 0): the orientation was not checked";
}

TEST(Procedural, SphereTessellationIsSmooth) {
    // The interpolated normal at a triangle's centroid stays within 2e-4 of unit length and
    // of the true sphere normal there (the default 128 rings).
    Mesh s = makeSphere(1.f);
    double worst = 0;
    for (size_t f = 0; f < s.triangleCount(); ++f) {
        glm::vec3 p(0.f), n(0.f);
        for (int k = 0; k < 3; ++k) {
            p += s.positions[s.indices[3 * f + k]] / 3.f;
            n += s.normals[s.indices[3 * f + k]] / 3.f;
        }
        worst = std::max<double>(worst, glm::length(glm::normalize(n) - glm::normalize(p)));
        worst = std::max<double>(worst, std::abs(glm::length(n) - 1.f));
    }
    EXPECT_LT(worst, 2e-4) << "sphere shading normals deviate by " << worst;
}

}  // namespace
}  // namespace plumb
