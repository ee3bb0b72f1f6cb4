// The one camera model: GL's matrices and the path tracer's rays must agree to 1e-4 pixel.
#include <glm/gtc/matrix_transform.hpp>
#include <random>

#include "scene/camera.h"
#include "test_util.h"

namespace plumb {
namespace {

struct Case {
    const char *name;
    CameraDesc desc;
    int width, height;
};

std::vector<Case> cases() {
    std::vector<Case> out;
    CameraDesc a;  // at the origin looking down -Z
    a.yfov = glm::radians(40.f);
    out.push_back({"origin square", a, 64, 64});
    CameraDesc b;
    b.cameraToWorld = glm::inverse(
        glm::lookAt(glm::vec3(3, 2, 5), glm::vec3(0.2f, -0.1f, 0), glm::vec3(0, 1, 0)));
    b.yfov = glm::radians(65.f);
    b.znear = 0.05f;
    b.zfar = 40.f;
    out.push_back({"lookAt wide", b, 320, 180});
    CameraDesc c = b;  // a glTF camera node may carry scale: it must not leak into rays
    c.cameraToWorld = c.cameraToWorld * glm::scale(glm::mat4(1.f), glm::vec3(2.f, 0.5f, 3.f));
    c.yfov = glm::radians(20.f);
    out.push_back({"scaled node tall", c, 90, 200});
    return out;
}

TEST(Camera, ProjectionMatchesRays) {
    Bounds bounds;
    bounds.extend(glm::vec3(-1.f));
    bounds.extend(glm::vec3(1.f));
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    for (const Case &k : cases()) {
        Camera cam(k.desc, k.width, k.height, bounds);
        double worst = 0.0;
        for (int i = 0; i < 2000; ++i) {
            float px = u(rng) * k.width, py = u(rng) * k.height;
            Ray ray = cam.generateRay(px, py);
            float t = ray.tmin + u(rng) * (cam.zfar() - cam.znear()) * 0.9f;
            // The point on the (float) ray, formed in double so that the test measures
            // the camera model, not the round-off of forming a point near the eye.
            const glm::dvec3 pw = glm::dvec3(ray.origin) + double(t) * glm::dvec3(ray.dir);
            glm::vec2 p = cam.project(pw);
            worst = std::max<double>(worst, glm::length(p - glm::vec2(px, py)));
        }
        EXPECT_LT(worst, 1e-4) << k.name << ": the GL projection of points on a pixel's ray lands "
                               << worst << " pixels away from that pixel (expected < 1e-4 px)";
    }
}

TEST(Camera, RaysStartAtTheNearPlane) {
    Bounds bounds;
    bounds.extend(glm::vec3(-1.f));
    bounds.extend(glm::vec3(1.f));
    for (const Case &k : cases()) {
        Camera cam(k.desc, k.width, k.height, bounds);
        for (glm::vec2 film : {glm::vec2(0.5f, 0.5f), glm::vec2(k.width * 0.5f, k.height * 0.5f),
                               glm::vec2(k.width - 0.5f, 3.25f)}) {
            Ray ray = cam.generateRay(film.x, film.y);
            glm::vec3 start = ray.origin + ray.tmin * ray.dir;
            // Float positions carry ~1e-7 relative error of their magnitude.
            const float tol = 4e-7f * (glm::length(start) + glm::length(ray.origin)) + 1e-7f;
            EXPECT_NEAR(cam.viewDepth(start), cam.znear(), tol)
                << k.name << ": ray start's view depth should equal near";
            glm::vec4 clip = cam.projection() * cam.view() * glm::vec4(start, 1.f);
            EXPECT_NEAR(clip.z / clip.w, -1.f, 1e-3f)
                << k.name << ": the ray start should sit on GL's near clip plane (z_ndc = -1)";
            EXPECT_NEAR(glm::length(ray.dir), 1.f, 1e-6f);
        }
    }
}

TEST(Camera, PixelCentresAndOrientation) {
    // Row 0 is the top of the image; x grows to the right.
    CameraDesc d;
    Bounds b;
    Camera cam(d, 100, 50, b);
    Ray topLeft = cam.generateRay(0.5f, 0.5f);
    EXPECT_LT(topLeft.dir.x, 0.f) << "pixel (0, 0) must look left";
    EXPECT_GT(topLeft.dir.y, 0.f) << "pixel (0, 0) must look up";
    Ray centre = cam.generateRay(50.f, 25.f);
    EXPECT_NEAR(centre.dir.z, -1.f, 1e-6f) << "the film centre looks down -Z";
    // The vertical field of view spans the image height exactly.
    Ray top = cam.generateRay(50.f, 0.f), bottom = cam.generateRay(50.f, 50.f);
    float angle = std::acos(glm::dot(top.dir, bottom.dir));
    EXPECT_NEAR(angle, d.yfov, 1e-5f);
}

TEST(Camera, FramingFitsBounds) {
    Bounds b;
    b.extend(glm::vec3(-0.01f, 0.002f, -0.003f));
    b.extend(glm::vec3(0.007f, 0.02f, 0.004f));  // millimetre-sized, like BoomBox
    for (auto [w, h] : {std::pair{64, 64}, std::pair{200, 50}, std::pair{50, 200}}) {
        CameraDesc d = frameBounds(b, glm::radians(40.f), w, h);
        Camera cam(d, w, h, b);
        // Every corner of the box projects inside the image and in front of near.
        for (int i = 0; i < 8; ++i) {
            glm::vec3 p(i & 1 ? b.hi.x : b.lo.x, i & 2 ? b.hi.y : b.lo.y, i & 4 ? b.hi.z : b.lo.z);
            glm::vec2 f = cam.project(p);
            EXPECT_TRUE(f.x > 0 && f.x < w && f.y > 0 && f.y < h)
                << w << "x" << h << ": corner " << i << " projects to (" << f.x << ", " << f.y
                << "), outside the image";
            float z = cam.viewDepth(p);
            EXPECT_TRUE(z > cam.znear() && z < cam.zfar())
                << "corner depth " << z << " outside [" << cam.znear() << ", " << cam.zfar() << "]";
        }
    }
}

}  // namespace
}  // namespace plumb
