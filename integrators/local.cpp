#include "integrators/local.h"

#include <chrono>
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

Film LocalIntegrator::render(const RenderContext &ctx, const RenderOptions &o,
                             RenderStats &stats) const {
    const Scene &scene = ctx.scene;
    const Environment &env = scene.environment;
    const Profile profile = scene.profile;
    const int w = ctx.camera.width(), h = ctx.camera.height(), k = ssaa_;
    Film film(w, h);
    const int beauty = film.addLayer("", {"R", "G", "B", "A"});
    const int variance = film.addLayer("variance", {"R", "G", "B"});
    const int sppLayer = film.addLayer("spp", {"Y"});
    const Crop crop = resolveCrop(o.crop, w, h);
    Progress progress("local", uint64_t(crop.x1 - crop.x0) * (crop.y1 - crop.y0), o.quiet);
    std::atomic<uint64_t> nans{0};
    const auto t0 = std::chrono::steady_clock::now();
    const bool useEnv = o.inputs.diffuseIBL || o.inputs.specularIBL;
    const FrameInputs frame = frameInputs(ctx, o.inputs);

    auto finite = [](glm::dvec3 c) { return std::isfinite(c.x + c.y + c.z); };
    forEachPixel(w, h, crop, progress, [&](int x, int y) {
        glm::dvec3 sum(0.0), var(0.0);
        float coverage = 0.f;
        int kept = 0;  // sub-samples whose value is finite (NaN/Inf ones are counted, dropped)
        for (int b = 0; b < k; ++b)
            for (int a = 0; a < k; ++a) {
                const glm::vec2 f = subsampleCentre(x, y, a, b, k);
                const Ray ray = ctx.camera.generateRay(f.x, f.y);
                Hit hit;
                if (!ctx.accel.intersect(ray.origin, ray.dir, ray.tmin,
                                         std::numeric_limits<float>::infinity(), hit)) {
                    const glm::dvec3 background(env.radiance(ray.dir));
                    if (!finite(background)) {
                        nans.fetch_add(1, std::memory_order_relaxed);
                        continue;
                    }
                    sum += background;
                    ++kept;
                    continue;
                }
                const ShadingPoint sp = makeShadingPoint(scene, hit, ray.dir, o.inputs);
                const SurfaceParams params = surfaceParams(sp);
                const glm::vec3 n = sp.n, v = -ray.dir;
                const glm::vec3 direct = shadePbrDirect(frame, sp, v);  // emission + lights
                // The sub-sample's value: emission and lights, the mirror's delta lobe, the
                // environment integral; a non-finite value is counted and dropped, never
                // written (docs/CODE_STYLE.md 7).
                glm::dvec3 sub(direct);
                if (!useEnv) {
                    if (!finite(sub)) {
                        nans.fetch_add(1, std::memory_order_relaxed);
                        continue;
                    }
                    sum += sub;
                    coverage += 1.f;
                    ++kept;
                    continue;
                }
                // f for environment light, restricted to the lobes whose table the program
                // reads: f = kD baseColor / pi (irradianceMap) + F D V (prefilterMap), the
                // split of brdf.h's BrdfTerms.
                auto fEnv = [&](glm::vec3 l) {
                    if (o.inputs.diffuseIBL && o.inputs.specularIBL)
                        return evalBrdf(profile, params, n, v, l, LightKind::Environment);
                    const glm::vec3 hv = halfVector(v, l, n);
                    const BrdfTerms t = evalBrdfTerms(
                        profile, params, glm::max(glm::dot(n, v), 0.f),
                        glm::max(glm::dot(n, l), 0.f), glm::max(glm::dot(n, hv), 0.f),
                        glm::max(glm::dot(v, hv), 0.f), LightKind::Environment);
                    return o.inputs.diffuseIBL ? t.kD * params.baseColor * Fd_Lambert()
                                               : t.F * t.D * t.V;
                };
                // The mirror's delta lobe, exactly.
                const float NoV = glm::max(glm::dot(n, v), 0.f);
                if (isDeltaLobe(params.perceptualRoughness) && o.inputs.specularIBL)
                    sub += glm::dvec3(deltaLobeWeight(profile, params, NoV) *
                                      env.radiance(2.f * glm::dot(n, v) * n - v) * sp.occlusion);
                if (!finite(sub)) {
                    nans.fetch_add(1, std::memory_order_relaxed);
                    continue;
                }
                // The environment integral by MIS: one environment and one BRDF sample per
                // iteration (Veach 1997, ch. 9, multi-sample model, power heuristic).
                const uint64_t stream = (uint64_t(y) * w + x) * uint64_t(k * k) + b * k + a;
                glm::dvec3 mean(0.0), m2(0.0);
                int count = 0;
                for (int s = 0; s < spp_; ++s) {
                    Rng rng = Rng::forSample(o.seed, stream, uint64_t(s));
                    glm::vec3 est(0.f);
                    const EnvSample es = ctx.envSampler->sample({rng.uniform(), rng.uniform()});
                    if (es.pdf > 0.f && glm::dot(n, es.dir) > 0.f) {
                        const glm::vec3 fl = fEnv(es.dir);
                        const float wgt =
                            powerHeuristic(es.pdf, pdfBrdf(profile, params, n, v, es.dir));
                        est += fl * env.radiance(es.dir) * glm::dot(n, es.dir) * wgt / es.pdf;
                    }
                    const float uLobe = rng.uniform();
                    const BrdfSample bs = sampleBrdf(profile, params, n, v, uLobe,
                                                     {rng.uniform(), rng.uniform()});
                    if (bs.valid() && !bs.isDelta) {
                        const glm::vec3 fl = fEnv(bs.l);
                        const float wgt = powerHeuristic(bs.pdf, ctx.envSampler->pdf(bs.l));
                        est += fl * env.radiance(bs.l) * glm::dot(n, bs.l) * wgt / bs.pdf;
                    }
                    est *= sp.occlusion;
                    if (!std::isfinite(est.x + est.y + est.z)) {
                        nans.fetch_add(1, std::memory_order_relaxed);
                        continue;
                    }
                    ++count;
                    const glm::dvec3 delta = glm::dvec3(est) - mean;
                    mean += delta / double(count);
                    m2 += delta * (glm::dvec3(est) - mean);
                }
                if (spp_ > 0 && count == 0) continue;  // every sample NaN/Inf (counted)
                sum += sub + mean;
                if (count > 1) var += m2 / double(count - 1) / double(count);
                coverage += 1.f;
                ++kept;
            }
        // The mean over the kept sub-samples.
        const double inv = kept > 0 ? 1.0 / double(kept) : 0.0;
        float *p = film.pixel(beauty, x, y);
        float *pv = film.pixel(variance, x, y);
        for (int c = 0; c < 3; ++c) {
            p[c] = float(sum[c] * inv);
            pv[c] = float(var[c] * inv * inv);  // the mean of k^2 independent estimates
        }
        p[3] = coverage * float(inv);
        film.pixel(sppLayer, x, y)[0] = float(spp_);
    });
    progress.done();
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stats.cameraSamples = uint64_t(crop.x1 - crop.x0) * (crop.y1 - crop.y0) * k * k;
    stats.nanSamples = nans.load();
    return film;
}

}  // namespace plumb
