// Vertex normals and MikkTSpace-equivalent tangents for meshes that do not supply them.
//
// Tangents follow M. Mikkelsen, "Simulation of wrinkled surfaces revisited", MSc thesis,
// University of Copenhagen, 2008 (the method behind MikkTSpace), written here from the
// method, not from its code:
//  1. each triangle gives dP/du and dP/dv from its edges and UV deltas (thesis ch. 2);
//  2. corners are grouped by identical (position, normal, uv) AND by the sign of the
//     triangle's UV area, so that mirrored UV islands keep their own frame (thesis 3.1);
//  3. within a group the per-corner tangents, projected onto the normal's plane and
//     normalised, are summed weighted by the corner angle (thesis 3.2), then
//     orthogonalised against N (Gram-Schmidt) and normalised;
//  4. vertices whose corners fall into different groups are split.
//
// Handedness (docs/CONVENTIONS.md "Transforms, normals, tangents"): the bitangent that shaders
// build is B = w cross(N, T), and it must point along -dP/dv: glTF's v runs down the
// image while a normal map's +Y (OpenGL convention) points up it. So w =
// sign(dot(cross(N, T), -dP/dv)). MikkTSpace computes w from the UV orientation of (u, v)
// and makes B follow +dP/dv; run on (u, 1 - v) its dP/dv is ours negated, so this w
// equals MikkTSpace on (u, 1 - v), which is also what the stored TANGENTs of glTF
// exporters (Blender) satisfy.
#include "scene/tangents.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <unordered_map>

#include "core/error.h"

