#include "integrators/raster_equivalent.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

#include "accel/embree_scene.h"
#include "core/progress.h"
#include "env/ibl_tables.h"
#include "integrators/lights.h"
#include "materials/blinn_phong.h"
#include "materials/half_vector.h"

namespace plumb {

std::string RasterEquivalentIntegrator::toString() const {
    return "raster-equivalent (" + std::string(shadingModelName(model_)) + ", " +
           std::to_string(ssaa_) + "x" + std::to_string(ssaa_) +
           " sub-samples, split-sum IBL on the shared tables, exact punctual lights)";
}

glm::vec3 RasterEquivalentIntegrator::shade(const RenderContext &ctx, const ShadingPoint &sp,
                                            glm::vec3 v, const ShadeInputs &in) {
    const Scene &scene = ctx.scene;
    const SurfaceParams params = surfaceParams(sp);
    const glm::vec3 n = sp.n;
    const float NoV = glm::max(glm::dot(n, v), 0.f);
    glm::vec3 color = sp.emission;
    if (in.punctualLights) {
        for (const Light &light : scene.lights) {
            const LightSample ls = illuminate(light, sp.p);
            const float NoL = glm::max(glm::dot(n, ls.l), 0.f);
            color += evalBrdf(scene.profile, params, n, v, ls.l, LightKind::Punctual) * ls.E * NoL;
        }
    }
    if ((in.diffuseIBL || in.specularIBL) && ctx.tables) {
        const IblTables &t = *ctx.tables;
        const float intensity = scene.environment.intensity;
        const glm::vec3 r = 2.f * glm::dot(n, v) * n - v;  // reflect(-v, n)
        const glm::vec3 irradiance =
            in.diffuseIBL ? t.irradiance.sampleBilinear(n, 0) * intensity : glm::vec3(0.f);
        const glm::vec3 prefiltered =
            in.specularIBL ? t.prefilter.sampleTrilinear(
                                 r, prefilterLod(sp.perceptualRoughness, t.prefilter.levels())) *
                                 intensity
                           : glm::vec3(0.f);
        const glm::vec2 AB = sampleBrdfLut(t.brdfLut, NoV, sp.perceptualRoughness);
        color += iblCompose(scene.profile, params, NoV, irradiance, prefiltered, AB.x, AB.y,
                            sp.occlusion);
    }
    return color;
}

glm::vec3 RasterEquivalentIntegrator::shadeModel(const RenderContext &ctx,
                                                 const ShadingPoint &sp, glm::vec3 v,
                                                 const RenderOptions &o) {
    switch (o.model) {
        case ShadingModel::Unlit:
            return sp.baseColor;
        case ShadingModel::Mirror: {
            // reflect(I, normalize(N_interp)) with I = -v; the source cubemap at level 0.
            const glm::vec3 n = sp.nInterp;
            return ctx.scene.environment.radiance(2.f * glm::dot(n, v) * n - v);
        }
        case ShadingModel::BlinnPhong: {
            // The course's level uses the first point light (docs/CONTRACT.md "Shader contract":
            // lightPosition, lightColor); E = lightColor / d^2.
            const Light *light = firstPointLight(ctx.scene);
            if (!light) return sp.baseColor * o.ambientStrength;
            const LightSample ls = illuminate(*light, sp.p);
            const glm::vec3 h = halfVector(v, ls.l, sp.n);
            return shadeBlinnPhong(sp.baseColor, glm::max(glm::dot(sp.n, ls.l), 0.f),
                                   glm::max(glm::dot(sp.n, h), 0.f), ls.E, o.ambientStrength,
                                   o.specularStrength, o.shininess);
        }
        default:
            return shade(ctx, sp, v, o.inputs);
    }
}

Film RasterEquivalentIntegrator::render(const RenderContext &ctx, const RenderOptions &o,
                                        RenderStats &stats) const {
    const int w = ctx.camera.width(), h = ctx.camera.height(), k = ssaa_;
    Film film(w, h);
    const int beauty = film.addLayer("", {"R", "G", "B", "A"});
    const Crop crop = resolveCrop(o.crop, w, h);
    Progress progress("raster-equivalent", uint64_t(crop.x1 - crop.x0) * (crop.y1 - crop.y0),
                      o.quiet);
    const uint64_t rays0 = ctx.accel.intersectCount();
    std::atomic<uint64_t> nans{0};
    const auto t0 = std::chrono::steady_clock::now();
    forEachPixel(w, h, crop, progress, [&](int x, int y) {
        glm::vec3 sum(0.f);
        float coverage = 0.f;
        int kept = 0;  // sub-samples whose value is finite (NaN/Inf ones are counted, dropped)
        for (int b = 0; b < k; ++b)
            for (int a = 0; a < k; ++a) {
                const glm::vec2 f = subsampleCentre(x, y, a, b, k);
                const Ray ray = ctx.camera.generateRay(f.x, f.y);
                Hit hit;
                const bool surface = ctx.accel.intersect(
                    ray.origin, ray.dir, ray.tmin, std::numeric_limits<float>::infinity(), hit);
                const glm::vec3 c =
                    surface ? shadeModel(ctx, makeShadingPoint(ctx.scene, hit, ray.dir, o.inputs),
                                         -ray.dir, o)
                            : ctx.scene.environment.radiance(ray.dir);  // the skybox
                if (!std::isfinite(c.x + c.y + c.z)) {
                    // docs/CODE_STYLE.md 7: never written.
                    nans.fetch_add(1, std::memory_order_relaxed);
                    continue;
                }
                sum += c;
                coverage += surface ? 1.f : 0.f;
                ++kept;
            }
        float *p = film.pixel(beauty, x, y);
        const float inv = kept > 0 ? 1.f / float(kept) : 0.f;  // the mean over kept sub-samples
        p[0] = sum.x * inv;
        p[1] = sum.y * inv;
        p[2] = sum.z * inv;
        p[3] = coverage * inv;
    });
    progress.done();
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stats.cameraSamples = uint64_t(crop.x1 - crop.x0) * (crop.y1 - crop.y0) * k * k;
    stats.rays = ctx.accel.intersectCount() - rays0;
    stats.nanSamples = nans.load();
    return film;
}

}  // namespace plumb
