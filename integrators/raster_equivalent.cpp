#include "integrators/raster_equivalent.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

#include "accel/embree_scene.h"
#include "core/progress.h"

namespace plumb {

std::string RasterEquivalentIntegrator::toString() const {
    const char *what = model_ == ShadingModel::Pbr
                           ? "split-sum IBL on the shared tables, exact punctual lights"
                       : model_ == ShadingModel::BlinnPhong ? "Blinn-Phong, the first point light"
                       : model_ == ShadingModel::Mirror     ? "the environment at level 0"
                                                            : "the base colour";
    return "raster-equivalent (" + std::string(shadingModelName(model_)) + ", " +
           std::to_string(ssaa_) + "x" + std::to_string(ssaa_) + " sub-samples, " + what + ")";
}

Film RasterEquivalentIntegrator::render(const RenderContext &ctx, const RenderOptions &o,
                                        RenderStats &stats) const {
    const int w = ctx.camera.width(), h = ctx.camera.height(), k = ssaa_;
    Film film(w, h);
    const int beauty = film.addLayer("", {"R", "G", "B", "A"});
    const Crop crop = resolveCrop(o.crop, w, h);
    Progress progress("raster-equivalent", uint64_t(crop.x1 - crop.x0) * (crop.y1 - crop.y0),
                      o.quiet);
    const FrameInputs frame = frameInputs(ctx, o.inputs);
    const uint64_t rays0 = ctx.accel.intersectCount();
    std::atomic<uint64_t> nans{0};
    const auto t0 = std::chrono::steady_clock::now();
    forEachPixel(w, h, crop, progress, [&](int x, int y) {
        glm::vec3 sum(0.f);
        float coverage = 0.f;
        int kept = 0;  // sub-samples whose value is finite (NaN/Inf ones are counted, dropped)
        forEachSubsample(x, y, k, [&](glm::vec2 f) {
            const Ray ray = ctx.camera.generateRay(f.x, f.y);
            Hit hit;
            const bool surface = ctx.accel.intersect(ray.origin, ray.dir, ray.tmin,
                                                     std::numeric_limits<float>::infinity(), hit);
            const glm::vec3 c =
                surface
                    ? shadeProgram(o.model, frame,
                                   makeShadingPoint(ctx.scene, hit, ray.dir, o.inputs), -ray.dir)
                    : frame.skybox(ray.dir);
            if (!std::isfinite(c.x + c.y + c.z)) {
                // docs/CODE_STYLE.md 7: never written.
                nans.fetch_add(1, std::memory_order_relaxed);
                return;
            }
            sum += c;
            coverage += surface ? 1.f : 0.f;
            ++kept;
        });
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
