#include "diagnose/hypothesis_renders.h"

#include <tbb/parallel_for.h>

#include <atomic>
#include <cstring>
#include <limits>
#include <sstream>

#include "accel/embree_scene.h"
#include "diagnose/hypotheses.h"
#include "diagnose/hypothesis_shading.h"
#include "env/ibl_tables.h"

namespace plumb::diagnose_detail {

// Bump when a hypothesis render's definition changes: old cache files then miss.
constexpr int kDiagnoseCacheVersion = 3;

HypothesisRenderer::HypothesisRenderer(const Scene &scene, const Camera &camera,
                                       const EmbreeScene &accel, const RenderOptions &options,
                                       int k, HypothesisCache cache)
    : scene_(scene),
      camera_(camera),
      accel_(accel),
      options_(options),
      cache_(std::move(cache)),
      w_(camera.width()),
      h_(camera.height()),
      k_(k) {
    traceSubsamples();
    const RenderOptions &ro = options_;
    std::ostringstream key;
    key << "plumb-diagnose v" << kDiagnoseCacheVersion << " build=" << hypothesisBuildStamp()
        << " scene=" << std::hex << hashSceneContent(scene_) << std::dec << " size=" << w_ << "x"
        << h_ << " k=" << k_ << " model=" << shadingModelName(ro.model)
        << " inputs=" << ro.inputs.punctualLights << ro.inputs.diffuseIBL << ro.inputs.specularIBL
        << ro.inputs.emission << ro.inputs.baseColorTexture << ro.inputs.metallicRoughnessTexture
        << ro.inputs.normalTexture << ro.inputs.occlusionTexture << ro.inputs.emissiveTexture
        << " ibl=" << kIblTablesVersion;
    keyBase_ = key.str();

    if (ro.model == ShadingModel::Pbr && ro.inputs.specularIBL) prepareLutKDirect();
}

void HypothesisRenderer::traceSubsamples() {
    const size_t kk = size_t(k_) * k_;
    subs_.resize(size_t(w_) * h_ * kk);
    tbb::parallel_for(0, h_, [&](int y) {
        for (int x = 0; x < w_; ++x)
            forEachSubsample(x, y, k_, [&](glm::vec2 f, int j) {
                const Ray ray = camera_.generateRay(f.x, f.y);
                SubSample &s = subs_[(size_t(y) * w_ + x) * kk + j];
                s.dir = ray.dir;
                s.surface = accel_.intersect(ray.origin, ray.dir, ray.tmin,
                                             std::numeric_limits<float>::infinity(), s.hit);
                if (s.surface) s.p = ray.origin + s.hit.t * ray.dir;
            });
    });
}

// k-direct-under-ibl's (A, B), cached with the renders (as RGB, B = 0).
void HypothesisRenderer::prepareLutKDirect() {
    const int n = 128;
    const std::string key = "plumb-diagnose v" + std::to_string(kDiagnoseCacheVersion) +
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

// From memory, else from the disk cache (half precision, ~1e-3 relative: enough to
// rank), else shaded.
const Image &HypothesisRenderer::render(ProbeState &ps, const Mistakes &m, bool exact) {
    const std::string rk = renderKey(m) + (withEmission_ ? " with-emission" : "");
    auto it = ps.renders.find(rk);
    if (it != ps.renders.end() && it->second.reference) return ps.reference;
    if (it != ps.renders.end() && (it->second.exact || !exact)) return it->second.image;
    // The mask is part of the key: only measured pixels are shaded.
    // The probe by its content, not only its name: a probe whose definition changed
    // (probes.cpp) is another probe.
    if (ps.contentHash.empty()) {
        std::ostringstream h;
        h << std::hex << hashSceneContent(ps.probe.scene);
        ps.contentHash = h.str();
    }
    const std::string key = keyBase_ + " probe=" + ps.probe.name + ":" + ps.contentHash +
                            " stride=" + std::to_string(ps.stride) +
                            " mask=" + std::to_string(ps.mask.count) + " " + rk;
    if (!exact)
        if (auto img = cache_.load(key, ps.test.width, ps.test.height)) {
            ++cached_;
            return ps.renders[rk] = {std::move(*img), false}, ps.renders[rk].image;
        }
    std::optional<Image> img = shadeAll(ps, m);
    if (!img) {  // the reference's shading points: the reference's image, exactly
        ++unchanged_;
        ps.renders[rk] = {Image(), true, true};
        return ps.reference;
    }
    ++computed_;
    if (it == ps.renders.end()) cache_.store(key, *img);
    ps.renders[rk] = {std::move(*img), true};
    return ps.renders[rk].image;
}

void HypothesisRenderer::buildReferencePoints(ProbeState &ps) const {
    if (!ps.refPoints.empty()) return;
    const Scene &s = ps.probe.scene;
    const size_t kk = size_t(k_) * k_;
    ps.refPoints.resize(ps.fullPixel.size() * kk);
    tbb::parallel_for(size_t(0), ps.refPoints.size(), [&](size_t i) {
        const SubSample &sub = subs_[ps.fullPixel[i / kk] * kk + i % kk];
        if (sub.surface) ps.refPoints[i] = makeShadingPoint(s, sub.hit, sub.dir, options_.inputs);
    });
}

namespace {

bool sameBits(const void *a, const void *b, size_t n) {
    return std::memcmp(a, b, n) == 0;
}

// Bit for bit (a NaN equals itself), member by member: the padding is not compared.
bool samePoint(const ShadingPoint &a, const ShadingPoint &b) {
    return sameBits(&a.p, &b.p, sizeof a.p) && sameBits(&a.ng, &b.ng, sizeof a.ng) &&
           sameBits(&a.nInterp, &b.nInterp, sizeof a.nInterp) && sameBits(&a.n, &b.n, sizeof a.n) &&
           sameBits(&a.tangent, &b.tangent, sizeof a.tangent) &&
           sameBits(&a.uv, &b.uv, sizeof a.uv) && a.frontFacing == b.frontFacing &&
           a.instance == b.instance && a.mesh == b.mesh && a.material == b.material &&
           a.objectId == b.objectId && sameBits(&a.baseColor, &b.baseColor, sizeof a.baseColor) &&
           sameBits(&a.alpha, &b.alpha, sizeof a.alpha) &&
           sameBits(&a.metallic, &b.metallic, sizeof a.metallic) &&
           sameBits(&a.perceptualRoughness, &b.perceptualRoughness, sizeof a.perceptualRoughness) &&
           sameBits(&a.occlusion, &b.occlusion, sizeof a.occlusion) &&
           sameBits(&a.emission, &b.emission, sizeof a.emission) &&
           sameBits(&a.specularFactor, &b.specularFactor, sizeof a.specularFactor);
}

}  // namespace

std::optional<Image> HypothesisRenderer::shadeAll(ProbeState &ps, const Mistakes &m) {
    const Scene &s = ps.probe.scene;
    const RenderContext ctx{s, camera_, accel_, nullptr, ps.tables.get()};
    RenderOptions ro = options_;
    if (withEmission_) ro.inputs.emission = ro.inputs.emissiveTexture = true;
    // The shading points: the reference's, or remade where `m` acts on them. A hypothesis
    // that acts on nothing else and remakes every measured point as the reference's (a
    // texture swap where the probe binds neither texture, a channel mix-up without a packed
    // texture) is the reference: the kernels get the same inputs.
    const bool remake = touchesShadingPoint(m) || withEmission_;
    const size_t kk = size_t(k_) * k_;
    buildReferencePoints(ps);
    const std::vector<ShadingPoint> *points = &ps.refPoints;
    if (remake) {
        points_.resize(ps.refPoints.size());
        tbb::parallel_for(size_t(0), points_.size(), [&](size_t i) {
            const SubSample &sub = subs_[ps.fullPixel[i / kk] * kk + i % kk];
            if (sub.surface && ps.mask.on[i / kk])
                points_[i] = makeShadingPoint(s, sub.hit, sub.dir, ro.inputs, &m);
        });
        points = &points_;
        if (!withEmission_ && actsOnlyOnShadingPoints(m)) {
            std::atomic<bool> differs{false};
            tbb::parallel_for(size_t(0), points_.size(), [&](size_t i) {
                if (subs_[ps.fullPixel[i / kk] * kk + i % kk].surface && ps.mask.on[i / kk] &&
                    !samePoint(points_[i], ps.refPoints[i]))
                    differs.store(true, std::memory_order_relaxed);
            });
            if (!differs) return std::nullopt;
        }
    }
    FrameInputs frame = frameInputs(ctx, ro.inputs);
    if (!lutKDirect_.empty()) frame.brdfLutKDirect = &lutKDirect_;
    // view-space-mixed (materials/mistakes.h): the lights brought to view space (GLSL twin in
    // lights.glsl), or the camera taken at the origin (viewDirection, shading_point.glsl).
    const bool viewSpaceLights = m[MistakeId::ViewSpaceMixed] && m.viewSpaceForm == 2;
    const bool cameraAtOrigin = m[MistakeId::ViewSpaceMixed] && m.viewSpaceForm == 1;
    if (viewSpaceLights)
        for (FrameLight &l : frame.lights)
            if (l.type != LightType::Directional)
                l.position = glm::vec3(camera_.view() * glm::vec4(l.position, 1.f));
    const int w = ps.test.width, h = ps.test.height;
    Image img(w, h, 3);
    tbb::parallel_for(0, h, [&](int y) {
        for (int x = 0; x < w; ++x) {
            const size_t i = size_t(y) * w + x;
            if (!ps.mask.on[i]) continue;  // only the measured pixels
            glm::vec3 sum(0.f);
            for (size_t j = 0; j < kk; ++j) {
                const SubSample &sub = subs_[ps.fullPixel[i] * kk + j];
                const ShadingPoint &sp = (*points)[i * kk + j];
                sum += shadeHypothesis(ro.model, frame, sp,
                                       cameraAtOrigin ? glm::normalize(-sp.p) : -sub.dir, m);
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

glm::vec3 outputView(glm::vec3 c, const Mistakes &m, float cap) {
    if (hasOutputMistakes(m)) c = applyOutputMistakes(c, m);
    return glm::min(c, glm::vec3(cap));
}

}  // namespace plumb::diagnose_detail
