#include "integrators/aov.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>

#include "accel/embree_scene.h"
#include "core/progress.h"
#include "env/ibl_tables.h"
#include "materials/environment_lookup.h"
#include "materials/half_vector.h"
#include "materials/lights.h"

namespace plumb {

Film AovIntegrator::render(const RenderContext &ctx, const RenderOptions &o,
                           RenderStats &stats) const {
    const Scene &scene = ctx.scene;
    const int w = ctx.camera.width(), h = ctx.camera.height();
    const bool gltf = scene.profile == Profile::Gltf;
    // Every input: the layers show the scene's first light and its tables whatever a
    // program reads.
    const FrameInputs frame = frameInputs(ctx, ShadeInputs());
    Film film(w, h);
    const int beauty = film.addLayer("", {"R", "G", "B", "A"});
    const int N = film.addLayer("N", {"X", "Y", "Z"});
    const int Ng = film.addLayer("Ng", {"X", "Y", "Z"});
    const int T = film.addLayer("T", {"X", "Y", "Z", "W"});
    const int uv = film.addLayer("uv", {"U", "V"});
    const int base = film.addLayer("baseColor", {"R", "G", "B"});
    const int metallic = film.addLayer("metallic", {"Y"});
    const int roughness = film.addLayer("roughness", {"Y"});
    const int occlusion = film.addLayer("occlusion", {"Y"});
    const int depth = film.addLayer("depth", {"Z"});
    const int objectId = film.addLayer("objectId", {"Y"});
    const int materialId = film.addLayer("materialId", {"Y"});
    const int frontFacing = film.addLayer("frontFacing", {"Y"});
    const int D = film.addLayer("brdf.D", {"Y"});
    const int GV = film.addLayer(gltf ? "brdf.V" : "brdf.G", {"Y"});
    const int F = film.addLayer("brdf.F", {"R", "G", "B"});
    const int kD = film.addLayer("brdf.kD", {"R", "G", "B"});
    const int irr = film.addLayer("ibl.irradiance", {"R", "G", "B"});
    const int pre = film.addLayer("ibl.prefiltered", {"R", "G", "B"});
    const int dfg = film.addLayer("ibl.dfg", {"A", "B"});
    const int lod = film.addLayer("ibl.lod", {"Y"});

    // NaN is frontFacing's defined value where there is no surface (the background, and
    // pixels outside a crop), set here since put() never writes a non-finite value.
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            *film.pixel(frontFacing, x, y) = std::numeric_limits<float>::quiet_NaN();

    const Crop crop = resolveCrop(o.crop, w, h);
    Progress progress("aov", uint64_t(crop.x1 - crop.x0) * (crop.y1 - crop.y0), o.quiet);
    const auto t0 = std::chrono::steady_clock::now();
    // Non-finite values (a NaN texel, say) are counted and written as 0, never as NaN
    // (docs/CODE_STYLE.md 7); depth's +inf on the background is the layer's defined value.
    std::atomic<uint64_t> nans{0};
    auto put = [&](int layer, int x, int y, std::initializer_list<float> values) {
        float *p = film.pixel(layer, x, y);
        for (float v : values) {
            if (!std::isfinite(v) && layer != depth) {
                nans.fetch_add(1, std::memory_order_relaxed);
                v = 0.f;
            }
            *p++ = v;
        }
    };
    const float inf = std::numeric_limits<float>::infinity();
    forEachPixel(w, h, crop, progress, [&](int x, int y) {
        const Ray ray = ctx.camera.generateRay(float(x) + 0.5f, float(y) + 0.5f);
        Hit hit;
        if (!ctx.accel.intersect(ray.origin, ray.dir, ray.tmin, inf, hit)) {
            put(depth, x, y, {inf});
            put(objectId, x, y, {-1.f});
            put(materialId, x, y, {-1.f});
            return;  // frontFacing stays NaN
        }
        const ShadingPoint sp = makeShadingPoint(scene, hit, ray.dir, o.inputs);
        const glm::vec3 v = -ray.dir, n = sp.n;
        const glm::vec3 unlit = shadeUnlitTexture(sp);  // the unlit-texture level's colour
        put(beauty, x, y, {unlit.r, unlit.g, unlit.b, 1.f});
        put(N, x, y, {n.x, n.y, n.z});
        put(Ng, x, y, {sp.ng.x, sp.ng.y, sp.ng.z});
        put(T, x, y, {sp.tangent.x, sp.tangent.y, sp.tangent.z, sp.tangent.w});
        put(uv, x, y, {sp.uv.x, sp.uv.y});
        put(base, x, y, {sp.baseColor.r, sp.baseColor.g, sp.baseColor.b});
        put(metallic, x, y, {sp.metallic});
        put(roughness, x, y, {sp.perceptualRoughness});
        put(occlusion, x, y, {sp.occlusion});
        put(depth, x, y, {ctx.camera.viewDepth(sp.p)});
        put(objectId, x, y, {float(sp.objectId)});
        put(materialId, x, y, {float(sp.material)});
        put(frontFacing, x, y, {sp.frontFacing ? 1.f : 0.f});
        const SurfaceParams params = surfaceParams(sp);
        const float NoV = glm::max(glm::dot(n, v), 0.f);
        if (!frame.lights.empty()) {
            const LightSample ls = illuminate(frame.lights[0], sp.p);
            const glm::vec3 hv = halfVector(v, ls.l, n);
            const BrdfTerms t =
                evalBrdfTerms(scene.profile, params, NoV, glm::max(glm::dot(n, ls.l), 0.f),
                              glm::max(glm::dot(n, hv), 0.f), glm::max(glm::dot(v, hv), 0.f),
                              LightKind::Punctual);
            put(D, x, y, {t.D});
            put(GV, x, y, {gltf ? t.V : t.G});
            put(F, x, y, {t.F.r, t.F.g, t.F.b});
            put(kD, x, y, {t.kD.r, t.kD.g, t.kD.b});
        }
        if (ctx.tables) {
            const glm::vec3 r = reflectView(v, n);
            const float l = sp.perceptualRoughness * frame.prefilterMaxLod;
            const glm::vec3 e = frame.irradiance(n);
            const glm::vec3 p = frame.prefiltered(r, l);
            const glm::vec2 ab = frame.brdfLut(NoV, sp.perceptualRoughness);
            put(irr, x, y, {e.r, e.g, e.b});
            put(pre, x, y, {p.r, p.g, p.b});
            put(dfg, x, y, {ab.x, ab.y});
            put(lod, x, y, {l});
        }
    });
    progress.done();
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stats.cameraSamples = uint64_t(crop.x1 - crop.x0) * (crop.y1 - crop.y0);
    stats.rays = stats.cameraSamples;
    stats.nanSamples = nans.load();
    return film;
}

}  // namespace plumb
