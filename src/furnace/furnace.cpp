// plumb furnace: the renders, the radial profiles and their checks (furnace.h).
#include "furnace/furnace.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <glm/gtc/matrix_transform.hpp>
#include <memory>
#include <sstream>

#include "accel/embree_scene.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/warnings.h"
#include "diagnose/precompute_findings.h"
#include "env/env_sampling.h"
#include "integrators/integrator.h"
#include "raster/egl_context.h"
#include "raster/gl_program.h"
#include "raster/gpu_precompute.h"
#include "scene/camera.h"
#include "scene/procedural.h"

namespace plumb::furnace {

namespace {

constexpr float kSphereDistance = 4.f;  // camera on +Z, looking at the unit sphere
constexpr float kYfovDeg = 35.f;
constexpr int kPathGrid = 8;        // path's jitter stood for by an 8 x 8 grid per pixel
constexpr int kWhiteCubeSize = 32;  // the white environment given to the GPU precompute

double secondsSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string pct(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%+.2f%%", 100 * v);
    return buf;
}

// A unit sphere of material m alone in a constant environment of radiance 1.
Scene sphereScene(const FurnaceMaterial &m, Profile profile, int size) {
    Scene scene;
    scene.file = "plumb furnace (" + m.name + ")";
    scene.profile = profile;
    Material mat;
    mat.name = m.name;
    mat.baseColorFactor = glm::vec4(glm::vec3(m.baseColor), 1.f);
    mat.metallicFactor = m.metallic;
    mat.roughnessFactor = m.roughness;
    mat.specularFactor = m.specularFactor;
    scene.materials.push_back(mat);
    Mesh mesh = makeSphere(1.f);
    mesh.name = "sphere";
    mesh.material = 0;
    scene.meshes.push_back(std::move(mesh));
    Instance inst;
    inst.node = "sphere";
    scene.instances.push_back(inst);
    scene.environment.kind = Environment::Kind::Constant;
    scene.environment.constant = glm::vec3(1.f);
    scene.environment.intensity = 1.f;
    scene.width = scene.height = size;
    scene.camera.cameraToWorld = glm::inverse(
        glm::lookAt(glm::vec3(0, 0, kSphereDistance), glm::vec3(0.f), glm::vec3(0, 1, 0)));
    scene.camera.yfov = glm::radians(kYfovDeg);
    scene.camera.source = "plumb furnace";
    return scene;
}

// mu = n.v where the ray through film position (px, py) meets the analytic unit sphere at
// the origin; false when it misses.
bool sphereMu(const Camera &camera, float px, float py, double &mu) {
    const Ray ray = camera.generateRay(px, py);
    const glm::dvec3 o(ray.origin), d(ray.dir);
    const double b = glm::dot(o, d), c = glm::dot(o, o) - 1.0;
    const double disc = b * b - c;
    if (disc <= 0) return false;
    const glm::dvec3 p = o + (-b - std::sqrt(disc)) * d;
    mu = glm::dot(glm::normalize(p), -d);
    return true;
}

// The radial profile of one render against one curve (furnace.h).
CurveCheck judge(const Image &beauty, const Image *variance, const Camera &camera,
                 const Curve &curve, const std::vector<glm::vec2> &offsets, double tolerance,
                 double sigmas) {
    CurveCheck c;
    c.tolerance = tolerance;
    c.sigmas = sigmas;
    const int nBins = int(std::lround((1 - kMinMu) / kBinWidth));
    struct Acc {
        double mu = 0, value = 0, expected = 0, var = 0;
        int n = 0;
    };
    std::vector<Acc> acc(nBins);
    double sumRel = 0;
    for (int y = 0; y < beauty.height; ++y)
        for (int x = 0; x < beauty.width; ++x) {
            const float *p = beauty.at(x, y);
            if (!(p[3] >= 0.999f)) continue;  // silhouette and background
            double expected = 0, muMean = 0, mu = 0;
            bool ok = true;
            for (glm::vec2 s : offsets) {
                ok = sphereMu(camera, float(x) + s.x, float(y) + s.y, mu) && mu >= kMinMu;
                if (!ok) break;
                expected += curve(mu);
                muMean += mu;
            }
            if (!ok) continue;
            expected /= double(offsets.size());
            muMean /= double(offsets.size());
            const double value = (double(p[0]) + p[1] + p[2]) / 3;
            if (!std::isfinite(value)) {
                ++c.nonFinite;
                continue;
            }
            const int b = std::clamp(int((muMean - kMinMu) / kBinWidth), 0, nBins - 1);
            Acc &a = acc[b];
            a.mu += muMean;
            a.value += value;
            a.expected += expected;
            if (variance) {
                const float *v = variance->at(x, y);
                a.var += (double(v[0]) + v[1] + v[2]) / 3;
            }
            ++a.n;
            ++c.pixels;
            sumRel += expected != 0 ? (value - expected) / expected : 0;
        }
    c.pass = c.pixels > 0 && c.nonFinite == 0;
    if (c.pixels == 0) c.note = "no judged pixel: the sphere is not drawn";
    if (c.nonFinite > 0)
        c.note = std::to_string(c.nonFinite) + " judged pixels are NaN or infinite";
    c.meanError = c.pixels ? sumRel / c.pixels : 0;
    for (int b = 0; b < nBins; ++b) {
        const Acc &a = acc[b];
        if (a.n == 0) continue;
        ProfileBin bin;
        bin.muLow = kMinMu + b * kBinWidth;
        bin.muHigh = bin.muLow + kBinWidth;
        bin.mu = a.mu / a.n;
        bin.value = a.value / a.n;
        bin.expected = a.expected / a.n;
        bin.sigma = std::sqrt(a.var) / a.n;
        bin.allowed = tolerance * std::abs(bin.expected) + sigmas * bin.sigma;
        bin.pixels = a.n;
        if (!bin.pass()) c.pass = false;
        if (std::abs(bin.relativeError()) >= std::abs(c.worstError) || c.bins.empty()) {
            c.worstError = bin.relativeError();
            c.worstMu = bin.mu;
        }
        c.bins.push_back(bin);
    }
    return c;
}

std::vector<glm::vec2> glOffsets(int k) {
    std::vector<glm::vec2> o;
    forEachSubsample(0, 0, k, [&](glm::vec2 f) { o.push_back(f); });
    return o;
}

std::vector<glm::vec2> pathOffsets() {
    return glOffsets(kPathGrid);
}

const Image &layer(const std::vector<ExrLayer> &layers, const std::string &name) {
    for (const ExrLayer &l : layers)
        if (l.name == name) return l.image;
    PLUMB_CHECK(false, "render without layer '" + name + "'");
    return layers[0].image;
}

// Which tables a failing user curve depends on, for naming its cause: the irradiance for
// a diffuse lobe, the prefilter and the LUT for a specular one.
bool dependsOn(const FurnaceMaterial &m, const std::string &table) {
    const bool diffuse = m.metallic<1, specular = m.specularFactor> 0;
    if (table == "irradiance") return diffuse;
    return specular;
}

}  // namespace

std::vector<FurnaceMaterial> furnaceMaterials() {
    std::vector<FurnaceMaterial> m;
    for (float r : {0.f, 0.25f, 0.5f, 0.75f, 1.f}) {
        char name[32], label[64];
        std::snprintf(name, sizeof name, "metal-r%.2f", r);
        std::snprintf(label, sizeof label, "F0 = 1 metal, roughness %.2f", r);
        m.push_back({name, label, 1.f, 1.f, r, 1.f});
    }
    m.push_back(
        {"dielectric-r0.50", "white dielectric (F0 0.04), roughness 0.50", 1.f, 0.f, 0.5f, 1.f});
    m.push_back({"lambert", "white Lambertian (specularFactor 0)", 1.f, 0.f, 1.f, 0.f});
    return m;
}

std::string CurveCheck::toString(const std::string &material) const {
    std::ostringstream s;
    char buf[256];
    std::snprintf(buf, sizeof buf, "%-17s %-9s %-9s ", material.c_str(), renderer.c_str(),
                  curve.c_str());
    s << buf;
    if (!judged) {
        s << "n/a   " << note;
        return s.str();
    }
    s << (pass ? "PASS  " : "FAIL  ");
    if (pixels == 0 || nonFinite > 0) {
        s << note;
        return s.str();
    }
    std::snprintf(buf, sizeof buf,
                  "worst bin mu %.2f: %s, mean %s over %d pixels (tolerance %.1f%%", worstMu,
                  pct(worstError).c_str(), pct(meanError).c_str(), pixels, 100 * tolerance);
    s << buf;
    if (sigmas > 0) s << " + " << sigmas << " sigma";
    s << ")";
    if (!causes.empty()) {
        s << "; named:";
        for (const std::string &id : causes) s << " " << id;
    }
    return s.str();
}

FurnaceResult runFurnace(const FurnaceOptions &o) {
    const auto start = std::chrono::steady_clock::now();
    FurnaceResult r;
    r.options = o;
    Warnings warnings;
    const std::vector<FurnaceMaterial> materials = furnaceMaterials();
    const bool user = o.hasUserProgram() || o.hasUserPrecompute();
    const int renderers = 2 + (user ? 1 : 0);
    Progress progress("furnace", uint64_t(materials.size() * renderers + 3), o.quiet);

    // 1. The GL context first: without one nothing else is worth computing.
    GlContext context;
    r.gl = context.description();

    // The user's program is compiled once here, to know whether it reads specularFactor
    // (the Lambertian is specularFactor 0: a program that ignores the knob cannot show it).
    if (o.hasUserProgram()) {
        GlProgram program(o.vert, o.frag);
        program.setBindings(o.bindings);
        r.userReadsSpecularFactor = program.reads("specularFactor");
        r.userProgram = program.name();
    }

    // 2. The expected curves (independent quadrature).
    auto t0 = std::chrono::steady_clock::now();
    std::vector<ExpectedCurves> curves = expectedCurves(o.profile, materials, o.lutSize);
    r.quadratureSeconds = secondsSince(t0);
    progress.advance();

    // 3. The CPU tables of the white environment (what every GL render is given: exactly
    //    1, Kind::Constant), the reference GPU precompute against them, and the user's
    //    precompute shaders. The GPU side gets the white environment as a renderer has it, a
    //    kWhiteCubeSize^2 cube of ones (a 1x1 cube would make a texel-sum convolution's
    //    quadrature itself the test: its sum of L cos d omega over six texels is 4 to 6,
    //    not pi, without the division by the weights).
    Environment white;
    white.kind = Environment::Kind::Constant;
    white.constant = glm::vec3(1.f);
    Environment whiteCube;
    {
        std::array<Image, 6> faces;
        for (Image &f : faces) f = Image(kWhiteCubeSize, kWhiteCubeSize, 3, 1.f);
        whiteCube.kind = Environment::Kind::Cubemap;
        whiteCube.cubemap = std::make_shared<const Cubemap>(std::move(faces));
        whiteCube.sources = {"white cube"};
    }
    IblOptions io;
    io.quiet = true;
    io.brdfLutSize = o.lutSize;
    io.warnings = &warnings;
    const IblTables cpu = buildIblTables(white, o.profile, io);
    t0 = std::chrono::steady_clock::now();
    const GpuPrecomputeResult referenceGpu =
        gpuPrecomputeIblTables(context, whiteCube, o.profile, precomputeOptionsLike(cpu), warnings);
    r.referencePrecompute = referenceGpu.programs;
    for (const TableCheck &c : checkIblTables(referenceGpu.tables, cpu))
        r.tables.push_back({"reference", c});
    progress.advance();
    std::unique_ptr<PrecomputeDiagnosis> userTables;
    if (o.hasUserPrecompute()) {
        const PrecomputeShaders shaders{o.irradiance, o.prefilter, o.brdfLut};
        userTables = std::make_unique<PrecomputeDiagnosis>(diagnosePrecompute(
            context, whiteCube, o.profile, shaders, cpu, warnings, &referenceGpu.tables));
        r.userPrecompute = userTables->programs;
        for (const TableCheck &c : userTables->checks) r.tables.push_back({"user", c});
        r.findings = userTables->findings;
    }
    r.precomputeSeconds = secondsSince(t0);
    progress.advance();

    // 4. The renders, material by material, and their radial profiles.
    for (size_t i = 0; i < materials.size(); ++i) {
        const FurnaceMaterial &m = materials[i];
        MaterialRun run;
        run.material = m;
        run.curves = curves[i];
        const Scene scene = sphereScene(m, o.profile, o.size);
        const Camera camera(scene.camera, scene.width, scene.height, scene.worldBounds());

        // The path tracer, direct light only: the exact curve.
        {
            t0 = std::chrono::steady_clock::now();
            RenderOptions ro;
            ro.spp = o.spp;
            ro.seed = o.seed;
            ro.maxDepth = 1;
            ro.quiet = true;
            const std::unique_ptr<Integrator> path = makeIntegrator("path", ro);
            const EmbreeScene accel(scene);
            std::unique_ptr<EnvSampler> envSampler;
            if (path->needsEnvSampler())
                envSampler = std::make_unique<EnvSampler>(scene.environment);
            const RenderContext ctx{scene, camera, accel, envSampler.get(), &cpu};
            RenderStats stats;
            const Film film = path->render(ctx, ro, stats);
            const Image &beauty = layer(film.layers(), ""),
                        &variance = layer(film.layers(), "variance");
            CurveCheck c = judge(beauty, &variance, camera, run.curves.exact, pathOffsets(),
                                 kPathTolerance, kPathSigmas);
            c.renderer = "path";
            c.curve = "exact";
            run.checks.push_back(c);
            run.beauty["path"] = beauty;
            r.pathSeconds += secondsSince(t0);
            progress.advance();
        }

        // GL: the reference program on the CPU tables, then the user's side.
        auto raster = [&](const std::string &renderer, const IblTables *tables, bool userProgram) {
            t0 = std::chrono::steady_clock::now();
            RasterOptions ro;
            ro.ssaa = o.ssaa;
            ro.layers = false;
            if (userProgram) {
                ro.vertPath = o.vert;
                ro.fragPath = o.frag;
                ro.bindings = o.bindings;
                ro.outputEncoding = o.outputEncoding;
            } else {
                ro.shader = "pbr-ibl";
            }
            const RasterResult rr = renderRaster(context, scene, camera, tables, ro, warnings);
            const Image &beauty = layer(rr.layers, "");
            CurveCheck c = judge(beauty, nullptr, camera, run.curves.splitSum, glOffsets(o.ssaa),
                                 kGlTolerance, 0);
            c.renderer = renderer;
            c.curve = "split-sum";
            if (renderer == "user" && m.specularFactor == 0 && o.hasUserProgram() &&
                !r.userReadsSpecularFactor) {
                c.judged = false;
                c.pass = true;
                c.note =
                    "your program does not read specularFactor: it cannot draw the "
                    "Lambertian";
            }
            run.checks.push_back(c);
            run.beauty[renderer] = beauty;
            r.rasterSeconds += secondsSince(t0);
            progress.advance();
        };
        raster("reference", &cpu, false);
        if (user) raster("user", userTables ? &userTables->tables : &cpu, o.hasUserProgram());
        r.materials.push_back(std::move(run));
    }
    progress.done();

    // 5. The verdict: every judged curve and every table; failing user curves name the
    //    findings of the tables they depend on.
    r.pass = true;
    for (MaterialRun &run : r.materials)
        for (CurveCheck &c : run.checks) {
            if (!c.judged || c.pass) continue;
            r.pass = false;
            if (c.renderer == "user")
                for (const Finding &f : r.findings)
                    if (dependsOn(run.material, f.detail)) c.causes.push_back(f.id);
            r.failures.push_back(c.toString(run.material.name));
        }
    for (const TableRun &t : r.tables)
        if (!t.check.pass) {
            r.pass = false;
            std::string line = t.program + " precompute: " + t.check.toString();
            for (const Finding &f : r.findings)
                if (f.detail == t.check.table) line += "; named: " + f.id;
            r.failures.push_back(line);
        }
    r.warnings = warnings.list();
    r.seconds = secondsSince(start);
    return r;
}

}  // namespace plumb::furnace
