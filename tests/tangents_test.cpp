// Normals and tangents (src/scene/tangents.cpp): frames on every shared model, agreement
// with the TANGENTs that exporters stored (MikkTSpace on (u, 1 - v), docs/CONVENTIONS.md
// "Transforms, normals, tangents"), and small synthetic meshes whose frames are known in
// closed form.
#include "scene/tangents.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>

#include "scene/gltf_loader.h"
#include "test_util.h"

namespace plumb {
namespace {

constexpr double kPi = 3.14159265358979323846;

double angleDeg(glm::vec3 a, glm::vec3 b) {
    const double c = glm::dot(glm::normalize(glm::dvec3(a)), glm::normalize(glm::dvec3(b)));
    return std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / kPi;
}

// Every vertex a triangle uses has a unit N, a unit T perpendicular to it and w = +-1.
void expectOrthonormal(const Mesh &m, const std::string &what) {
    ASSERT_EQ(m.normals.size(), m.positions.size()) << what;
    ASSERT_EQ(m.tangents.size(), m.positions.size()) << what;
    ASSERT_EQ(m.uv0.size(), m.positions.size()) << what;
    int bad = 0;
    for (size_t i = 0; i < m.positions.size() && bad < 5; ++i) {
        const glm::vec3 n = m.normals[i], t = glm::vec3(m.tangents[i]);
        const float w = m.tangents[i].w;
        const bool ok = std::abs(glm::length(n) - 1.f) < 1e-5f &&
                        std::abs(glm::length(t) - 1.f) < 1e-5f &&
                        std::abs(glm::dot(n, t)) < 1e-5f && (w == 1.f || w == -1.f);
        if (!ok) {
            ++bad;
            ADD_FAILURE() << what << " vertex " << i << ": |N| = " << glm::length(n)
                          << ", |T| = " << glm::length(t) << ", T.N = " << glm::dot(n, t)
                          << ", w = " << w << " (expected 1, 1, 0, +-1)";
        }
    }
    for (uint32_t i : m.indices) ASSERT_LT(i, m.positions.size()) << what;
}

TEST(Tangents, OrthonormalFramesOnAllModels) {
    PLUMB_REQUIRE_SHARED_ASSET(probe, "models/BoxTextured/BoxTextured.glb");
    for (const char *rel :
         {"BoomBox/BoomBox.gltf", "BoxTextured/BoxTextured.glb", "DamagedHelmet/DamagedHelmet.glb",
          "MetalRoughSpheresNoTextures/MetalRoughSpheresNoTextures.glb",
          "NormalTangentMirrorTest/NormalTangentMirrorTest.glb",
          "NormalTangentTest/NormalTangentTest.glb", "OrientationTest/OrientationTest.glb",
          "Suzanne/Suzanne.gltf", "TextureCoordinateTest/TextureCoordinateTest.glb",
          "TwoSidedPlane/TwoSidedPlane.gltf", "WaterBottle/WaterBottle.gltf"}) {
        const std::string path = test::sharedAsset(std::string("models/") + rel);
        ASSERT_FALSE(path.empty()) << rel;
        Scene s;
        loadGltf(path, s);
        int generated = 0, degenerate = 0;
        for (const Mesh &m : s.meshes) {
            expectOrthonormal(m, path + " mesh " + m.name);
            generated += m.generatedTangents;
            degenerate += m.degenerateUVTriangles;
        }
        std::cout << rel << ": " << generated << " of " << s.meshes.size()
                  << " meshes with generated tangents, " << degenerate
                  << " degenerate-UV triangles\n";
    }
}

// Generated against stored tangents of one model. The stored mesh (loaded with its
// TANGENT) is copied without tangents and regenerated; each generated vertex is matched
// to the stored vertices with bit-identical position, normal and uv. Where those disagree
// among themselves (a vertex split by the exporter) the match is ambiguous and skipped.
struct Agreement {
    size_t compared = 0, ambiguous = 0, sameW = 0;
    double mean = 0, p95 = 0, max = 0, within5 = 0;
};

Agreement compareWithStored(const Mesh &stored) {
    using Key = std::array<float, 8>;
    std::map<Key, std::vector<glm::vec4>> byKey;
    auto keyOf = [](const Mesh &m, size_t i) {
        return Key{m.positions[i].x, m.positions[i].y, m.positions[i].z, m.normals[i].x,
                   m.normals[i].y,   m.normals[i].z,   m.uv0[i].x,       m.uv0[i].y};
    };
    for (size_t i = 0; i < stored.positions.size(); ++i)
        byKey[keyOf(stored, i)].push_back(stored.tangents[i]);

    Mesh gen = stored;
    gen.tangents.clear();
    gen.generatedTangents = false;
    generateTangents(gen);
    EXPECT_TRUE(gen.generatedTangents);

    std::vector<char> used(gen.positions.size(), 0);
    for (uint32_t i : gen.indices) used[i] = 1;
    std::vector<double> angles;
    Agreement a;
    for (size_t i = 0; i < gen.positions.size(); ++i) {
        if (!used[i]) continue;
        auto it = byKey.find(keyOf(gen, i));
        if (it == byKey.end()) {
            ADD_FAILURE() << "generated vertex " << i << " matches no stored vertex";
            continue;
        }
        const std::vector<glm::vec4> &cands = it->second;
        bool consistent = true;
        for (const glm::vec4 &c : cands)
            consistent = consistent && c.w == cands[0].w && angleDeg(c, cands[0]) < 0.1;
        if (!consistent) {
            ++a.ambiguous;
            continue;
        }
        angles.push_back(angleDeg(gen.tangents[i], cands[0]));
        a.sameW += gen.tangents[i].w == cands[0].w;
    }
    a.compared = angles.size();
    if (angles.empty()) return a;
    std::sort(angles.begin(), angles.end());
    a.mean = std::accumulate(angles.begin(), angles.end(), 0.0) / angles.size();
    a.p95 = angles[size_t(0.95 * (angles.size() - 1))];
    a.max = angles.back();
    a.within5 = double(std::upper_bound(angles.begin(), angles.end(), 5.0) - angles.begin()) /
                angles.size();
    return a;
}

// Bounds. Where the exporter ran MikkTSpace the frames agree to float precision
// (measured mean 0.0001 degrees on NormalTangentMirrorTest, 0.006 on WaterBottle).
// BoomBox's stored tangents come from another tool that averages differently across UV
// seams: mean 0.40, p95 1.8, max 14.6 degrees, the largest at seam vertices (same
// position, another uv). Handedness agreed on 100% of vertices of all three. The bounds
// hold any MikkTSpace-like generator, not just ours: mean < 2 degrees, >= 95% of vertices
// within 5 degrees, >= 99% equal w.
void expectAgreesWithStored(const std::string &rel) {
    const std::string path = test::sharedAsset("models/" + rel);
    if (path.empty()) GTEST_SKIP() << "../shared/assets/models/" << rel << " is absent";
    Scene s;
    loadGltf(path, s);
    ASSERT_FALSE(s.meshes.empty());
    for (const Mesh &m : s.meshes) {
        ASSERT_FALSE(m.generatedTangents) << path << ": expected stored TANGENTs";
        const Agreement a = compareWithStored(m);
        std::cout << rel << " " << m.name << ": " << a.compared << " vertices compared ("
                  << a.ambiguous << " ambiguous), mean " << a.mean << " deg, p95 " << a.p95
                  << " deg, max " << a.max << " deg, within 5 deg " << 100 * a.within5
                  << "%, same w " << 100.0 * a.sameW / std::max<size_t>(a.compared, 1) << "%\n";
        ASSERT_GT(a.compared, 0.9 * m.positions.size()) << path;
        EXPECT_LT(a.mean, 2.0) << path << " " << m.name << ": mean angle to stored TANGENT (deg)";
        EXPECT_GE(a.within5, 0.95) << path << " " << m.name << ": fraction within 5 deg";
        EXPECT_GE(double(a.sameW) / a.compared, 0.99)
            << path << " " << m.name << ": same handedness";
    }
}

TEST(Tangents, MatchStoredOnNormalTangentMirrorTest) {
    expectAgreesWithStored("NormalTangentMirrorTest/NormalTangentMirrorTest.glb");
}
TEST(Tangents, MatchStoredOnWaterBottle) {
    expectAgreesWithStored("WaterBottle/WaterBottle.gltf");
}
TEST(Tangents, MatchStoredOnBoomBox) {
    expectAgreesWithStored("BoomBox/BoomBox.gltf");
}

// ---- Synthetic meshes ---------------------------------------------------------------

// Two unit squares side by side in z = 0, facing +Z, sharing the seam x = 0. Left:
// u = x + 1, right: u = 1 - x (mirrored); both v = 1 - y (glTF v runs down). So
// dP/du = +X left, -X right, and dP/dv = -Y on both: B must be +Y everywhere, hence
// T = +X with w = +1 on the left and T = -X with w = -1 on the right.
Mesh mirroredQuad() {
    Mesh m;
    m.positions = {{-1, 0, 0}, {0, 0, 0}, {0, 1, 0}, {-1, 1, 0}, {1, 0, 0}, {1, 1, 0}};
    m.uv0 = {{0, 1}, {1, 1}, {1, 0}, {0, 0}, {0, 1}, {0, 0}};
    m.normals.assign(6, glm::vec3(0, 0, 1));
    m.indices = {0, 1, 2, 0, 2, 3, 1, 4, 5, 1, 5, 2};
    return m;
}

TEST(Tangents, MirroredUvIslandGetsOppositeHandedness) {
    Mesh m = mirroredQuad();
    generateTangents(m);
    expectOrthonormal(m, "mirrored quad");
    EXPECT_EQ(m.degenerateUVTriangles, 0);
    EXPECT_EQ(m.positions.size(), 8u) << "the two seam vertices are split";
    for (size_t t = 0; t < m.triangleCount(); ++t) {
        const bool left = t < 2;
        const glm::vec3 dPdu = left ? glm::vec3(1, 0, 0) : glm::vec3(-1, 0, 0);
        const glm::vec3 minusdPdv(0, 1, 0);
        for (int c = 0; c < 3; ++c) {
            const uint32_t v = m.indices[3 * t + c];
            const glm::vec4 T = m.tangents[v];
            const glm::vec3 B = T.w * glm::cross(m.normals[v], glm::vec3(T));
            EXPECT_EQ(T.w, left ? 1.f : -1.f) << "triangle " << t << " corner " << c;
            EXPECT_LT(angleDeg(T, dPdu), 1e-3)
                << "triangle " << t << " corner " << c << ": T vs dP/du";
            EXPECT_LT(angleDeg(B, minusdPdv), 1e-3)
                << "triangle " << t << " corner " << c << ": B vs -dP/dv";
        }
    }
}

// A skewed, non-axis-aligned parallelogram: T must be dP/du projected onto the tangent
// plane and w the sign of dot(cross(N, T), -dP/dv), checked from the closed form.
TEST(Tangents, SkewedUvsFollowDerivatives) {
    Mesh m;
    const glm::vec3 o(0.3f, -0.2f, 0.5f), a(1.f, 0.2f, 0.1f), b(0.4f, 1.f, -0.3f);
    // P = o + s a + t b with uv = (0.5 s + 0.25 t, 0.8 t - 0.1 s): dP/du, dP/dv by
    // inverting [du/ds du/dt; dv/ds dv/dt] = [0.5 0.25; -0.1 0.8].
    auto uvOf = [](float s, float t) {
        return glm::vec2(0.5f * s + 0.25f * t, 0.8f * t - 0.1f * s);
    };
    m.positions = {o, o + a, o + a + b, o + b};
    m.uv0 = {uvOf(0, 0), uvOf(1, 0), uvOf(1, 1), uvOf(0, 1)};
    const glm::vec3 n = glm::normalize(glm::cross(a, b));
    m.normals.assign(4, n);
    m.indices = {0, 1, 2, 0, 2, 3};
    generateTangents(m);
    const double det = 0.5 * 0.8 - 0.25 * -0.1;
    // (s, t) as functions of (u, v): s = (0.8 u - 0.25 v) / det, t = (0.1 u + 0.5 v) /
    // det.
    const glm::vec3 dPdu = (0.8f * a + 0.1f * b) / float(det);
    const glm::vec3 dPdv = (-0.25f * a + 0.5f * b) / float(det);
    const glm::vec3 T = glm::normalize(dPdu - n * glm::dot(n, dPdu));
    const float w = glm::dot(glm::cross(n, T), -dPdv) > 0 ? 1.f : -1.f;
    for (size_t v = 0; v < m.positions.size(); ++v) {
        EXPECT_LT(angleDeg(m.tangents[v], T), 1e-3) << "vertex " << v;
        EXPECT_EQ(m.tangents[v].w, w) << "vertex " << v;
    }
    EXPECT_EQ(m.positions.size(), 4u) << "nothing to split";
}

TEST(Tangents, DegenerateUvsGiveUnitFrames) {
    Mesh m = mirroredQuad();
    m.uv0.assign(m.positions.size(), glm::vec2(0.5f));
    generateTangents(m);
    expectOrthonormal(m, "quad with constant uv");
    EXPECT_EQ(m.degenerateUVTriangles, 4);
    for (const glm::vec4 &t : m.tangents) EXPECT_EQ(t.w, 1.f);
}

// A UV-degenerate triangle (0, 6, 1) hangs below the left square: its corners at 0 and 1
// share position, normal and uv with good corners and take their frame (T = +X, w = +1);
// vertex 6 has no good neighbour and gets some unit T perpendicular to N, w = 1.
TEST(Tangents, DegenerateTriangleTakesNeighbourFrame) {
    Mesh m;
    m.positions = {{-1, 0, 0}, {0, 0, 0}, {0, 1, 0}, {-1, 1, 0}, {-0.5f, -1, 0}};
    m.uv0 = {{0, 1}, {1, 1}, {1, 0}, {0, 0}, {0, 1}};
    m.normals.assign(5, glm::vec3(0, 0, 1));
    m.indices = {0, 1, 2, 0, 2, 3, 0, 4, 1};
    generateTangents(m);
    expectOrthonormal(m, "square with a degenerate flap");
    EXPECT_EQ(m.degenerateUVTriangles, 1);
    EXPECT_EQ(m.positions.size(), 5u) << "no split needed";
    for (uint32_t v : {0u, 1u}) {
        EXPECT_LT(angleDeg(m.tangents[v], glm::vec3(1, 0, 0)), 1e-3) << "vertex " << v;
        EXPECT_EQ(m.tangents[v].w, 1.f);
    }
    EXPECT_EQ(m.tangents[4].w, 1.f);
}

TEST(Tangents, MeshWithoutUvs) {
    Mesh m = mirroredQuad();
    m.uv0.clear();
    m.hasUVs = false;
    generateTangents(m);
    expectOrthonormal(m, "quad without uv");
    EXPECT_FALSE(m.hasUVs);
    EXPECT_TRUE(m.generatedTangents);
    EXPECT_EQ(m.degenerateUVTriangles, 0);
    for (size_t i = 0; i < m.positions.size(); ++i) {
        EXPECT_EQ(m.uv0[i], glm::vec2(0.f));
        EXPECT_EQ(m.tangents[i].w, 1.f);
    }
}

// A latitude-longitude sphere: vertex (i, j) at phi = 2 pi i / nu, theta = pi j / nv,
// P = c + r (sin theta sin phi, cos theta, sin theta cos phi), uv = (i / nu, j / nv),
// with the seam column and the pole rows duplicated (as exporters write them) and the
// zero-area pole triangles left out. Triangles face outwards.
Mesh latLongSphere(int nu, int nv, float r, glm::vec3 c) {
    Mesh m;
    for (int j = 0; j <= nv; ++j)
        for (int i = 0; i <= nu; ++i) {
            const double phi = 2 * kPi * i / nu, theta = kPi * j / nv;
            m.positions.push_back(c + r * glm::vec3(std::sin(theta) * std::sin(phi),
                                                    std::cos(theta),
                                                    std::sin(theta) * std::cos(phi)));
            m.uv0.push_back(glm::vec2(float(i) / nu, float(j) / nv));
        }
    auto id = [&](int i, int j) { return uint32_t(j * (nu + 1) + i); };
    auto add = [&](uint32_t a, uint32_t b, uint32_t d) {
        const glm::vec3 pa = m.positions[a], pb = m.positions[b], pd = m.positions[d];
        const glm::vec3 fn = glm::cross(pb - pa, pd - pa);
        if (glm::length(fn) < 1e-9f * r * r) return;
        if (glm::dot(fn, (pa + pb + pd) / 3.f - c) < 0) std::swap(b, d);
        m.indices.insert(m.indices.end(), {a, b, d});
    };
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            add(id(i, j), id(i + 1, j), id(i + 1, j + 1));
            add(id(i, j), id(i + 1, j + 1), id(i, j + 1));
        }
    return m;
}

// Smooth normals against the analytic ones. With area-and-angle weights the error of a
// lat-long tessellation is second order in the step (measured at 48 x 24: max 0.30,
// mean 0.17 degrees, largest next to the poles): bounds 1 degree max, 0.25 degrees mean.
TEST(Tangents, SmoothNormalsOnSphereMatchAnalytic) {
    const glm::vec3 c(1.f, -2.f, 0.5f);
    Mesh m = latLongSphere(48, 24, 2.f, c);
    generateNormals(m);
    EXPECT_TRUE(m.generatedNormals);
    double maxErr = 0, sum = 0;
    for (size_t i = 0; i < m.positions.size(); ++i) {
        const double e = angleDeg(m.normals[i], m.positions[i] - c);
        maxErr = std::max(maxErr, e);
        sum += e;
        EXPECT_NEAR(glm::length(m.normals[i]), 1.f, 1e-5f);
    }
    std::cout << "sphere 48x24 smooth normals: max " << maxErr << " deg, mean "
              << sum / m.positions.size() << " deg from analytic\n";
    EXPECT_LT(maxErr, 1.0) << "max angle to the analytic normal (deg)";
    EXPECT_LT(sum / m.positions.size(), 0.25) << "mean angle to the analytic normal (deg)";

    // The same triangles as a soup (three vertices each): welding by position must give
    // the indexed result, seams and poles included.
    Mesh soup;
    for (uint32_t i : m.indices) {
        soup.positions.push_back(m.positions[i]);
        soup.indices.push_back(uint32_t(soup.indices.size()));
    }
    generateNormals(soup);
    double maxDiff = 0;
    for (size_t k = 0; k < m.indices.size(); ++k)
        maxDiff = std::max(maxDiff, angleDeg(soup.normals[k], m.normals[m.indices[k]]));
    EXPECT_LT(maxDiff, 1e-3) << "soup vs indexed normals (deg)";
}

// Generated tangents on the same sphere (analytic normals): T along dP/du = east,
// (cos phi, 0, -sin phi), and B = w cross(N, T) along -dP/dv = north, which gives w = +1
// (at phi = 0 on the equator N = +Z, T = +X, cross(N, T) = +Y = north). A triangle's
// dP/du is along its latitude chord, which turns half a step (dphi / 2 = 3.75 degrees at
// nu = 48) from the vertex's east; inside the grid the chords on both sides are mirror
// images about the vertex's meridian and cancel (measured 1e-5 degrees away from the
// poles, theta in [0.15 pi, 0.85 pi]; bound 0.01 degrees).
// On the seam (u = 0 and u = 1 are different vertices) only one side contributes: there
// the bound is the half step, 3.75 degrees.
TEST(Tangents, SphereFrameFollowsLatLong) {
    const glm::vec3 c(0.f);
    Mesh m = latLongSphere(48, 24, 1.f, c);
    for (const glm::vec3 &p : m.positions) m.normals.push_back(glm::normalize(p - c));
    generateTangents(m);
    expectOrthonormal(m, "sphere");
    double maxInside = 0, maxSeam = 0;
    size_t checked = 0;
    for (size_t i = 0; i < m.positions.size(); ++i) {
        const glm::vec3 p = m.positions[i];
        const double theta = std::acos(std::clamp(double(p.y), -1.0, 1.0));
        if (theta < 0.15 * kPi || theta > 0.85 * kPi) continue;
        const double phi = std::atan2(p.x, p.z);
        const glm::vec3 east(std::cos(phi), 0.f, -std::sin(phi));
        const bool seam = m.uv0[i].x == 0.f || m.uv0[i].x == 1.f;
        double &e = seam ? maxSeam : maxInside;
        e = std::max(e, angleDeg(m.tangents[i], east));
        EXPECT_EQ(m.tangents[i].w, 1.f) << "vertex " << i;
        ++checked;
    }
    std::cout << "sphere 48x24 tangents vs east: max " << maxInside << " deg inside, " << maxSeam
              << " deg on the seam\n";
    EXPECT_GT(checked, 500u);
    EXPECT_LT(maxInside, 0.01) << "max angle between T and east off the seam (deg)";
    EXPECT_LT(maxSeam, 3.75 + 0.05) << "max angle between T and east on the seam (deg)";
}

}  // namespace
}  // namespace plumb
