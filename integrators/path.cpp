#include "integrators/path.h"

#include <chrono>
#include <cmath>
#include <limits>

#include "accel/embree_scene.h"
#include "core/progress.h"
#include "core/rng.h"
#include "env/env_sampling.h"
#include "materials/brdf.h"
#include "materials/lights.h"
#include "materials/sampling.h"

namespace plumb {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();

float maxComponent(glm::vec3 v) {
    return std::max(v.x, std::max(v.y, v.z));
}

// The path tracer computes occlusion itself and never reads ShadingPoint::occlusion: skip
// that texture's lookup (one of five bilinear reads per hit).
ShadeInputs pathInputs() {
    ShadeInputs in;
    in.occlusionTexture = false;
    return in;
}
const ShadeInputs kPathInputs = pathInputs();
}  // namespace

std::string PathIntegrator::toString() const {
    return "path (" + std::to_string(spp_) + " spp, max depth " + std::to_string(maxDepth_) +
           ", NEE + MIS, Russian roulette after 3 bounces)";
}

glm::vec3 PathIntegrator::Li(const RenderContext &ctx, const FrameInputs &frame,
                             const Ray &cameraRay, Rng &rng, bool &hitGeometry) const {
    const Scene &scene = ctx.scene;
    const Profile profile = scene.profile;
    glm::vec3 L(0.f), beta(1.f);
    glm::vec3 o = cameraRay.origin, d = cameraRay.dir;
    float tmin = cameraRay.tmin;
    bool deltaBounce = false;  // the last bounce sampled a mirror's delta lobe
    float prevBrdfPdf = 0.f;   // the density of the last BRDF-sampled direction
    hitGeometry = false;

    for (int depth = 0;; ++depth) {
        // 1. Find the next surface; on a miss, add the environment (MIS-weighted against
        //    environment sampling unless the direction came from the camera or a delta lobe).
        Hit hit;
        if (!ctx.accel.intersect(o, d, tmin, kInf, hit)) {
            const glm::vec3 Le = scene.environment.radiance(d);
            float w = 1.f;
            if (depth > 0 && !deltaBounce && ctx.envSampler)
                w = powerHeuristic(prevBrdfPdf, ctx.envSampler->pdf(d));
            L += beta * Le * w;
            break;
        }
        if (depth == 0) hitGeometry = true;
        const ShadingPoint sp = makeShadingPoint(scene, hit, d, kPathInputs);

        // 2. Emission (emissive surfaces are found by BRDF sampling only: weight 1).
        L += beta * sp.emission;
        if (depth >= maxDepth_) break;

        const glm::vec3 v = -d, n = sp.n;
        const SurfaceParams params = surfaceParams(sp);
        const glm::vec3 origin = offsetRayOrigin(sp.p, sp.ng);

        // 3. Punctual lights: delta distributions, sampled explicitly, shadow-tested.
        for (const FrameLight &light : frame.lights) {
            const LightSample ls = illuminate(light, sp.p);
            const float NoL = glm::dot(n, ls.l);
            if (NoL <= 0.f || glm::dot(ls.l, sp.ng) <= 0.f || ls.E == glm::vec3(0.f)) continue;
            const float tmax = std::isinf(ls.distance) ? kInf : ls.distance * (1.f - 1e-4f);
            if (ctx.accel.occluded(origin, ls.l, 0.f, tmax)) continue;
            L += beta * evalBrdf(profile, params, n, v, ls.l, LightKind::Punctual) * ls.E * NoL;
        }

        // 4. The environment, sampled by its importance, MIS-weighted against the BRDF.
        if (ctx.envSampler) {
            const glm::vec2 u(rng.uniform(), rng.uniform());
            const EnvSample es = ctx.envSampler->sample(u);
            const float NoL = glm::dot(n, es.dir);
            if (es.pdf > 0.f && NoL > 0.f && glm::dot(es.dir, sp.ng) > 0.f &&
                !ctx.accel.occluded(origin, es.dir, 0.f, kInf)) {
                const glm::vec3 f = evalBrdf(profile, params, n, v, es.dir, LightKind::Environment);
                const float w = powerHeuristic(es.pdf, pdfBrdf(profile, params, n, v, es.dir));
                L += beta * f * scene.environment.radiance(es.dir) * NoL * w / es.pdf;
            }
        }

        // 5. Continue the path by sampling the BRDF.
        const float uLobe = rng.uniform();
        const glm::vec2 u(rng.uniform(), rng.uniform());
        const BrdfSample bs = sampleBrdf(profile, params, n, v, uLobe, u);
        if (!bs.valid() || glm::dot(bs.l, sp.ng) <= 0.f) break;  // into the surface: f = 0
        if (bs.isDelta) {
            beta *= deltaLobeWeight(profile, params, glm::max(glm::dot(n, v), 0.f)) / bs.pdf;
        } else {
            const float NoL = glm::dot(n, bs.l);
            beta *= evalBrdf(profile, params, n, v, bs.l, LightKind::Environment) * NoL / bs.pdf;
            prevBrdfPdf = bs.pdf;
        }
        deltaBounce = bs.isDelta;

        // 6. Russian roulette (Arvo and Kirk 1990) after three bounces.
        if (depth >= 3) {
            const float q = std::max(0.05f, 1.f - maxComponent(beta));
            if (rng.uniform() < q) break;
            beta /= 1.f - q;
        }
        if (beta == glm::vec3(0.f)) break;
        o = origin;
        d = bs.l;
        tmin = 0.f;
    }
    return L;
}

