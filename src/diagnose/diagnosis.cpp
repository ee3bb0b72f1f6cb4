#include "diagnose/diagnosis.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "accel/embree_scene.h"
#include "compare/comparison.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/warnings.h"
#include "diagnose/hypothesis_cache.h"
#include "diagnose/hypothesis_shading.h"
#include "diagnose/inputs_check.h"
#include "diagnose/precompute_findings.h"
#include "diagnose/probes.h"
#include "diagnose/program_reading.h"
#include "env/ibl_tables.h"
#include "raster/egl_context.h"
#include "raster/gl_program.h"
#include "raster/shader_contract.h"

namespace plumb {

namespace {

using M = MistakeId;

// Bump when a hypothesis render's definition changes: old cache files then miss.
constexpr int kDiagnoseCacheVersion = 2;

// ---- Hypotheses
// ---------------------------------------------------------------------------

struct Hypothesis {
    std::string id, detail;
    Mistakes m;
    bool rerender = true;  // false: an output transform of the reference render
};

bool outputOnly(MistakeId id) {
    return id == M::DoubleGamma || id == M::Gamma22VsSrgb || id == M::TonemapNotDisabled;
}

// Whether the catalogue entry can change what a program that reads `r` draws.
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
            return in.baseColorTexture || in.normalTexture ||
                   in.metallicRoughnessTexture || in.occlusionTexture ||
                   in.emissiveTexture;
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
    auto swap = [&](bool ok, TextureSwap s, const char *what) {
        if (!ok) return;
        Hypothesis h{"texture-units-swapped", what, {}, true};
        h.m.set(M::TextureUnitsSwapped);
        h.m.textureSwap = s;
        hs.push_back(h);
    };
    // A program that samples one texture in another's place reads the texture it samples,
    // and maybe not the one it should: the condition is on the texture it reads.
    swap(in.normalTexture, TextureSwap::NormalAsBaseColor,
         "the normal map read as base colour");
    swap(in.baseColorTexture, TextureSwap::BaseColorAsNormal,
         "the base colour read as normal map");
    swap(in.occlusionTexture, TextureSwap::OcclusionAsRoughness,
         "the occlusion texture read as metallic-roughness");
    return hs;
}

// alpha = r^p candidates for effective-alpha (p = 2 is the reference; 1 and 4 are the
// catalogue's discrete entries, scored separately).
const float kAlphaPowers[] = {0.5f, 0.75f, 1.25f, 1.5f, 1.75f, 2.5f, 3.f, 5.f};

Mistakes merged(const Mistakes &a, const Mistakes &b) {
    Mistakes m = a;
    for (int i = 0; i < int(MistakeId::Count); ++i) m.on[i] = a.on[i] || b.on[i];
    if (b.cubePermutation) m.cubePermutation = b.cubePermutation;
    if (b.textureSwap != TextureSwap::None) m.textureSwap = b.textureSwap;
    if (b.alphaPower != 2.f) m.alphaPower = b.alphaPower;
    if (b.exposure != 1.f) m.exposure = b.exposure;
    if (b.outputPower != 1.f) m.outputPower = b.outputPower;
    return m;
}

bool touchesShadingPoint(const Mistakes &m) {
    for (MistakeId id :
         {M::UvVFlipped, M::NormalMatrixMissing, M::NormalGreenFlipped,
          M::TangentHandednessIgnored, M::NormalMapNotRemapped, M::TbnNotOrthogonalized,
          M::BasecolorDecodedTwice, M::OcclusionStrengthIgnored, M::EmissiveMissing})
        if (m[id]) return true;
    return m.textureSwap != TextureSwap::None;
}

// A stable text of the switches that change a render (the cache key's hypothesis part).
std::string renderKey(const Mistakes &m) {
    std::string s;
    for (int i = 0; i < int(MistakeId::Count); ++i)
        if (m.on[i] && !outputOnly(MistakeId(i))) s += std::to_string(i) + ",";
    s += " perm=" + std::to_string(m.cubePermutation) +
         " swap=" + std::to_string(int(m.textureSwap)) +
         " alpha=" + std::to_string(m.alphaPower);
    return s;
}

// ---- Images and errors
// ----------------------------------------------------------------------

// The pixels the error measure reads: geometry in both images, finite, not clipped.
struct ProbeMask {
    std::vector<uint8_t> on;
    size_t count = 0;
};

// The program's view of a linear colour after a display encoding's clamp (the harness
// clamps display values to [0, 1] before decoding them).
float outputCap(OutputEncoding e) {
    return e == OutputEncoding::Linear ? std::numeric_limits<float>::infinity()
                                       : decodeOutput(e, 1.f);
}

// A reference colour as the program with output mistakes `m` writes it, after the clamp.
glm::vec3 outputView(glm::vec3 c, const Mistakes &m, float cap) {
    if (hasOutputMistakes(m)) c = applyOutputMistakes(c, m);
    return glm::min(c, glm::vec3(cap));
}

// Relative L1 error of `test` against outputView(`hyp`) over the mask (RGB).
double relativeError(const Image &test, const Image &hyp, const ProbeMask &mask,
                     const Mistakes &m = {},
                     float cap = std::numeric_limits<float>::infinity()) {
    double num = 0, den = 0;
    for (size_t i = 0; i < mask.on.size(); ++i) {
        if (!mask.on[i]) continue;
        const float *p = &hyp.pixels[i * 3];
        const glm::vec3 h = outputView({p[0], p[1], p[2]}, m, cap);
        for (int c = 0; c < 3; ++c) {
            const double t = test.pixels[i * 3 + c];
            num += std::abs(t - double(h[c]));
            den += std::abs(double(h[c]));
        }
    }
    return den > 0 ? num / den : (num > 0 ? 1.0 : 0.0);
}

Image withOutput(const Image &ref, const Mistakes &m, float cap) {
    Image out = ref;
    for (size_t i = 0; i < out.pixels.size(); i += 3) {
        float *p = &out.pixels[i];
        const glm::vec3 c = outputView({p[0], p[1], p[2]}, m, cap);
        p[0] = c.x;
        p[1] = c.y;
        p[2] = c.z;
    }
    return out;
}

// ---- One probe: the program's image and the hypotheses' renders
// -----------------------------

struct SubSample {
    Hit hit;
    glm::vec3 dir;
    glm::vec3 p{0.f};  // the hit's world position
    bool surface = false;
};

// Photometric stereo's normals (probes.h, stereo-k): per pixel, unit n or zero where the
// fit fails.
struct StereoNormals {
    std::vector<glm::vec3> n;
    size_t valid = 0;
};

struct ProbeState {
    Probe probe;
    IblTables tables;
    bool hasTables = false;
    Image test;  // RGB, the program's
    ProbeMask mask;
    Image reference;                      // RGB, the reference with no switch
    std::vector<ShadingPoint> refPoints;  // per sub-sample, lazily built
    struct Render {
        Image image;         // RGB before the output transform
        bool exact = false;  // shaded in this run (not from the half-precision cache)
    };
    std::map<std::string, Render> renders;  // by renderKey
    // Fail closed (docs/VERDICTS.md): pixels the program gets wrong outright, outside the
    // measured mask, so no hypothesis can explain them away.
    ProbeFailure failure;
};

class Engine {
  public:
    Engine(const GlContext &gl, const Scene &scene, const DiagnoseOptions &o,
           Warnings &warnings)
        : gl_(gl),
          scene_(scene),
          o_(o),
          warnings_(warnings),
          cache_(o.useCache, o.cacheDir) {}

