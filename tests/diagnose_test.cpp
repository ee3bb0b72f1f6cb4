// `plumb diagnose` (issue 6): the catalogue's switches against their references, the
// diagnosis on the reference programs (no finding) and on every mutation of the catalogue
// (src/diagnose/mutations.cpp: the planted mistake must come first), printed as a
// confusion list kept in docs/DIAGNOSIS.md, and the command line on a course-style
// program.
//
// Independence: the switches' expected values come from the reference functions
// (brdf.h, raster_equivalent.cpp) they must reproduce with no switch, and from closed
// forms for single switches (pi, 4 NoV NoL); the diagnosis tests plant mistakes in GLSL
// (a second implementation of each mistake) and check that the C++ switches name them.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>

#include "accel/embree_scene.h"
#include "core/error.h"
#include "core/warnings.h"
#include "diagnose/diagnosis.h"
#include "diagnose/hypotheses.h"
#include "diagnose/hypothesis_cache.h"
#include "diagnose/hypothesis_shading.h"
#include "diagnose/mutations.h"
#include "diagnose/program_reading.h"
#include "env/ibl_tables.h"
#include "gl_util.h"
#include "integrators/raster_equivalent.h"
#include "materials/normal_map.h"
#include "materials/programs.h"
#include "raster/egl_context.h"
#include "raster/gl_program.h"
#include "raster/shader_contract.h"
#include "scene/scene_file.h"
#include "test_util.h"

namespace plumb {
namespace {

namespace fs = std::filesystem;

using test::gl;

std::string source(const std::string &rel) {
    return (fs::path(PLUMB_SOURCE_DIR) / rel).string();
}

// ---- The catalogue
// ----------------------------------------------------------------------------

TEST(Catalogue, EntriesInIdOrderWithUniqueNames) {
    const auto &c = mistakeCatalogue();
    ASSERT_EQ(c.size(), size_t(MistakeId::Count));
    std::set<std::pair<std::string, bool>> names;
    for (size_t i = 0; i < c.size(); ++i) {
        EXPECT_EQ(int(c[i].id), int(i)) << c[i].name << " is out of MistakeId order";
        EXPECT_TRUE(names.insert({c[i].name, c[i].stage == MistakeStage::Precompute}).second)
            << c[i].name << " appears twice in one stage";
        EXPECT_GT(std::string(c[i].wrong).size(), 10u) << c[i].name;
    }
    EXPECT_EQ(findMistake("lut-axes-swapped", true)->stage, MistakeStage::Precompute);
    EXPECT_EQ(findMistake("lut-axes-swapped", false)->stage, MistakeStage::IblUse);
}

TEST(Catalogue, EveryEntryHasAMutation) {
    for (const MistakeInfo &m : mistakeCatalogue()) {
        if (m.id == MistakeId::UnusedInput) continue;
        EXPECT_NE(findMutation(m.name, m.stage == MistakeStage::Precompute), nullptr)
            << "no mutation of the reference GLSL plants " << m.name;
    }
}

// The 48 permutations are exactly the signed permutation matrices: 48 distinct images of
// a vector with distinct non-zero components, each a permutation of (+-1, +-2, +-3); the
// GLSL text applies the same map.
TEST(Catalogue, CubePermutationsAreTheSignedAxisPermutations) {
    std::set<std::tuple<float, float, float>> images;
    const glm::vec3 d(1.f, 2.f, 3.f);
    for (int p = 0; p < kCubePermutations; ++p) {
        const AxisPermutation a = cubePermutation(p);
        const glm::vec3 o(a.sign[0] * d[a.axis[0]], a.sign[1] * d[a.axis[1]],
                          a.sign[2] * d[a.axis[2]]);
        std::multiset<float> mags = {std::abs(o.x), std::abs(o.y), std::abs(o.z)};
        EXPECT_EQ(mags, (std::multiset<float>{1.f, 2.f, 3.f})) << p;
        images.insert({o.x, o.y, o.z});
        std::string expect = "vec3(";
        for (int i = 0; i < 3; ++i)
            expect +=
                std::string(i ? ", " : "") + (a.sign[i] < 0 ? "-" : "") + "d." + "xyz"[a.axis[i]];
        EXPECT_EQ(cubePermutationGlsl(p, "d"), expect + ")");
    }
    EXPECT_EQ(images.size(), 48u);
    EXPECT_EQ(cubePermutationGlsl(0, "d"), "vec3(d.x, d.y, d.z)");
}

// ---- Switches against their references
// ------------------------------------------------------

SurfaceParams randomParams(std::mt19937 &rng) {
    std::uniform_real_distribution<float> u(0.f, 1.f);
    SurfaceParams p;
    p.baseColor = {u(rng), u(rng), u(rng)};
    p.metallic = u(rng) < 0.3f ? 1.f : u(rng);
    p.perceptualRoughness = 0.02f + 0.98f * u(rng);
    p.specularFactor = u(rng) < 0.2f ? 0.f : 1.f;
    return p;
}

// The kernels' run-time instantiation (Mistakes, every switch off) against the reference one
// (NoMistakes, where no switch survives compilation): the same value, bit for bit.
TEST(MistakenBrdf, NoSwitchIsTheReferenceExactly) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.01f, 1.f);
    const Mistakes none;
    for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf})
        for (int i = 0; i < 2000; ++i) {
            const SurfaceParams p = randomParams(rng);
            const float NoV = u(rng), NoL = u(rng), NoH = u(rng), VoH = u(rng);
            for (LightKind kind : {LightKind::Punctual, LightKind::Environment}) {
                const glm::vec3 a = evalBrdf(profile, p, NoV, NoL, NoH, VoH, kind);
                const glm::vec3 b = evalBrdf(profile, p, NoV, NoL, NoH, VoH, kind, none);
                ASSERT_EQ(a, b) << profileName(profile) << " sample " << i;
            }
            const glm::vec3 irr(u(rng), u(rng), u(rng)), pre(u(rng), u(rng), u(rng));
            const float A = u(rng), B = 0.1f * u(rng), ao = u(rng);
            ASSERT_EQ(iblCompose(profile, p, NoV, irr, pre, A, B, ao),
                      iblCompose(profile, p, NoV, irr, pre, A, B, ao, none));
            const glm::vec3 texel(u(rng), u(rng), u(rng)), N(u(rng), u(rng), 1.f),
                T(1.f, u(rng), 0.f);
            ASSERT_EQ(perturbNormal(texel, 0.8f, N, T, -1.f),
                      perturbNormal(texel, 0.8f, N, T, -1.f, none));
        }
}