namespace plumb {

namespace {

// A unit vector perpendicular to unit n, continuous except across n.z = 0 (Duff et al.
// 2017, "Building an orthonormal basis, revisited", JCGT 6(1), listing 3).
glm::vec3 anyPerpendicular(glm::vec3 n) {
    const float sign = std::copysign(1.f, n.z);
    const float a = -1.f / (sign + n.z);
    const float b = n.x * n.y * a;
    return glm::normalize(glm::vec3(1.f + sign * n.x * n.x * a, sign * b, -sign * n.x));
}

// Bit pattern of a float with -0 folded onto +0, for exact-equality hashing.
uint32_t floatKey(float f) {
    if (f == 0.f) f = 0.f;
    uint32_t u;
    std::memcpy(&u, &f, sizeof u);
    return u;
}

// Exact (position, normal, uv) identity, as MikkTSpace welds vertices before grouping.
struct VertexKey {
    uint32_t v[8];
    bool operator==(const VertexKey &o) const { return std::memcmp(v, o.v, sizeof v) == 0; }
};
struct VertexKeyHash {
    size_t operator()(const VertexKey &k) const {
        uint64_t h = 1469598103934665603ull;  // FNV-1a over the 8 words
        for (uint32_t w : k.v) h = (h ^ w) * 1099511628211ull;
        return size_t(h);
    }
};

// The angle at corner p between the edges to a and b, measured in the plane
// perpendicular to n as MikkTSpace does (falls back to the 3D angle when an edge is
// parallel to n).
double cornerAngle(glm::dvec3 p, glm::dvec3 a, glm::dvec3 b, glm::dvec3 n) {
    glm::dvec3 e1 = a - p, e2 = b - p;
    glm::dvec3 p1 = e1 - n * glm::dot(n, e1), p2 = e2 - n * glm::dot(n, e2);
    double l1 = glm::length(p1), l2 = glm::length(p2);
    if (!(l1 > 0) || !(l2 > 0)) {
        p1 = e1, p2 = e2;
        l1 = glm::length(p1), l2 = glm::length(p2);
        if (!(l1 > 0) || !(l2 > 0)) return 0.0;
    }
    return std::acos(std::clamp(glm::dot(p1, p2) / (l1 * l2), -1.0, 1.0));
}

// Tangents for a mesh without texture coordinates: docs/CONVENTIONS.md "Transforms, normals,
// tangents" fixes uv0 = (0, 0), any unit T perpendicular to N and w = 1.
void tangentsWithoutUVs(Mesh &mesh) {
    const size_t n = mesh.positions.size();
    mesh.uv0.assign(n, glm::vec2(0.f));
    mesh.tangents.resize(n);
    for (size_t i = 0; i < n; ++i)
        mesh.tangents[i] = glm::vec4(anyPerpendicular(mesh.normals[i]), 1.f);
    mesh.hasUVs = false;
    mesh.generatedTangents = true;
    mesh.degenerateUVTriangles = 0;
}

}  // namespace

void generateNormals(Mesh &mesh) {
    const size_t n = mesh.positions.size();
    PLUMB_CHECK(mesh.indices.size() % 3 == 0, "mesh indices must come in triples");
    for (uint32_t i : mesh.indices) PLUMB_CHECK(i < n, "mesh index out of range");

    // 1. Weld positions closer than eps (1e-6 of the bounding-box diagonal) with a hash
    //    grid of cell size eps: a vertex looks for an earlier representative within eps
    //    in the 27 cells around it.
    Bounds b;
    for (const glm::vec3 &p : mesh.positions) b.extend(p);
    const double diag = n ? glm::length(glm::dvec3(b.hi) - glm::dvec3(b.lo)) : 0.0;
    const double eps = std::max(diag * 1e-6, 1e-30);
    struct Cell {
        int64_t x, y, z;
    };
    auto cellOf = [&](const glm::vec3 &p) {
        glm::dvec3 c = glm::floor((glm::dvec3(p) - glm::dvec3(b.lo)) / eps);
        return Cell{int64_t(c.x), int64_t(c.y), int64_t(c.z)};
    };
    auto cellHash = [](Cell c) {
        return uint64_t(c.x) * 73856093ull ^ uint64_t(c.y) * 19349663ull ^
               uint64_t(c.z) * 83492791ull;
    };
    std::unordered_multimap<uint64_t, uint32_t> grid;
    grid.reserve(n);
    std::vector<uint32_t> rep(n);
    for (uint32_t v = 0; v < n; ++v) {
        const Cell c = cellOf(mesh.positions[v]);
        rep[v] = v;
        bool found = false;
        for (int dz = -1; dz <= 1 && !found; ++dz)
            for (int dy = -1; dy <= 1 && !found; ++dy)
                for (int dx = -1; dx <= 1 && !found; ++dx) {
                    auto range = grid.equal_range(cellHash(Cell{c.x + dx, c.y + dy, c.z + dz}));
                    for (auto it = range.first; it != range.second; ++it) {
                        glm::dvec3 d =
                            glm::dvec3(mesh.positions[it->second]) - glm::dvec3(mesh.positions[v]);
                        if (glm::dot(d, d) <= eps * eps) {
                            rep[v] = rep[it->second];
                            found = true;
                            break;
                        }
                    }
                }
        if (!found) grid.emplace(cellHash(c), v);
    }

    // 2. Each triangle adds cross(e1, e2) (its unit normal times twice its area)
    //    times the corner angle to each of its corners' representatives.
    std::vector<glm::dvec3> acc(n, glm::dvec3(0.0)), plain(n, glm::dvec3(0.0));
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const uint32_t i[3] = {mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]};
        const glm::dvec3 p[3] = {glm::dvec3(mesh.positions[i[0]]), glm::dvec3(mesh.positions[i[1]]),
                                 glm::dvec3(mesh.positions[i[2]])};
        const glm::dvec3 fn = glm::cross(p[1] - p[0], p[2] - p[0]);
        if (!(glm::dot(fn, fn) > 0)) continue;  // zero area: no direction to add
        for (int k = 0; k < 3; ++k) {
            glm::dvec3 a = p[(k + 1) % 3] - p[k], c = p[(k + 2) % 3] - p[k];
            double angle = std::acos(
                std::clamp(glm::dot(a, c) / (glm::length(a) * glm::length(c)), -1.0, 1.0));
            acc[rep[i[k]]] += fn * angle;
            plain[rep[i[k]]] += fn;
        }
    }

    // 3. Normalise; a vertex only on zero-area triangles gets +Z (any unit vector
    //    will do: it covers no pixels).
    mesh.normals.resize(n);
    for (size_t v = 0; v < n; ++v) {
        glm::dvec3 s = acc[rep[v]];
        if (!(glm::length(s) > 0)) s = plain[rep[v]];
        mesh.normals[v] = glm::length(s) > 0 ? glm::vec3(glm::normalize(s)) : glm::vec3(0, 0, 1);
    }
    mesh.generatedNormals = true;
}

