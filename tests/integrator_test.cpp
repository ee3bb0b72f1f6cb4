// Physics of the integrators (integrators/): each test renders a small scene through the
// whole renderer (Scene -> Camera -> EmbreeScene -> IblTables / EnvSampler -> integrator, as
// src/cli/render.cpp does) and holds the image against a closed form computed here from the
// pixel's camera ray, or against an independent table:
//  - Lights.*: a Lambertian plane under a point, directional and spot light,
//    L = (baseColor / pi) E cos(theta), E = I / d^2 (point), I (directional), I / d^2 x the
//    KHR_lights_punctual cone attenuation (spot), for path, local and raster-equivalent;
//  - Integrators.ConvergenceIsInverseSqrtSpp: RMSE of path against a 1024 spp reference;
//  - Integrators.DeterministicAcrossThreads: bit-identical films with 1 and 2 threads;
//  - Integrators.NanInputsDoNotPoisonImage: NaN / Inf texels are counted, never written;
//  - Integrators.RasterEquivalentMatchesSplitSumFormula: raster-equivalent = iblCompose on
//    (A, B) of tools/brdf_lut_quadrature (tests/data/brdf_lut_<profile>.csv);
//  - Integrators.LocalVsRasterEquivalentConstantEnv: the split-sum error, measured;
//  - Integrators.MirrorSphereReflectsEnvironment: deltaLobeWeight x L(reflect(-v, n));
//  - Integrators.AovLayersAreConsistent: N, depth, ids, uv, T against the geometry.
// Every test prints its figures as "[ measured ]" lines and writes the offending render as
// EXR under the test output folder (build/test-output/integrators) when it fails.
#include <tbb/global_control.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <glm/gtc/matrix_transform.hpp>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "accel/embree_scene.h"
#include "cube_util.h"
#include "env/env_sampling.h"
#include "env/ibl_tables.h"
#include "image/image_io.h"
#include "integrators/integrator.h"
#include "render_util.h"
#include "scene/procedural.h"
#include "scene/scene_file.h"
#include "test_util.h"