    Diagnosis run();

  private:
    void prepare();
    void prepareProbe(ProbeState &ps);
    const Image &render(ProbeState &ps, const Mistakes &m, bool exact = false);
    HypothesisScore scoreExact(const Hypothesis &h);
    Image shadeAll(ProbeState &ps, const Mistakes &m);
    HypothesisScore score(const Hypothesis &h);
    std::string evidence(const Hypothesis &h, const HypothesisScore &s);
    double exposureFit() const;
    std::string whereErrorLives(const Mistakes &m);
    void addImages(Diagnosis &d, const Mistakes &best);
    std::vector<Finding> unusedInputs() const;
    std::vector<Finding> missingEmission();
    StereoNormals stereoNormals(const std::function<Image(ProbeState &)> &image);
    const StereoNormals &stereoOfProgram();
    const StereoNormals &stereoOfReference();
    std::string stereoEvidence(const Mistakes &best, const std::string &name);

    const GlContext &gl_;
    const Scene &scene_;
    DiagnoseOptions o_;
    Warnings &warnings_;
    HypothesisCache cache_;

    ProgramReading reading_;
    std::unique_ptr<Camera> camera_;
    std::unique_ptr<EmbreeScene> accel_;
    std::vector<SubSample> subs_;
    int w_ = 0, h_ = 0, k_ = 1;
    float cap_ = 0;
    std::string keyBase_;
    Image lutKDirect_;
    std::vector<ProbeState> probes_;
    int cached_ = 0, computed_ = 0;
    HypothesisScore baseline_;
    // emissive-missing: a program that reads no emission input shades emissive materials
    // without it; the reference then renders them with it, to measure what is missing.
    bool withEmission_ = false;
    bool exact_ = false;  // score() with shaded renders only (scoreExact)
    std::optional<StereoNormals> stereoProgram_, stereoReference_;  // fitted once
};

void Engine::prepare() {
    reading_ = readProgram(gl_, o_.raster, o_.modelGiven, o_.model);
    w_ = o_.width ? o_.width : scene_.width;
    h_ = o_.height ? o_.height : scene_.height;
    k_ = std::max(1, o_.raster.ssaa);
    cap_ = outputCap(o_.raster.outputEncoding);
    camera_ = std::make_unique<Camera>(scene_.camera, w_, h_, scene_.worldBounds());
    accel_ = std::make_unique<EmbreeScene>(scene_);

    // The camera hits, once: every probe has the user's geometry and camera.
    subs_.resize(size_t(w_) * h_ * k_ * k_);
    tbb::parallel_for(0, h_, [&](int y) {
        for (int x = 0; x < w_; ++x)
            for (int b = 0; b < k_; ++b)
                for (int a = 0; a < k_; ++a) {
                    const glm::vec2 f = subsampleCentre(x, y, a, b, k_);
                    const Ray ray = camera_->generateRay(f.x, f.y);
                    SubSample &s = subs_[((size_t(y) * w_ + x) * k_ + b) * k_ + a];
                    s.dir = ray.dir;
                    s.surface =
                        accel_->intersect(ray.origin, ray.dir, ray.tmin,
                                          std::numeric_limits<float>::infinity(), s.hit);
                    if (s.surface) s.p = ray.origin + s.hit.t * ray.dir;
                }
    });

    const RenderOptions &ro = reading_.options;
    std::ostringstream key;
    key << "plumb-diagnose v" << kDiagnoseCacheVersion
        << " build=" << hypothesisBuildStamp() << " scene=" << std::hex
        << hashSceneContent(scene_) << std::dec << " size=" << w_ << "x" << h_
        << " k=" << k_ << " model=" << shadingModelName(ro.model)
        << " inputs=" << ro.inputs.punctualLights << ro.inputs.diffuseIBL
        << ro.inputs.specularIBL << ro.inputs.emission << ro.inputs.baseColorTexture
        << ro.inputs.metallicRoughnessTexture << ro.inputs.normalTexture
        << ro.inputs.occlusionTexture << ro.inputs.emissiveTexture
        << " ibl=" << kIblTablesVersion;
    keyBase_ = key.str();

    for (Probe &p : makeProbes(scene_, reading_.needs)) {
        ProbeState ps;
        ps.probe = std::move(p);
        probes_.push_back(std::move(ps));
    }
    if (ro.model == ShadingModel::Pbr && ro.inputs.specularIBL) {
        // k-direct-under-ibl's (A, B), cached with the renders (as RGB, B = 0).
        const int n = 128;
        const std::string key =
            "plumb-diagnose v" + std::to_string(kDiagnoseCacheVersion) +
            " ibl=" + std::to_string(kIblTablesVersion) + " lut-k-direct " +
            profileName(scene_.profile) + " " + std::to_string(n);
        // Stored exactly: the table enters the findings' figures.
        if (auto rgb = cache_.load(key, n, n, HypothesisCache::Stored::Exact)) {
            lutKDirect_ = Image(n, n, 2);
            for (size_t i = 0; i < size_t(n) * n; ++i) {
                lutKDirect_.pixels[i * 2] = rgb->pixels[i * 3];
                lutKDirect_.pixels[i * 2 + 1] = rgb->pixels[i * 3 + 1];
            }
        } else {
            lutKDirect_ = computeBrdfLut(scene_.profile, n, true, LutSmith::KDirect);
            Image out(n, n, 3);
            for (size_t i = 0; i < size_t(n) * n; ++i) {
                out.pixels[i * 3] = lutKDirect_.pixels[i * 2];
                out.pixels[i * 3 + 1] = lutKDirect_.pixels[i * 2 + 1];
            }
            cache_.store(key, out, HypothesisCache::Stored::Exact);
        }
    }
}

void Engine::prepareProbe(ProbeState &ps) {
    const Scene &s = ps.probe.scene;
    if (reading_.needs.ibl && reading_.options.model == ShadingModel::Pbr) {
        IblOptions
            io;  // the tables' own cache (~/.cache/plumb), whatever --no-cache says
        io.quiet = true;
        io.warnings = &warnings_;
        ps.tables = buildIblTables(s.environment, s.profile, io);
        ps.hasTables = true;
    }
    RasterOptions ro = o_.raster;
    ro.layers = false;
    const RasterResult rr = renderRaster(
        gl_, s, *camera_, ps.hasTables ? &ps.tables : nullptr, ro, warnings_);
    const Image &beauty = rr.layers[0].image;  // RGBA
    const Image *clipped = nullptr;
    for (const ExrLayer &l : rr.layers)
        if (l.name == "clipped") clipped = &l.image;
    ps.test = Image(w_, h_, 3);
    ps.mask.on.assign(size_t(w_) * h_, 0);
    ps.mask.count = 0;
    for (int y = 0; y < h_; ++y)
        for (int x = 0; x < w_; ++x) {
            const size_t i = size_t(y) * w_ + x;
            const float *p = beauty.at(x, y);
            for (int c = 0; c < 3; ++c) ps.test.pixels[i * 3 + c] = p[c];
            int surfaces = 0;
            for (int s2 = 0; s2 < k_ * k_; ++s2) surfaces += subs_[i * k_ * k_ + s2].surface;
            const bool geometry = p[3] >= 0.999f && surfaces == k_ * k_;
            const bool finite = std::isfinite(p[0] + p[1] + p[2]);
            const bool negative =
                finite && std::min({p[0], p[1], p[2]}) < -float(kNegativeTolerance);
            const bool clip = clipped && clipped->at(x, y)[0] > 0.f;
            // Outright failures, as plumb compare counts them (regions.h): the covered
            // sub-sample counts differ, or the program wrote NaN, Inf or a negative value
            // where the reference has a surface.
            ps.failure.referencePixels += surfaces > 0;
            if (std::lround(double(p[3]) * k_ * k_) != surfaces) ++ps.failure.coverage;
            else if (surfaces > 0 && (!finite || negative)) ++ps.failure.nonFinite;
            if (geometry && finite && !negative && !clip) {
                ps.mask.on[i] = 1;
                ++ps.mask.count;
            }
        }
    ps.reference = render(ps, Mistakes{}, true);
}

Image Engine::shadeAll(ProbeState &ps, const Mistakes &m) {
    const Scene &s = ps.probe.scene;
    const RenderContext ctx{s, *camera_, *accel_, nullptr,
                            ps.hasTables ? &ps.tables : nullptr};
    RenderOptions ro = reading_.options;
    if (withEmission_) ro.inputs.emission = ro.inputs.emissiveTexture = true;
    FrameInputs frame = frameInputs(ctx, ro.inputs);
    if (!lutKDirect_.empty()) frame.brdfLutKDirect = &lutKDirect_;
    const bool remake = touchesShadingPoint(m) || withEmission_;
    const size_t kk = size_t(k_) * k_;
    if (!remake && ps.refPoints.empty()) {
        ps.refPoints.resize(subs_.size());
        tbb::parallel_for(size_t(0), subs_.size(), [&](size_t i) {
            if (subs_[i].surface)
                ps.refPoints[i] =
                    makeShadingPoint(s, subs_[i].hit, subs_[i].dir, ro.inputs);
        });
    }
    Image img(w_, h_, 3);
    tbb::parallel_for(0, h_, [&](int y) {
        for (int x = 0; x < w_; ++x) {
            const size_t i = size_t(y) * w_ + x;
            if (!ps.mask.on[i]) continue;  // only the measured pixels
            glm::vec3 sum(0.f);
            for (size_t j = 0; j < kk; ++j) {
                const SubSample &sub = subs_[i * kk + j];
                const ShadingPoint sp =
                    remake ? makeShadingPoint(s, sub.hit, sub.dir, ro.inputs, &m)
                           : ps.refPoints[i * kk + j];
                sum += shadeHypothesis(ro.model, frame, sp, -sub.dir, m);
            }
            sum /= float(kk);
            float *p = &img.pixels[i * 3];
            p[0] = sum.x;
            p[1] = sum.y;
            p[2] = sum.z;
        }
    });
    return img;
}

// A hypothesis render: from memory, else from the disk cache (half precision, ~1e-3
// relative: enough to rank), else shaded. `exact` asks for a shaded one (the reference,
// the findings' figures and images, the stereo fit): cached values would put their ~1e-3
// quantisation into a figure that is otherwise ~1e-6.
const Image &Engine::render(ProbeState &ps, const Mistakes &m, bool exact) {
    const std::string rk = renderKey(m) + (withEmission_ ? " with-emission" : "");
    auto it = ps.renders.find(rk);
    if (it != ps.renders.end() && (it->second.exact || !exact)) return it->second.image;
    // The mask is part of the key: only measured pixels are shaded.
    const std::string key = keyBase_ + " probe=" + ps.probe.name +
                            " mask=" + std::to_string(ps.mask.count) + " " + rk;
    if (!exact)
        if (auto img = cache_.load(key, w_, h_)) {
            ++cached_;
            return ps.renders[rk] = {std::move(*img), false}, ps.renders[rk].image;
        }
    Image img = shadeAll(ps, m);
    ++computed_;
    if (it == ps.renders.end()) cache_.store(key, img);
    ps.renders[rk] = {std::move(img), true};
    return ps.renders[rk].image;
}

// Whether switches `m` can change the reference on probe `p`: light mistakes need lights,
// cube-lookup mistakes an environment that varies with direction, the IBL terms any
// environment. A probe they cannot change reuses the reference render (exactly what the
// re-shade would give), which saves most of the cube permutations' renders.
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
        const bool light =
            id == M::KIblForLights || id == M::DiffuseMissingInvPi ||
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

// The error of a hypothesis: the weighted mean of the probes' errors, the six stereo
// probes counting as one probe together (they are one experiment), and the worst probe's
// error.
HypothesisScore Engine::scoreExact(const Hypothesis &h) {
    exact_ = true;
    HypothesisScore s = score(h);
    exact_ = false;
    return s;
}

HypothesisScore Engine::score(const Hypothesis &h) {
    HypothesisScore s{h.id, h.detail, 0, 0, {}};
    int stereo = 0;
    for (const ProbeState &ps : probes_) stereo += ps.probe.stereo ? 1 : 0;
    double weights = 0;
    for (ProbeState &ps : probes_) {
        const Image &base = h.rerender && mayChange(h.m, ps.probe.scene)
                                ? render(ps, h.m, exact_)
                                : ps.reference;
        const double e = relativeError(ps.test, base, ps.mask, h.m, cap_);
        const double w = ps.probe.stereo ? 1.0 / stereo : 1.0;
        s.perProbe.push_back(e);
        s.error += w * e;
        s.worst = std::max(s.worst, e);
        weights += w;
    }
    if (weights > 0) s.error /= weights;
    return s;
}

// exposure-scale: the least-squares s of test ~ s ref over every probe's measured pixels.
double Engine::exposureFit() const {
    double tr = 0, rr = 0;
    for (const ProbeState &ps : probes_)
        for (size_t i = 0; i < ps.mask.on.size(); ++i) {
            if (!ps.mask.on[i]) continue;
            for (int c = 0; c < 3; ++c) {
                const double r = std::min(ps.reference.pixels[i * 3 + c], cap_);
                tr += ps.test.pixels[i * 3 + c] * r;
                rr += r * r;
            }
        }
    return rr > 0 ? tr / rr : 1.0;
}

std::string percent(double e) {
    std::ostringstream s;
    s.precision(e < 0.01 ? 2 : 3);
    s << e * 100 << "%";
    return s.str();
}

std::string Engine::evidence(const Hypothesis &h, const HypothesisScore &s) {
    std::ostringstream e;
    const MistakeInfo *info = findMistake(h.id);
    if (info) e << "The program behaves as if it does: " << info->wrong << ". ";
    if (!h.detail.empty()) e << "Variant: " << h.detail << ". ";
    e << "Error by probe, before -> after:";
    const HypothesisScore &before = baseline_;
    for (size_t i = 0; i < probes_.size(); ++i)
        e << (i ? "," : "") << " " << probes_[i].probe.name << " "
          << percent(before.perProbe[i]) << " -> " << percent(s.perProbe[i]);
    e << ".";
    if (info) e << " Reference: " << info->right << ".";
    return e.str();
}

// Where the error of the reference (no switch) lives on the scene probe, in plain words:
// grazing versus facing pixels, rough versus smooth, metal versus dielectric.
std::string Engine::whereErrorLives(const Mistakes &m) {
    ProbeState &ps = probes_.front();
    const Image &hyp = render(ps, m);
    if (ps.refPoints.empty()) shadeAll(ps, Mistakes{});  // builds the reference points
    const size_t kk = size_t(k_) * k_;
    struct Bin {
        double err = 0, val = 0;
        size_t n = 0;
    };
    Bin grazing, facing, rough, smooth, metal, dielectric;
    for (size_t i = 0; i < ps.mask.on.size(); ++i) {
        if (!ps.mask.on[i] || ps.refPoints.empty()) continue;
        const ShadingPoint &sp = ps.refPoints[i * kk];
        const float NoV = glm::dot(sp.n, -subs_[i * kk].dir);
        double err = 0, val = 0;
        for (int c = 0; c < 3; ++c) {
            err += std::abs(ps.test.pixels[i * 3 + c] - hyp.pixels[i * 3 + c]);
            val += std::abs(hyp.pixels[i * 3 + c]);
        }
        auto add = [&](Bin &b) { b.err += err, b.val += val, ++b.n; };
        add(NoV < 0.3f ? grazing : facing);
        add(sp.perceptualRoughness >= 0.5f ? rough : smooth);
        add(sp.metallic >= 0.5f ? metal : dielectric);
    }
    auto rel = [](const Bin &b) { return b.val > 0 ? b.err / b.val : 0.0; };
    std::vector<std::string> parts;
    auto compare = [&](const Bin &a, const Bin &b, const char *aName, const char *bName) {
        if (a.n < 16 || b.n < 16) return;
        const double ra = rel(a), rb = rel(b);
        if (ra > 2 * rb && ra > o_.budget)
            parts.push_back(std::string(aName) + " (" + percent(ra) + " against " +
                            percent(rb) + " " + bName + ")");
        else if (rb > 2 * ra && rb > o_.budget)
            parts.push_back(std::string(bName) + " (" + percent(rb) + " against " +
                            percent(ra) + " " + aName + ")");
    };
    compare(grazing, facing, "towards grazing angles, n.v < 0.3", "facing the camera");
    compare(rough, smooth, "on rough surfaces, roughness >= 0.5", "on smooth ones");
    compare(metal, dielectric, "on metals", "on dielectrics");
    if (parts.empty()) return "";
    std::string s = "On the scene, the error lives ";
    for (size_t i = 0; i < parts.size(); ++i) s += (i ? "; and " : "") + parts[i];
    return s + ".";
}

std::vector<Finding> Engine::unusedInputs() const {
    std::vector<Finding> out;
    const ShadeInputs &in = reading_.options.inputs;
    const ShadingModel model = reading_.options.model;
    auto count = [&](auto pred) {
        int n = 0;
        for (const Material &m : scene_.materials) n += pred(m) ? 1 : 0;
        return n;
    };
    const int materials = int(scene_.materials.size());
    auto add = [&](const std::string &what, const std::string &why) {
        Finding f;
        f.id = "unused-input";
        f.detail = what;
        f.stage = mistakeStageName(MistakeStage::Input);
        f.evidence = why;
        out.push_back(f);
    };
    auto texture = [&](bool read, TextureRef Material::*slot, const char *uniform) {
        const int n = count([&](const Material &m) { return (m.*slot).valid(); });
        if (!read && n > 0)
            add(uniform,
                std::to_string(n) + " of " + std::to_string(materials) +
                    " materials have a " + uniform +
                    " but the program does not sample it: the reference leaves it "
                    "out too, so its absence is not scored as a wrong formula");
    };
    if (!scene_.lights.empty() && !reading_.needs.lights && model != ShadingModel::Unlit)
        add("lights", "the scene has " + std::to_string(scene_.lights.size()) +
                          " punctual light(s) but the program reads no light uniform");
    const bool envStructured = scene_.environment.kind != Environment::Kind::Constant;
    if (envStructured && !reading_.needs.ibl && model == ShadingModel::Pbr)
        add("environment",
            "the scene has an environment map but the program reads neither "
            "irradianceMap, prefilterMap, brdfLUT nor skybox: no image-based "
            "lighting");
    if (model == ShadingModel::Pbr) {
        if (reading_.needs.ibl && !in.diffuseIBL && in.specularIBL)
            add("irradianceMap",
                "the program reads the specular tables but not "
                "irradianceMap: no diffuse image-based lighting");
        // Emission the program does not read is emissive-missing (missingEmission).
        texture(in.metallicRoughnessTexture, &Material::metallicRoughnessTexture,
                "metallicRoughnessTexture");
        texture(in.occlusionTexture, &Material::occlusionTexture, "occlusionTexture");
        texture(in.emissiveTexture, &Material::emissiveTexture, "emissiveTexture");
    }
    if (model != ShadingModel::Mirror) {
        texture(in.baseColorTexture, &Material::baseColorTexture, "colorTexture");
        texture(in.normalTexture, &Material::normalTexture, "normalTexture");
    }
    return out;
}

// Woodham 1980, "Photometric method for determining surface orientation from multiple
// images": with lights of known direction l_k and irradiance E_k, a Lambertian pixel is
// c_k = g . (E_k l_k) with g = albedo n / pi; an ambient term a (Blinn-Phong's) makes it
// c_k = g . (E_k l_k) + a, four unknowns from six lights, solved by least squares on the
// mean of RGB. Robust steps: lights the fit puts below the horizon (g . l_k < 0, where
// the clamp breaks linearity) are dropped, then the light with the largest residual when
// it is past 3 times the median (a specular highlight); then refitted. Fewer than four
// lights left: no normal.
StereoNormals Engine::stereoNormals(const std::function<Image(ProbeState &)> &image) {
    std::vector<ProbeState *> set;
    for (ProbeState &ps : probes_)
        if (ps.probe.stereo) set.push_back(&ps);
    StereoNormals out;
    out.n.assign(size_t(w_) * h_, glm::vec3(0.f));
    if (set.size() < 4) return out;
    std::vector<Image> images;
    for (ProbeState *ps : set) images.push_back(image(*ps));
    const size_t kk = size_t(k_) * k_;
    for (size_t i = 0; i < out.n.size(); ++i) {
        bool all = true;
        for (ProbeState *ps : set) all = all && ps->mask.on[i];
        if (!all) continue;
        const glm::vec3 p = subs_[i * kk].p;
        struct Row {
            glm::dvec4 a;
            double c;
            bool use = true;
        };
        std::vector<Row> rows;
        for (size_t k = 0; k < set.size(); ++k) {
            const LightSample ls = illuminate(frameLight(set[k]->probe.scene.lights[0]), p);
            const glm::dvec3 el = glm::dvec3(ls.l) * double(ls.E.x);
            const float *c = &images[k].pixels[i * 3];
            rows.push_back({glm::dvec4(el, 1.0), (double(c[0]) + c[1] + c[2]) / 3.0});
        }
        auto fit = [&](glm::dvec4 &x) {
            glm::dmat4 ata(0.0);
            glm::dvec4 atc(0.0);
            int n = 0;
            for (const Row &r : rows) {
                if (!r.use) continue;
                ata += glm::outerProduct(r.a, r.a);
                atc += r.a * r.c;
                ++n;
            }
            if (n < 4 || std::abs(glm::determinant(ata)) < 1e-12) return false;
            x = glm::inverse(ata) * atc;
            return true;
        };
        glm::dvec4 x;
        if (!fit(x)) continue;
        bool dropped = false;
        for (Row &r : rows)
            if (glm::dot(glm::dvec3(x), glm::dvec3(r.a)) < 0.0)
                r.use = false, dropped = true;
        if (dropped && !fit(x)) continue;
        std::vector<double> res;
        for (const Row &r : rows)
            if (r.use) res.push_back(std::abs(glm::dot(x, r.a) - r.c));
        if (res.size() > 4) {
            std::vector<double> sorted = res;
            std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2,
                             sorted.end());
            const double median = sorted[sorted.size() / 2];
            size_t worst = 0, j = 0;
            double worstRes = -1;
            for (size_t r = 0; r < rows.size(); ++r)
                if (rows[r].use) {
                    if (res[j] > worstRes) worstRes = res[j], worst = r;
                    ++j;
                }
            if (worstRes > 3 * median && worstRes > 1e-6) {
                rows[worst].use = false;
                if (!fit(x)) continue;
            }
        }
        const glm::dvec3 g(x);
        const double len = glm::length(g);
        if (len > 1e-9) {
            out.n[i] = glm::vec3(g / len);
            ++out.valid;
        }
    }
    return out;
}

