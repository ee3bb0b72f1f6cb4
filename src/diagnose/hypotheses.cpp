#include "diagnose/hypotheses.h"

namespace plumb::diagnose_detail {

using M = MistakeId;

bool outputOnly(MistakeId id) {
    return id == M::DoubleGamma || id == M::Gamma22VsSrgb || id == M::TonemapNotDisabled;
}

bool applicable(MistakeId id, const ProgramReading &r) {
    const ShadeInputs &in = r.options.inputs;
    const ShadingModel model = r.options.model;
    const bool pbr = model == ShadingModel::Pbr;
    const bool lights = in.punctualLights && (pbr || model == ShadingModel::BlinnPhong);
    switch (id) {
        case M::RoughnessNotSquared:
        case M::RoughnessSquaredTwice:
        case M::KIblForLights:
        case M::DiffuseMissingInvPi:
        case M::FresnelUsesNdotV:
        case M::SpecularMissing4NdotVNdotL:
        case M::OcclusionAppliedToDirect:
            return pbr && in.punctualLights;
        case M::MissingNdotL:
        case M::LightAttenuationMissing:
        case M::LightDirectionFlipped:
            return lights;
        case M::KDirectUnderIbl:
        case M::PrefilterLodMapping:
        case M::LutAxesSwapped:
            return pbr && in.specularIBL;
        case M::F0NotMixedByMetallic:
        case M::KdMissingOneMinusMetallic:
        case M::AmbientConstantTerm:
            return pbr;
        case M::EmissiveMissing:
            return pbr && in.emission;
        case M::OcclusionStrengthIgnored:
            return pbr && in.occlusionTexture && (in.diffuseIBL || in.specularIBL);
        case M::IblDiffuseMissingKd:
        case M::IrradianceExtraInvPi:
            return pbr && in.diffuseIBL;
        case M::ReflectWrongIncident:
            return (pbr && in.specularIBL) || model == ShadingModel::Mirror;
        case M::NormalGreenFlipped:
        case M::TangentHandednessIgnored:
        case M::NormalMapNotRemapped:
        case M::TbnNotOrthogonalized:
            return in.normalTexture && model != ShadingModel::Unlit &&
                   model != ShadingModel::Mirror;
        case M::NormalMatrixMissing:
            return model != ShadingModel::Unlit;
        case M::UvVFlipped:
            return in.baseColorTexture || in.normalTexture || in.metallicRoughnessTexture ||
                   in.occlusionTexture || in.emissiveTexture;
        case M::BasecolorDecodedTwice:
            return in.baseColorTexture;
        case M::DoubleGamma:
        case M::Gamma22VsSrgb:
        case M::TonemapNotDisabled:
            return true;
        default:
            return false;  // families and fits are generated separately
    }
}

std::vector<Hypothesis> singleHypotheses(const ProgramReading &r, OutputEncoding enc) {
    std::vector<Hypothesis> hs;
    for (const MistakeInfo &info : mistakeCatalogue()) {
        if (!applicable(info.id, r)) continue;
        if (info.id == M::Gamma22VsSrgb && enc != OutputEncoding::Srgb) continue;
        Hypothesis h{info.name, "", {}, !outputOnly(info.id)};
        h.m.set(info.id);
        hs.push_back(h);
    }
    const ShadeInputs &in = r.options.inputs;
    const bool cubes =
        (r.options.model == ShadingModel::Pbr && (in.diffuseIBL || in.specularIBL)) ||
        r.options.model == ShadingModel::Mirror;
    if (cubes)
        for (int p = 1; p < kCubePermutations; ++p) {
            Hypothesis h{"cubemap-lookup-remapped",
                         "texture(cube, " + cubePermutationGlsl(p, "d") + ")",
                         {},
                         true};
            h.m.set(M::CubemapLookupRemapped);
            h.m.cubePermutation = p;
            hs.push_back(h);
        }
    // texture-units-swapped, one role at a time: role r reads texture t. A program that
    // samples t in r's place reads t (its sampler is active), maybe not r: the condition is
    // on t. Roles the model never reads are left out. Swaps both ways, cycles and one texture
    // in two roles are combinations of these, fitted by fitTextureBindings.
    using R = TextureRole;
    const ShadingModel model = r.options.model;
    for (int role = 0; role < kTextureRoles; ++role) {
        const bool used = model == ShadingModel::Pbr ||
                          (role == int(R::BaseColor) && model != ShadingModel::Mirror) ||
                          (role == int(R::Normal) && model == ShadingModel::BlinnPhong);
        if (!used) continue;
        for (int t = 0; t < kTextureRoles; ++t) {
            if (t == role || !readsTexture(in, R(t))) continue;
            Hypothesis h{"texture-units-swapped", "", {}, true};
            h.m.set(M::TextureUnitsSwapped);
            h.m.textureRead[role] = R(t);
            h.detail = textureBindingsDetail(h.m);
            hs.push_back(h);
        }
    }
    return hs;
}

bool readsTexture(const ShadeInputs &in, TextureRole t) {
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

std::string textureBindingsDetail(const Mistakes &m) {
    std::string s;
    for (int r = 0; r < kTextureRoles; ++r) {
        const TextureRole t = m.textureRead[r];
        if (int(t) == r) continue;
        s += std::string(s.empty() ? "" : "; ") + "texture(" + textureSamplerName(t) +
             ") where texture(" + textureSamplerName(TextureRole(r)) + ") belongs";
    }
    return s;
}

Mistakes merged(const Mistakes &a, const Mistakes &b) {
    Mistakes m = a;
    for (int i = 0; i < int(MistakeId::Count); ++i) m.on[i] = a.on[i] || b.on[i];
    if (b.cubePermutation) m.cubePermutation = b.cubePermutation;
    for (int r = 0; r < kTextureRoles; ++r)
        if (int(b.textureRead[r]) != r) m.textureRead[r] = b.textureRead[r];
    if (b.alphaPower != 2.f) m.alphaPower = b.alphaPower;
    if (b.exposure != 1.f) m.exposure = b.exposure;
    if (b.outputPower != 1.f) m.outputPower = b.outputPower;
    return m;
}

bool touchesShadingPoint(const Mistakes &m) {
    for (MistakeId id :
         {M::UvVFlipped, M::NormalMatrixMissing, M::NormalGreenFlipped, M::TangentHandednessIgnored,
          M::NormalMapNotRemapped, M::TbnNotOrthogonalized, M::BasecolorDecodedTwice,
          M::OcclusionStrengthIgnored, M::EmissiveMissing})
        if (m[id]) return true;
    return m.texturesRebound();
}

// "01234" for the reference: the texture each role reads.
std::string textureReadKey(const Mistakes &m) {
    std::string s;
    for (TextureRole t : m.textureRead) s += char('0' + int(t));
    return s;
}

std::string renderKey(const Mistakes &m) {
    std::string s;
    for (int i = 0; i < int(MistakeId::Count); ++i)
        if (m.on[i] && !outputOnly(MistakeId(i))) s += std::to_string(i) + ",";
    s += " perm=" + std::to_string(m.cubePermutation) + " textures=" + textureReadKey(m) +
         " alpha=" + std::to_string(m.alphaPower);
    return s;
}

// Light mistakes need lights, cube-lookup mistakes an environment that varies with
// direction, the IBL terms any environment. Reusing the reference render on the other
// probes is exactly what the re-shade would give, and saves most of the cube
// permutations' renders.
bool mayChange(const Mistakes &m, const Scene &probe) {
    const bool lights = !probe.lights.empty();
    const Environment &env = probe.environment;
    const bool constantEnv = env.kind == Environment::Kind::Constant;
    bool lightOnly = true, cubeOnly = true;
    bool anyOn = false;
    for (int i = 0; i < int(MistakeId::Count); ++i) {
        if (!m.on[i]) continue;
        anyOn = true;
        const MistakeId id = MistakeId(i);
        const bool light = id == M::KIblForLights || id == M::DiffuseMissingInvPi ||
                           id == M::MissingNdotL || id == M::FresnelUsesNdotV ||
                           id == M::OcclusionAppliedToDirect || id == M::LightAttenuationMissing ||
                           id == M::LightDirectionFlipped || id == M::RoughnessNotSquared ||
                           id == M::RoughnessSquaredTwice || id == M::SpecularMissing4NdotVNdotL;
        const bool cube = id == M::CubemapLookupRemapped || id == M::ReflectWrongIncident;
        lightOnly = lightOnly && light;
        cubeOnly = cubeOnly && cube;
    }
    if (m.alphaPower != 2.f) anyOn = true, cubeOnly = false;  // alpha: in D, lights only
    if (!anyOn) return true;
    if (lightOnly && !lights) return false;
    if (cubeOnly && constantEnv) return false;
    return true;
}

}  // namespace plumb::diagnose_detail
