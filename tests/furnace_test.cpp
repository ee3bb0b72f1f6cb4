// White-furnace tests of the path tracer and of `local` (README.md "plumb furnace"): closed
// forms and the independent quadrature of tools/albedo_quadrature.cpp, reached through the
// whole renderer (scene, camera, Embree, environment sampling, MIS, Russian roulette, film).
//
//  - Furnace.LambertIsOne: white Lambertian objects (s = 0, metallic 0, baseColor 1) in a
//    constant environment of radiance 1 reflect exactly what arrives, at every bounce, so
//    every surface pixel is 1 (Kajiya's equation with albedo 1 and L_env = 1 has L = 1 as its
//    solution). A sphere inside an open box of five inward-facing walls, so that long
//    interreflection paths exercise Russian roulette (a path escapes through the opening
//    after about 6 bounces on average; P(> 64 bounces) ~ (5/6)^64 ~ 1e-5), max depth 64.
//  - Furnace.MetalMatchesQuadrature: an F0 = 1 metal sphere (baseColor 1, metallic 1, s = 1:
//    F = 1) in a white environment, direct light only (max depth 1; a convex object never
//    sees itself), so the pixel is the directional albedo E(mu, r) = int f NoL dl at mu = n.v,
//    for the profile's Smith term (learnopengl: k = alpha / 2 for environment light).
//    E comes from tests/data/albedo_<profile>.csv, interpolated linearly in mu.
//
// Expected values per pixel are averages over the positions the integrator shades: `local`
// shades GL's 4 x 4 sub-sample centres exactly; `path` jitters uniformly over the pixel (the
// expectation is the pixel's area average, taken here on an 8 x 8 grid). mu comes from the
// analytic sphere hit of the pixel's camera ray (Camera::generateRay).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <glm/gtc/matrix_transform.hpp>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "accel/embree_scene.h"
#include "env/env_sampling.h"
#include "image/image_io.h"
#include "integrators/integrator.h"
#include "render_util.h"
#include "scene/procedural.h"
#include "scene/scene_file.h"
#include "test_util.h"

namespace plumb {
namespace {

// ---- Renders (the same set-up as src/cli/render.cpp) -----------------------------------

Film render(const Scene &scene, const std::string &integrator, RenderOptions o,
            RenderStats *stats = nullptr) {
    return test::renderFilm(scene, integrator, o, stats);
}
const Image &layer(const Film &film, const std::string &name) {
    return test::filmLayer(film, name);
}
std::string dumpFilm(const Film &film, const std::string &name) {
    return test::dumpFilm(film, "furnace", name);
}

// ---- The albedo table of tools/albedo_quadrature.cpp --------------------------------------

// E(mu, r) on the CSV's grid (mu = 1/32 .. 1 in steps of 1/32, r in the listed values),
// linear in mu between grid points. Interpolation error bound: on a cell of width h the
// linear interpolant is off by at most h^2 / 8 max |E''| (Davis 1975, Interpolation and
// Approximation, th. 3.1.1); E'' is estimated from the table's second divided differences
// at the cell's two nodes (and their neighbours), taken x 2 for safety. Printed per case.
class AlbedoTable {
  public:
    explicit AlbedoTable(const std::string &profile) {
        const std::string path = test::testData("albedo_" + profile + ".csv");
        std::ifstream in(path);
        if (!in) {
            ADD_FAILURE() << "cannot read " << path;
            return;
        }
        std::string line;
        while (std::getline(in, line)) {
            if (line.empty() || line[0] == '#' || line[0] == 'm') continue;
            std::istringstream s(line);
            double mu, r, E;
            char c1, c2;
            if (!(s >> mu >> c1 >> r >> c2 >> E)) continue;
            rows_[key(r)].push_back({mu, E});
        }
    }
    bool has(double r) const { return rows_.count(key(r)) > 0; }

    // E at mu, linear between the grid's points (clamped to its range).
    double E(double mu, double r) const {
        const auto &row = rows_.at(key(r));
        const size_t i = cell(row, mu);
        const double t = std::clamp((mu - row[i].mu) / (row[i + 1].mu - row[i].mu), 0.0, 1.0);
        return row[i].E + t * (row[i + 1].E - row[i].E);
    }
    // The interpolation error bound at mu (see the class comment).
    double bound(double mu, double r) const {
        const auto &row = rows_.at(key(r));
        const size_t i = cell(row, mu);
        const double h = row[i + 1].mu - row[i].mu;
        double e2 = 0;
        for (size_t j = std::max<size_t>(i, 1); j <= std::min(i + 1, row.size() - 2); ++j)
            e2 = std::max(e2, std::abs(secondDifference(row, j)));
        return 2.0 * h * h / 8.0 * e2;
    }