// Single switches against closed forms of what the wrong code computes.
TEST(MistakenBrdf, SwitchesComputeTheWrongCode) {
    SurfaceParams lambert;  // s = 0, metallic 0: f = baseColor / pi exactly
    lambert.baseColor = glm::vec3(0.6f);
    lambert.specularFactor = 0.f;
    Mistakes m;
    m.set(MistakeId::DiffuseMissingInvPi);
    for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf}) {
        const glm::vec3 f =
            evalBrdf(profile, lambert, 0.5f, 0.7f, 0.9f, 0.8f, LightKind::Punctual, m);
        EXPECT_NEAR(f.x, 0.6f, 1e-6f) << profileName(profile);
    }
    // specular-missing-4-ndotv-ndotl: the specular lobe times 4 NoV NoL.
    SurfaceParams metal;
    metal.baseColor = glm::vec3(1.f);
    metal.metallic = 1.f;
    metal.perceptualRoughness = 0.5f;
    const float NoV = 0.4f, NoL = 0.6f, NoH = 0.95f, VoH = 0.7f;
    Mistakes m4;
    m4.set(MistakeId::SpecularMissing4NdotVNdotL);
    for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf}) {
        const float ref = evalBrdf(profile, metal, NoV, NoL, NoH, VoH, LightKind::Punctual).x;
        const float wrong = evalBrdf(profile, metal, NoV, NoL, NoH, VoH, LightKind::Punctual, m4).x;
        EXPECT_NEAR(wrong / ref, 4.f * NoV * NoL, 1e-5f) << profileName(profile);
    }
    // roughness-not-squared: D at alpha = r, i.e. the reference at roughness sqrt(r) as
    // far as D is concerned: compare D ratios directly.
    Mistakes mr;
    mr.set(MistakeId::RoughnessNotSquared);
    EXPECT_EQ(lobeAlpha(0.5f, mr), 0.5f);
    Mistakes mt;
    mt.set(MistakeId::RoughnessSquaredTwice);
    EXPECT_FLOAT_EQ(lobeAlpha(0.5f, mt), 0.0625f);
    // fresnel-uses-ndotv changes nothing where VoH = NoV (l = v).
    Mistakes mf;
    mf.set(MistakeId::FresnelUsesNdotV);
    EXPECT_EQ(
        evalBrdf(Profile::LearnOpenGL, metal, 0.6f, 0.6f, 1.f, 0.6f, LightKind::Punctual),
        evalBrdf(Profile::LearnOpenGL, metal, 0.6f, 0.6f, 1.f, 0.6f, LightKind::Punctual, mf));
}

// A frame of constant tables for the kernels (materials/pbr_ibl.h takes any type with
// FrameInputs' members): irradiance 1, no prefiltered light, (A, B) = (1, 0), no lights.
struct ConstantFrame {
    Profile profile = Profile::LearnOpenGL;
    std::vector<FrameLight> lights;
    float prefilterMaxLod = 4.f;
    bool hasIbl() const { return true; }
    glm::vec3 irradiance(glm::vec3) const { return glm::vec3(1.f); }
    glm::vec3 prefiltered(glm::vec3, float) const { return glm::vec3(0.f); }
    glm::vec2 brdfLut(float, float, bool) const { return {1.f, 0.f}; }
};

// irradiance-extra-inv-pi, in the pbr-ibl kernel: a diffuse material of albedo 0.6 (no
// specular: s = 0) under irradiance 1 gives 0.6 / pi where the reference gives 0.6.
TEST(MistakenBrdf, IrradianceExtraInvPiInTheKernel) {
    ShadingPoint sp;
    sp.n = sp.nInterp = glm::vec3(0.f, 0.f, 1.f);
    sp.baseColor = glm::vec3(0.6f);
    sp.metallic = 0.f;
    sp.perceptualRoughness = 0.5f;
    sp.specularFactor = 0.f;
    const glm::vec3 v = glm::normalize(glm::vec3(0.3f, 0.f, 1.f));
    const ConstantFrame frame;
    EXPECT_NEAR(shadePbrIbl(frame, sp, v).x, 0.6f, 1e-6f);
    Mistakes mi;
    mi.set(MistakeId::IrradianceExtraInvPi);
    EXPECT_NEAR(shadePbrIbl(frame, sp, v, mi).x, 0.6f / 3.14159265f, 1e-6f);
}

// The families' forms (issue 13), each against its closed form.
TEST(MistakenBrdf, FamiliesComputeTheirForms) {
    // light-attenuation-exponent: 1 / d^p, and 1 / (1 + kl d + kq d^2).
    Mistakes p1;
    p1.attenuationPower = 1.f;
    EXPECT_FLOAT_EQ(falloffAt(4.f, 2.f, p1), 0.5f);
    Mistakes table;
    table.attenuationLinear = 0.09f;
    table.attenuationQuadratic = 0.032f;
    EXPECT_FLOAT_EQ(falloffAt(9.f, 3.f, table), 1.f / (1.f + 0.27f + 0.288f));
    EXPECT_FLOAT_EQ(falloffAt(9.f, 3.f, Mistakes{}), 1.f / 9.f);
    // lambert-scale: a Lambertian of albedo 0.6 (s = 0) gives 0.6 s / pi.
    SurfaceParams lambert;
    lambert.baseColor = glm::vec3(0.6f);
    lambert.specularFactor = 0.f;
    Mistakes half;
    half.lambertScale = 0.5f;
    for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf})
        EXPECT_NEAR(evalBrdf(profile, lambert, 0.5f, 0.7f, 0.9f, 0.8f, LightKind::Punctual, half).x,
                    0.3f / 3.14159265f, 1e-7f)
            << profileName(profile);
    // The lobes alone add up to f, and the specular without N.L is 0 below the horizon in
    // learnopengl only (G1(NoL) = 0 there), unless written in the visibility form.
    SurfaceParams plastic;
    plastic.baseColor = glm::vec3(0.5f, 0.2f, 0.1f);
    plastic.metallic = 0.3f;
    plastic.perceptualRoughness = 0.4f;
    for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf}) {
        const auto f = [&](Lobes l) {
            return evalBrdf(profile, plastic, 0.6f, 0.5f, 0.9f, 0.8f, LightKind::Punctual,
                            NoMistakes(), l);
        };
        const glm::vec3 sum = f(Lobes::Diffuse) + f(Lobes::Specular), both = f(Lobes::Both);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(sum[c], both[c], 1e-6f * both[c]);
        EXPECT_GT(f(Lobes::Specular).x, 0.f);
    }
    EXPECT_EQ(specularWithoutCosine(Profile::LearnOpenGL, 0.f, false), 0.f);
    EXPECT_EQ(specularWithoutCosine(Profile::LearnOpenGL, 0.f, true), 1.f);
    EXPECT_EQ(specularWithoutCosine(Profile::Gltf, 0.f, false), 1.f);
    EXPECT_EQ(specularWithoutCosine(Profile::LearnOpenGL, 0.3f, false), 1.f);
}

// prefilter-lod-mapping in the pbr-ibl kernel: a frame whose prefiltered radiance is the lod
// it is sampled at (no irradiance, (A, B) = (1, 0)) shows the lod itself: roughness 0.5
// reads lod 2 in the reference, 4 x 0.5^2 = 1 with the squared form, 0.5 unscaled.
TEST(MistakenBrdf, PrefilterLodFormsInTheKernel) {
    struct LodFrame : ConstantFrame {
        glm::vec3 irradiance(glm::vec3) const { return glm::vec3(0.f); }
        glm::vec3 prefiltered(glm::vec3, float lod) const { return glm::vec3(lod); }
    } frame;
    ShadingPoint sp;
    sp.n = sp.nInterp = glm::vec3(0.f, 0.f, 1.f);
    sp.baseColor = glm::vec3(1.f);
    sp.metallic = 1.f;
    sp.perceptualRoughness = 0.5f;
    const glm::vec3 v(0.f, 0.f, 1.f);
    const float ref = shadePbrIbl(frame, sp, v).x;
    ASSERT_GT(ref, 0.f);
    Mistakes squared;
    squared.set(MistakeId::PrefilterLodMapping);
    squared.prefilterLodMax = 4.f;
    squared.prefilterLodPower = 2.f;
    EXPECT_NEAR(shadePbrIbl(frame, sp, v, squared).x / ref, 1.f / 2.f, 1e-6f);
    Mistakes unscaled;
    unscaled.set(MistakeId::PrefilterLodMapping);
    EXPECT_NEAR(shadePbrIbl(frame, sp, v, unscaled).x / ref, 0.5f / 2.f, 1e-6f);
}

