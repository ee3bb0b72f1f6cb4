#include "integrators/local.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

#include "accel/embree_scene.h"
#include "core/progress.h"
#include "core/rng.h"
#include "env/env_sampling.h"
#include "integrators/path.h"
#include "materials/half_vector.h"
#include "materials/sampling.h"

namespace plumb {

std::string LocalIntegrator::toString() const {
    return "local (" + std::to_string(ssaa_) + "x" + std::to_string(ssaa_) + " sub-samples, " +
           std::to_string(spp_) + " environment samples each, no occlusion)";
}

namespace {

bool finite(glm::dvec3 c) {
    return std::isfinite(c.x + c.y + c.z);
}

// One pixel's kept sub-samples, summed.
struct PixelSum {
    glm::dvec3 sum{0.0}, var{0.0};
    float coverage = 0.f;
    int kept = 0;  // sub-samples whose value is finite (NaN/Inf ones are counted, dropped)
};

// The environment integral's running mean and M2 (Welford) over its finite samples.
struct EnvEstimate {
    glm::dvec3 mean{0.0}, m2{0.0};
    int count = 0;
};

// f for environment light, restricted to the lobes whose table the program reads:
// f = kD baseColor / pi (irradianceMap) + F D V (prefilterMap), the split of brdf.h's
// BrdfTerms.
glm::vec3 environmentBrdf(Profile profile, const SurfaceParams &params, glm::vec3 n, glm::vec3 v,
                          glm::vec3 l, const ShadeInputs &inputs) {
    if (inputs.diffuseIBL && inputs.specularIBL)
        return evalBrdf(profile, params, n, v, l, LightKind::Environment);
    const glm::vec3 hv = halfVector(v, l, n);
    const BrdfTerms t = evalBrdfTerms(profile, params, glm::max(glm::dot(n, v), 0.f),
                                      glm::max(glm::dot(n, l), 0.f), glm::max(glm::dot(n, hv), 0.f),
                                      glm::max(glm::dot(v, hv), 0.f), LightKind::Environment);
    return inputs.diffuseIBL ? t.kD * params.baseColor * Fd_Lambert() : t.F * t.D * t.V;
}

// The shading of one sub-sample, for one render.
struct SubsampleShader {
    const RenderContext &ctx;
    const RenderOptions &o;
    int spp;
    std::atomic<uint64_t> &nans;
    const FrameInputs &frame;  // the program's lights (pbr-direct's kernel)

    // Adds the value of the sub-sample at film position f (random stream `stream`) to
    // `px`: emission and lights, the mirror's delta lobe, the environment integral; a
    // non-finite value is counted and dropped, never written (docs/CODE_STYLE.md 7).
    void add(glm::vec2 f, uint64_t stream, PixelSum &px) const {
        const Ray ray = ctx.camera.generateRay(f.x, f.y);
        Hit hit;
        if (!ctx.accel.intersect(ray.origin, ray.dir, ray.tmin,
                                 std::numeric_limits<float>::infinity(), hit)) {
            const glm::dvec3 background(ctx.scene.environment.radiance(ray.dir));
            if (!finite(background)) return drop();
            px.sum += background;
            ++px.kept;
            return;
        }
        const ShadingPoint sp = makeShadingPoint(ctx.scene, hit, ray.dir, o.inputs);
        const SurfaceParams params = surfaceParams(sp);
        const glm::vec3 v = -ray.dir;
        glm::dvec3 sub(shadePbrDirect(frame, sp, v));  // emission and the punctual lights
        if (o.inputs.diffuseIBL || o.inputs.specularIBL) {
            if (isDeltaLobe(params.perceptualRoughness) && o.inputs.specularIBL)
                sub += deltaLobe(sp, params, v);
            if (!finite(sub)) return drop();
            const EnvEstimate e = environmentIntegral(sp, params, v, stream);
            if (spp > 0 && e.count == 0) return;  // every sample NaN/Inf (counted)
            px.sum += sub + e.mean;
            if (e.count > 1) px.var += e.m2 / double(e.count - 1) / double(e.count);
        } else {
            if (!finite(sub)) return drop();
            px.sum += sub;
        }
        px.coverage += 1.f;
        ++px.kept;
    }

    void drop() const { nans.fetch_add(1, std::memory_order_relaxed); }

