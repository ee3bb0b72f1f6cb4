// The Embree layer: the only file that includes Embree. It builds one Embree geometry per
// mesh (a child scene each) and one instance per scene Instance, so meshes a glTF reuses
// are stored once. Back faces of single-sided materials and alpha-MASK cut-outs are
// rejected in intersection filters, so every hit the renderer sees is one GL would draw.
#pragma once

#include <atomic>  // kept: integrators/local.cpp and path.cpp get std::atomic from here
#include <cstdint>
#include <glm/glm.hpp>
#include <memory>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace plumb {

struct Hit {
    float t = 0.f;
    int instance = -1;         // index into Scene::instances
    int prim = -1;             // triangle index within the instance's mesh
    float b1 = 0.f, b2 = 0.f;  // barycentrics of vertices 1 and 2 (vertex 0: 1 - b1 - b2)
};

// One ray as the renderer cast it (benchmark recording, below).
struct RecordedRay {
    glm::vec3 o, d;
    float tmin, tmax;
    bool shadow;  // occluded() rather than intersect()
};

struct ThreadRecord;  // embree_scene.cpp: one thread's ray counts and recording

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

    // Rays traced so far (closest-hit and shadow), for the renderer's summary. Counted per
    // thread (one shared atomic counter took a third of a 2-thread render's time in
    // cache-line traffic: docs/PERFORMANCE.md) and summed here: call them while no rays
    // are in flight.
    uint64_t intersectCount() const;
    uint64_t occludedCount() const;

    // Benchmark hook (tools/bench_path.cpp): while recording, every `every`-th ray that
    // each thread casts through intersect() or occluded() is appended to that thread's own
    // list, so the renderer's ray mix can be re-traced alone. Off by default, and then one
    // predictable branch per ray. Start and stop it only while no rays are in flight.
    void startRecording(unsigned every = 1);
    // Stops recording and returns the rays, thread by thread, each in its casting order.
    std::vector<RecordedRay> stopRecording();
    // Re-traces rays[0, count) with bare rtcIntersect1 / rtcOccluded1 (the same filters and
    // context as intersect() and occluded(), none of their bookkeeping); returns the number
    // of hits. Single-threaded: the caller splits the work.
    uint64_t retrace(const RecordedRay *rays, size_t count) const;

    struct Impl;

  private:
    void record(ThreadRecord &r, const RecordedRay &ray) const;
    std::unique_ptr<Impl> impl_;
};

// The error path of EmbreeScene's constructor (tests/accel_test.cpp): a fresh device asked
// for a vertex buffer it refuses (2^40 vertices); returns the DeviceError's message, ""
// when nothing was thrown. EmbreeScene throws DeviceError (core/error.h) when any step of
// its build fails (out of memory above all), so that no scene is judged without its
// geometry.
std::string embreeRefusedRequestMessage();

// Moves a ray origin off the surface at p with geometric normal ng (unit, on the side the
// new ray leaves towards), by a few ULPs of p's coordinates: Waechter and Binder 2019, "A
// Fast and Robust Method for Avoiding Self-Intersection" (Ray Tracing Gems, chapter 6).
glm::vec3 offsetRayOrigin(glm::vec3 p, glm::vec3 ng);

}  // namespace plumb