// shadeHypothesis with no switch is raster-equivalent's colour, bit for bit, on every
// model and both profiles: the raster-equivalent integrator's film (one sub-sample per pixel,
// so a pixel is its sub-sample's colour) against the hypothesis at the same ray;
// makeShadingPoint with a Mistakes{} pointer is the reference point.
TEST(HypothesisShading, NoSwitchIsRasterEquivalentExactly) {
    Scene scene = loadScene(source("scenes/diagnose/tangent.json"));
    scene.width = scene.height = 48;
    const Camera camera(scene.camera, scene.width, scene.height, scene.worldBounds());
    const EmbreeScene accel(scene);
    for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf}) {
        scene.profile = profile;
        // Both sides read the same tables, so their size does not matter: small ones, no
        // cache (the full-size defaults of env/ibl_tables.h cost 20 s on a cold cache).
        IblOptions io;
        io.quiet = true;
        io.useCache = false;
        io.irradianceSize = 8;
        io.prefilterBaseSize = 32;
        io.brdfLutSize = 32;
        const IblTables tables = buildIblTables(scene.environment, profile, io);
        const RenderContext ctx{scene, camera, accel, nullptr, &tables};
        const Mistakes none;
        int shaded = 0;
        for (ShadingModel model : {ShadingModel::Pbr, ShadingModel::BlinnPhong, ShadingModel::Unlit,
                                   ShadingModel::Mirror}) {
            RenderOptions o;
            o.model = model;
            o.ssaa = 1;
            o.quiet = true;
            RenderStats stats;
            Film film = RasterEquivalentIntegrator(o).render(ctx, o, stats);
            const FrameInputs frame = frameInputs(ctx, o.inputs);
            for (int y = 0; y < camera.height(); y += 3)
                for (int x = 0; x < camera.width(); x += 3) {
                    const Ray ray = camera.generateRay(x + 0.5f, y + 0.5f);
                    Hit hit;
                    if (!accel.intersect(ray.origin, ray.dir, ray.tmin, 1e30f, hit)) continue;
                    const ShadingPoint a = makeShadingPoint(scene, hit, ray.dir, o.inputs);
                    const ShadingPoint b = makeShadingPoint(scene, hit, ray.dir, o.inputs, &none);
                    ASSERT_EQ(a.n, b.n);
                    ASSERT_EQ(a.baseColor, b.baseColor);
                    const float *px = film.pixel(0, x, y);
                    const glm::vec3 ref(px[0], px[1], px[2]);
                    const glm::vec3 hyp = shadeHypothesis(model, frame, b, -ray.dir, none);
                    ASSERT_EQ(ref, hyp) << shadingModelName(model) << " at " << x << "," << y;
                    ++shaded;
                }
        }
        EXPECT_GT(shaded, 100);
    }
}

namespace {

// One switch of every kind the catalogue has, the parametrised families at a wrong value.
std::vector<Mistakes> everySwitch() {
    std::vector<Mistakes> out;
    for (int i = 0; i < int(MistakeId::Count); ++i) {
        Mistakes m;
        m.set(MistakeId(i));
        out.push_back(m);
    }
    Mistakes m;
    m.set(MistakeId::CubemapLookupRemapped).cubePermutation = 5;
    out.push_back(m);
    m = {};
    m.set(MistakeId::PrefilterLodMapping).prefilterLodMax = 4.f;
    m.prefilterLodPower = 2.f;
    out.push_back(m);
    m = {};
    m.irradianceScale = 0.4f;
    out.push_back(m);
    m = {};
    m.lambertScale = 3.f;
    out.push_back(m);
    m = {};
    m.alphaPower = 1.f;
    out.push_back(m);
    m = {};
    m.set(MistakeId::LightAttenuationExponent).attenuationPower = 1.f;
    out.push_back(m);
    for (int r = 0; r < kTextureRoles; ++r)
        for (int t = 0; t < kTextureRoles; ++t) {
            if (r == t) continue;
            m = {};
            m.set(MistakeId::TextureUnitsSwapped).textureRead[r] = TextureRole(t);
            out.push_back(m);
        }
    for (int v = 0; v < kOrmValues; ++v)
        for (int c = 0; c < 3; ++c) {
            if (c == v) continue;
            m = {};
            m.set(MistakeId::OrmChannelsSwapped).ormChannel[v] = c;
            out.push_back(m);
        }
    return out;
}

}  // namespace