// The stereo normals of the program's images and of the reference's, fitted once.
const StereoNormals &Engine::stereoOfProgram() {
    if (!stereoProgram_)
        stereoProgram_ = stereoNormals([](ProbeState &ps) { return ps.test; });
    return *stereoProgram_;
}

const StereoNormals &Engine::stereoOfReference() {
    if (!stereoReference_)
        stereoReference_ = stereoNormals(
            [&](ProbeState &ps) { return withOutput(ps.reference, Mistakes{}, cap_); });
    return *stereoReference_;
}

// The mean angle between the program's stereo normals and the reference's, before and
// with `best`, in words (empty without stereo probes).
std::string Engine::stereoEvidence(const Mistakes &best, const std::string &name) {
    const StereoNormals &test = stereoOfProgram();
    if (test.valid == 0) return "";
    const StereoNormals &ref = stereoOfReference();
    const StereoNormals hyp = stereoNormals([&](ProbeState &ps) {
        return withOutput(
            mayChange(best, ps.probe.scene) ? render(ps, best, true) : ps.reference, best,
            cap_);
    });
    auto meanAngle = [&](const StereoNormals &a, const StereoNormals &b) {
        double sum = 0;
        size_t n = 0;
        for (size_t i = 0; i < a.n.size(); ++i) {
            if (a.n[i] == glm::vec3(0.f) || b.n[i] == glm::vec3(0.f)) continue;
            sum += glm::degrees(
                std::acos(double(glm::clamp(glm::dot(a.n[i], b.n[i]), -1.f, 1.f))));
            ++n;
        }
        return n ? sum / double(n) : 0.0;
    };
    const double before = meanAngle(test, ref), after = meanAngle(test, hyp);
    std::ostringstream e;
    e.precision(2);
    e << std::fixed
      << "Photometric stereo (six point lights) recovers the program's shading "
      << "normals on " << test.valid << " pixels: they differ from the reference's by "
      << before << " degrees on average";
    if (!name.empty()) e << ", by " << after << " degrees with " << name;
    e << ".";
    return e.str();
}