void generateTangents(Mesh &mesh) {
    const size_t nv = mesh.positions.size();
    PLUMB_CHECK(mesh.indices.size() % 3 == 0, "mesh indices must come in triples");
    for (uint32_t i : mesh.indices) PLUMB_CHECK(i < nv, "mesh index out of range");
    if (mesh.normals.size() != nv) generateNormals(mesh);
    if (!mesh.hasUVs || mesh.uv0.size() != nv) {
        tangentsWithoutUVs(mesh);
        return;
    }
    const size_t nc = mesh.indices.size();  // corners
    const size_t nt = nc / 3;

    // 1. Weld: vertices with identical position, normal and uv share one id.
    std::unordered_map<VertexKey, uint32_t, VertexKeyHash> weldIds;
    weldIds.reserve(nv);
    std::vector<uint32_t> weld(nv);
    for (size_t v = 0; v < nv; ++v) {
        const glm::vec3 &p = mesh.positions[v], &nn = mesh.normals[v];
        const glm::vec2 &uv = mesh.uv0[v];
        VertexKey k{{floatKey(p.x), floatKey(p.y), floatKey(p.z), floatKey(nn.x), floatKey(nn.y),
                     floatKey(nn.z), floatKey(uv.x), floatKey(uv.y)}};
        weld[v] = weldIds.emplace(k, uint32_t(weldIds.size())).first->second;
    }

    // 2. Per triangle: dP/du, dP/dv and the UV orientation. With e1 = P1 - P0,
    //    e2 = P2 - P0 and UV deltas d1, d2: e1 = d1.u dP/du + d1.v dP/dv (same for e2),
    //    solved by Cramer's rule with det = d1.u d2.v - d2.u d1.v (twice the signed UV
    //    area). A triangle is UV-degenerate when its UV edges are (nearly) parallel.
    struct Face {
        glm::dvec3 dPdu{0.0}, dPdv{0.0};
        int orient = 1;
        bool degenerateUV = false;
    };
    std::vector<Face> faces(nt);
    int degenerateUV = 0;
    for (size_t t = 0; t < nt; ++t) {
        const uint32_t *i = &mesh.indices[3 * t];
        const glm::dvec3 e1 = glm::dvec3(mesh.positions[i[1]]) - glm::dvec3(mesh.positions[i[0]]);
        const glm::dvec3 e2 = glm::dvec3(mesh.positions[i[2]]) - glm::dvec3(mesh.positions[i[0]]);
        const glm::dvec2 d1 = glm::dvec2(mesh.uv0[i[1]]) - glm::dvec2(mesh.uv0[i[0]]);
        const glm::dvec2 d2 = glm::dvec2(mesh.uv0[i[2]]) - glm::dvec2(mesh.uv0[i[0]]);
        const double det = d1.x * d2.y - d2.x * d1.y;
        Face &f = faces[t];
        if (!(std::abs(det) > 1e-7 * glm::length(d1) * glm::length(d2)) || det == 0.0) {
            f.degenerateUV = true;
            ++degenerateUV;
            continue;
        }
        f.dPdu = (e1 * d2.y - e2 * d1.y) / det;
        f.dPdv = (e2 * d1.x - e1 * d2.x) / det;
        f.orient = det > 0 ? 1 : -1;
    }

    // 3. Groups (weld id, orientation): accumulate angle-weighted unit tangents and unit
    //    (-dP/dv) directions, each projected onto the plane perpendicular to N.
    struct Group {
        glm::dvec3 t{0.0}, b{0.0};
        double weight = 0.0;
        int orient = 1;
        glm::vec4 frame{0.f};
    };
    std::vector<Group> groups;
    std::unordered_map<uint64_t, uint32_t> groupIds;  // (weld << 1 | orient bit) -> group
    constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
    std::vector<uint32_t> cornerGroup(nc, kNone);
    for (size_t t = 0; t < nt; ++t) {
        const Face &f = faces[t];
        if (f.degenerateUV) continue;
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = mesh.indices[3 * t + k];
            const glm::dvec3 N = glm::dvec3(mesh.normals[v]);
            const glm::dvec3 tp = f.dPdu - N * glm::dot(N, f.dPdu);
            const glm::dvec3 bp = -f.dPdv + N * glm::dot(N, f.dPdv);
            if (!(glm::length(tp) > 0)) continue;  // dP/du along N (or zero area)
            const double angle =
                cornerAngle(glm::dvec3(mesh.positions[v]),
                            glm::dvec3(mesh.positions[mesh.indices[3 * t + (k + 1) % 3]]),
                            glm::dvec3(mesh.positions[mesh.indices[3 * t + (k + 2) % 3]]), N);
            if (!(angle > 0)) continue;  // zero-area corner: contributes no direction
            const uint64_t key = (uint64_t(weld[v]) << 1) | (f.orient > 0 ? 1u : 0u);
            auto [it, inserted] = groupIds.emplace(key, uint32_t(groups.size()));
            if (inserted) {
                groups.emplace_back();
                groups.back().orient = f.orient;
            }
            Group &g = groups[it->second];
            g.t += angle * glm::normalize(tp);
            if (glm::length(bp) > 0) g.b += angle * glm::normalize(bp);
            g.weight += angle;
            cornerGroup[3 * t + k] = it->second;
        }
    }

    // 4. Each group's frame: Gram-Schmidt against N, w from the accumulated -dP/dv (the
    //    UV orientation decides when that is ambiguous: det < 0 is glTF's unmirrored
    //    case, where -dP/dv lies along cross(N, dP/du) for triangles facing along N).
    std::vector<uint32_t> groupVertex(groups.size(), kNone);  // any vertex of the group
    for (size_t c = 0; c < nc; ++c)
        if (cornerGroup[c] != kNone) groupVertex[cornerGroup[c]] = mesh.indices[c];
    for (size_t g = 0; g < groups.size(); ++g) {
        Group &gr = groups[g];
        const glm::dvec3 N = glm::dvec3(mesh.normals[groupVertex[g]]);
        glm::dvec3 T = gr.t - N * glm::dot(N, gr.t);
        if (!(glm::length(T) > 1e-12 * gr.weight)) {
            gr.frame = glm::vec4(anyPerpendicular(glm::vec3(N)), 1.f);
            continue;
        }
        T = glm::normalize(T);
        const double s = glm::dot(glm::cross(N, T), gr.b);
        const float w = s > 0 ? 1.f : s < 0 ? -1.f : (gr.orient < 0 ? 1.f : -1.f);
        gr.frame = glm::vec4(glm::vec3(T), w);
    }

    // 5. Corners without a group (UV-degenerate triangles, zero-area corners) take the
    //    frame of a group at the same welded vertex, the heaviest one; where there is
    //    none, one fallback group per welded vertex: any T perpendicular to N, w = 1.
    std::vector<uint32_t> bestGroupOfWeld(weldIds.size(), kNone);
    for (const auto &[key, g] : groupIds) {
        uint32_t w = uint32_t(key >> 1);
        if (bestGroupOfWeld[w] == kNone || groups[g].weight > groups[bestGroupOfWeld[w]].weight)
            bestGroupOfWeld[w] = g;
    }
    for (size_t c = 0; c < nc; ++c) {
        if (cornerGroup[c] != kNone) continue;
        const uint32_t v = mesh.indices[c];
        uint32_t &g = bestGroupOfWeld[weld[v]];
        if (g == kNone) {
            g = uint32_t(groups.size());
            groups.emplace_back();
            groups.back().frame = glm::vec4(anyPerpendicular(mesh.normals[v]), 1.f);
        }
        cornerGroup[c] = g;
    }

    // 6. Split: vertex v keeps its index for the first group seen at it; corners of v in
    //    another group get a copy of v. Vertices no triangle uses keep a fallback frame.
    std::vector<uint32_t> slotGroup(nv, kNone);
    std::unordered_map<uint64_t, uint32_t> copies;  // (v << 32 | group) -> new vertex
    std::vector<glm::vec4> tangents(nv, glm::vec4(0.f));
    for (size_t c = 0; c < nc; ++c) {
        const uint32_t v = mesh.indices[c], g = cornerGroup[c];
        if (slotGroup[v] == kNone) {
            slotGroup[v] = g;
            tangents[v] = groups[g].frame;
            continue;
        }
        if (slotGroup[v] == g) continue;
        const uint64_t key = (uint64_t(v) << 32) | g;
        auto [it, inserted] = copies.emplace(key, uint32_t(mesh.positions.size()));
        if (inserted) {
            const glm::vec3 p = mesh.positions[v], n = mesh.normals[v];
            const glm::vec2 uv = mesh.uv0[v];
            mesh.positions.push_back(p);
            mesh.normals.push_back(n);
            mesh.uv0.push_back(uv);
            tangents.push_back(groups[g].frame);
        }
        mesh.indices[c] = it->second;
    }
    for (size_t v = 0; v < nv; ++v)
        if (slotGroup[v] == kNone) tangents[v] = glm::vec4(anyPerpendicular(mesh.normals[v]), 1.f);
    mesh.tangents = std::move(tangents);
    mesh.generatedTangents = true;
    mesh.degenerateUVTriangles = degenerateUV;
}

}  // namespace plumb