namespace plumb {
namespace {

constexpr double kPi = 3.14159265358979323846;

// ---- Scenes built in code ----------------------------------------------------------------

Material lambert(glm::vec3 baseColor) {
    Material m;
    m.name = "lambert";
    m.baseColorFactor = glm::vec4(baseColor, 1.f);
    m.metallicFactor = 0.f;
    m.roughnessFactor = 0.5f;
    m.specularFactor = 0.f;
    return m;
}

Material pbr(glm::vec3 baseColor, float metallic, float roughness, float s = 1.f) {
    Material m;
    m.name = "pbr";
    m.baseColorFactor = glm::vec4(baseColor, 1.f);
    m.metallicFactor = metallic;
    m.roughnessFactor = roughness;
    m.specularFactor = s;
    return m;
}

void addInstance(Scene &scene, Mesh mesh, const Material &material, glm::vec3 centre) {
    scene.materials.push_back(material);
    mesh.material = int(scene.materials.size()) - 1;
    scene.meshes.push_back(std::move(mesh));
    Instance inst;
    inst.mesh = int(scene.meshes.size()) - 1;
    inst.model = glm::translate(glm::mat4(1.f), centre);
    inst.normalMatrix = glm::transpose(glm::inverse(glm::mat3(inst.model)));
    inst.node = "objects[" + std::to_string(scene.instances.size()) + "]";
    inst.objectId = int(scene.instances.size());
    scene.instances.push_back(inst);
}

void addSphere(Scene &scene, glm::vec3 centre, float radius, const Material &m) {
    addInstance(scene, makeSphere(radius), m, centre);
}

void addPlane(Scene &scene, glm::vec3 centre, glm::vec3 normal, glm::vec2 size, const Material &m) {
    addInstance(scene, makePlane(normal, size, 2), m, centre);
}

void setCamera(Scene &scene, glm::vec3 position, glm::vec3 target, float yfovDeg, int width,
               int height, glm::vec3 up = {0, 1, 0}) {
    scene.camera.cameraToWorld = glm::inverse(glm::lookAt(position, target, up));
    scene.camera.yfov = glm::radians(yfovDeg);
    scene.width = width;
    scene.height = height;
}

void setConstantEnvironment(Scene &scene, glm::vec3 c, float intensity = 1.f) {
    scene.environment = Environment();
    scene.environment.kind = Environment::Kind::Constant;
    scene.environment.constant = c;
    scene.environment.intensity = intensity;
}

// A cube map of `size` whose texel (face, x, y) holds radiance(centre direction).
Environment cubeEnvironment(int size, const std::function<glm::vec3(glm::vec3)> &radiance) {
    return test::cubeEnvironment(test::cubeFromDirections(size, radiance), true);
}

// ---- Renders (the set-up of src/cli/render.cpp) ---------------------------------------------

IblOptions tableOptions(int lutSize = kBrdfLutSize) {
    IblOptions opt;
    opt.useCache = false;
    opt.quiet = true;
    opt.brdfLutSize = lutSize;
    return opt;
}

// raster-equivalent gets tables of its own when none are given (small LUT: for tests whose
// environment is black or irrelevant); aov fills its ibl.* layers only when given tables,
// and no test here reads them.
Film render(const Scene &scene, const std::string &integrator, RenderOptions o,
            RenderStats *stats = nullptr, const IblTables *tables = nullptr) {
    std::unique_ptr<IblTables> own;
    if (integrator == "raster-equivalent" && !tables) {
        own = std::make_unique<IblTables>(
            buildIblTables(scene.environment, scene.profile, tableOptions(16)));
        tables = own.get();
    }
    return test::renderFilm(scene, integrator, o, stats, tables);
}

Camera cameraOf(const Scene &scene) {
    return Camera(scene.camera, scene.width, scene.height, scene.worldBounds());
}

const Image &layer(const Film &film, const std::string &name) {
    return test::filmLayer(film, name);
}

std::string dumpFilm(const Film &film, const std::string &name) {
    return test::dumpFilm(film, "integrators", name);
}

// A closed form at film position (px, py); false where it is undefined (the ray misses).
using FilmFunction = std::function<bool(float px, float py, glm::dvec3 &value)>;

// What an integrator's pixel (x, y) must equal when each of its samples is the closed form f
// at the sample's film position (no other noise): `mean` is the average of f over the
// positions it shades, and `jitter` bounds path's deviation from it. The comparison
// integrators shade GL's k x k sub-sample centres exactly (jitter = 0). path jitters
// uniformly over the pixel; its expectation is the area average (taken on an 8 x 8 grid), and
// since its spp = m^2 samples are one per cell of an m x m grid of strata (path.cpp), each
// sample lies within its stratum's range of f, so the pixel is within the mean over strata
// of those ranges (taken on a 5 x 5 grid with edges) of the area average. False where f is
// undefined at any of these positions.
bool pixelExpectation(const std::string &integrator, const RenderOptions &o, int x, int y,
                      const FilmFunction &f, glm::dvec3 &mean, glm::dvec3 &jitter) {
    const bool path = integrator == "path";
    const int k = path ? 8 : o.ssaa;
    glm::dvec3 v(0.0);
    mean = jitter = glm::dvec3(0.0);
    for (int b = 0; b < k; ++b)
        for (int a = 0; a < k; ++a) {
            const glm::vec2 s = subsampleCentre(x, y, a, b, k);
            if (!f(s.x, s.y, v)) return false;
            mean += v / double(k * k);
        }
    if (!path) return true;
    const int m = int(std::lround(std::sqrt(double(o.spp))));
    EXPECT_EQ(m * m, o.spp) << "pixelExpectation needs a square spp for path";
    for (int sy = 0; sy < m; ++sy)
        for (int sx = 0; sx < m; ++sx) {
            glm::dvec3 lo(1e30), hi(-1e30);
            for (int j = 0; j <= 4; ++j)
                for (int i = 0; i <= 4; ++i) {
                    if (!f(x + (sx + i / 4.f) / m, y + (sy + j / 4.f) / m, v)) return false;
                    lo = glm::min(lo, v), hi = glm::max(hi, v);
                }
            jitter += (hi - lo) / double(m * m);
        }
    return true;
}

// The analytic hit of a ray with a sphere (false on a miss).
bool hitSphere(const Ray &ray, glm::dvec3 centre, double radius, glm::dvec3 &p, glm::dvec3 &n) {
    const glm::dvec3 o = glm::dvec3(ray.origin) - centre, d(ray.dir);
    const double b = glm::dot(o, d), c = glm::dot(o, o) - radius * radius;
    const double disc = b * b - c;
    if (disc <= 0) return false;
    const double t = -b - std::sqrt(disc);
    if (t <= 0) return false;
    p = glm::dvec3(ray.origin) + t * d;
    n = (p - centre) / radius;
    return true;
}

std::string str(glm::dvec3 v) {
    std::ostringstream s;
    s.precision(7);
    s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
    return s.str();
}

// ---- Lights.* ------------------------------------------------------------------------------

// A white-ish Lambertian floor y = 0 (30 m square, normal +Y) under one light, no environment.
// `radianceAt(p)` is the closed form at a floor point; every integrator must reproduce its
// average over the positions it shades: to 1e-4 relative (+ 1e-6 of the image's peak, for
// the float rounding of a spot's attenuation near its cone edge) for local and
// raster-equivalent, within its noise for path. Path's only noise here is its jitter (light
// sampling is exact, the black environment adds 0), bounded by pixelExpectation's stratum
// ranges, added to 5 sigma (sigma underrates a stratified estimator's error where the
// footprint straddles the spot's cone edge).
void checkLambertFloor(const std::string &name, const Light &light,
                       const std::function<glm::dvec3(glm::dvec3 p)> &radianceAt) {
    const glm::vec3 baseColor(0.9f, 0.7f, 0.5f);
    for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf}) {
        Scene scene;
        scene.profile = profile;
        addPlane(scene, glm::vec3(0.f), glm::vec3(0, 1, 0), glm::vec2(30.f), lambert(baseColor));
        scene.lights.push_back(light);
        setConstantEnvironment(scene, glm::vec3(0.f));
        setCamera(scene, {0.4f, 2.2f, 3.f}, {0.f, 0.f, -0.6f}, 50.f, 40, 30);
        const Camera camera = cameraOf(scene);
        const IblTables tables = buildIblTables(scene.environment, profile, tableOptions(16));

        // The closed form at film position (px, py): false when the ray misses the floor.
        auto expectedAt = [&](float px, float py, glm::dvec3 &L) {
            const Ray ray = camera.generateRay(px, py);
            if (ray.dir.y >= 0.f) return false;
            const double t = -double(ray.origin.y) / double(ray.dir.y);
            const glm::dvec3 p = glm::dvec3(ray.origin) + t * glm::dvec3(ray.dir);
            if (std::abs(p.x) > 15 || std::abs(p.z) > 15) return false;
            L = glm::dvec3(baseColor) / kPi * radianceAt(p);
            return true;
        };
        double peak = 0;
        for (int y = 0; y < scene.height; ++y)
            for (int x = 0; x < scene.width; ++x) {
                glm::dvec3 L(0.0);
                if (expectedAt(x + 0.5f, y + 0.5f, L))
                    peak = std::max(peak, std::max(L.x, std::max(L.y, L.z)));
            }
        ASSERT_GT(peak, 0.0) << name << ": the light does not reach the visible floor";

        for (const std::string integrator : {"path", "local", "raster-equivalent"}) {
            RenderOptions o;
            o.spp = integrator == "path" ? 16 : 1;  // path: 4 x 4 strata
            o.maxDepth = 2;
            o.seed = 5;
            RenderStats stats;
            const Film film = render(scene, integrator, o, &stats, &tables);
            const Image &beauty = layer(film, "");
            const Image *var =
                integrator == "raster-equivalent" ? nullptr : &layer(film, "variance");
            int checked = 0, outside = 0;
            double worstRel = 0, worstZ = 0;
            std::string first;
            for (int y = 0; y < film.height(); ++y)
                for (int x = 0; x < film.width(); ++x) {
                    const float *p = beauty.at(x, y);
                    glm::dvec3 expected(0.0), stratumRange(0.0);
                    if (p[3] < 1.f ||
                        !pixelExpectation(integrator, o, x, y, expectedAt, expected, stratumRange))
                        continue;
                    ++checked;
                    for (int c = 0; c < 3; ++c) {
                        const double err = std::abs(double(p[c]) - expected[c]);
                        double tol = 1e-4 * expected[c] + 1e-6 * peak + stratumRange[c];
                        if (var) {
                            const double sigma = std::sqrt(double(var->at(x, y)[c]));
                            tol += 5 * sigma;
                            if (sigma > 0) worstZ = std::max(worstZ, err / sigma);
                        }
                        if (expected[c] > 1e-3 * peak)
                            worstRel = std::max(worstRel, err / expected[c]);
                        if (err > tol && outside++ == 0) {
                            std::ostringstream s;
                            s << "pixel (" << x << ", " << y << ") channel " << c << ": expected "
                              << expected[c] << ", seen " << p[c] << ", tolerance " << tol;
                            first = s.str();
                        }
                    }
                }
            const std::string what = name + " " + profileName(profile) + " " + integrator;
            std::cout << "[ measured ] " << what << ": " << checked
                      << " pixels, max relative error " << worstRel
                      << (var ? ", max |z| " + std::to_string(worstZ) : std::string()) << "\n";
            const std::string where =
                outside ? dumpFilm(film, name + "_" + profileName(profile) + "_" + integrator) : "";
            EXPECT_GT(checked, 600) << what;
            EXPECT_EQ(stats.nanSamples, 0u) << what;
            EXPECT_EQ(outside, 0) << what << ": " << outside
                                  << " pixel channels off the closed form; first: " << first
                                  << "; render: " << where;
        }
    }
}