    // The mirror's delta lobe, exactly.
    glm::dvec3 deltaLobe(const ShadingPoint &sp, const SurfaceParams &params, glm::vec3 v) const {
        const glm::vec3 n = sp.n;
        const float NoV = glm::max(glm::dot(n, v), 0.f);
        return glm::dvec3(deltaLobeWeight(ctx.scene.profile, params, NoV) *
                          ctx.scene.environment.radiance(reflectView(v, n)) * sp.occlusion);
    }

    // The environment integral by MIS: one environment and one BRDF sample per iteration
    // (Veach 1997, ch. 9, multi-sample model, power heuristic).
    EnvEstimate environmentIntegral(const ShadingPoint &sp, const SurfaceParams &params,
                                    glm::vec3 v, uint64_t stream) const {
        const Profile profile = ctx.scene.profile;
        const Environment &env = ctx.scene.environment;
        const glm::vec3 n = sp.n;
        EnvEstimate e;
        for (int s = 0; s < spp; ++s) {
            Rng rng = Rng::forSample(o.seed, stream, uint64_t(s));
            glm::vec3 est(0.f);
            const EnvSample es = ctx.envSampler->sample({rng.uniform(), rng.uniform()});
            if (es.pdf > 0.f && glm::dot(n, es.dir) > 0.f) {
                const glm::vec3 fl = environmentBrdf(profile, params, n, v, es.dir, o.inputs);
                const float wgt = powerHeuristic(es.pdf, pdfBrdf(profile, params, n, v, es.dir));
                est += fl * env.radiance(es.dir) * glm::dot(n, es.dir) * wgt / es.pdf;
            }
            const float uLobe = rng.uniform();
            const BrdfSample bs =
                sampleBrdf(profile, params, n, v, uLobe, {rng.uniform(), rng.uniform()});
            if (bs.valid() && !bs.isDelta) {
                const glm::vec3 fl = environmentBrdf(profile, params, n, v, bs.l, o.inputs);
                const float wgt = powerHeuristic(bs.pdf, ctx.envSampler->pdf(bs.l));
                est += fl * env.radiance(bs.l) * glm::dot(n, bs.l) * wgt / bs.pdf;
            }
            est *= sp.occlusion;
            if (!std::isfinite(est.x + est.y + est.z)) {
                drop();
                continue;
            }
            ++e.count;
            const glm::dvec3 delta = glm::dvec3(est) - e.mean;
            e.mean += delta / double(e.count);
            e.m2 += delta * (glm::dvec3(est) - e.mean);
        }
        return e;
    }
};

}  // namespace

Film LocalIntegrator::render(const RenderContext &ctx, const RenderOptions &o,
                             RenderStats &stats) const {
    const int w = ctx.camera.width(), h = ctx.camera.height(), k = ssaa_;
    Film film(w, h);
    const int beauty = film.addLayer("", {"R", "G", "B", "A"});
    const int variance = film.addLayer("variance", {"R", "G", "B"});
    const int sppLayer = film.addLayer("spp", {"Y"});
    const Crop crop = resolveCrop(o.crop, w, h);
    Progress progress("local", uint64_t(crop.x1 - crop.x0) * (crop.y1 - crop.y0), o.quiet);
    std::atomic<uint64_t> nans{0};
    const auto t0 = std::chrono::steady_clock::now();
    const FrameInputs frame = frameInputs(ctx, o.inputs);
    const SubsampleShader shader{ctx, o, spp_, nans, frame};
    forEachPixel(w, h, crop, progress, [&](int x, int y) {
        PixelSum px;
        const uint64_t firstStream = (uint64_t(y) * w + x) * uint64_t(k * k);
        forEachSubsample(x, y, k,
                         [&](glm::vec2 f, int j) { shader.add(f, firstStream + uint64_t(j), px); });
        // The mean over the kept sub-samples.
        const double inv = px.kept > 0 ? 1.0 / double(px.kept) : 0.0;
        float *p = film.pixel(beauty, x, y);
        float *pv = film.pixel(variance, x, y);
        for (int c = 0; c < 3; ++c) {
            p[c] = float(px.sum[c] * inv);
            pv[c] = float(px.var[c] * inv * inv);  // the mean of k^2 independent estimates
        }
        p[3] = px.coverage * float(inv);
        film.pixel(sppLayer, x, y)[0] = float(spp_);
    });
    progress.done();
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stats.cameraSamples = uint64_t(crop.x1 - crop.x0) * (crop.y1 - crop.y0) * k * k;
    stats.nanSamples = nans.load();
    return film;
}

}  // namespace plumb
