// The Embree layer: the only file that includes Embree. It builds one Embree geometry per
// mesh (a child scene each) and one instance per scene Instance, so meshes a glTF reuses
// are stored once. Back faces of single-sided materials and alpha-MASK cut-outs are
// rejected in intersection filters, so every hit the renderer sees is one GL would draw.
#pragma once

#include <atomic>
#include <glm/glm.hpp>
#include <memory>

#include "scene/scene.h"

namespace plumb {

struct Hit {
    float t = 0.f;
    int instance = -1;  // index into Scene::instances
    int prim = -1;      // triangle index within the instance's mesh
    float b1 = 0.f, b2 = 0.f;  // barycentrics of vertices 1 and 2 (vertex 0: 1 - b1 - b2)
};

class EmbreeScene {
public:
    explicit EmbreeScene(const Scene &scene);
    ~EmbreeScene();
    EmbreeScene(const EmbreeScene &) = delete;
    EmbreeScene &operator=(const EmbreeScene &) = delete;

    // Closest hit along o + t d for t in (tmin, tmax); d need not be normalised (t is in
    // units of |d|).
    bool intersect(glm::vec3 o, glm::vec3 d, float tmin, float tmax, Hit &hit) const;
    // Whether anything lies along o + t d for t in (tmin, tmax).
    bool occluded(glm::vec3 o, glm::vec3 d, float tmin, float tmax) const;

    // Rays traced so far (closest-hit and shadow), for the renderer's summary.
    uint64_t intersectCount() const { return intersects_.load(std::memory_order_relaxed); }
    uint64_t occludedCount() const { return occludeds_.load(std::memory_order_relaxed); }

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
    mutable std::atomic<uint64_t> intersects_{0}, occludeds_{0};
};

// Moves a ray origin off the surface at p with geometric normal ng (unit, on the side the
// new ray leaves towards), by a few ULPs of p's coordinates: Waechter and Binder 2019, "A
// Fast and Robust Method for Avoiding Self-Intersection" (Ray Tracing Gems, chapter 6).
glm::vec3 offsetRayOrigin(glm::vec3 p, glm::vec3 ng);

}  // namespace plumb