// The two shortcuts of the hypothesis renders, each against the kernels themselves, on every
// model and switch: (1) a hypothesis that actsOnlyOnShadingPoints shades the reference's
// colour from the reference's shading point (its switches act nowhere in the kernels), so a
// probe whose shading points it leaves unchanged is the reference's image; (2) where
// mayChange says a probe cannot change (no lights, a constant or a black environment), the
// switch's own shading points and kernels give the reference's colour there, to float
// rounding (a constant environment's mip levels and their trilinear blend may differ from
// one another in the last bit).
TEST(HypothesisShading, RenderShortcutsMatchTheKernels) {
    Scene base = loadScene(source("scenes/diagnose/tangent.json"));
    base.width = base.height = 40;
    for (Material &mat : base.materials) mat.emissiveFactor = glm::vec3(0.2f, 0.1f, 0.05f);
    const Camera camera(base.camera, base.width, base.height, base.worldBounds());
    IblOptions io;
    io.quiet = true;
    io.useCache = false;
    io.irradianceSize = 8;
    io.prefilterBaseSize = 32;
    io.brdfLutSize = 32;
    Environment black, grey;
    black.kind = grey.kind = Environment::Kind::Constant;
    black.constant = glm::vec3(0.f);
    grey.constant = glm::vec3(0.7f);
    struct Variant {
        const char *name;
        Scene scene;
    };
    std::vector<Variant> variants;
    variants.push_back({"the scene", base});
    variants.push_back({"no lights", base});
    variants.back().scene.lights.clear();
    variants.push_back({"black environment", base});
    variants.back().scene.environment = black;
    variants.push_back({"constant environment", base});
    variants.back().scene.environment = grey;
    ASSERT_FALSE(base.lights.empty()) << "the scene needs lights for the no-lights variant";
    const std::vector<Mistakes> switches = everySwitch();
    int spOnly = 0, skipped = 0, compared = 0;
    for (const Variant &v : variants) {
        const Scene &scene = v.scene;
        const EmbreeScene accel(scene);
        const IblTables tables = buildIblTables(scene.environment, scene.profile, io);
        const RenderContext ctx{scene, camera, accel, nullptr, &tables};
        const Mistakes none;
        for (ShadingModel model : {ShadingModel::Pbr, ShadingModel::BlinnPhong, ShadingModel::Unlit,
                                   ShadingModel::Mirror}) {
            RenderOptions o;
            o.model = model;
            FrameInputs frame = frameInputs(ctx, o.inputs);
            const Image lut = computeBrdfLut(scene.profile, 16, true, LutSmith::KDirect);
            frame.brdfLutKDirect = &lut;
            for (const Mistakes &m : switches) {
                const bool onlySp = diagnose_detail::actsOnlyOnShadingPoints(m);
                const bool skip = !diagnose_detail::mayChange(m, scene);
                if (!onlySp && !skip) continue;
                spOnly += onlySp;
                skipped += skip;
                const std::string what = std::string(v.name) + ", " + shadingModelName(model) +
                                         ", " + diagnose_detail::renderKey(m);
                for (int y = 0; y < camera.height(); y += 3)
                    for (int x = 0; x < camera.width(); x += 3) {
                        const Ray ray = camera.generateRay(x + 0.5f, y + 0.5f);
                        Hit hit;
                        if (!accel.intersect(ray.origin, ray.dir, ray.tmin, 1e30f, hit)) continue;
                        const ShadingPoint ref = makeShadingPoint(scene, hit, ray.dir, o.inputs);
                        const glm::vec3 want = shadeHypothesis(model, frame, ref, -ray.dir, none);
                        if (onlySp) {
                            ASSERT_EQ(shadeHypothesis(model, frame, ref, -ray.dir, m), want)
                                << what
                                << ": a switch said to act only on the shading point "
                                   "changes the kernel's colour at pixel "
                                << x << "," << y;
                        }
                        if (skip) {
                            const ShadingPoint sp =
                                makeShadingPoint(scene, hit, ray.dir, o.inputs, &m);
                            const glm::vec3 got = shadeHypothesis(model, frame, sp, -ray.dir, m);
                            for (int c = 0; c < 3; ++c)
                                ASSERT_NEAR(got[c], want[c], 1e-6f * std::abs(want[c]))
                                    << what
                                    << ": mayChange says this probe cannot change, but "
                                       "pixel "
                                    << x << "," << y << " does";
                        }
                        ++compared;
                    }
            }
        }
    }
    EXPECT_GT(spOnly, 40);
    EXPECT_GT(skipped, 40);
    EXPECT_GT(compared, 1000);
}

// ---- The render cache
// -------------------------------------------------------------------------

// Round trip over 18 decades with ~1e-3 relative precision (the error measure's scale),
// signs kept; a different key, or a disabled cache, loads nothing.
TEST(HypothesisCache, RoundTripKeepsRelativePrecision) {
    const std::string dir = test::outputDir("diagnose-cache-roundtrip");
    const HypothesisCache cache(true, dir);
    Image img(6, 4, 3);
    for (size_t i = 0; i < img.pixels.size(); ++i)
        img.pixels[i] = float((i % 2 ? -1.0 : 1.0) * std::pow(10.0, -9.0 + 13.0 * i / 71.0));
    const std::string key = "test key " + std::to_string(getpid());
    cache.store(key, img);
    const auto back = cache.load(key, 6, 4);
    ASSERT_TRUE(back.has_value());
    for (size_t i = 0; i < img.pixels.size(); ++i)
        EXPECT_NEAR(back->pixels[i] / img.pixels[i], 1.0, 2e-3)
            << "value " << img.pixels[i] << " came back as " << back->pixels[i];
    EXPECT_FALSE(cache.load(key + " other", 6, 4).has_value());
    EXPECT_FALSE(HypothesisCache(false, dir).load(key, 6, 4).has_value());
}

// ---- The diagnosis
// -----------------------------------------------------------------------------

Scene smallScene(const std::string &rel, int width) {
    Scene s = loadScene(source(rel));
    const int h = std::max(8, int(std::lround(double(width) * s.height / s.width)));
    s.width = width;
    s.height = h;
    return s;
}

DiagnoseOptions testOptions() {
    DiagnoseOptions o;
    o.quiet = true;
    o.cacheDir = test::outputDir("diagnose-cache");
    return o;
}

std::string describe(const Diagnosis &d) {
    std::ostringstream s;
    s << "error before " << d.errorBefore << " (worst probe " << d.errorWorst << ", budget "
      << d.budget << "); ranking:";
    for (const HypothesisScore &h : d.ranking)
        s << " " << h.id << "[" << h.detail << "]=" << h.error;
    s << "; findings:";
    for (const Finding &f : d.findings) s << " " << f.id << "[" << f.detail << "]";
    return s.str();
}

// The best-ranked single hypothesis other than `id`, with the error it leaves: how far
// the diagnosis is from confusing the planted mistake with another.
std::string runnerUp(const Diagnosis &d, const std::string &id) {
    for (const HypothesisScore &h : d.ranking)
        if (h.id != id && h.id.find(" + ") == std::string::npos) {
            std::ostringstream s;
            s << h.id << " (" << h.error << ")";
            return s.str();
        }
    return "-";
}

const Finding *firstBug(const Diagnosis &d) {
    for (const Finding &f : d.findings)
        if (f.id != "unused-input") return &f;
    return nullptr;
}

// The unmutated reference programs give no finding on every diagnosis scene.
TEST(Diagnose, ReferenceProgramsGiveNoFinding) {
    const std::vector<std::string> scenes = {
        "scenes/default/default.json", "scenes/diagnose/materials.json",
        "scenes/diagnose/lights.json", "scenes/diagnose/tangent.json"};
    for (const std::string &rel : scenes)
        for (const std::string shader :
             {"pbr-ibl", "pbr-direct", "phong-normalmap", "mirror", "unlit-texture"}) {
            for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf}) {
                // The two PBR programs under both profiles; the others have no profile.
                const bool pbr = std::string(shader).rfind("pbr-", 0) == 0;
                if (profile == Profile::Gltf && !pbr) continue;
                Scene scene = smallScene(rel, 64);
                scene.profile = profile;
                DiagnoseOptions o = testOptions();
                o.raster.shader = shader;
                Warnings w;
                const Diagnosis d = diagnose(gl(), scene, o, w);
                EXPECT_TRUE(d.match()) << shader << " on " << rel << ": " << describe(d);
                EXPECT_EQ(firstBug(d), nullptr) << shader << " on " << rel << ": " << describe(d);
                EXPECT_TRUE(d.inputFindings.empty())
                    << shader << " on " << rel << ": " << d.inputFindings[0].evidence;
            }
        }
}

// GL's own filtering of native 8-bit textures is not taken for a bug either (the default
// budget for native textures, defaultBudget).
TEST(Diagnose, NativeTexturesGiveNoFinding) {
    for (const std::string rel : {"scenes/default/default.json", "scenes/diagnose/tangent.json"}) {
        Scene scene = smallScene(rel, 96);
        DiagnoseOptions o = testOptions();
        o.raster.shader = "pbr-ibl";
        o.raster.textureFormat = TextureFormat::Native;
        Warnings w;
        const Diagnosis d = diagnose(gl(), scene, o, w);
        EXPECT_TRUE(d.match()) << rel << ": " << describe(d);
        EXPECT_EQ(firstBug(d), nullptr) << rel << ": " << describe(d);
    }
}