std::vector<Finding> Engine::missingEmission() {
    const ShadeInputs &in = reading_.options.inputs;
    if (reading_.options.model != ShadingModel::Pbr || in.emission) return {};
    bool emissive = false;
    for (const Material &m : scene_.materials)
        emissive |= m.emissiveFactor != glm::vec3(0.f) && m.emissiveStrength > 0.f;
    if (!emissive) return {};
    withEmission_ = true;
    const HypothesisScore full = score(Hypothesis{"with-emission", "", {}, true});
    withEmission_ = false;
    if (full.error <= std::max(o_.budget, baseline_.error / (1.0 - kExplainedShare)))
        return {};
    Finding f;
    f.id = mistakeInfo(M::EmissiveMissing).name;
    f.stage = mistakeStageName(MistakeStage::Brdf);
    f.errorBefore = full.error;
    f.errorAfter = baseline_.error;
    f.evidence =
        "The scene has emissive materials, but the program reads neither "
        "emissiveFactor nor emissiveTexture: against the reference with emission the "
        "error is " +
        percent(full.error) + ", without it " + percent(baseline_.error) +
        ". Reference: " + mistakeInfo(M::EmissiveMissing).right + ".";
    return {f};
}

void Engine::addImages(Diagnosis &d, const Mistakes &best) {
    for (ProbeState &ps : probes_) {
        ProbeImages pi;
        pi.name = ps.probe.name;
        pi.description = ps.probe.description;
        pi.test = ps.test;
        pi.reference = withOutput(ps.reference, Mistakes{}, cap_);
        pi.best = withOutput(
            mayChange(best, ps.probe.scene) ? render(ps, best, true) : ps.reference, best,
            cap_);
        pi.errorBefore = relativeError(ps.test, pi.reference, ps.mask);
        pi.errorAfter = relativeError(ps.test, pi.best, ps.mask);
        if (ps.probe.decodesNormals) {
            pi.normalTest = Image(w_, h_, 3);
            pi.normalReference = Image(w_, h_, 3);
            for (size_t i = 0; i < ps.mask.on.size(); ++i) {
                if (!ps.mask.on[i]) continue;
                auto decode = [&](const Image &img, Image &out) {
                    const glm::vec3 n =
                        decodeLinearEnvNormal({img.pixels[i * 3], img.pixels[i * 3 + 1],
                                               img.pixels[i * 3 + 2]});
                    for (int c = 0; c < 3; ++c)
                        out.pixels[i * 3 + c] = 0.5f + 0.5f * n[c];
                };
                decode(ps.test, pi.normalTest);
                decode(pi.reference, pi.normalReference);
            }
        }
        for (Image *img :
             {&pi.test, &pi.reference, &pi.best})  // the background: not measured
            for (size_t i = 0; i < ps.mask.on.size(); ++i)
                if (!ps.mask.on[i] && i * 3 + 2 < img->pixels.size())
                    for (int c = 0; c < 3; ++c) img->pixels[i * 3 + c] = 0.f;
        pi.showImages = !ps.probe.stereo;
        d.probes.push_back(std::move(pi));
    }
    const StereoNormals &test = stereoOfProgram();
    if (test.valid > 0) {
        const StereoNormals &ref = stereoOfReference();
        ProbeImages pi;
        pi.name = "stereo";
        pi.description =
            "shading normals recovered by photometric stereo from the six "
            "stereo probes (RGB = 0.5 + 0.5 n)";
        auto rgb = [&](const StereoNormals &s) {
            Image img(w_, h_, 3);
            for (size_t i = 0; i < s.n.size(); ++i)
                if (s.n[i] != glm::vec3(0.f))
                    for (int c = 0; c < 3; ++c)
                        img.pixels[i * 3 + c] = 0.5f + 0.5f * s.n[i][c];
            return img;
        };
        pi.normalTest = rgb(test);
        pi.normalReference = rgb(ref);
        pi.summaryOnly = true;
        d.probes.push_back(std::move(pi));
    }
}