TEST(Lights, LambertPlaneUnderPointLight) {
    Light light;
    light.type = Light::Type::Point;
    light.position = glm::vec3(0.3f, 1.5f, -0.4f);
    light.color = glm::vec3(1.f, 0.9f, 0.7f);
    light.intensity = 10.f;
    checkLambertFloor("point", light, [&](glm::dvec3 p) {
        // E = I / d^2 normal to the light; cos(theta) = l.y for the floor's normal +Y.
        const glm::dvec3 l = glm::dvec3(light.position) - p;
        const double d2 = glm::dot(l, l);
        return glm::dvec3(light.color) * double(light.intensity) / d2 * (l.y / std::sqrt(d2));
    });
}

TEST(Lights, LambertPlaneUnderDirectionalLight) {
    Light light;
    light.type = Light::Type::Directional;
    light.direction = glm::normalize(glm::vec3(0.3f, -1.f, 0.4f));
    light.color = glm::vec3(0.8f, 1.f, 0.6f);
    light.intensity = 3.f;
    checkLambertFloor("directional", light, [&](glm::dvec3) {
        // E = I; cos(theta) = n.(-direction) = -direction.y.
        return glm::dvec3(light.color) * double(light.intensity) * -double(light.direction.y);
    });
}

TEST(Lights, LambertPlaneUnderSpotLight) {
    Light light;
    light.type = Light::Type::Spot;
    light.position = glm::vec3(0.2f, 2.f, -0.5f);
    light.direction = glm::normalize(glm::vec3(0.15f, -1.f, -0.25f));
    light.innerConeAngle = 0.25f;
    light.outerConeAngle = 0.45f;
    light.color = glm::vec3(1.f, 0.9f, 0.8f);
    light.intensity = 20.f;
    checkLambertFloor("spot", light, [&](glm::dvec3 p) {
        // KHR_lights_punctual, "Inner and Outer Cone Angles" (the extension's reference
        // implementation, written out here in double):
        //   scale = 1 / max(0.001, cos(inner) - cos(outer)), offset = -cos(outer) scale,
        //   a = clamp(dot(spotDirection, -l) scale + offset, 0, 1), attenuation = a^2.
        const glm::dvec3 toLight = glm::dvec3(light.position) - p;
        const double d2 = glm::dot(toLight, toLight);
        const glm::dvec3 l = toLight / std::sqrt(d2);
        const double cosOuter = std::cos(double(light.outerConeAngle));
        const double scale =
            1.0 / std::max(0.001, std::cos(double(light.innerConeAngle)) - cosOuter);
        const double a = std::clamp(
            glm::dot(glm::dvec3(light.direction), -l) * scale - cosOuter * scale, 0.0, 1.0);
        return glm::dvec3(light.color) * double(light.intensity) / d2 * l.y * (a * a);
    });
}

// ---- A non-trivial scene: env map, a light, interreflection ------------------------------

// A gold sphere on a grey floor under a sky with a soft sun, plus a point light.
Scene showcase(int width, int height) {
    Scene scene;
    addSphere(scene, {0.f, 0.f, 0.f}, 0.8f, pbr({1.f, 0.78f, 0.34f}, 1.f, 0.35f));
    addPlane(scene, {0.f, -0.8f, 0.f}, {0, 1, 0}, {6.f, 6.f}, pbr({0.6f, 0.6f, 0.6f}, 0.f, 0.6f));
    const glm::vec3 sun = glm::normalize(glm::vec3(0.5f, 0.7f, 0.3f));
    scene.environment = cubeEnvironment(32, [&](glm::vec3 d) {
        const float up = std::max(d.y, 0.f);
        const float s = std::pow(std::max(glm::dot(d, sun), 0.f), 16.f);
        return glm::vec3(0.3f, 0.45f, 0.7f) * up + glm::vec3(0.1f) + glm::vec3(8.f, 7.f, 5.f) * s;
    });
    Light light;
    light.position = glm::vec3(-1.5f, 2.f, 1.5f);
    light.intensity = 6.f;
    scene.lights.push_back(light);
    setCamera(scene, {0.3f, 0.9f, 3.2f}, {0.f, -0.2f, 0.f}, 45.f, width, height);
    return scene;
}

// ---- Integrators.ConvergenceIsInverseSqrtSpp ------------------------------------------------

TEST(Integrators, ConvergenceIsInverseSqrtSpp) {
    const Scene scene = showcase(32, 24);
    RenderOptions o;
    o.maxDepth = 4;
    o.spp = 1024;
    o.seed = 1000;
    const Film reference = render(scene, "path", o);
    const Image &ref = layer(reference, ""), &refVar = layer(reference, "variance");
    double refNoise = 0;  // the reference's own mean squared error, subtracted below
    for (int y = 0; y < ref.height; ++y)
        for (int x = 0; x < ref.width; ++x)
            for (int c = 0; c < 3; ++c) refNoise += refVar.at(x, y)[c];
    refNoise /= 3.0 * ref.width * ref.height;

    const std::vector<int> spps = {4, 16, 64};
    std::vector<double> logSpp, logRmse;
    std::ostringstream figures;
    for (int spp : spps) {
        o.spp = spp;
        o.seed = uint64_t(spp);  // independent of the reference's streams
        const Film film = render(scene, "path", o);
        const Image &img = layer(film, "");
        double se = 0;
        for (int y = 0; y < img.height; ++y)
            for (int x = 0; x < img.width; ++x)
                for (int c = 0; c < 3; ++c) {
                    const double d = double(img.at(x, y)[c]) - ref.at(x, y)[c];
                    se += d * d;
                }
        const double mse = se / (3.0 * img.width * img.height);
        const double rmse = std::sqrt(std::max(mse - refNoise, 1e-30));
        logSpp.push_back(std::log(double(spp)));
        logRmse.push_back(std::log(rmse));
        figures << " spp " << spp << ": RMSE " << rmse << ";";
    }
    // Least-squares slope of log RMSE against log spp.
    const double n = double(spps.size());
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (size_t i = 0; i < spps.size(); ++i) {
        sx += logSpp[i], sy += logRmse[i], sxx += logSpp[i] * logSpp[i],
            sxy += logSpp[i] * logRmse[i];
    }
    const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    std::cout
        << "[ measured ] Integrators.ConvergenceIsInverseSqrtSpp (reference 1024 spp, its own RMSE "
        << std::sqrt(refNoise) << " subtracted):" << figures.str() << " slope " << slope << "\n";
    const std::string where =
        (slope < -0.6 || slope > -0.4) ? dumpFilm(reference, "convergence_reference") : "";
    EXPECT_GE(slope, -0.6) << figures.str() << " reference: " << where;
    EXPECT_LE(slope, -0.4) << figures.str() << " reference: " << where;
}