  private:
    struct Point {
        double mu, E;
    };
    static int key(double r) { return int(std::lround(r * 100.0)); }
    static size_t cell(const std::vector<Point> &row, double mu) {
        size_t i = 0;
        while (i + 2 < row.size() && mu > row[i + 1].mu) ++i;
        return i;
    }
    static double secondDifference(const std::vector<Point> &row, size_t j) {
        const Point &a = row[j - 1], &b = row[j], &c = row[j + 1];
        return 2.0 * ((c.E - b.E) / (c.mu - b.mu) - (b.E - a.E) / (b.mu - a.mu)) / (c.mu - a.mu);
    }
    std::map<int, std::vector<Point>> rows_;
};

// ---- Scenes ---------------------------------------------------------------------------------

constexpr float kSphereDistance = 4.f;
constexpr int kImageSize = 49;  // odd: the sphere's centre projects to a pixel centre

// An F0 = 1 metal sphere of radius 1 at the origin in a constant white environment, seen
// from +Z.
Scene metalSphere(Profile profile, float roughness) {
    Scene scene;
    scene.profile = profile;
    Material m;
    m.name = "F0 = 1 metal";
    m.baseColorFactor = glm::vec4(1.f);
    m.metallicFactor = 1.f;
    m.roughnessFactor = roughness;
    m.specularFactor = 1.f;
    scene.materials.push_back(m);
    Mesh mesh = makeSphere(1.f);
    mesh.material = 0;
    scene.meshes.push_back(std::move(mesh));
    Instance inst;
    inst.node = "sphere";
    scene.instances.push_back(inst);
    scene.environment.kind = Environment::Kind::Constant;
    scene.environment.constant = glm::vec3(1.f);
    scene.width = scene.height = kImageSize;
    scene.camera.cameraToWorld = glm::inverse(
        glm::lookAt(glm::vec3(0, 0, kSphereDistance), glm::vec3(0.f), glm::vec3(0, 1, 0)));
    scene.camera.yfov = glm::radians(35.f);
    return scene;
}

// mu = n.v where the ray through film position (px, py) meets the analytic unit sphere at the
// origin; false when it misses.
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

// ---- Furnace.LambertIsOne -------------------------------------------------------------------

TEST(Furnace, LambertIsOne) {
    // The scene as a user writes it: a scene file, loaded by the scene-file reader.
    const std::string dir = test::outputDir("furnace");
    const std::string file = dir + "/lambert_furnace.json";
    {
        std::ofstream out(file);
        out << R"({
  "description": "Furnace.LambertIsOne: a white Lambertian sphere in an open white box (5 inward walls), white sky",
  "objects": [
    {"shape": "sphere", "center": [0, -0.45, 0], "radius": 0.5, "material": {"name": "white", "baseColor": [1, 1, 1], "metallic": 0, "specularFactor": 0}},
    {"shape": "plane", "center": [0, -1, 0], "normal": [0, 1, 0], "size": [2, 2], "material": {"baseColor": [1, 1, 1], "metallic": 0, "specularFactor": 0}},
    {"shape": "plane", "center": [0, 1, 0], "normal": [0, -1, 0], "size": [2, 2], "material": {"baseColor": [1, 1, 1], "metallic": 0, "specularFactor": 0}},
    {"shape": "plane", "center": [0, 0, -1], "normal": [0, 0, 1], "size": [2, 2], "material": {"baseColor": [1, 1, 1], "metallic": 0, "specularFactor": 0}},
    {"shape": "plane", "center": [-1, 0, 0], "normal": [1, 0, 0], "size": [2, 2], "material": {"baseColor": [1, 1, 1], "metallic": 0, "specularFactor": 0}},
    {"shape": "plane", "center": [1, 0, 0], "normal": [-1, 0, 0], "size": [2, 2], "material": {"baseColor": [1, 1, 1], "metallic": 0, "specularFactor": 0}}
  ],
  "environment": {"constant": [1, 1, 1]},
  "camera": {"position": [0.3, 0.4, 4.5], "target": [0, -0.1, 0], "yfovDeg": 34},
  "image": {"width": 48, "height": 36}
})";
    }
    for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf}) {
        Scene scene = loadScene(file);
        scene.profile = profile;
        RenderOptions o;
        o.spp = 256;
        o.maxDepth = 64;
        o.seed = 11;
        RenderStats stats;
        const Film film = render(scene, "path", o, &stats);
        const Image &beauty = layer(film, ""), &var = layer(film, "variance");
        double sum = 0, worstZ = 0;
        int count = 0, outside = 0;
        std::ostringstream first;
        for (int y = 0; y < film.height(); ++y)
            for (int x = 0; x < film.width(); ++x) {
                const float *p = beauty.at(x, y);
                if (p[3] < 1.f) continue;  // background and silhouette pixels
                for (int c = 0; c < 3; ++c) {
                    const double sigma = std::sqrt(double(var.at(x, y)[c]));
                    const double err = std::abs(double(p[c]) - 1.0);
                    worstZ = std::max(worstZ, err / std::max(sigma, 1e-12));
                    if (err > 5 * sigma + 1e-4 && outside++ == 0)
                        first << "pixel (" << x << ", " << y << ") channel " << c
                              << ": expected 1, seen " << p[c] << ", sigma " << sigma;
                    sum += p[c];
                }
                ++count;
            }
        const double mean = sum / (3.0 * count);
        std::cout << "[ measured ] Furnace.LambertIsOne " << profileName(profile) << ": " << count
                  << " pixels, mean " << mean << " (error " << (mean - 1) * 100 << "%), max |z| "
                  << worstZ << ", " << stats.nanSamples << " NaN samples\n";
        EXPECT_GT(count, 500);
        const bool bad = outside > 0 || std::abs(mean - 1) > 0.002 || stats.nanSamples > 0;
        const std::string where =
            bad ? dumpFilm(film, std::string("lambert_") + profileName(profile)) : "";
        EXPECT_EQ(outside, 0) << profileName(profile) << " path spp 256 max depth 64: " << outside
                              << " pixel channels beyond 5 sigma + 1e-4 of 1; first: "
                              << first.str() << "; render: " << where;
        EXPECT_NEAR(mean, 1.0, 0.002)
            << profileName(profile)
            << ": mean over the surface pixels, expected 1 within 0.2%; render: " << where;
        EXPECT_EQ(stats.nanSamples, 0u) << where;
    }
}

