#include "integrators/shading_point.h"

#include "materials/normal_map.h"

namespace plumb {

namespace {
glm::vec4 texel(const Scene &scene, const TextureRef &ref, bool enabled, glm::vec2 uv,
                glm::vec4 missing = glm::vec4(1.f)) {
    if (!enabled || !ref.valid()) return missing;
    return sampleBilinear(scene.textures[ref.texture], uv);
}

// The 1x1 texel the harness binds for a missing normal map (docs/CONTRACT.md "Shader contract").
constexpr glm::vec4 kFlatNormalTexel(0.5f, 0.5f, 1.f, 1.f);

// What a program's sampler of role `t` returns at `uv`: the material's texture of that role
// when the program reads it, else the 1x1 default the harness binds (white; flat for the
// normal map).
glm::vec4 samplerTexel(const Scene &scene, const Material &mat, const ShadeInputs &in,
                       TextureRole t, glm::vec2 uv) {
    const bool read = readsTexture(in, t);
    switch (t) {
        case TextureRole::BaseColor:
            return texel(scene, mat.baseColorTexture, read, uv);
        case TextureRole::MetallicRoughness:
            return texel(scene, mat.metallicRoughnessTexture, read, uv);
        case TextureRole::Normal:
            return texel(scene, mat.normalTexture, read, uv, kFlatNormalTexel);
        case TextureRole::Occlusion:
            return texel(scene, mat.occlusionTexture, read, uv);
        case TextureRole::Emissive:
            return texel(scene, mat.emissiveTexture, read, uv);
    }
    return glm::vec4(1.f);
}

// The texture and tangent-space switches (materials/mistakes.h) at the lines they change, as
// in shading_point.glsl; `m` is NoMistakes (the reference) or a hypothesis's Mistakes.
template <class Policy>
ShadingPoint makeShadingPointWith(const Scene &scene, const Hit &hit, glm::vec3 dir,
                                  const ShadeInputs &in, const Policy &m) {
    using M = MistakeId;
    const Instance &inst = scene.instances[hit.instance];
    const Mesh &mesh = scene.meshes[inst.mesh];
    const Material &mat = scene.materials[mesh.material];
    const uint32_t *tri = &mesh.indices[3 * size_t(hit.prim)];
    const float b[3] = {1.f - hit.b1 - hit.b2, hit.b1, hit.b2};
    const glm::mat3 m3(inst.model);

    ShadingPoint sp;
    sp.instance = hit.instance;
    sp.mesh = inst.mesh;
    sp.material = mesh.material;
    sp.objectId = inst.objectId;

    glm::vec3 pw[3];
    glm::vec3 N(0.f), T(0.f);
    float w = 0.f;
    sp.p = glm::vec3(0.f);
    sp.uv = glm::vec2(0.f);
    for (int k = 0; k < 3; ++k) {
        const uint32_t v = tri[k];
        pw[k] = glm::vec3(inst.model * glm::vec4(mesh.positions[v], 1.f));
        sp.p += b[k] * pw[k];
        // normal-matrix-missing: the model matrix where its inverse transpose belongs.
        N += b[k] * ((m[M::NormalMatrixMissing] ? m3 : inst.normalMatrix) * mesh.normals[v]);
        T += b[k] * (m3 * glm::vec3(mesh.tangents[v]));
        w += b[k] * mesh.tangents[v].w;
        sp.uv += b[k] * mesh.uv0[v];
    }
    // Front side: the object-space counter-clockwise side, carried by the normal matrix
    // (GL's front face follows sign(det M); see embree_scene.cpp).
    const glm::vec3 ngObj = glm::cross(mesh.positions[tri[1]] - mesh.positions[tri[0]],
                                       mesh.positions[tri[2]] - mesh.positions[tri[0]]);
    glm::vec3 ngFront = inst.normalMatrix * ngObj;
    float len = glm::length(ngFront);
    ngFront = len > 0.f ? ngFront / len : glm::normalize(N);
    sp.frontFacing = glm::dot(ngFront, dir) < 0.f;
    sp.ng = sp.frontFacing ? ngFront : -ngFront;

    if (m[M::UvVFlipped]) sp.uv.y = 1.f - sp.uv.y;

    // Material inputs. texture-units-swapped: a role reads another role's texture
    // (m.textureFor(role); the role's own in the reference).
    using R = TextureRole;
    auto read = [&](R role) { return samplerTexel(scene, mat, in, m.textureFor(role), sp.uv); };
    glm::vec4 bc = read(R::BaseColor);
    if (m[M::BasecolorDecodedTwice]) bc = glm::vec4(glm::pow(glm::vec3(bc), glm::vec3(2.2f)), bc.a);
    sp.baseColor = glm::vec3(mat.baseColorFactor) * glm::vec3(bc);
    sp.alpha = mat.baseColorFactor.a * bc.a;
    // orm-channels-swapped: a packed value read from another channel (m.channelFor; glTF's
    // R occlusion, G roughness, B metallic in the reference).
    using O = OrmValue;
    const glm::vec4 mr = read(R::MetallicRoughness);
    sp.metallic = mat.metallicFactor * mr[m.channelFor(O::Metallic)];
    sp.perceptualRoughness = mat.roughnessFactor * mr[m.channelFor(O::Roughness)];
    const float ao = read(R::Occlusion)[m.channelFor(O::Occlusion)];
    sp.occlusion = m[M::OcclusionStrengthIgnored] ? ao : 1.f + mat.occlusionStrength * (ao - 1.f);
    const glm::vec4 em = read(R::Emissive);
    sp.emission = in.emission ? mat.emissive() * glm::vec3(em) : glm::vec3(0.f);
    sp.specularFactor = mat.specularFactor;

    // Shading normal: "no normal map" equals mapping with the default texel (0.5, 0.5, 1),
    // which perturbNormal turns into normalize(N) exactly.
    const glm::vec3 nmap(read(R::Normal));
    sp.n = perturbNormal(nmap, mat.normalScale, N, T, w, m);
    sp.nInterp = glm::normalize(N);
    glm::vec3 Tn = glm::normalize(T);
    // Double-sided back faces: N, T and B all negate (B computed before the flip), so the
    // mapped normal negates too (docs/CONVENTIONS.md "Faces").
    if (!sp.frontFacing) {
        sp.n = -sp.n;
        sp.nInterp = -sp.nInterp;
        Tn = -Tn;
    }
    sp.tangent = glm::vec4(Tn, w);
    return sp;
}

}  // namespace

ShadingPoint makeShadingPoint(const Scene &scene, const Hit &hit, glm::vec3 dir,
                              const ShadeInputs &in, const Mistakes *mistakes) {
    return mistakes ? makeShadingPointWith(scene, hit, dir, in, *mistakes)
                    : makeShadingPointWith(scene, hit, dir, in, NoMistakes());
}

}  // namespace plumb