// ---- Integrators.DeterministicAcrossThreads -------------------------------------------------

TEST(Integrators, DeterministicAcrossThreads) {
    const Scene scene = showcase(40, 30);
    for (const std::string integrator : {"path", "local"}) {
        RenderOptions o;
        o.spp = integrator == "path" ? 8 : 2;
        o.seed = 42;
        std::vector<Film> films;
        for (size_t threads : {size_t(1), size_t(2)}) {
            const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
            films.push_back(render(scene, integrator, o));
        }
        const auto &a = films[0].layers(), &b = films[1].layers();
        ASSERT_EQ(a.size(), b.size());
        for (size_t l = 0; l < a.size(); ++l) {
            const std::vector<float> &pa = a[l].image.pixels, &pb = b[l].image.pixels;
            ASSERT_EQ(pa.size(), pb.size());
            size_t differ = 0, firstAt = 0;
            for (size_t i = 0; i < pa.size(); ++i)
                if (std::memcmp(&pa[i], &pb[i], sizeof(float)) != 0 && differ++ == 0) firstAt = i;
            if (differ) {
                const int c = a[l].image.channels;
                const size_t px = firstAt / c;
                EXPECT_EQ(differ, 0u)
                    << integrator << " layer '" << a[l].name << "': " << differ
                    << " values differ between 1 and 2 threads; first at pixel ("
                    << px % a[l].image.width << ", " << px / a[l].image.width << ") channel "
                    << firstAt % c << ": " << pa[firstAt] << " vs " << pb[firstAt]
                    << "; renders: " << dumpFilm(films[0], integrator + "_1thread") << ", "
                    << dumpFilm(films[1], integrator + "_2threads");
            }
        }
    }
}

// ---- Integrators.NanInputsDoNotPoisonImage --------------------------------------------------

TEST(Integrators, NanInputsDoNotPoisonImage) {
    // An 8 x 8 float baseColor texture with a 2 x 2 block of NaN and one +Inf texel, on a
    // plane facing the camera, lit by a point light and a constant environment: every
    // sample that reads them is NaN or Inf, and must be counted and dropped.
    const std::string dir = test::outputDir("integrators/nan");
    Image tex(8, 8, 4, 0.5f);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int y = 3; y < 5; ++y)
        for (int x = 3; x < 5; ++x)
            for (int c = 0; c < 3; ++c) tex.at(x, y)[c] = nan;
    tex.at(6, 1)[1] = std::numeric_limits<float>::infinity();
    writeImageFloat(dir + "/nan_texels.exr", tex);
    {
        std::ofstream out(dir + "/nan.json");
        out << R"({
  "description": "Integrators.NanInputsDoNotPoisonImage: NaN and Inf texels in a baseColor texture",
  "objects": [
    {"shape": "plane", "center": [0, 0, 0], "normal": [0, 0, 1], "size": [2, 2],
     "material": {"baseColorTexture": "nan_texels.exr", "metallic": 0, "roughness": 0.5, "wrap": "clamp"}}
  ],
  "lights": [{"type": "point", "position": [0.5, 0.5, 2], "intensity": 4}],
  "environment": {"constant": [0.5, 0.5, 0.5]},
  "camera": {"position": [0, 0, 3], "target": [0, 0, 0], "yfovDeg": 40},
  "image": {"width": 32, "height": 32}
})";
    }
    const Scene scene = loadScene(dir + "/nan.json");
    {
        // The input really holds the NaN and Inf texels (else this test tests nothing).
        ASSERT_EQ(scene.textures.size(), 1u);
        const Image &t = *scene.textures[0].image;
        ASSERT_TRUE(std::isnan(t.at(3, 3)[0])) << "the loader dropped the NaN texel";
        ASSERT_TRUE(std::isinf(t.at(6, 1)[1])) << "the loader dropped the Inf texel";
    }
    for (const std::string integrator : {"path", "local", "raster-equivalent"}) {
        RenderOptions o;
        o.spp = integrator == "path" ? 16 : 2;
        o.seed = 9;
        RenderStats stats;
        const Film film = render(scene, integrator, o, &stats);
        size_t bad = 0;
        std::string first;
        for (const ExrLayer &l : film.layers())
            for (int y = 0; y < l.image.height; ++y)
                for (int x = 0; x < l.image.width; ++x)
                    for (int c = 0; c < l.image.channels; ++c) {
                        const float v = l.image.at(x, y)[c];
                        if (!std::isfinite(v) && bad++ == 0)
                            first = "layer '" + l.name + "' pixel (" + std::to_string(x) + ", " +
                                    std::to_string(y) + ") channel " + l.channels[c] + " = " +
                                    std::to_string(v);
                    }
        std::cout << "[ measured ] Integrators.NanInputsDoNotPoisonImage " << integrator << ": "
                  << stats.nanSamples << " NaN/Inf samples counted, " << bad
                  << " non-finite values written\n";
        const std::string where =
            bad || stats.nanSamples == 0 ? dumpFilm(film, "nan_" + integrator) : "";
        EXPECT_EQ(bad, 0u) << integrator << ": non-finite values in the film; first: " << first
                           << "; render: " << where;
        EXPECT_GT(stats.nanSamples, 0u)
            << integrator << ": NaN/Inf samples were not counted; render: " << where;
    }
}

// ---- Split-sum IBL: the LUT of tools/brdf_lut_quadrature ------------------------------------