// Plants every mutation of `list` in its reference program and diagnoses it on the scene
// chosen for it under `profile`; expects the planted id first. Returns the planted ->
// diagnosed table (markdown) and writes it to test-output/<name>/confusion.md.
std::string diagnoseMutations(const std::string &name, Profile profile,
                              const std::vector<const Mutation *> &list) {
    const std::string dir = test::outputDir(name);
    std::ostringstream table;
    table << "| planted | variant | scene | diagnosed first | error before | after | "
             "runner-up "
             "(error left) |\n"
          << "|---|---|---|---|---|---|---|\n";
    int right = 0, total = 0;
    for (const Mutation *mp : list) {
        const Mutation &m = *mp;
        const std::string tag =
            m.id + (m.precompute ? "-precompute" : "") + (m.variant.empty() ? "" : "-" + m.variant);
        const PlantedProgram p = plantMutation(m, dir + "/" + tag);
        Scene scene = smallScene(m.scene, 64);
        scene.profile = profile;
        DiagnoseOptions o = testOptions();
        // What is diagnosed first is measured here; the located, verified edits are the
        // corpus's and VertexFixCli's to test (each is one more diagnosis of a copy).
        o.proposeFixes = false;
        o.raster.vertPath = p.vert;
        o.raster.fragPath = p.frag;
        if (p.frag.empty()) {  // a precompute mutation: the reference surface program
            o.raster.vertPath = materialsDir() + "/glsl/surface.vert";
            o.raster.fragPath = materialsDir() + "/glsl/pbr-ibl.frag";
        }
        o.raster.outputEncoding = parseOutputEncoding(p.outputEncoding);
        o.irradianceShader = p.irradiance;
        o.prefilterShader = p.prefilter;
        o.brdfLutShader = p.brdfLut;
        Warnings w;
        const Diagnosis d = diagnose(gl(), scene, o, w);
        const Finding *f = firstBug(d);
        const std::string got = f ? f->id : "none";
        ++total;
        right += got == m.id;
        EXPECT_EQ(got, m.id) << "planted " << tag << " on " << m.scene << " ("
                             << profileName(profile) << "): " << describe(d);
        table << "| " << m.id << (m.precompute ? " (precompute)" : "") << " | " << m.variant
              << " | " << fs::path(m.scene).filename().string() << " | " << got << " | "
              << (f ? f->errorBefore : d.errorBefore) << " | " << (f ? f->errorAfter : 0.0) << " | "
              << runnerUp(d, got) << " |\n";
    }
    table << "\n"
          << right << " of " << total << " mutations diagnosed first (" << profileName(profile)
          << " profile).\n";
    std::ofstream(dir + "/confusion.md") << table.str();
    return table.str();
}

// Every mutation of the catalogue, planted in its reference program, is diagnosed first
// on the scene chosen for it (learnopengl, the scenes' profile). Prints the planted ->
// diagnosed list (docs/DIAGNOSIS.md).
TEST(Diagnose, EveryMutationIsDiagnosedFirst) {
    std::vector<const Mutation *> all;
    for (const Mutation &m : mutations()) all.push_back(&m);
    std::cout << diagnoseMutations("diagnose-mutations", Profile::LearnOpenGL, all);
}

// The same under the gltf profile, for the mutations that exist there: gltf has one
// visibility term for every light and no Schlick-GGX k (k-ibl-for-lights; the mutated LUT
// shader of lut-uses-k-direct edits learnopengl's branch only), and the patches of
// kd-missing-one-minus-metallic, ibl-diffuse-missing-kd and k-direct-under-ibl are in
// learnopengl's code paths; ambient-constant-term is LearnOpenGL's lighting chapter.
TEST(Diagnose, EveryMutationIsDiagnosedFirstUnderGltf) {
    const std::set<std::string> learnopenglOnly = {
        "kd-missing-one-minus-metallic", "ibl-diffuse-missing-kd", "k-direct-under-ibl",
        "ambient-constant-term",         "k-ibl-for-lights",       "lut-uses-k-direct"};
    std::vector<const Mutation *> list;
    for (const Mutation &m : mutations())
        if (!learnopenglOnly.count(m.id)) list.push_back(&m);
    std::cout << diagnoseMutations("diagnose-mutations-gltf", Profile::Gltf, list);
}

// ---- The command line
// ---------------------------------------------------------------------------

struct CliRun {
    int code = -1;
    std::string out, err;
};

CliRun plumbCli(const std::string &args, const std::string &tag) {
    const std::string dir = test::outputDir("diagnose-cli");
    const std::string out = dir + "/" + tag + ".out", err = dir + "/" + tag + ".err";
    const int status =
        std::system((std::string(PLUMB_EXE) + " " + args + " >" + out + " 2>" + err).c_str());
    CliRun r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    auto slurp = [](const std::string &p) {
        std::stringstream s;
        s << std::ifstream(p).rdbuf();
        return s.str();
    };
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
}

std::string readText(const std::string &path) {
    std::stringstream s;
    s << std::ifstream(path).rdbuf();
    return s.str();
}

// A course-style program (the course's names through a bindings file) with a planted bug,
// diagnosed end to end from the command line: the LUT sampled with its axes swapped.
TEST(DiagnoseCli, CourseProgramWithPlantedBug) {
    const std::string dir = test::outputDir("diagnose-course");
    std::string frag = readText(source("examples/course/pbr_ibl.frag"));
    const std::string right = "vec2(max(dot(N, V), 0.0), roughness)";
    const size_t at = frag.find(right);
    ASSERT_NE(at, std::string::npos) << "examples/course/pbr_ibl.frag changed: update the test";
    frag.replace(at, right.size(), "vec2(roughness, max(dot(N, V), 0.0))");
    const std::string fragPath = dir + "/pbr_ibl_bug.frag";
    std::ofstream(fragPath) << frag;
    const std::string json = dir + "/diagnosis.json";
    fs::remove(json);
    const CliRun r = plumbCli("diagnose " + source("scenes/diagnose/materials.json") + " --vert " +
                                  source("examples/course/pbr_ibl.vert") + " --frag " + fragPath +
                                  " --bindings " + source("examples/course/pbr_bindings.json") +
                                  " --output-encoding reinhard-gamma2.2 --width 64 --quiet -o " +
                                  dir + "/report --json " + json,
                              "course");
    EXPECT_EQ(r.code, 1) << "a bug is exit 1; stdout: " << r.out << " stderr: " << r.err;
    ASSERT_TRUE(fs::exists(json)) << r.err;
    const nlohmann::json j = nlohmann::json::parse(readText(json));
    ASSERT_FALSE(j["findings"].empty()) << j.dump(2);
    EXPECT_EQ(j["findings"][0]["id"], "lut-axes-swapped") << j.dump(2);
    EXPECT_LT(j["findings"][0]["errorAfter"].get<double>(),
              0.1 * j["findings"][0]["errorBefore"].get<double>());
    EXPECT_NE(r.out.find("Most likely: lut-axes-swapped"), std::string::npos) << r.out;
    EXPECT_TRUE(fs::exists(dir + "/report/index.html"));

    // The same program without the bug: no finding, exit 0.
    const CliRun ok = plumbCli("diagnose " + source("scenes/diagnose/materials.json") + " --vert " +
                                   source("examples/course/pbr_ibl.vert") + " --frag " +
                                   source("examples/course/pbr_ibl.frag") + " --bindings " +
                                   source("examples/course/pbr_bindings.json") +
                                   " --output-encoding reinhard-gamma2.2 --width 64 --quiet -o " +
                                   dir + "/report-ok",
                               "course-ok");
    EXPECT_EQ(ok.code, 0) << ok.out << ok.err;
}

