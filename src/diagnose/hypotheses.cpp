#include "diagnose/hypotheses.h"

#include <sstream>

#include "env/ibl_tables.h"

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
        case M::SpecularMissingNdotL:
            return pbr && in.punctualLights;
        case M::MissingNdotL:
        case M::LightAttenuationMissing:
        case M::LightDirectionFlipped:
            return lights;
        case M::LightColorIgnored:  // named by the uniform the program does not read
            return lights && !r.reads_("lightColor") && !r.reads_("lightColors");
        case M::KDirectUnderIbl:
        case M::PrefilterLodMapping:
        case M::LutAxesSwapped:
            return pbr && in.specularIBL;
        case M::F0NotMixedByMetallic:
        case M::KdMissingOneMinusMetallic:
            return pbr;
        case M::AmbientConstantTerm:
            return pbr || model == ShadingModel::BlinnPhong;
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
        case M::TbnTransposed:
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

std::vector<Hypothesis> singleHypotheses(const ProgramReading &r, OutputEncoding enc,
                                         Profile profile) {
    std::vector<Hypothesis> hs;
    const ShadeInputs &in = r.options.inputs;
    const bool pbr = r.options.model == ShadingModel::Pbr;
    for (const MistakeInfo &info : mistakeCatalogue()) {
        if (!applicable(info.id, r)) continue;
        if (info.id == M::Gamma22VsSrgb && enc != OutputEncoding::Srgb) continue;
        Hypothesis h{info.name, "", {}, !outputOnly(info.id)};
        h.m.set(info.id);
        // The families' first members; their fits (continuous_fits.h) refine the constant.
        if (info.id == M::AmbientConstantTerm) {
            if (!pbr) h.m.ambient = 1.f;
            h.detail = ambientDetail(r, h.m.ambient);
        }
        if (info.id == M::LightColorIgnored) h.detail = lightColorDetail(r, 1.f, true);
        if (info.id == M::MissingNdotL && pbr) h.detail = "on both lobes";
        if (info.id == M::PrefilterLodMapping) h.detail = prefilterLodDetail(h.m);
        hs.push_back(h);
        // double-gamma after the program's own display encoding too (the gamma line
        // written twice after its tone map): the same as before it for gamma2.2 alone.
        if (info.id == M::DoubleGamma &&
            (enc == OutputEncoding::Srgb || enc == OutputEncoding::ReinhardGamma22)) {
            h.m.doubleGammaAfter = int(enc);
            h.detail = "pow(1 / 2.2) once more after the program's own encoding";
            hs.push_back(h);
        }
    }
    // The specular without NdotL in the visibility form, which keeps its value below the
    // horizon (learnopengl only: gltf's V already does).
    if (applicable(M::SpecularMissingNdotL, r) && profile == Profile::LearnOpenGL)
        for (MistakeId id : {M::MissingNdotL, M::SpecularMissingNdotL}) {
            Hypothesis h{mistakeInfo(id).name, "", {}, true};
            h.m.set(id);
            h.m.ndotlVisibilityForm = true;
            h.detail = std::string(id == M::MissingNdotL ? "on both lobes; " : "") +
                       "the specular in the visibility form (V = G / (4 NoV NoL)), so it "
                       "stays lit below the horizon";
            hs.push_back(h);
        }
    // missing-ndotl on the diffuse lobe alone (the specular keeps NdotL).
    if (applicable(M::SpecularMissingNdotL, r)) {
        Hypothesis h{
            "missing-ndotl", "on the diffuse lobe only (the specular keeps NdotL)", {}, true};
        h.m.set(M::MissingNdotL);
        h.m.ndotlDiffuseOnly = true;
        hs.push_back(h);
    }
    // prefilter-lod-mapping: lod = MAX_LOD r^p over the forms a course program writes (no
    // lod at all, r unscaled, r^2, another MAX_LOD); max 1, power 1 (lod = r) is above.
    if (applicable(M::PrefilterLodMapping, r)) {
        std::vector<std::pair<float, float>> forms = {{0.f, 1.f}, {4.f, 2.f}, {4.f, 0.5f}};
        for (float max : {1.f, 2.f, 3.f, 5.f, 6.f, 8.f})
            for (float power : {1.f, 2.f})
                if (!(max == 1.f && power == 1.f)) forms.push_back({max, power});
        for (const auto &[max, power] : forms) {
            Hypothesis h{"prefilter-lod-mapping", "", {}, true};
            h.m.set(M::PrefilterLodMapping);
            h.m.prefilterLodMax = max;
            h.m.prefilterLodPower = power;
            h.detail = prefilterLodDetail(h.m);
            hs.push_back(h);
        }
    }
    // orm-channels-swapped, one value at a time: value v read from channel c. Combinations
    // (two values swapped, a rotation) are fitted by fitOrmChannels.
    using O = OrmValue;
    for (int v = 0; v < kOrmValues; ++v) {
        const bool read = v == int(O::Occlusion)
                              ? in.occlusionTexture && (in.diffuseIBL || in.specularIBL)
                              : in.metallicRoughnessTexture;
        if (!pbr || !read) continue;
        for (int c = 0; c < 3; ++c) {
            if (c == ormReferenceChannel(O(v))) continue;
            Hypothesis h{"orm-channels-swapped", "", {}, true};
            h.m.set(M::OrmChannelsSwapped);
            h.m.ormChannel[v] = c;
            h.detail = ormChannelsDetail(h.m);
            hs.push_back(h);
        }
    }
    const bool cubes =
        (r.options.model == ShadingModel::Pbr && (in.diffuseIBL || in.specularIBL)) ||
        r.options.model == ShadingModel::Mirror;
    if (cubes)
        for (int p = 1; p < kCubePermutations; ++p) {
            // Every axis negated is reflect-wrong-incident itself for the mirror, whose one
            // cube lookup is at r (reflect(v, n) = -reflect(-v, n)).
            if (r.options.model == ShadingModel::Mirror && p == 7) continue;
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
    // view-space-mixed, the fragment stage's forms (the vertex stage's are measured there):
    // the camera taken at the origin wherever a view direction is read, the lights brought
    // to view space where there are lights.
    if (pbr || model == ShadingModel::BlinnPhong || model == ShadingModel::Mirror) {
        Hypothesis h{"view-space-mixed",
                     "v = normalize(-fragPos): the camera taken at the origin",
                     {},
                     true};
        h.m.set(M::ViewSpaceMixed).viewSpaceForm = 1;
        hs.push_back(h);
    }
    if (in.punctualLights && (pbr || model == ShadingModel::BlinnPhong)) {
        Hypothesis h{"view-space-mixed",
                     "the light positions multiplied by view, the surface left in world space",
                     {},
                     true};
        h.m.set(M::ViewSpaceMixed).viewSpaceForm = 2;
        hs.push_back(h);
    }
    return hs;
}

std::string ormChannelsDetail(const Mistakes &m) {
    static const char *texture[kOrmValues] = {"occlusionTexture", "metallicRoughnessTexture",
                                              "metallicRoughnessTexture"};
    std::string s;
    for (int v = 0; v < kOrmValues; ++v) {
        const int c = m.ormChannel[v];
        if (c == ormReferenceChannel(OrmValue(v))) continue;
        s += std::string(s.empty() ? "" : "; ") + ormValueName(OrmValue(v)) + " = " + texture[v] +
             "." + "rgb"[c] + " (glTF: ." + "rgb"[ormReferenceChannel(OrmValue(v))] + ")";
    }
    return s;
}

std::string prefilterLodDetail(const Mistakes &m) {
    std::ostringstream s;
    s.precision(3);
    const float max = m.prefilterLodMax, p = m.prefilterLodPower;
    if (max == 0.f) return "lod = 0: the sharpest level for every roughness (no lod given)";
    s << "lod = ";
    if (max != 1.f) s << max << " x ";
    s << "roughness";
    if (p != 1.f) s << "^" << p;
    if (max == 1.f)
        s << " (not scaled by MAX_REFLECTION_LOD = " << kPrefilterMaxLod << ")";
    else if (max != kPrefilterMaxLod)
        s << " (MAX_REFLECTION_LOD " << kPrefilterMaxLod << " expected)";
    else
        s << " (the reference: " << kPrefilterMaxLod << " x roughness)";
    return s.str();
}

std::string ambientDetail(const ProgramReading &r, float c) {
    std::ostringstream s;
    s.precision(3);
    if (r.options.model == ShadingModel::Pbr) {
        s << "ambient = " << c << " x albedo x ao";
    } else {
        s << "ambient = " << c << " x albedo";
        s << (r.reads_("ambientStrength") ? " (ambientStrength read but not used)"
                                          : "; ambientStrength is never read");
    }
    return s.str();
}

std::string lightColorDetail(const ProgramReading &r, float scale, bool falloff) {
    std::ostringstream s;
    s.precision(3);
    const char *uniform =
        r.options.model == ShadingModel::BlinnPhong ? "lightColor" : "lightColors";
    s << uniform << " is never read: radiance = vec3(" << scale << ")" << (falloff ? " / d^2" : "");
    return s.str();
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
    for (int v = 0; v < kOrmValues; ++v)
        if (b.ormChannel[v] != ormReferenceChannel(OrmValue(v))) m.ormChannel[v] = b.ormChannel[v];
    const Mistakes none;
    if (b[M::MissingNdotL]) m.ndotlDiffuseOnly = b.ndotlDiffuseOnly;
    if (b[M::MissingNdotL] || b[M::SpecularMissingNdotL])
        m.ndotlVisibilityForm = b.ndotlVisibilityForm;
    if (b[M::PrefilterLodMapping]) {
        m.prefilterLodMax = b.prefilterLodMax;
        m.prefilterLodPower = b.prefilterLodPower;
    }
    if (b[M::AmbientConstantTerm]) m.ambient = b.ambient;
    if (b[M::DoubleGamma]) m.doubleGammaAfter = b.doubleGammaAfter;
    if (b[M::LightColorIgnored]) m.lightColorScale = b.lightColorScale;
    if (b[M::ViewSpaceMixed]) m.viewSpaceForm = b.viewSpaceForm;
    auto take = [](float &to, float from, float unset) {
        if (from != unset) to = from;
    };
    take(m.alphaPower, b.alphaPower, none.alphaPower);
    take(m.exposure, b.exposure, none.exposure);
    take(m.outputPower, b.outputPower, none.outputPower);
    take(m.lambertScale, b.lambertScale, none.lambertScale);
    take(m.irradianceScale, b.irradianceScale, none.irradianceScale);
    if (b.attenuationPower != none.attenuationPower || b.attenuationLinear != 0.f ||
        b.attenuationQuadratic != 0.f) {
        m.attenuationPower = b.attenuationPower;
        m.attenuationLinear = b.attenuationLinear;
        m.attenuationQuadratic = b.attenuationQuadratic;
    }
    return m;
}

bool touchesShadingPoint(const Mistakes &m) {
    for (MistakeId id :
         {M::UvVFlipped, M::NormalMatrixMissing, M::NormalGreenFlipped, M::TangentHandednessIgnored,
          M::NormalMapNotRemapped, M::TbnNotOrthogonalized, M::TbnTransposed,
          M::BasecolorDecodedTwice, M::OcclusionStrengthIgnored, M::EmissiveMissing})
        if (m[id]) return true;
    return m.texturesRebound() || m.channelsSwapped();
}

bool actsOnlyOnShadingPoints(const Mistakes &m) {
    Mistakes rest = m;
    for (MistakeId id :
         {M::UvVFlipped, M::NormalMatrixMissing, M::NormalGreenFlipped, M::TangentHandednessIgnored,
          M::NormalMapNotRemapped, M::TbnNotOrthogonalized, M::TbnTransposed,
          M::BasecolorDecodedTwice, M::OcclusionStrengthIgnored, M::TextureUnitsSwapped,
          M::OrmChannelsSwapped})
        rest.set(id, false);
    const Mistakes none;
    std::copy(std::begin(none.textureRead), std::end(none.textureRead), rest.textureRead);
    std::copy(std::begin(none.ormChannel), std::end(none.ormChannel), rest.ormChannel);
    return renderKey(rest) == renderKey(none);
}

// "01234" for the reference: the texture each role reads.
std::string textureReadKey(const Mistakes &m) {
    std::string s;
    for (TextureRole t : m.textureRead) s += char('0' + int(t));
    return s;
}

// Every parameter that changes a render, named; the switches by their stable ids.
std::string renderKey(const Mistakes &m) {
    std::ostringstream s;
    s.precision(9);
    for (int i = 0; i < int(MistakeId::Count); ++i)
        if (m.on[i] && !outputOnly(MistakeId(i))) s << mistakeInfo(MistakeId(i)).name << ",";
    s << " perm=" << m.cubePermutation << " textures=" << textureReadKey(m)
      << " orm=" << m.ormChannel[0] << m.ormChannel[1] << m.ormChannel[2]
      << " alpha=" << m.alphaPower;
    if (m[M::MissingNdotL]) s << " diffuseOnly=" << m.ndotlDiffuseOnly;
    if (m[M::MissingNdotL] || m[M::SpecularMissingNdotL])
        s << " visibility=" << m.ndotlVisibilityForm;
    if (m[M::PrefilterLodMapping]) s << " lod=" << m.prefilterLodMax << "^" << m.prefilterLodPower;
    if (m[M::AmbientConstantTerm]) s << " ambient=" << m.ambient;
    if (m[M::LightColorIgnored]) s << " white=" << m.lightColorScale;
    if (m[M::ViewSpaceMixed]) s << " viewspace=" << m.viewSpaceForm;
    s << " lambert=" << m.lambertScale << " irradiance=" << m.irradianceScale
      << " falloff=" << m.attenuationPower << "," << m.attenuationLinear << ","
      << m.attenuationQuadratic;
    return s.str();
}

// Light mistakes need lights, cube-lookup mistakes an environment that varies with
// direction, the IBL terms an environment that is not black. Reusing the reference render on the
// other probes is what the re-shade would give (to float rounding: tests/diagnose_test.cpp
// HypothesisShading.RenderShortcutsMatchTheKernels), and saves most of the cube
// permutations' renders.
bool mayChange(const Mistakes &m, const Scene &probe) {
    const bool lights = !probe.lights.empty();
    const Environment &env = probe.environment;
    const bool constantEnv = env.kind == Environment::Kind::Constant;
    // A black environment: every IBL term is 0 x (finite factors), whatever those factors.
    const bool blackEnv = constantEnv && env.constant == glm::vec3(0.f);
    bool lightOnly = true, cubeOnly = true, iblOnly = true;
    bool anyOn = false;
    for (int i = 0; i < int(MistakeId::Count); ++i) {
        if (!m.on[i]) continue;
        anyOn = true;
        const MistakeId id = MistakeId(i);
        const bool light = id == M::KIblForLights || id == M::DiffuseMissingInvPi ||
                           id == M::MissingNdotL || id == M::SpecularMissingNdotL ||
                           id == M::FresnelUsesNdotV || id == M::OcclusionAppliedToDirect ||
                           id == M::LightAttenuationMissing || id == M::LightDirectionFlipped ||
                           id == M::LightColorIgnored || id == M::RoughnessNotSquared ||
                           id == M::RoughnessSquaredTwice || id == M::SpecularMissing4NdotVNdotL;
        // The environment's directions and levels: nothing changes under a constant one.
        const bool cube = id == M::CubemapLookupRemapped || id == M::ReflectWrongIncident ||
                          id == M::PrefilterLodMapping;
        // The IBL terms' own factors (materials/pbr_ibl.h, brdf.h's iblSplitSum forms).
        const bool ibl = cube || id == M::KDirectUnderIbl || id == M::IblDiffuseMissingKd ||
                         id == M::LutAxesSwapped || id == M::IrradianceExtraInvPi;
        lightOnly = lightOnly && light;
        cubeOnly = cubeOnly && cube;
        iblOnly = iblOnly && ibl;
    }
    const Mistakes none;
    // alpha (in D), the Lambert scale and the falloff: the lights' terms only.
    if (m.alphaPower != none.alphaPower || m.lambertScale != none.lambertScale ||
        m.attenuationPower != none.attenuationPower || m.attenuationLinear != 0.f ||
        m.attenuationQuadratic != 0.f)
        anyOn = true, cubeOnly = iblOnly = false;
    if (m.irradianceScale != none.irradianceScale) anyOn = true, lightOnly = cubeOnly = false;
    if (!anyOn) return true;
    if (lightOnly && !lights) return false;
    if (cubeOnly && constantEnv) return false;
    if (iblOnly && blackEnv) return false;
    return true;
}

}  // namespace plumb::diagnose_detail