// (A, B) of tests/data/brdf_lut_<profile>.csv at the texels it lists: rows j (roughness
// (j + 0.5) / 512), and within a row NoV = (i + 0.5) / 512, i in {0, 8, 24, ..., 504, 511}.
// Linear in NoV between them, clamped to the end texels (what GL's CLAMP_TO_EDGE does past
// the first and last texel centres). Interpolation error bound per cell: h^2 / 8 max |f''|
// with f'' estimated from the table's second divided differences (x 2 for safety).
class LutTable {
  public:
    explicit LutTable(Profile profile) {
        const std::string path =
            test::testData(std::string("brdf_lut_") + profileName(profile) + ".csv");
        std::ifstream in(path);
        if (!in) ADD_FAILURE() << "cannot read " << path;
        std::string line;
        while (std::getline(in, line)) {
            if (line.empty() || line[0] == '#' || line[0] == 'i') continue;
            std::istringstream s(line);
            int i, j;
            double nov, r, A, B;
            char c;
            if (!(s >> i >> c >> j >> c >> nov >> c >> r >> c >> A >> c >> B)) continue;
            rows_[j].push_back({nov, A, B});
        }
    }
    bool has(int j) const { return rows_.count(j) > 0; }
    // (A, B) and their interpolation bounds at NoV, on row j.
    void at(int j, double nov, double &A, double &B, double &boundA, double &boundB) const {
        const std::vector<Point> &row = rows_.at(j);
        if (nov <= row.front().nov || nov >= row.back().nov) {
            const Point &p = nov <= row.front().nov ? row.front() : row.back();
            A = p.A, B = p.B, boundA = boundB = 0;
            return;
        }
        size_t k = 0;
        while (k + 2 < row.size() && nov > row[k + 1].nov) ++k;
        const Point &a = row[k], &b = row[k + 1];
        const double t = (nov - a.nov) / (b.nov - a.nov);
        A = a.A + t * (b.A - a.A);
        B = a.B + t * (b.B - a.B);
        double fA = 0, fB = 0;
        for (size_t m = std::max<size_t>(k, 1); m <= std::min(k + 1, row.size() - 2); ++m) {
            fA = std::max(fA, std::abs(second(row, m, &Point::A)));
            fB = std::max(fB, std::abs(second(row, m, &Point::B)));
        }
        const double h2 = (b.nov - a.nov) * (b.nov - a.nov);
        boundA = 2 * h2 / 8 * fA;
        boundB = 2 * h2 / 8 * fB;
    }

  private:
    struct Point {
        double nov, A, B;
    };
    static double second(const std::vector<Point> &row, size_t m, double Point::*f) {
        const Point &a = row[m - 1], &b = row[m], &c = row[m + 1];
        return 2 * ((c.*f - b.*f) / (c.nov - b.nov) - (b.*f - a.*f) / (b.nov - a.nov)) /
               (c.nov - a.nov);
    }
    std::map<int, std::vector<Point>> rows_;
};

// A sphere of radius 1 at the origin seen from +Z, in a constant environment.
Scene sphereInConstantEnv(Profile profile, const Material &m, glm::vec3 c, float intensity,
                          int size) {
    Scene scene;
    scene.profile = profile;
    addSphere(scene, glm::vec3(0.f), 1.f, m);
    setConstantEnvironment(scene, c, intensity);
    setCamera(scene, {0.f, 0.f, 4.f}, glm::vec3(0.f), 35.f, size, size);
    return scene;
}

TEST(Integrators, RasterEquivalentMatchesSplitSumFormula) {
    // Constant environment c x intensity: both cubes hold c exactly (ibl_tables.h), so the
    // pixel is iblCompose(profile, params, NoV, cI, cI, A, B, ao = 1) with (A, B) from the
    // independent CSV. Roughness sits on CSV rows (j + 0.5) / 512, so the LUT lookup needs
    // no interpolation in roughness; NoV from the aov N layer at the pixel centre (ssaa 1:
    // raster-equivalent shades exactly there). Tolerance: the composition is linear in A
    // and B, so tol = |d color / dA| dA + |d color / dB| dB, with dA, dB = the CSV's
    // interpolation bound + 1e-4 (the LUT's accuracy, ibl_tables.h) + 1e-5 (the 512-texel
    // LUT's own bilinear interpolation).
    const glm::vec3 c(0.9f, 0.6f, 0.3f);
    const float intensity = 1.5f;
    const glm::dvec3 cI = glm::dvec3(c) * double(intensity);
    struct Case {
        glm::vec3 baseColor;
        float metallic;
        int j;  // CSV row: roughness (j + 0.5) / 512
    };
    const Case cases[] = {{{0.8f, 0.5f, 0.2f}, 0.5f, 120},
                          {{0.7f, 0.7f, 0.7f}, 0.f, 248},
                          {{0.95f, 0.64f, 0.54f}, 1.f, 504}};
    for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf}) {
        const LutTable lut(profile);
        const auto t0 = std::chrono::steady_clock::now();
        const IblTables tables =
            buildIblTables(sphereInConstantEnv(profile, Material(), c, intensity, 8).environment,
                           profile, tableOptions());
        std::cout << "[ measured ] IBL tables (512^2 LUT, " << profileName(profile) << ") in "
                  << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
                  << " s\n";
        for (const Case &k : cases) {
            ASSERT_TRUE(lut.has(k.j)) << "CSV lacks row j = " << k.j;
            const float roughness = (float(k.j) + 0.5f) / 512.f;
            const Material m = pbr(k.baseColor, k.metallic, roughness);
            const Scene scene = sphereInConstantEnv(profile, m, c, intensity, 33);
            const Camera camera = cameraOf(scene);
            RenderOptions o;
            o.ssaa = 1;
            const Film re = render(scene, "raster-equivalent", o, nullptr, &tables);
            const Film aov = render(scene, "aov", o);
            const Image &beauty = layer(re, ""), &N = layer(aov, "N"), &id = layer(aov, "objectId");
            const SurfaceParams params{k.baseColor, k.metallic, roughness, 1.f};
            int checked = 0, outside = 0;
            double worst = 0;
            std::string first;
            for (int y = 0; y < scene.height; ++y)
                for (int x = 0; x < scene.width; ++x) {
                    if (id.at(x, y)[0] != 0.f) continue;  // background
                    const glm::vec3 n(N.at(x, y)[0], N.at(x, y)[1], N.at(x, y)[2]);
                    const glm::vec3 v = -camera.generateRay(x + 0.5f, y + 0.5f).dir;
                    const float NoV = std::max(glm::dot(n, v), 0.f);
                    double A, B, dA, dB;
                    lut.at(k.j, NoV, A, B, dA, dB);
                    dA += 1e-4 + 1e-5, dB += 1e-4 + 1e-5;
                    auto compose = [&](double a, double b) {
                        return glm::dvec3(iblCompose(profile, params, NoV, glm::vec3(cI),
                                                     glm::vec3(cI), float(a), float(b), 1.f));
                    };
                    const glm::dvec3 expected = compose(A, B);
                    const glm::dvec3 base = compose(0, 0);
                    const glm::dvec3 perA = compose(1, 0) - base, perB = compose(0, 1) - base;
                    ++checked;
                    for (int ch = 0; ch < 3; ++ch) {
                        const double tol = std::abs(perA[ch]) * dA + std::abs(perB[ch]) * dB + 1e-6;
                        const double err = std::abs(beauty.at(x, y)[ch] - expected[ch]);
                        worst = std::max(worst, err / tol);
                        if (err > tol && outside++ == 0) {
                            std::ostringstream s;
                            s << "pixel (" << x << ", " << y << ") NoV " << NoV << " channel " << ch
                              << ": expected " << expected[ch] << " (A " << A << ", B " << B
                              << "), seen " << beauty.at(x, y)[ch] << ", tolerance " << tol;
                            first = s.str();
                        }
                    }
                }
            std::ostringstream what;
            what << profileName(profile) << " baseColor " << str(glm::dvec3(k.baseColor))
                 << " metallic " << k.metallic << " roughness " << roughness;
            std::cout << "[ measured ] RasterEquivalentMatchesSplitSumFormula " << what.str()
                      << ": " << checked << " pixels, max error / tolerance " << worst << "\n";
            const std::string where =
                outside ? dumpFilm(re, "splitsum_" + std::string(profileName(profile)) + "_j" +
                                           std::to_string(k.j))
                        : "";
            EXPECT_GT(checked, 300) << what.str();
            EXPECT_EQ(outside, 0) << what.str() << ": " << outside
                                  << " pixel channels off iblCompose on the CSV's"
                                  << " (A, B); first: " << first << "; render: " << where;
        }
    }
}