// The course's normal-mapping level (Blinn-Phong, examples/course/normal_mapping.*) with
// a DirectX-convention normal map read as OpenGL's: the green channel flipped. And the
// same program, correct, run without declaring its gamma-encoded output: double-gamma.
TEST(DiagnoseCli, CourseNormalMappingLevel) {
    const std::string dir = test::outputDir("diagnose-course-nm");
    std::string frag = readText(source("examples/course/normal_mapping.frag"));
    const std::string right = "texture(normalTexture, fs_in.TexCoords).rgb * 2.0 - 1.0";
    const size_t at = frag.find(right);
    ASSERT_NE(at, std::string::npos)
        << "examples/course/normal_mapping.frag changed: update the test";
    frag.replace(at, right.size(), "vec3(1.0, -1.0, 1.0) * (" + right + ")");
    const std::string fragPath = dir + "/normal_mapping_dx.frag";
    std::ofstream(fragPath) << frag;
    const std::string common = "diagnose " + source("scenes/normal_map_plane.json") + " --vert " +
                               source("examples/course/normal_mapping.vert") + " --bindings " +
                               source("examples/course/bindings.json") + " --width 64 --quiet";
    const std::string json = dir + "/flipped.json";
    const CliRun r = plumbCli(common + " --frag " + fragPath + " --output-encoding gamma2.2 -o " +
                                  dir + "/flipped --json " + json,
                              "course-nm");
    EXPECT_EQ(r.code, 1) << r.out << r.err;
    ASSERT_TRUE(fs::exists(json)) << r.err;
    const nlohmann::json j = nlohmann::json::parse(readText(json));
    ASSERT_FALSE(j["findings"].empty()) << j.dump(2);
    EXPECT_EQ(j["findings"][0]["id"], "normal-green-flipped") << j.dump(2);
    EXPECT_EQ(j["model"], "blinn-phong");

    const std::string json2 = dir + "/gamma.json";
    const CliRun g = plumbCli(common + " --frag " + source("examples/course/normal_mapping.frag") +
                                  " -o " + dir + "/gamma --json " + json2,
                              "course-nm-gamma");
    EXPECT_EQ(g.code, 1) << g.out << g.err;
    ASSERT_TRUE(fs::exists(json2)) << g.err;
    const nlohmann::json k = nlohmann::json::parse(readText(json2));
    ASSERT_FALSE(k["findings"].empty()) << k.dump(2);
    EXPECT_EQ(k["findings"][0]["id"], "double-gamma") << k.dump(2);
}

// --watch: the course normal-mapping level diagnosed (no bug), then, once the test has
// saved the file with the normal map's green flipped, diagnosed again (normal-green-flipped)
// into the same report, which reloads itself; --watch-runs 2 ends it.
TEST(DiagnoseCli, WatchDiagnosesAgainWhenTheShaderIsSaved) {
    const std::string dir = test::outputDir("diagnose-watch");
    fs::remove_all(dir + "/report");
    const std::string frag = readText(source("examples/course/normal_mapping.frag"));
    const std::string right = "texture(normalTexture, fs_in.TexCoords).rgb * 2.0 - 1.0";
    std::string flipped = frag;
    const size_t at = flipped.find(right);
    ASSERT_NE(at, std::string::npos) << "examples/course/normal_mapping.frag changed";
    flipped.replace(at, right.size(), "vec3(1.0, -1.0, 1.0) * (" + right + ")");
    const std::string fragPath = dir + "/watched.frag", flippedPath = dir + "/flipped.frag";
    std::ofstream(fragPath) << frag;
    std::ofstream(flippedPath) << flipped;
    const std::string log = dir + "/watch.log", json = dir + "/report.json";
    // plumb in the background; once it says it is watching, the save (an atomic rename, as
    // editors do), then wait for it.
    const std::string script =
        std::string(PLUMB_EXE) + " diagnose " + source("scenes/normal_map_plane.json") +
        " --vert " + source("examples/course/normal_mapping.vert") + " --frag " + fragPath +
        " --bindings " + source("examples/course/bindings.json") +
        " --output-encoding gamma2.2 --width 48 --quiet --watch --watch-runs 2 -o " + dir +
        "/report --json " + json + " > " + log + " 2>&1 & pid=$!; for i in $(seq 600); do " +
        "grep -q Watching " + log + " && break; sleep 0.1; done; sleep 1; cp " + flippedPath + " " +
        fragPath + ".tmp && mv " + fragPath + ".tmp " + fragPath + "; wait $pid";
    const int status = std::system(("timeout 300 bash -c '" + script + "'").c_str());
    const std::string out = readText(log);
    ASSERT_TRUE(WIFEXITED(status)) << out;
    EXPECT_EQ(WEXITSTATUS(status), 1) << "the last run's verdict (a bug): " << out;
    const size_t first = out.find("No bug found"), second = out.find("normal-green-flipped");
    EXPECT_NE(first, std::string::npos) << out;
    EXPECT_NE(second, std::string::npos) << out;
    EXPECT_LT(first, second) << out;
    const nlohmann::json j = nlohmann::json::parse(readText(json));
    ASSERT_FALSE(j["findings"].empty()) << j.dump(2);
    EXPECT_EQ(j["findings"][0]["id"], "normal-green-flipped");
    EXPECT_NE(readText(dir + "/report/index.html").find("http-equiv=\"refresh\""),
              std::string::npos);
}

// ShadeInputs as text: every subset round-trips; an unknown name is an InputError naming
// the option.
TEST(ProgramReading, ShadeInputsRoundTrip) {
    const std::vector<std::string> names = shadeInputNames();
    for (unsigned mask = 0; mask < (1u << names.size()); mask += 7) {
        std::string list;
        for (size_t i = 0; i < names.size(); ++i)
            if (mask & (1u << i)) list += (list.empty() ? "" : ",") + names[i];
        if (list.empty()) list = "none";
        EXPECT_EQ(formatShadeInputs(parseShadeInputs(list, "--inputs")), list);
    }
    EXPECT_EQ(formatShadeInputs(parseShadeInputs("all", "--inputs")),
              formatShadeInputs(ShadeInputs{}));
    EXPECT_THROW(parseShadeInputs("lights,normalMap", "--inputs"), InputError);
}

// What the course programs read (their active uniforms through the bindings) sets the
// reference's model and inputs.
TEST(ProgramReading, CourseProgramsReadTheirLevel) {
    RasterOptions nm;
    nm.vertPath = source("examples/course/normal_mapping.vert");
    nm.fragPath = source("examples/course/normal_mapping.frag");
    nm.bindings = readBindings(source("examples/course/bindings.json"));
    const ProgramReading a = readProgram(gl(), nm, false, ShadingModel::Pbr);
    EXPECT_EQ(a.options.model, ShadingModel::BlinnPhong) << readsLine(a);
    EXPECT_EQ(formatShadeInputs(a.options.inputs), "lights,colorTexture,normalTexture");
    RasterOptions pbr;
    pbr.vertPath = source("examples/course/pbr_ibl.vert");
    pbr.fragPath = source("examples/course/pbr_ibl.frag");
    pbr.bindings = readBindings(source("examples/course/pbr_bindings.json"));
    const ProgramReading b = readProgram(gl(), pbr, false, ShadingModel::Pbr);
    EXPECT_EQ(b.options.model, ShadingModel::Pbr) << readsLine(b);
    EXPECT_TRUE(b.options.inputs.diffuseIBL && b.options.inputs.specularIBL &&
                b.options.inputs.punctualLights && b.options.inputs.normalTexture)
        << formatShadeInputs(b.options.inputs);
}