// How many singles and pairs the ranking shows (each re-scored exactly).
constexpr size_t kRankingShown = 8, kPairsShown = 3;

Finding makeFinding(const Hypothesis &h, const HypothesisScore &s, double before,
                    const std::string &evidence, const HypothesisScore &baseline,
                    const std::vector<ProbeState> &probes) {
    Finding f;
    // A probe counts as made worse past float noise: 1% of its error and 1e-5 absolute.
    for (size_t i = 0; i < s.perProbe.size() && i < baseline.perProbe.size(); ++i)
        if (s.perProbe[i] > baseline.perProbe[i] * 1.01 + 1e-5)
            f.worsens.push_back(probes[i].probe.name);
    f.id = h.id;
    f.detail = h.detail;
    f.errorBefore = before;
    f.errorAfter = s.error;
    f.evidence = evidence;
    const MistakeInfo *info = findMistake(h.id);
    f.stage = info ? mistakeStageName(info->stage) : "";
    return f;
}

Diagnosis Engine::run() {
    const auto t0 = std::chrono::steady_clock::now();
    Diagnosis d;
    d.budget = o_.budget;
    prepare();
    d.program = reading_.programName;
    d.model = shadingModelName(reading_.options.model);
    d.reads = readsLine(reading_);
    const std::vector<Hypothesis> singles =
        singleHypotheses(reading_, o_.raster.outputEncoding);
    // Progress: one step per probe prepared, per single scored, and the fits and pairs.
    Progress progress("diagnose", probes_.size() + singles.size() + 40, o_.quiet);
    for (ProbeState &ps : probes_) {
        prepareProbe(ps);
        progress.advance(1);
    }
    d.inputFindings = checkInputs(gl_, scene_, *camera_, *accel_,
                                  probes_[0].hasTables ? &probes_[0].tables : nullptr,
                                  o_.raster, warnings_);

    baseline_ = score(Hypothesis{"reference", "", {}, false});
    d.errorBefore = baseline_.error;
    d.errorWorst = baseline_.worst;
    d.coverageShare = defaultCoverageShare();
    for (const ProbeState &ps : probes_) {
        if (ps.failure.referencePixels == 0)
            throw InputError(ps.probe.name, "cannot judge: the reference sees no surface "
                                            "on this probe (is the camera on the scene?)");
        if (ps.failure.nonFinite || ps.failure.coverage) {
            ProbeFailure f = ps.failure;
            f.probe = ps.probe.name;
            d.failures.push_back(f);
        }
    }
    std::vector<Finding> missing = missingEmission();

    std::vector<std::pair<Hypothesis, HypothesisScore>> scored;
    // Hypotheses explain a measured error; pixels that fail outright (NaN, coverage) are
    // reported as such and no switch of the reference can produce them.
    if (d.errorWorst > d.budget) {
        for (const Hypothesis &h : singles) {
            scored.push_back({h, score(h)});
            progress.advance(1);
        }
        // Continuous forms. exposure: closed form; output power and alpha: 1-D searches.
        {
            Hypothesis h{"exposure-scale", "", {}, false};
            h.m.exposure = float(exposureFit());
            std::ostringstream detail;
            detail.precision(3);
            detail << "output = " << h.m.exposure << " x reference";
            h.detail = detail.str();
            scored.push_back({h, score(h)});
        }
        {
            // Golden-section search of p in [0.2, 3] for output = reference^p.
            auto at = [&](double p) {
                Hypothesis h{"output-gamma", "", {}, false};
                h.m.outputPower = float(p);
                return std::make_pair(h, score(h));
            };
            double a = 0.2, b = 3.0;
            const double g = (std::sqrt(5.0) - 1) / 2;
            double c = b - g * (b - a), e = a + g * (b - a);
            auto fc = at(c), fe = at(e);
            for (int i = 0; i < 24; ++i) {
                if (fc.second.error < fe.second.error) {
                    b = e, e = c, fe = fc, c = b - g * (b - a), fc = at(c);
                } else {
                    a = c, c = e, fc = fe, e = a + g * (b - a), fe = at(e);
                }
            }
            auto best = fc.second.error < fe.second.error ? fc : fe;
            std::ostringstream detail;
            detail.precision(3);
            detail << "output = reference^" << best.first.m.outputPower;
            best.first.detail = detail.str();
            scored.push_back(best);
        }
        progress.advance(20);
        if (applicable(M::RoughnessNotSquared, reading_)) {
            std::pair<Hypothesis, HypothesisScore> best;
            best.second.error = std::numeric_limits<double>::infinity();
            for (float p : kAlphaPowers) {
                Hypothesis h{"effective-alpha", "", {}, true};
                h.m.alphaPower = p;
                std::ostringstream detail;
                detail << "alpha = roughness^" << p << " in D";
                h.detail = detail.str();
                HypothesisScore s = score(h);
                if (s.error < best.second.error) best = {h, s};
            }
            scored.push_back(best);
        }
        progress.advance(10);
        std::stable_sort(scored.begin(), scored.end(), [](const auto &a, const auto &b) {
            return a.second.error < b.second.error;
        });

        // A continuous fit is a finding only where no discrete entry already explains as
        // much (alpha = r^1 is roughness-not-squared; output^(1/2.2) is double-gamma).
        double bestDiscrete = d.errorBefore;
        for (const auto &hs : scored)
            if (hs.first.id != "exposure-scale" && hs.first.id != "output-gamma" &&
                hs.first.id != "effective-alpha")
                bestDiscrete = std::min(bestDiscrete, hs.second.error);
        std::vector<std::pair<Hypothesis, HypothesisScore>> candidates;
        std::vector<std::string> seen;
        for (const auto &hs : scored) {
            const bool fit = hs.first.id == "exposure-scale" ||
                             hs.first.id == "output-gamma" ||
                             hs.first.id == "effective-alpha";
            if (fit && hs.second.error > 0.7 * bestDiscrete) continue;
            if (std::find(seen.begin(), seen.end(), hs.first.id) != seen.end()) continue;
            seen.push_back(hs.first.id);
            candidates.push_back(hs);
        }
        // The cache ranks; what is reported is shaded afresh (a cached half float must
        // never change a figure, docs/VERDICTS.md): the hypotheses the ranking and the
        // findings can show are re-scored exactly and re-sorted.
        // Every entry the cached order could have put among the first n (within the half
        // floats' precision of the n-th) is re-scored; entries that change nothing are
        // left out; ties are broken by id, so the list does not depend on the cache.
        auto exactly = [&](auto &list, size_t n, auto hypothesisOf) {
            if (list.empty()) return;
            const double cut = list[std::min(n, list.size()) - 1].second.error * 1.01 + 1e-4;
            size_t m = 0;
            while (m < list.size() && (m < n || list[m].second.error <= cut)) ++m;
            list.resize(m);
            for (auto &entry : list) {
                const std::string id = entry.second.id, detail = entry.second.detail;
                entry.second = scoreExact(hypothesisOf(entry));
                entry.second.id = id;
                entry.second.detail = detail;
            }
            list.erase(std::remove_if(list.begin(), list.end(),
                                      [&](const auto &e) {
                                          return std::abs(e.second.error - d.errorBefore) <=
                                                 1e-6 * d.errorBefore;
                                      }),
                       list.end());
            std::stable_sort(list.begin(), list.end(), [](const auto &a, const auto &b) {
                if (a.second.error != b.second.error) return a.second.error < b.second.error;
                if (a.second.id != b.second.id) return a.second.id < b.second.id;
                return a.second.detail < b.second.detail;
            });
        };
        exactly(candidates, kRankingShown, [](const auto &c) { return c.first; });

        // Pairs among the five best singles, when the best single leaves a real error.
        std::vector<std::pair<std::pair<Hypothesis, Hypothesis>, HypothesisScore>> pairs;
        if (!candidates.empty() && candidates[0].second.error > o_.budget) {
            const size_t n = std::min<size_t>(5, candidates.size());
            for (size_t i = 0; i < n; ++i)
                for (size_t j = i + 1; j < n; ++j) {
                    const Hypothesis &a = candidates[i].first, &b = candidates[j].first;
                    Hypothesis h{a.id + " + " + b.id, "", merged(a.m, b.m),
                                 a.rerender || b.rerender};
                    pairs.push_back({{a, b}, score(h)});
                }
            std::stable_sort(pairs.begin(), pairs.end(),
                             [](const auto &x, const auto &y) {
                                 return x.second.error < y.second.error;
                             });
            exactly(pairs, kPairsShown, [](const auto &p) {
                const Hypothesis &a = p.first.first, &b = p.first.second;
                return Hypothesis{a.id + " + " + b.id, "", merged(a.m, b.m),
                                  a.rerender || b.rerender};
            });
        }
        progress.advance(10);

        for (size_t i = 0; i < std::min(kRankingShown, candidates.size()); ++i)
            d.ranking.push_back(candidates[i].second);
        for (size_t i = 0; i < std::min(kPairsShown, pairs.size()); ++i) {
            HypothesisScore s = pairs[i].second;
            s.id = pairs[i].first.first.id + " + " + pairs[i].first.second.id;
            d.ranking.push_back(s);
        }
        std::stable_sort(d.ranking.begin(), d.ranking.end(),
                         [](const auto &a, const auto &b) { return a.error < b.error; });

        const double explained = d.errorBefore * (1.0 - kExplainedShare);
        Mistakes best;
        const bool pairWins = !pairs.empty() &&
                              pairs[0].second.error < 0.5 * candidates[0].second.error &&
                              pairs[0].second.error < explained;
        std::vector<std::string> reported;
        if (pairWins) {
            const auto &p = pairs[0];
            best = merged(p.first.first.m, p.first.second.m);
            const HypothesisScore exact = scoreExact(Hypothesis{
                "pair", "", best, p.first.first.rerender || p.first.second.rerender});
            const std::string where = whereErrorLives(Mistakes{});
            for (const Hypothesis *h : {&p.first.first, &p.first.second}) {
                const Hypothesis &other =
                    h == &p.first.first ? p.first.second : p.first.first;
                Finding f = makeFinding(*h, exact, d.errorBefore,
                                        evidence(*h, exact) + " " + where, baseline_,
                                        probes_);
                f.detail += std::string(f.detail.empty() ? "" : "; ") + "together with " +
                            other.id + " (neither alone explains the image)";
                d.findings.push_back(f);
                reported.push_back(h->id);
            }
        }
        for (const auto &c : candidates) {
            if (d.findings.size() >= 5) break;
            if (c.second.error > explained) break;
            if (std::find(reported.begin(), reported.end(), c.first.id) != reported.end())
                continue;
            if (d.findings.empty()) best = c.first.m;
            const HypothesisScore exact = scoreExact(c.first);
            std::string ev = evidence(c.first, exact);
            if (d.findings.empty()) {
                const std::string where = whereErrorLives(Mistakes{});
                if (!where.empty()) ev += " " + where;
            }
            d.findings.push_back(
                makeFinding(c.first, exact, d.errorBefore, ev, baseline_, probes_));
            reported.push_back(c.first.id);
        }
        if (!d.findings.empty()) {
            const std::string stereo = stereoEvidence(best, d.findings[0].id);
            if (!stereo.empty()) d.findings[0].evidence += " " + stereo;
        }
        d.hypotheses = int(scored.size() + pairs.size()) + 1;
        addImages(d, best);
    } else {
        d.hypotheses = 1;
        addImages(d, Mistakes{});
    }

    PrecomputeShaders shaders{o_.irradianceShader, o_.prefilterShader, o_.brdfLutShader};
    if (shaders.any()) {
        IblOptions io;
        io.quiet = true;
        io.warnings = &warnings_;
        const IblTables reference =
            probes_[0].hasTables ? probes_[0].tables
                                 : buildIblTables(scene_.environment, scene_.profile, io);
        for (Finding &f : diagnosePrecompute(gl_, scene_.environment, scene_.profile,
                                             shaders, reference, warnings_)
                              .findings)
            d.findings.push_back(f);
    }
    d.findings.insert(d.findings.begin(), missing.begin(), missing.end());
    for (Finding &f : unusedInputs()) d.findings.push_back(f);
    progress.done();
    d.cachedRenders = cached_;
    d.computedRenders = computed_;
    d.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return d;
}

}  // namespace

bool Diagnosis::failsOutright() const {
    for (const ProbeFailure &f : failures)
        if (f.nonFinite > 0 || double(f.coverage) > coverageShare * double(f.referencePixels))
            return true;
    return false;
}

double defaultBudget(TextureFormat format) {
    return format == TextureFormat::Native ? 1e-2 : 5e-3;
}

Diagnosis diagnose(const GlContext &gl, const Scene &scene,
                   const DiagnoseOptions &options, Warnings &warnings) {
    DiagnoseOptions o = options;
    if (!(o.budget > 0)) o.budget = defaultBudget(o.raster.textureFormat);
    Engine engine(gl, scene, o, warnings);
    return engine.run();
}

}  // namespace plumb