TEST(Integrators, LocalVsRasterEquivalentConstantEnv) {
    // In a constant environment the tables are exact, so local (the exact integral of
    // f L cos) and raster-equivalent (split sum) differ only by the split-sum approximation:
    // for a pure Lambertian (s = 0) not at all (both give c baseColor), and for a rough
    // dielectric (s = 1) by the Fresnel-at-NoV terms: kD = 1 - s F_SchlickRoughness(NoV)
    // instead of the integral of (1 - s F(VoH)) baseColor / pi NoL, and F_SchlickRoughness's
    // grazing max(1 - r, F0) on A instead of F0 (the LUT's F0 A + B is the exact specular
    // integral for a constant environment). That figure is printed per NoV band; the
    // Lambertian case must agree to 0.1%.
    const glm::vec3 c(0.9f, 0.8f, 0.6f);
    for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf}) {
        const IblTables tables =
            buildIblTables(sphereInConstantEnv(profile, Material(), c, 1.f, 8).environment, profile,
                           tableOptions());
        for (float s : {0.f, 1.f}) {
            const Material m = pbr({0.8f, 0.6f, 0.4f}, 0.f, 0.6f, s);
            const Scene scene = sphereInConstantEnv(profile, m, c, 1.f, 33);
            const Camera camera = cameraOf(scene);
            // Both at pixel centres (ssaa 1): the same shading points. local's noise on the
            // mean over the sphere must sit well under 0.1% (measured: 0.02% at 4096).
            RenderOptions o;
            o.ssaa = 1;
            o.spp = 4096;
            o.seed = 21;
            const Film local = render(scene, "local", o);
            const Film re = render(scene, "raster-equivalent", o, nullptr, &tables);
            const Image &L = layer(local, ""), &var = layer(local, "variance"), &R = layer(re, "");
            // Relative difference (raster-equivalent - local) / local, per NoV band.
            const double bands[] = {0.0, 0.25, 0.5, 0.75, 1.0001};
            double bandSum[4] = {0, 0, 0, 0}, bandMax[4] = {0, 0, 0, 0};
            int bandCount[4] = {0, 0, 0, 0};
            int checked = 0, outside = 0;
            double sumLocal = 0, sumRe = 0, varSum = 0;
            std::string first;
            for (int y = 0; y < scene.height; ++y)
                for (int x = 0; x < scene.width; ++x) {
                    if (L.at(x, y)[3] < 1.f) continue;
                    glm::dvec3 hp(0.0), hn(0.0);
                    const Ray ray = camera.generateRay(x + 0.5f, y + 0.5f);
                    if (!hitSphere(ray, glm::dvec3(0.0), 1.0, hp, hn)) continue;
                    const double NoV = glm::dot(hn, -glm::dvec3(ray.dir));
                    int band = 0;
                    while (band < 3 && NoV >= bands[band + 1]) ++band;
                    ++checked;
                    for (int ch = 0; ch < 3; ++ch) {
                        const double a = L.at(x, y)[ch], b = R.at(x, y)[ch];
                        const double rel = (b - a) / a;
                        sumLocal += a, sumRe += b, varSum += var.at(x, y)[ch];
                        bandSum[band] += rel / 3,
                            bandMax[band] = std::max(bandMax[band], std::abs(rel));
                        const double tol = 5 * std::sqrt(double(var.at(x, y)[ch])) + 1e-3 * a;
                        if (s == 0.f && std::abs(b - a) > tol && outside++ == 0) {
                            std::ostringstream m;
                            m << "pixel (" << x << ", " << y << ") NoV " << NoV << " channel " << ch
                              << ": local " << a << ", raster-equivalent " << b << ", tolerance "
                              << tol;
                            first = m.str();
                        }
                    }
                    ++bandCount[band];
                }
            const double ratio = sumRe / sumLocal - 1, ratioSigma = std::sqrt(varSum) / sumLocal;
            std::ostringstream what, figures;
            what << profileName(profile) << " dielectric baseColor (0.8, 0.6, 0.4) roughness 0.6 s "
                 << s;
            figures.precision(3);
            for (int b = 0; b < 4; ++b)
                figures << "; NoV [" << bands[b] << ", " << std::min(bands[b + 1], 1.0)
                        << "): mean " << 100 * bandSum[b] / std::max(bandCount[b], 1)
                        << "%, max |.| " << 100 * bandMax[b] << "% (" << bandCount[b] << " px)";
            std::cout << "[ measured ] LocalVsRasterEquivalentConstantEnv " << what.str()
                      << ": (raster-equivalent - local) / local over the sphere " << 100 * ratio
                      << "% (local's noise " << 100 * ratioSigma << "%)" << figures.str() << "\n";
            EXPECT_GT(checked, 300);
            if (s == 0.f) {
                const bool bad = outside > 0 || std::abs(ratio) > 1e-3;
                const std::string where =
                    bad ? dumpFilm(local, "local_lambert_" + std::string(profileName(profile))) +
                              ", " + dumpFilm(re, "re_lambert_" + std::string(profileName(profile)))
                        : "";
                EXPECT_EQ(outside, 0)
                    << what.str() << ": " << outside
                    << " pixel channels differ beyond 5 sigma + 0.1%; first: " << first
                    << "; renders: " << where;
                EXPECT_LT(std::abs(ratio), 1e-3)
                    << what.str() << ": the diffuse parts differ by " << ratio * 100
                    << "% over the sphere (expected 0 within 0.1%); renders: " << where;
            } else {
                // The split-sum error of this material: a few percent over the sphere (sanity).
                EXPECT_LT(std::abs(ratio), 0.03) << what.str() << figures.str();
            }
        }
    }
}