Film PathIntegrator::render(const RenderContext &ctx, const RenderOptions &o,
                            RenderStats &stats) const {
    const int w = ctx.camera.width(), h = ctx.camera.height();
    Film film(w, h);
    const int beauty = film.addLayer("", {"R", "G", "B", "A"});
    const int variance = film.addLayer("variance", {"R", "G", "B"});
    const int sppLayer = film.addLayer("spp", {"Y"});
    const Crop crop = resolveCrop(o.crop, w, h);
    Progress progress("path", uint64_t(crop.x1 - crop.x0) * (crop.y1 - crop.y0), o.quiet);
    std::atomic<uint64_t> nans{0};
    const uint64_t rays0 = ctx.accel.intersectCount() + ctx.accel.occludedCount();
    const auto t0 = std::chrono::steady_clock::now();
    // Stratified jitter: the first m^2 samples fill an m x m grid of strata (m =
    // floor(sqrt(spp))), one jittered sample each; any others are uniform in the pixel.
    const int m = std::max(1, int(std::sqrt(double(spp_))));
    const FrameInputs frame = frameInputs(ctx, ShadeInputs());

    forEachPixel(w, h, crop, progress, [&](int x, int y) {
        const uint64_t pixel = uint64_t(y) * w + x;
        glm::dvec3 mean(0.0), m2(0.0);  // Welford's running mean and sum of squares
        double coverage = 0.0;
        int n = 0;
        for (int s = 0; s < spp_; ++s) {
            Rng rng = Rng::forSample(o.seed, pixel, uint64_t(s));
            float jx = rng.uniform(), jy = rng.uniform();
            if (s < m * m) {
                jx = (float(s % m) + jx) / float(m);
                jy = (float(s / m) + jy) / float(m);
            }
            const Ray ray = ctx.camera.generateRay(float(x) + jx, float(y) + jy);
            bool hitGeometry = false;
            const glm::vec3 L = Li(ctx, frame, ray, rng, hitGeometry);
            if (!std::isfinite(L.x) || !std::isfinite(L.y) || !std::isfinite(L.z)) {
                nans.fetch_add(1, std::memory_order_relaxed);
                continue;
            }
            ++n;
            const glm::dvec3 delta = glm::dvec3(L) - mean;
            mean += delta / double(n);
            m2 += delta * (glm::dvec3(L) - mean);
            coverage += hitGeometry ? 1.0 : 0.0;
        }
        float *b = film.pixel(beauty, x, y);
        float *var = film.pixel(variance, x, y);
        for (int k = 0; k < 3; ++k) {
            b[k] = float(mean[k]);
            // The variance of the pixel mean: the sample variance over n.
            var[k] = n > 1 ? float(m2[k] / double(n - 1) / double(n)) : 0.f;
        }
        b[3] = n > 0 ? float(coverage / n) : 0.f;
        film.pixel(sppLayer, x, y)[0] = float(n);
    });
    progress.done();
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stats.cameraSamples = uint64_t(crop.x1 - crop.x0) * (crop.y1 - crop.y0) * spp_;
    stats.rays = ctx.accel.intersectCount() + ctx.accel.occludedCount() - rays0;
    stats.nanSamples = nans.load();
    return film;
}

}  // namespace plumb
