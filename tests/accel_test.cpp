// The Embree layer and the course-level shading models of raster-equivalent:
//  - Accel.*: what a ray hits is what GL draws: single-sided back faces are skipped (for
//    camera and shadow rays), double-sided ones are hit; alpha-MASK texels below the cutoff
//    let rays through; instanced meshes land where their model matrix puts them; a ray
//    leaving a surface at a grazing angle does not hit that surface again.
//  - ShadingModels.*: raster-equivalent's unlit, mirror and blinn-phong models against
//    their closed forms (docs/CONVENTIONS.md "Shading models").
#include <array>
#include <glm/gtc/matrix_transform.hpp>
#include <limits>
#include <memory>

#include "accel/embree_scene.h"
#include "cube_util.h"
#include "env/ibl_tables.h"
#include "integrators/integrator.h"
#include "render_util.h"
#include "scene/procedural.h"
#include "test_util.h"

namespace plumb {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

int addObject(Scene &scene, Mesh mesh, const Material &m, const glm::mat4 &model) {
    scene.materials.push_back(m);
    mesh.material = int(scene.materials.size()) - 1;
    scene.meshes.push_back(std::move(mesh));
    Instance inst;
    inst.mesh = int(scene.meshes.size()) - 1;
    inst.model = model;
    inst.normalMatrix = glm::transpose(glm::inverse(glm::mat3(model)));
    inst.objectId = int(scene.instances.size());
    scene.instances.push_back(inst);
    return inst.objectId;
}

TEST(Accel, SingleSidedBackFacesAreSkipped) {
    for (bool doubleSided : {false, true}) {
        Scene scene;
        Material m;
        m.doubleSided = doubleSided;
        addObject(scene, makePlane({0, 0, 1}, {2, 2}, 1), m, glm::mat4(1.f));
        EmbreeScene accel(scene);
        Hit hit;
        // From the front (+Z side) the plane is always hit.
        EXPECT_TRUE(accel.intersect({0, 0, 5}, {0, 0, -1}, 0.f, kInf, hit));
        EXPECT_NEAR(hit.t, 5.f, 1e-5f);
        // From behind only when double-sided, for camera and shadow rays alike.
        EXPECT_EQ(accel.intersect({0, 0, -5}, {0, 0, 1}, 0.f, kInf, hit), doubleSided)
            << (doubleSided ? "double" : "single") << "-sided plane seen from behind";
        EXPECT_EQ(accel.occluded({0, 0, -5}, {0, 0, 1}, 0.f, kInf), doubleSided);
    }
}

TEST(Accel, MirroredInstanceKeepsItsFrontFace) {
    // A model matrix with det < 0 (scale -1 in x) flips the triangles' world winding; GL's
    // glFrontFace(sign det M) keeps the object-space front, and so must the ray tracer.
    Scene scene;
    Material m;
    addObject(scene, makePlane({0, 0, 1}, {2, 2}, 1), m,
              glm::scale(glm::mat4(1.f), glm::vec3(-1.f, 1.f, 1.f)));
    EmbreeScene accel(scene);
    Hit hit;
    EXPECT_TRUE(accel.intersect({0.3f, 0, 5}, {0, 0, -1}, 0.f, kInf, hit))
        << "the front of a mirrored instance must stay visible";
    EXPECT_FALSE(accel.intersect({0.3f, 0, -5}, {0, 0, 1}, 0.f, kInf, hit));
}

TEST(Accel, AlphaMaskCutsOut) {
    // A 2x1 texture: left texel alpha 0, right texel alpha 1, sampled with nearest-like
    // positions far from the texel boundary (bilinear weights are 1 there).
    Scene scene;
    Image img(2, 1, 4, 1.f);
    img.at(0, 0)[3] = 0.f;
    Texture tex = makeTexture("mask", img, 8, TextureEncoding::Linear);
    tex.wrapS = tex.wrapT = Wrap::ClampToEdge;
    scene.textures.push_back(tex);
    Material m;
    m.alphaMode = AlphaMode::Mask;
    m.alphaCutoff = 0.5f;
    m.baseColorTexture.texture = 0;
    addObject(scene, makePlane({0, 0, 1}, {2, 2}, 1), m, glm::mat4(1.f));
    EmbreeScene accel(scene);
    Hit hit;
    // u runs along +X: x = -0.8 is u = 0.1 (alpha 0), x = +0.8 is u = 0.9 (alpha 1).
    EXPECT_FALSE(accel.intersect({-0.8f, 0, 5}, {0, 0, -1}, 0.f, kInf, hit))
        << "alpha 0 < cutoff: the ray must pass";
    EXPECT_TRUE(accel.intersect({0.8f, 0, 5}, {0, 0, -1}, 0.f, kInf, hit));
    EXPECT_FALSE(accel.occluded({-0.8f, 0, 5}, {0, 0, -1}, 0.f, kInf));
    EXPECT_TRUE(accel.occluded({0.8f, 0, 5}, {0, 0, -1}, 0.f, kInf));
}

TEST(Accel, InstancesShareOneMesh) {
    Scene scene;
    Material m;
    Mesh sphere = makeSphere(0.5f, 16);
    addObject(scene, sphere, m, glm::translate(glm::mat4(1.f), glm::vec3(-2, 0, 0)));
    // A second instance of the same mesh (as a glTF that reuses it).
    Instance second = scene.instances[0];
    second.model = glm::translate(glm::mat4(1.f), glm::vec3(2, 0, 0));
    second.objectId = 1;
    scene.instances.push_back(second);
    EmbreeScene accel(scene);
    Hit hit;
    ASSERT_TRUE(accel.intersect({2, 0, 5}, {0, 0, -1}, 0.f, kInf, hit));
    EXPECT_EQ(hit.instance, 1);
    EXPECT_NEAR(hit.t, 4.5f, 2e-3f);
    ASSERT_TRUE(accel.intersect({-2, 0, 5}, {0, 0, -1}, 0.f, kInf, hit));
    EXPECT_EQ(hit.instance, 0);
    EXPECT_FALSE(accel.intersect({0, 0, 5}, {0, 0, -1}, 0.f, kInf, hit));
}

TEST(Accel, OffsetRayOriginAvoidsSelfIntersection) {
    // Rays leaving a far-from-origin, tilted surface at grazing angles must not hit it.
    Scene scene;
    Material m;
    const glm::mat4 model = glm::rotate(glm::translate(glm::mat4(1.f), glm::vec3(1000, 250, -40)),
                                        0.7f, glm::normalize(glm::vec3(1, 2, 3)));
    addObject(scene, makePlane({0, 1, 0}, {50, 50}, 8), m, model);
    EmbreeScene accel(scene);
    const glm::vec3 n = glm::normalize(glm::mat3(model) * glm::vec3(0, 1, 0));
    const glm::vec3 t = glm::normalize(glm::mat3(model) * glm::vec3(1, 0, 0));
    int selfHits = 0, tries = 0;
    for (int i = 0; i < 400; ++i) {
        const glm::vec3 from =
            glm::vec3(model * glm::vec4(0.37f * (i % 20) - 3.f, 5.f, 0.29f * (i / 20) - 3.f, 1.f));
        Hit hit;
        if (!accel.intersect(from, -n, 0.f, kInf, hit)) continue;
        const glm::vec3 p = from - n * hit.t;
        const float grazing = 1e-3f * float(1 + i % 7);
        const glm::vec3 d = glm::normalize(t + grazing * n);
        ++tries;
        Hit again;
        if (accel.intersect(offsetRayOrigin(p, n), d, 0.f, kInf, again)) ++selfHits;
    }
    EXPECT_GT(tries, 300);
    EXPECT_EQ(selfHits, 0) << "of " << tries << " grazing rays leaving the surface";
}

// ---- raster-equivalent's course-level models -----------------------------------------------

struct Rendered {
    Film film;
    Camera camera;
};

Rendered renderModel(const Scene &scene, ShadingModel model, int ssaa) {
    // The course-level models read no IBL table (materials/programs.h): small
    // tables, no cache, so that a cold cache costs no 30 s of full-size tables (the defaults
    // of env/ibl_tables.h) and the test writes nothing under the user's cache folder.
    IblOptions io;
    io.quiet = true;
    io.useCache = false;
    io.irradianceSize = 4;
    io.prefilterBaseSize = 16;
    io.brdfLutSize = 16;
    const IblTables tables = buildIblTables(scene.environment, scene.profile, io);
    RenderOptions o;
    o.ssaa = ssaa;
    o.model = model;
    Film film = test::renderFilm(scene, "raster-equivalent", o, nullptr, &tables);
    return {std::move(film), Camera(scene.camera, scene.width, scene.height, scene.worldBounds())};
}

Scene planeScene(glm::vec3 baseColor) {
    Scene scene;
    Material m;
    m.baseColorFactor = glm::vec4(baseColor, 1.f);
    addObject(scene, makePlane({0, 0, 1}, {4, 4}, 2), m, glm::mat4(1.f));
    scene.width = 24;
    scene.height = 16;
    scene.camera.cameraToWorld = glm::translate(glm::mat4(1.f), glm::vec3(0.1f, -0.2f, 3.f));
    scene.camera.yfov = glm::radians(30.f);
    return scene;
}

TEST(ShadingModels, UnlitIsBaseColor) {
    Scene scene = planeScene({0.2f, 0.5f, 0.9f});
    Rendered r = renderModel(scene, ShadingModel::Unlit, 2);
    const float *p = r.film.pixel(0, 12, 8);
    EXPECT_FLOAT_EQ(p[0], 0.2f);
    EXPECT_FLOAT_EQ(p[1], 0.5f);
    EXPECT_FLOAT_EQ(p[2], 0.9f);
}

TEST(ShadingModels, BlinnPhongMatchesClosedForm) {
    // One sub-sample per pixel at its centre: the plane z = 0 under a point light, shaded
    // with the formula of docs/CONVENTIONS.md "Shading models",
    // albedo (ambient + NoL E) + specular NoH^shininess E, E = colour x intensity / d^2,
    // computed here from the pixel's ray.
    Scene scene = planeScene({0.6f, 0.4f, 0.3f});
    Light l;
    l.position = {0.5f, 0.7f, 1.5f};
    l.intensity = 3.f;
    l.color = {1.f, 0.9f, 0.8f};
    scene.lights.push_back(l);
    Rendered r = renderModel(scene, ShadingModel::BlinnPhong, 1);
    double worst = 0;
    for (int y = 0; y < scene.height; ++y)
        for (int x = 0; x < scene.width; ++x) {
            const Ray ray = r.camera.generateRay(x + 0.5f, y + 0.5f);
            const float t = -ray.origin.z / ray.dir.z;
            const glm::dvec3 p = glm::dvec3(ray.origin) + double(t) * glm::dvec3(ray.dir);
            const glm::dvec3 toL = glm::dvec3(l.position) - p;
            const double d2 = glm::dot(toL, toL);
            const glm::dvec3 L = toL / std::sqrt(d2), V = -glm::dvec3(ray.dir);
            const glm::dvec3 H = glm::normalize(L + V);
            const glm::dvec3 E = glm::dvec3(l.color) * double(l.intensity) / d2;
            const glm::dvec3 albedo(0.6, 0.4, 0.3);
            const glm::dvec3 expect = albedo * (0.1 + std::max(L.z, 0.0) * E) +
                                      0.2 * std::pow(std::max(H.z, 0.0), 32.0) * E;
            const float *px = r.film.pixel(0, x, y);
            for (int c = 0; c < 3; ++c)
                worst = std::max(worst, std::abs(px[c] - expect[c]) / std::max(expect[c], 1e-3));
        }
    EXPECT_LT(worst, 1e-4) << "blinn-phong vs its closed form, worst relative error";
}

TEST(ShadingModels, MirrorReflectsEnvironmentAlongInterpolatedNormal) {
    // A direction-coded environment (each texel stores its own centre direction): the
    // mirror's pixel, normalised, is the reflection of the pixel's ray about the plane's
    // normal z, d' = (d.x, d.y, -d.z), computed here, to within a texel (1/32 of a face).
    Scene scene = planeScene({1, 1, 1});
    const int n = 32;
    scene.environment =
        test::cubeEnvironment(test::cubeFromDirections(n, [](glm::vec3 d) { return d; }), true);
    Rendered r = renderModel(scene, ShadingModel::Mirror, 1);
    double worst = 0;
    for (int y = 0; y < scene.height; ++y)
        for (int x = 0; x < scene.width; ++x) {
            const Ray ray = r.camera.generateRay(x + 0.5f, y + 0.5f);
            const glm::vec3 expect(ray.dir.x, ray.dir.y, -ray.dir.z);
            const float *p = r.film.pixel(0, x, y);
            const glm::vec3 seen = glm::normalize(glm::vec3(p[0], p[1], p[2]));
            worst = std::max<double>(worst, std::acos(std::min(1.f, glm::dot(seen, expect))));
        }
    EXPECT_LT(worst, 2.0 / n) << "mirror direction off by " << worst << " rad";
}

}  // namespace
}  // namespace plumb