// ---- Integrators.MirrorSphereReflectsEnvironment --------------------------------------------

TEST(Integrators, MirrorSphereReflectsEnvironment) {
    // A roughness-0 metal sphere in a direction-coded environment (each channel linear in
    // one axis of the direction, so a wrong reflection shows). The pixel at the sphere's
    // centre: deltaLobeWeight(NoV) x L(reflect(-v, n)), n from the aov N layer; its footprint
    // is symmetric about the centre (odd image size), so the pixel average equals the centre
    // value to second order (0.2% allowed). Then every sphere pixel with n.v > 0.2 against
    // the same closed form at the analytic sphere normal, averaged over the positions each
    // integrator shades (pixelExpectation; path's jitter bounded by its strata), within
    // 0.2% (the tessellated sphere's normals are within 1.2e-4 of the analytic ones).
    const Environment env = cubeEnvironment(64, [](glm::vec3 d) {
        return glm::vec3(0.6f + 0.4f * d.x, 0.6f + 0.4f * d.y, 0.6f + 0.4f * d.z) *
               (1.2f + 0.5f * d.x * d.y);
    });
    const int size = 49, centre = size / 2;
    for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf}) {
        for (glm::vec3 baseColor : {glm::vec3(1.f), glm::vec3(0.9f, 0.6f, 0.3f)}) {
            Scene scene;
            scene.profile = profile;
            addSphere(scene, glm::vec3(0.f), 1.f, pbr(baseColor, 1.f, 0.f));
            scene.environment = env;
            setCamera(scene, {0.f, 0.f, 4.f}, glm::vec3(0.f), 35.f, size, size);
            const Camera camera = cameraOf(scene);
            const SurfaceParams params{baseColor, 1.f, 0.f, 1.f};
            const Film aov = render(scene, "aov", RenderOptions());
            const float *Nc = layer(aov, "N").at(centre, centre);
            const glm::vec3 n(Nc[0], Nc[1], Nc[2]);
            const glm::vec3 v = -camera.generateRay(centre + 0.5f, centre + 0.5f).dir;
            const float NoV = std::max(glm::dot(n, v), 0.f);
            const glm::dvec3 expected = glm::dvec3(deltaLobeWeight(profile, params, NoV) *
                                                   env.radiance(2.f * glm::dot(n, v) * n - v));
            // The closed form at a film position, on the analytic sphere.
            const FilmFunction reflection = [&](float px, float py, glm::dvec3 &L) {
                const Ray ray = camera.generateRay(px, py);
                glm::dvec3 hp(0.0), hn(0.0);
                if (!hitSphere(ray, glm::dvec3(0.0), 1.0, hp, hn) ||
                    glm::dot(hn, -glm::dvec3(ray.dir)) < 0.2)
                    return false;
                const glm::vec3 nn(hn), vv = -ray.dir;
                const float nv = glm::dot(nn, vv);
                L = glm::dvec3(deltaLobeWeight(profile, params, nv) *
                               env.radiance(2.f * nv * nn - vv));
                return true;
            };
            std::ostringstream what;
            what << profileName(profile) << " mirror metal baseColor "
                 << str(glm::dvec3(baseColor));
            for (const std::string integrator : {"path", "local"}) {
                RenderOptions o;
                o.spp = integrator == "path" ? 16 : 1;
                o.maxDepth = 3;
                const Film film = render(scene, integrator, o);
                const Image &img = layer(film, ""), &var = layer(film, "variance");
                const float *p = img.at(centre, centre);
                bool bad = false;
                std::ostringstream seen;
                for (int ch = 0; ch < 3; ++ch) {
                    const double tol =
                        5 * std::sqrt(double(var.at(centre, centre)[ch])) + 2e-3 * expected[ch];
                    bad |= std::abs(p[ch] - expected[ch]) > tol;
                    seen << (ch ? ", " : "(") << p[ch];
                }
                seen << ")";
                // Every sphere pixel.
                int checked = 0, outside = 0;
                std::string first;
                for (int y = 0; y < size; ++y)
                    for (int x = 0; x < size; ++x) {
                        glm::dvec3 e(0.0), jitter(0.0);
                        if (img.at(x, y)[3] < 1.f ||
                            !pixelExpectation(integrator, o, x, y, reflection, e, jitter))
                            continue;
                        ++checked;
                        for (int ch = 0; ch < 3; ++ch) {
                            const double tol =
                                5 * std::sqrt(double(var.at(x, y)[ch])) + jitter[ch] + 2e-3 * e[ch];
                            if (std::abs(img.at(x, y)[ch] - e[ch]) > tol && outside++ == 0)
                                first = "pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                                        ") channel " + std::to_string(ch) + ": expected " +
                                        std::to_string(e[ch]) + ", seen " +
                                        std::to_string(img.at(x, y)[ch]) + ", tolerance " +
                                        std::to_string(tol);
                        }
                    }
                std::cout << "[ measured ] MirrorSphereReflectsEnvironment " << what.str() << " "
                          << integrator << ": centre pixel " << seen.str() << " vs "
                          << str(expected) << "; " << checked << " sphere pixels checked\n";
                const std::string where =
                    bad || outside ? dumpFilm(film, "mirror_" + integrator) : "";
                EXPECT_FALSE(bad) << what.str() << " " << integrator << ": centre pixel, n "
                                  << str(glm::dvec3(n))
                                  << ": expected deltaLobeWeight x L(reflect(-v, n)) = "
                                  << str(expected) << ", seen " << seen.str()
                                  << "; render: " << where;
                EXPECT_GT(checked, 800) << what.str() << " " << integrator;
                EXPECT_EQ(outside, 0)
                    << what.str() << " " << integrator << ": " << outside << " of " << checked
                    << " sphere pixels off deltaLobeWeight x L(reflect(-v, n)); first: " << first
                    << "; render: " << where;
            }
        }
    }
}

// ---- Integrators.AovLayersAreConsistent -----------------------------------------------------