// plumb check holds a user program to what it reads: the course's normal-mapping level
// passes without --model, and says which inputs the reference left out.
TEST(CheckCli, UserProgramIsHeldToWhatItReads) {
    const std::string dir = test::outputDir("check-course-nm");
    const CliRun r =
        plumbCli("check " + source("scenes/normal_map_plane.json") + " --vert " +
                     source("examples/course/normal_mapping.vert") + " --frag " +
                     source("examples/course/normal_mapping.frag") + " --bindings " +
                     source("examples/course/bindings.json") +
                     " --output-encoding gamma2.2 --width 64 --height 48 " + "--no-path -o " + dir,
                 "check-course");
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_NE(r.err.find("implements blinn-phong"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("leaves out what it does not read"), std::string::npos) << r.err;
}

// A program that ignores a material input the scene uses (emission here) renders another
// object: the reference keeps the input and the check fails, naming it. Declared with
// --inputs, the program is held to what it says it implements, and passes.
TEST(CheckCli, IgnoredSceneEmissionFailsUnlessDeclared) {
    const std::string dir = test::outputDir("check-emission");
    const std::string common = "--quiet check " + source("scenes/diagnose/materials.json") +
                               " --plant emissive-missing --width 64 --height 64 --no-path";
    CliRun r = plumbCli(common + " -o " + dir + "/ignored", "emission-ignored");
    EXPECT_EQ(r.code, 1) << "a program without the scene's emission must fail (see " << dir
                         << "/ignored/index.html): " << r.err;
    EXPECT_NE(r.err.find("does not read emission"), std::string::npos) << r.err;
    r = plumbCli(common +
                     " --inputs lights,diffuse-ibl,specular-ibl,colorTexture,"
                     "metallicRoughnessTexture,normalTexture,occlusionTexture -o " +
                     dir + "/declared",
                 "emission-declared");
    EXPECT_EQ(r.code, 0) << "with emission declared out, the program is its own formula: " << r.err;
}

// GLSL that does not compile: one line naming the file, exit 2, no JSON written.
TEST(DiagnoseCli, ProgramThatDoesNotCompile) {
    const std::string dir = test::outputDir("diagnose-bad");
    const std::string frag = dir + "/broken.frag";
    std::ofstream(frag) << "#version 410 core\nout vec4 c;\nvoid main() { c = vec4(1.0) }\n";
    const std::string json = dir + "/d.json";
    fs::remove(json);
    fs::remove_all(dir + "/report");
    const CliRun r = plumbCli("diagnose " + source("scenes/diagnose/materials.json") + " --vert " +
                                  source("materials/glsl/surface.vert") + " --frag " + frag +
                                  " --width 32 --quiet -o " + dir + "/report --json " + json,
                              "broken");
    EXPECT_EQ(r.code, 2) << r.out << r.err;
    // One error line (the compiler's log follows it, mapped to the file and line).
    size_t errors = 0;
    for (size_t at = r.err.find("plumb: error:"); at != std::string::npos;
         at = r.err.find("plumb: error:", at + 1))
        ++errors;
    EXPECT_EQ(errors, 1u) << r.err;
    EXPECT_EQ(r.err.rfind("plumb: error:", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("broken.frag"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(json));
    EXPECT_FALSE(fs::exists(dir + "/report")) << "no report folder on bad input";
}

}  // namespace
}  // namespace plumb

namespace plumb {
namespace {

// ---- fail-closed verdicts (docs/VERDICTS.md) ------------------------------------------

namespace verdict {

// The course normal-mapping level, edited by `edit` (sed-like: the first occurrence of
// `from` replaced by `to`, which must be there), written to the test folder.
std::string editedCopy(const std::string &rel, const std::string &from, const std::string &to,
                       const std::string &name) {
    std::string text = readText(source(rel));
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << rel << " no longer contains " << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    const std::string path = test::outputDir("diagnose-verdict") + "/" + name;
    std::ofstream(path) << text;
    return path;
}

const char kOutput[] = "FragColor = vec4(pow(result, vec3(1.0 / 2.2)), 1.0);";

CliRun diagnoseCourse(const std::string &vert, const std::string &frag, const std::string &tag) {
    const std::string dir = test::outputDir("diagnose-verdict") + "/" + tag;
    fs::remove_all(dir);
    return plumbCli("diagnose " + source("scenes/normal_map_plane.json") + " --vert " + vert +
                        " --frag " + frag + " --bindings " +
                        source("examples/course/bindings.json") +
                        " --output-encoding gamma2.2 --width 48 --quiet -o " + dir + " --json " +
                        dir + "/d.json",
                    tag);
}

nlohmann::json diagnosisJson(const std::string &tag) {
    return nlohmann::json::parse(
        readText(test::outputDir("diagnose-verdict") + "/" + tag + "/d.json"));
}

}  // namespace verdict

// A fragment shader that writes NaN never "matches", whatever the error over the
// pixels that can be measured (none).
TEST(DiagnoseVerdict, NanProgramDoesNotMatch) {
    const std::string frag = verdict::editedCopy(
        "examples/course/normal_mapping.frag", verdict::kOutput,
        "FragColor = vec4(pow(result, vec3(1.0 / 2.2)), 1.0) * (0.0 / 0.0);", "nan.frag");
    const CliRun r =
        verdict::diagnoseCourse(source("examples/course/normal_mapping.vert"), frag, "nan");
    EXPECT_EQ(r.code, 1) << r.out << r.err;
    EXPECT_NE(r.out.find("Does not match: the program writes NaN"), std::string::npos) << r.out;
    const nlohmann::json j = verdict::diagnosisJson("nan");
    EXPECT_EQ(j["match"], false);
    EXPECT_EQ(j["verdict"], "mismatch");
    EXPECT_TRUE(j["findings"].empty() || j["findings"][0]["id"] == "unused-input")
        << "no catalogue entry can produce NaN: " << j["findings"].dump();
}

// A program that writes white everywhere under a display encoding: every pixel is clipped,
// nothing can be measured, so it cannot be judged (exit 2, the reason said), never a match.
TEST(DiagnoseVerdict, EverythingClippedCannotBeJudged) {
    const std::string frag =
        verdict::editedCopy("examples/course/normal_mapping.frag", verdict::kOutput,
                            "FragColor = vec4(1.0);", "white.frag");
    const CliRun r =
        verdict::diagnoseCourse(source("examples/course/normal_mapping.vert"), frag, "white");
    EXPECT_EQ(r.code, 2) << r.out << r.err;
    EXPECT_NE(r.err.find("cannot judge: no pixel of any probe can be measured"), std::string::npos)
        << r.err;
}

// A vertex shader that puts everything off screen: coverage fails on every probe.
TEST(DiagnoseVerdict, ProgramThatDrawsNothingDoesNotMatch) {
    const std::string vert =
        verdict::editedCopy("examples/course/normal_mapping.vert",
                            "gl_Position = projection * view * vec4(vs_out.FragPos, 1.0);",
                            "gl_Position = vec4(5.0, 5.0, 0.0, 1.0);", "offscreen.vert");
    const CliRun r =
        verdict::diagnoseCourse(vert, source("examples/course/normal_mapping.frag"), "nothing");
    EXPECT_EQ(r.code, 1) << r.out << r.err;
    EXPECT_NE(r.out.find("its coverage differs"), std::string::npos) << r.out;
    EXPECT_EQ(verdict::diagnosisJson("nothing")["match"], false);
}

// The budget per object (docs/DIAGNOSIS.md decision 10): occlusion strength ignored on one
// small sphere (tests/data/diagnose/small_object.json) stays under the budget on the scene's
// whole image, yet is a bug: the object's own error is over it, and the diagnosis names the
// planted entry. (Another probe, half-rough-metal, may show it over its whole image too.)
TEST(DiagnoseVerdict, BugOnOneSmallObjectIsFound) {
    const std::string dir = test::outputDir("diagnose-verdict") + "/small-object";
    fs::remove_all(dir);
    const CliRun r = plumbCli("diagnose " + test::testData("diagnose/small_object.json") +
                                  " --shader pbr-ibl --plant occlusion-strength-ignored --width 64 "
                                  "--quiet -o " +
                                  dir + " --json " + dir + "/d.json",
                              "small-object");
    EXPECT_EQ(r.code, 1) << r.out << r.err;
    const nlohmann::json j = nlohmann::json::parse(readText(dir + "/d.json"));
    double sceneError = -1;
    for (const auto &p : j["probes"])
        if (p["name"] == "scene") sceneError = p["errorBefore"].get<double>();
    EXPECT_GE(sceneError, 0) << "no scene probe; " << j.dump();
    EXPECT_LT(sceneError, j["budget"].get<double>())
        << "the premise: the scene's whole image is within the budget; " << j.dump();
    EXPECT_GT(j["errorWorstObject"].get<double>(), j["budget"].get<double>()) << j.dump();
    EXPECT_EQ(j["worstObject"]["object"], "small") << j.dump();
    ASSERT_FALSE(j["findings"].empty()) << r.out;
    EXPECT_EQ(j["findings"][0]["id"], "occlusion-strength-ignored") << r.out;
}

// A difference no catalogue entry explains is a failure (exit 1), said as such.
TEST(DiagnoseVerdict, UnexplainedDifferenceExitsOne) {
    const std::string frag =
        verdict::editedCopy("examples/course/normal_mapping.frag", verdict::kOutput,
                            "FragColor = vec4(0.3, 0.6, 0.2, 1.0);", "constant.frag");
    const CliRun r =
        verdict::diagnoseCourse(source("examples/course/normal_mapping.vert"), frag, "const");
    EXPECT_EQ(r.code, 1) << r.out << r.err;
    EXPECT_NE(r.out.find("no entry of the catalogue explains it"), std::string::npos) << r.out;
    EXPECT_EQ(verdict::diagnosisJson("const")["verdict"], "mismatch");
}

// A catalogue bug (the normal map's green flipped) plus a difference no entry explains (a
// stripe pattern): the top finding leaves most of the error, so the headline says
// "partial explanation", never "Most likely".
TEST(DiagnoseVerdict, PartialExplanationIsSaidSo) {
    std::string frag = verdict::editedCopy(
        "examples/course/normal_mapping.frag",
        "normal = normalize(texture(normalTexture, fs_in.TexCoords).rgb * 2.0 - 1.0);",
        "normal = normalize(texture(normalTexture, fs_in.TexCoords).rgb * 2.0 - 1.0);\n"
        "    normal.y = -normal.y;",
        "partial_step.frag");
    const std::string text = readText(frag);
    std::ofstream(frag) << std::string(text).replace(
        text.find(verdict::kOutput), std::strlen(verdict::kOutput),
        "FragColor = vec4(pow(result * (1.0 + 0.6 * step(0.5, fract(gl_FragCoord.x / 4.0))),"
        " vec3(1.0 / 2.2)), 1.0);");
    const CliRun r =
        verdict::diagnoseCourse(source("examples/course/normal_mapping.vert"), frag, "partial");
    EXPECT_EQ(r.code, 1) << r.out << r.err;
    const nlohmann::json j = verdict::diagnosisJson("partial");
    EXPECT_NE(j["verdict"], "explained") << r.out;
    EXPECT_EQ(r.out.find("Most likely"), std::string::npos) << r.out;
}

// A finding's figures, the ranking and every other figure are the same with --no-cache, a
// cold cache and a warm one (the cache stores half floats: it may rank, never report).
TEST(DiagnoseVerdict, FiguresDoNotDependOnTheCache) {
    const std::string dir = test::outputDir("diagnose-verdict/cache");
    fs::remove_all(dir);
    fs::create_directories(dir + "/cache");
    // A cache folder of its own whose diagnose/ part starts empty; the IBL tables already
    // built by other tests are copied in (the cold run would otherwise spend a minute on
    // them), and the variable is restored afterwards.
    const char *old = std::getenv("PLUMB_CACHE_DIR");
    const std::string previous = old ? old : "";
    std::error_code ec;
    for (const auto &e : fs::directory_iterator(defaultIblCacheDir(), ec))
        if (e.is_regular_file())
            fs::copy_file(e.path(), dir + "/cache/" + e.path().filename().string(), ec);
    setenv("PLUMB_CACHE_DIR", (dir + "/cache").c_str(), 1);
    struct Restore {
        std::string value;
        bool had;
        ~Restore() {
            if (had)
                setenv("PLUMB_CACHE_DIR", value.c_str(), 1);
            else
                unsetenv("PLUMB_CACHE_DIR");
        }
    } restore{previous, old != nullptr};
    std::vector<nlohmann::json> runs;
    for (const std::string mode : {"nocache", "cold", "warm"}) {
        const std::string json = dir + "/" + mode + ".json";
        const CliRun r = plumbCli(
            "diagnose " + source("scenes/default/default.json") +
                " --shader pbr-ibl --plant k-direct-under-ibl --width 48 --quiet -o " + dir + "/" +
                mode + " --json " + json + (mode == "nocache" ? " --no-cache" : ""),
            "cache-" + mode);
        ASSERT_EQ(r.code, 1) << mode << ": " << r.out << r.err;
        nlohmann::json j = nlohmann::json::parse(readText(json));
        if (mode == "warm") {
            EXPECT_GT(j["renders"]["cached"].get<int>(), 0) << "the warm run read the cache";
        }
        j.erase("renders");
        j.erase("seconds");
        runs.push_back(j);
    }
    ASSERT_FALSE(runs[0]["findings"].empty());
    EXPECT_EQ(runs[0], runs[1]) << "--no-cache against a cold cache";
    EXPECT_EQ(runs[1], runs[2]) << "cold against warm: " << runs[1]["findings"].dump() << " vs "
                                << runs[2]["findings"].dump();
}

}  // namespace
}  // namespace plumb