// ---- Furnace.MetalMatchesQuadrature ---------------------------------------------------------

struct MetalFigures {
    int pixels = 0, outside = 0;
    double meanRel = 0, meanAbsRel = 0, worstZ = 0, worstBound = 0;
    std::string first;
};

// Compares a render of metalSphere against E. `subsamples`: the film positions the
// integrator shades in a pixel (offsets in [0, 1)^2).
MetalFigures compareWithAlbedo(const Film &film, const Camera &camera, const AlbedoTable &table,
                               float roughness, const std::vector<glm::vec2> &subsamples) {
    constexpr double kMinMu = 0.1;  // silhouette pixels have coverage < 1 or mu below this
    MetalFigures f;
    const Image &beauty = layer(film, ""), &var = layer(film, "variance");
    double sumRel = 0, sumAbsRel = 0;
    for (int y = 0; y < film.height(); ++y)
        for (int x = 0; x < film.width(); ++x) {
            const float *p = beauty.at(x, y);
            if (p[3] < 1.f) continue;
            double expected = 0, bound = 0, mu = 0;
            bool ok = true;
            for (glm::vec2 s : subsamples) {
                ok = ok && sphereMu(camera, float(x) + s.x, float(y) + s.y, mu) && mu >= kMinMu;
                if (!ok) break;
                expected += table.E(mu, roughness);
                bound = std::max(bound, table.bound(mu, roughness));
            }
            if (!ok) continue;
            expected /= double(subsamples.size());
            f.worstBound = std::max(f.worstBound, bound);
            const double sigma = std::sqrt(double(var.at(x, y)[0]));
            // Tolerance: the noise, the interpolation bound, and 1e-4 for the tessellated
            // sphere (normals within 1.2e-4 of the analytic ones, procedural.cpp).
            const double err = double(p[0]) - expected;
            const double tol = 5 * sigma + bound + 1e-4;
            f.worstZ = std::max(f.worstZ, std::abs(err) / std::max(sigma, 1e-12));
            if (std::abs(err) > tol && f.outside++ == 0) {
                std::ostringstream s;
                s << "pixel (" << x << ", " << y << ") mu " << mu << ": expected " << expected
                  << ", seen " << p[0] << ", sigma " << sigma << ", interpolation bound " << bound;
                f.first = s.str();
            }
            sumRel += err / expected;
            sumAbsRel += std::abs(err) / expected;
            ++f.pixels;
        }
    f.meanRel = sumRel / std::max(f.pixels, 1);
    f.meanAbsRel = sumAbsRel / std::max(f.pixels, 1);
    return f;
}