TEST(Integrators, AovLayersAreConsistent) {
    // A sphere (object 0) above a plane (object 1, 6 x 4 m, normal +Y, u along +X and v along
    // +Z: makePlane's frame for n = +Y), with background above the horizon.
    const glm::dvec3 sphereCentre(0.0, 0.2, 0.0), planeCentre(0.5, -1.0, -0.5);
    const glm::dvec2 planeSize(6.0, 4.0);
    Scene scene;
    addSphere(scene, glm::vec3(sphereCentre), 1.f, pbr({0.8f, 0.2f, 0.2f}, 0.f, 0.5f));
    addPlane(scene, glm::vec3(planeCentre), {0, 1, 0}, glm::vec2(planeSize),
             pbr({0.5f, 0.5f, 0.5f}, 0.f, 0.8f));
    setConstantEnvironment(scene, glm::vec3(0.5f));
    setCamera(scene, {0.3f, 1.2f, 5.f}, {0.f, -0.3f, 0.f}, 45.f, 64, 48);
    const Camera camera = cameraOf(scene);
    const Film film = render(scene, "aov", RenderOptions());
    const Image &N = layer(film, "N"), &T = layer(film, "T"), &uv = layer(film, "uv"),
                &depth = layer(film, "depth"), &obj = layer(film, "objectId"),
                &mat = layer(film, "materialId"), &Ng = layer(film, "Ng");
    const glm::dvec3 fwd(camera.forward());
    int counts[3] = {0, 0, 0}, failures = 0;
    std::ostringstream first;
    auto fail = [&](int x, int y, const std::string &what) {
        if (failures++ < 5) first << "\n  pixel (" << x << ", " << y << "): " << what;
    };
    double worstUv = 0, worstDepth = 0, worstTN = 0, worstLen = 0;
    for (int y = 0; y < film.height(); ++y)
        for (int x = 0; x < film.width(); ++x) {
            const Ray ray = camera.generateRay(x + 0.5f, y + 0.5f);
            const glm::dvec3 o(ray.origin), d(ray.dir);
            const int id = int(obj.at(x, y)[0]);
            if (id < 0) {
                ++counts[2];
                if (obj.at(x, y)[0] != -1.f || mat.at(x, y)[0] != -1.f ||
                    !std::isinf(depth.at(x, y)[0]))
                    fail(x, y,
                         "background: objectId " + std::to_string(obj.at(x, y)[0]) +
                             ", materialId " + std::to_string(mat.at(x, y)[0]) + ", depth " +
                             std::to_string(depth.at(x, y)[0]) + " (expected -1, -1, inf)");
                continue;
            }
            ++counts[std::min(id, 1)];
            if (mat.at(x, y)[0] != float(id))
                fail(x, y,
                     "materialId " + std::to_string(mat.at(x, y)[0]) + " on object " +
                         std::to_string(id));
            const glm::dvec3 n(N.at(x, y)[0], N.at(x, y)[1], N.at(x, y)[2]);
            const glm::dvec3 t(T.at(x, y)[0], T.at(x, y)[1], T.at(x, y)[2]);
            const glm::dvec3 ng(Ng.at(x, y)[0], Ng.at(x, y)[1], Ng.at(x, y)[2]);
            // N: unit, facing the camera (an interpolated sphere normal may lean up to about
            // pi/256 rad off the facet's, so at grazing pixels N.v may dip to -0.012).
            worstLen = std::max(worstLen, std::abs(glm::length(n) - 1));
            if (std::abs(glm::length(n) - 1) > 1e-5)
                fail(x, y, "|N| = " + std::to_string(glm::length(n)));
            if (glm::dot(n, -d) < (glm::dot(ng, -d) > 0.02 ? 0.0 : -0.02))
                fail(x, y,
                     "N " + str(n) + " faces away from the camera (N.v = " +
                         std::to_string(glm::dot(n, -d)) + ")");
            // T orthogonal to N (before normal mapping: the interpolated tangent), unit, w = +1
            // (both procedural meshes have w = +1 everywhere).
            worstTN = std::max(worstTN, std::abs(glm::dot(t, n)));
            if (std::abs(glm::dot(t, n)) > 1e-3)
                fail(x, y, "T.N = " + std::to_string(glm::dot(t, n)));
            // w is interpolated as GL interpolates it: 1 up to the rounding of the weights.
            if (std::abs(glm::length(t) - 1) > 1e-5 || std::abs(T.at(x, y)[3] - 1.f) > 1e-6f)
                fail(x, y,
                     "|T| = " + std::to_string(glm::length(t)) +
                         ", w = " + std::to_string(T.at(x, y)[3]));
            // depth: distance along the view axis to the analytic surface.
            double tHit = -1;
            if (id == 1) {
                tHit = (planeCentre.y - o.y) / d.y;
                const glm::dvec3 p = o + tHit * d;
                const glm::dvec2 uvExpected((p.x - planeCentre.x) / planeSize.x + 0.5,
                                            (p.z - planeCentre.z) / planeSize.y + 0.5);
                const double e = std::max(std::abs(uv.at(x, y)[0] - uvExpected.x),
                                          std::abs(uv.at(x, y)[1] - uvExpected.y));
                worstUv = std::max(worstUv, e);
                if (e > 1e-4)
                    fail(x, y,
                         "uv (" + std::to_string(uv.at(x, y)[0]) + ", " +
                             std::to_string(uv.at(x, y)[1]) + "), expected (" +
                             std::to_string(uvExpected.x) + ", " + std::to_string(uvExpected.y) +
                             ")");
                if (glm::distance(n, glm::dvec3(0, 1, 0)) > 1e-6) fail(x, y, "plane N " + str(n));
            } else {
                glm::dvec3 p(0.0), sn(0.0);
                // Near the silhouette the ray meets a facet far from the sphere: compare only
                // where the analytic hit is at least mildly frontal.
                if (hitSphere(ray, sphereCentre, 1.0, p, sn) && glm::dot(sn, -d) > 0.3)
                    tHit = glm::dot(p - o, d);
            }
            if (tHit > 0) {
                const double expected = tHit * glm::dot(d, fwd);
                const double rel = std::abs(depth.at(x, y)[0] - expected) / expected;
                worstDepth = std::max(worstDepth, rel);
                if (rel > (id == 1 ? 1e-5 : 5e-4))
                    fail(x, y,
                         "depth " + std::to_string(depth.at(x, y)[0]) + ", expected " +
                             std::to_string(expected));
            }
        }
    std::cout << "[ measured ] AovLayersAreConsistent: " << counts[0] << " sphere, " << counts[1]
              << " plane, " << counts[2] << " background pixels; max | |N| - 1 | " << worstLen
              << ", max |T.N| " << worstTN << ", max uv error " << worstUv
              << ", max relative depth error " << worstDepth << "\n";
    EXPECT_GT(counts[0], 300);
    EXPECT_GT(counts[1], 300);
    EXPECT_GT(counts[2], 50);
    EXPECT_EQ(failures, 0) << failures << " inconsistent pixels; first:" << first.str()
                           << "\n  render: " << (failures ? dumpFilm(film, "aov") : "");
}

}  // namespace
}  // namespace plumb