TEST(Furnace, MetalMatchesQuadrature) {
    // 1 - ln 2: E(1, 1) for every Smith form (alpha = 1 makes D = 1/pi, and at normal
    // incidence int G / (4 NoL) NoL / pi dl reduces to it; tools/albedo_quadrature.cpp).
    const double kAnchor = 1.0 - std::log(2.0);
    const int centre = kImageSize / 2;
    for (Profile profile : {Profile::LearnOpenGL, Profile::Gltf}) {
        const AlbedoTable table(profileName(profile));
        for (float roughness : {0.25f, 0.5f, 0.75f, 1.f}) {
            ASSERT_TRUE(table.has(roughness)) << "albedo CSV lacks roughness " << roughness;
            const Scene scene = metalSphere(profile, roughness);
            const Camera camera(scene.camera, scene.width, scene.height, scene.worldBounds());
            for (const std::string integrator : {"path", "local"}) {
                RenderOptions o;
                o.seed = 3;
                o.maxDepth = 1;
                std::vector<glm::vec2> subsamples;
                if (integrator == "path") {
                    o.spp = 256;
                    for (int b = 0; b < 8; ++b)
                        for (int a = 0; a < 8; ++a)
                            subsamples.push_back({(a + 0.5f) / 8.f, (b + 0.5f) / 8.f});
                } else {
                    o.spp = 32;  // environment samples per sub-sample, 4 x 4 sub-samples
                    for (int b = 0; b < o.ssaa; ++b)
                        for (int a = 0; a < o.ssaa; ++a)
                            subsamples.push_back(subsampleCentre(0, 0, a, b, o.ssaa));
                }
                RenderStats stats;
                const Film film = render(scene, integrator, o, &stats);
                const MetalFigures f =
                    compareWithAlbedo(film, camera, table, roughness, subsamples);
                std::ostringstream what;
                what << profileName(profile) << " roughness " << roughness << " " << integrator
                     << " spp " << o.spp;
                std::cout << "[ measured ] Furnace.MetalMatchesQuadrature " << what.str() << ": "
                          << f.pixels << " pixels, mean relative error " << f.meanRel * 100
                          << "%, mean |relative error| " << f.meanAbsRel * 100 << "%, max |z| "
                          << f.worstZ << ", max interpolation bound " << f.worstBound << "\n";
                const float *c = layer(film, "").at(centre, centre);
                const double cSigma =
                    std::sqrt(double(layer(film, "variance").at(centre, centre)[0]));
                const bool anchorBad =
                    roughness == 1.f && std::abs(c[0] - kAnchor) > 5 * cSigma + 2e-4;
                const bool bad = f.outside > 0 || std::abs(f.meanRel) > 0.005 || anchorBad ||
                                 stats.nanSamples > 0;
                const std::string where =
                    bad ? dumpFilm(film, "metal_" + std::string(profileName(profile)) + "_r" +
                                             std::to_string(int(roughness * 100)) + "_" +
                                             integrator)
                        : "";
                EXPECT_GT(f.pixels, 900) << what.str();
                EXPECT_EQ(f.outside, 0)
                    << what.str() << ": " << f.outside << " of " << f.pixels
                    << " pixels beyond 5 sigma + bound + 1e-4 of E; first: " << f.first
                    << "; render: " << where;
                EXPECT_LT(std::abs(f.meanRel), 0.005)
                    << what.str() << ": mean relative error " << f.meanRel * 100
                    << "%, allowed 0.5%; render: " << where;
                EXPECT_EQ(stats.nanSamples, 0u) << what.str();
                if (roughness == 1.f) {
                    std::cout << "[ measured ]   centre pixel " << c[0]
                              << " vs 1 - ln 2 = " << kAnchor << " (sigma " << cSigma << ")\n";
                    EXPECT_FALSE(anchorBad)
                        << what.str() << ": centre pixel (mu ~ 1): expected 1 - ln 2 = " << kAnchor
                        << ", seen " << c[0] << ", sigma " << cSigma << "; render: " << where;
                }
            }
        }
    }
}

}  // namespace
}  // namespace plumb
