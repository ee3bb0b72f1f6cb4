#include "accel/embree_scene.h"

#include <embree3/rtcore.h>
#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include "core/error.h"

namespace plumb {

// One thread's ray counts, and its recorded rays while recording (`seen` counts the rays it
// cast since startRecording).
struct ThreadRecord {
    uint64_t intersects = 0, occludeds = 0;
    uint64_t seen = 0;
    std::vector<RecordedRay> rays;
};

namespace {

// What a filter needs to know about one mesh's geometry.
struct GeometryData {
    const Mesh *mesh;
    const Material *material;
    const Texture *baseColor;  // for alpha MASK; null when the material has none
    bool cullBackFaces;
    bool alphaMask;
};

// The extended context (Embree 3 tutorials' pattern): filters receive it and read the
// world-space ray direction and the instances' normal matrices from it.
struct Context {
    RTCIntersectContext rtc;
    glm::vec3 worldDir;
    const std::vector<Instance> *instances;
};

// Embree's name for an error code (rtcore_device.h).
const char *embreeErrorName(RTCError code) {
    switch (code) {
        case RTC_ERROR_NONE:
            return "no error";
        case RTC_ERROR_UNKNOWN:
            return "unknown error";
        case RTC_ERROR_INVALID_ARGUMENT:
            return "invalid argument";
        case RTC_ERROR_INVALID_OPERATION:
            return "invalid operation";
        case RTC_ERROR_OUT_OF_MEMORY:
            return "out of memory";
        case RTC_ERROR_UNSUPPORTED_CPU:
            return "unsupported CPU";
        case RTC_ERROR_CANCELLED:
            return "cancelled";
    }
    return "unknown error code";
}

// The first error the device reported since the last check (Embree 3 reports errors to
// the device's error function and keeps only a code for rtcGetDeviceError; the function
// keeps the message as well). Embree may call it from its build threads.
struct EmbreeErrorLog {
    std::mutex mutex;
    RTCError code = RTC_ERROR_NONE;
    std::string message;

    static void record(void *self, RTCError code, const char *message) {
        auto *log = static_cast<EmbreeErrorLog *>(self);
        std::lock_guard<std::mutex> lock(log->mutex);
        if (log->code != RTC_ERROR_NONE) return;
        log->code = code;
        log->message = message ? message : "";
    }
};

// A geometry reference released when it goes out of scope (what it was attached to keeps
// its own).
void releaseGeometry(RTCGeometry g) {
    rtcReleaseGeometry(g);
}
using GeometryRef = std::unique_ptr<RTCGeometryTy, void (*)(RTCGeometry)>;

std::string embreeErrorText(RTCError code, const std::string &message) {
    std::string s =
        "Embree error " + std::to_string(int(code)) + " (" + embreeErrorName(code) + ")";
    if (!message.empty() && message != embreeErrorName(code)) s += ": " + message;
    return s;
}

void checkEmbreeDevice(RTCDevice device, EmbreeErrorLog &log, const std::string &what) {
    const RTCError pending = rtcGetDeviceError(device);  // also clears it
    std::lock_guard<std::mutex> lock(log.mutex);
    const RTCError code = log.code != RTC_ERROR_NONE ? log.code : pending;
    if (code == RTC_ERROR_NONE) return;
    throw DeviceError(embreeErrorText(code, log.code != RTC_ERROR_NONE ? log.message : "") +
                      " while " + what);
}

// Rejects the hit when it is a back face of a single-sided material, or an alpha-MASK
// texel below the cutoff (glTF 2.0 section 3.9.4).
void filter(const RTCFilterFunctionNArguments *args) {
    const GeometryData *g = static_cast<const GeometryData *>(args->geometryUserPtr);
    const Context *ctx = reinterpret_cast<const Context *>(args->context);
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1) continue;
        const unsigned prim = RTCHitN_primID(args->hit, args->N, i);
        const unsigned inst = RTCHitN_instID(args->hit, args->N, i, 0);
        const uint32_t *tri = &g->mesh->indices[3 * prim];
        if (g->cullBackFaces) {
            // The front side is the side of the object-space counter-clockwise normal,
            // carried to world space by the normal matrix (for det M < 0 this is the
            // side GL's glFrontFace(sign det M) keeps).
            const glm::vec3 &p0 = g->mesh->positions[tri[0]];
            glm::vec3 ngObj =
                glm::cross(g->mesh->positions[tri[1]] - p0, g->mesh->positions[tri[2]] - p0);
            glm::vec3 ng = (*ctx->instances)[inst].normalMatrix * ngObj;
            if (glm::dot(ng, ctx->worldDir) >= 0.f) {
                args->valid[i] = 0;
                continue;
            }
        }
        if (g->alphaMask) {
            const float b1 = RTCHitN_u(args->hit, args->N, i),
                        b2 = RTCHitN_v(args->hit, args->N, i);
            float alpha = g->material->baseColorFactor.a;
            if (g->baseColor) {
                glm::vec2 uv = (1.f - b1 - b2) * g->mesh->uv0[tri[0]] + b1 * g->mesh->uv0[tri[1]] +
                               b2 * g->mesh->uv0[tri[2]];
                alpha *= sampleBilinear(*g->baseColor, uv).a;
            }
            if (alpha < g->material->alphaCutoff) args->valid[i] = 0;
        }
    }
}

}  // namespace

struct EmbreeScene::Impl {
    RTCDevice device = nullptr;
    RTCScene top = nullptr;
    std::vector<RTCScene> meshScenes;
    EmbreeErrorLog errors;
    std::vector<GeometryData> geometry;
    const Scene *scene = nullptr;
    // Per-thread counts and recordings. ets_key_per_instance: local() is one native TLS
    // lookup; cache-aligned, so two threads never write to one cache line.
    tbb::enumerable_thread_specific<ThreadRecord, tbb::cache_aligned_allocator<ThreadRecord>,
                                    tbb::ets_key_per_instance>
        threads;
    bool recording = false;  // benchmarks only
    unsigned recordEvery = 1;
    // Releases whatever the constructor made, also when it throws half-way.
    ~Impl() {
        if (top) rtcReleaseScene(top);
        for (RTCScene s : meshScenes) rtcReleaseScene(s);
        if (device) rtcReleaseDevice(device);
    }
};

// Every step that can fail is checked (rtcGetDeviceError and the error function: an
// out-of-memory build otherwise leaves a scene without the geometry, which renders as
// background: docs/VERDICTS.md "Verdicts fail closed"); the first error throws DeviceError.
EmbreeScene::EmbreeScene(const Scene &scene) : impl_(std::make_unique<Impl>()) {
    Impl &m = *impl_;
    m.scene = &scene;
    // 1. Device, with one error function registered once.
    m.device = rtcNewDevice(nullptr);
    if (!m.device) {
        const RTCError code = rtcGetDeviceError(nullptr);
        throw DeviceError(embreeErrorText(code, "") + " while creating the Embree device");
    }
    rtcSetDeviceErrorFunction(m.device, &EmbreeErrorLog::record, &m.errors);
    auto check = [&](const std::string &what) { checkEmbreeDevice(m.device, m.errors, what); };
    const std::string meshes = std::to_string(scene.meshes.size());

    // 2. One child scene per mesh, holding its triangles in object space.
    m.geometry.resize(scene.meshes.size());
    for (size_t i = 0; i < scene.meshes.size(); ++i) {
        const Mesh &mesh = scene.meshes[i];
        const Material &mat = scene.materials[mesh.material];
        GeometryData &gd = m.geometry[i];
        gd.mesh = &mesh;
        gd.material = &mat;
        gd.baseColor =
            mat.baseColorTexture.valid() ? &scene.textures[mat.baseColorTexture.texture] : nullptr;
        gd.cullBackFaces = !mat.doubleSided;
        gd.alphaMask = mat.alphaMode == AlphaMode::Mask;

        const std::string which = "building mesh " + std::to_string(i + 1) + " of " + meshes;
        RTCGeometry geom = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
        // Released on every way out; the child scene holds its own reference.
        const GeometryRef held(geom, releaseGeometry);
        check(which);
        auto *v = static_cast<float *>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                               RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                               mesh.positions.size()));
        check(which + " (its vertex buffer)");
        for (size_t k = 0; k < mesh.positions.size(); ++k)
            std::memcpy(v + 3 * k, &mesh.positions[k], 3 * sizeof(float));
        auto *idx = static_cast<uint32_t *>(
            rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                    3 * sizeof(uint32_t), mesh.triangleCount()));
        check(which + " (its index buffer)");
        std::memcpy(idx, mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t));
        rtcSetGeometryUserData(geom, &gd);
        if (gd.cullBackFaces || gd.alphaMask) {
            rtcSetGeometryIntersectFilterFunction(geom, filter);
            rtcSetGeometryOccludedFilterFunction(geom, filter);
        }
        rtcCommitGeometry(geom);
        check(which);

        RTCScene child = rtcNewScene(m.device);
        check(which);
        m.meshScenes.push_back(child);
        rtcSetSceneBuildQuality(child, RTC_BUILD_QUALITY_HIGH);
        rtcAttachGeometryByID(child, geom, 0);
        rtcCommitScene(child);
        check(which + " (its BVH)");
    }

    // 3. The top-level scene: one instance per scene Instance, geometry ID = its index.
    const std::string instances = std::to_string(scene.instances.size());
    m.top = rtcNewScene(m.device);
    check("building the top-level scene");
    for (size_t i = 0; i < scene.instances.size(); ++i) {
        const Instance &inst = scene.instances[i];
        RTCGeometry geom = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_INSTANCE);
        const GeometryRef held(geom, releaseGeometry);
        const std::string which = "building instance " + std::to_string(i + 1) + " of " + instances;
        check(which);
        rtcSetGeometryInstancedScene(geom, m.meshScenes[inst.mesh]);
        rtcSetGeometryTransform(geom, 0, RTC_FORMAT_FLOAT4X4_COLUMN_MAJOR, &inst.model[0][0]);
        rtcCommitGeometry(geom);
        rtcAttachGeometryByID(m.top, geom, unsigned(i));
        check(which);
    }
    rtcCommitScene(m.top);
    check("building the top-level BVH (" + instances + " instances)");
}

EmbreeScene::~EmbreeScene() = default;

std::string embreeRefusedRequestMessage() {
    EmbreeScene::Impl m;
    m.device = rtcNewDevice(nullptr);
    if (!m.device) return "no Embree device";
    rtcSetDeviceErrorFunction(m.device, &EmbreeErrorLog::record, &m.errors);
    RTCGeometry geom = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    const GeometryRef held(geom, releaseGeometry);
    rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                            size_t(1) << 40);
    try {
        checkEmbreeDevice(m.device, m.errors, "building a test mesh");
    } catch (const DeviceError &e) {
        return e.what();
    }
    return "";
}

namespace {
void initRay(RTCRay &ray, glm::vec3 o, glm::vec3 d, float tmin, float tmax) {
    ray.org_x = o.x;
    ray.org_y = o.y;
    ray.org_z = o.z;
    ray.dir_x = d.x;
    ray.dir_y = d.y;
    ray.dir_z = d.z;
    ray.tnear = tmin;
    ray.tfar = tmax;
    ray.time = 0.f;
    ray.mask = 0xFFFFFFFFu;
    ray.id = 0;
    ray.flags = 0;
}
}  // namespace

bool EmbreeScene::intersect(glm::vec3 o, glm::vec3 d, float tmin, float tmax, Hit &hit) const {
    ThreadRecord &r = impl_->threads.local();
    ++r.intersects;
    if (__builtin_expect(impl_->recording, false)) record(r, {o, d, tmin, tmax, false});
    Context ctx;
    rtcInitIntersectContext(&ctx.rtc);
    ctx.worldDir = d;
    ctx.instances = &impl_->scene->instances;
    RTCRayHit rh;
    initRay(rh.ray, o, d, tmin, tmax);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(impl_->top, &ctx.rtc, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
    hit.t = rh.ray.tfar;
    hit.instance = int(rh.hit.instID[0]);
    hit.prim = int(rh.hit.primID);
    hit.b1 = rh.hit.u;
    hit.b2 = rh.hit.v;
    return true;
}

bool EmbreeScene::occluded(glm::vec3 o, glm::vec3 d, float tmin, float tmax) const {
    ThreadRecord &r = impl_->threads.local();
    ++r.occludeds;
    if (__builtin_expect(impl_->recording, false)) record(r, {o, d, tmin, tmax, true});
    Context ctx;
    rtcInitIntersectContext(&ctx.rtc);
    ctx.worldDir = d;
    ctx.instances = &impl_->scene->instances;
    RTCRay ray;
    initRay(ray, o, d, tmin, tmax);
    rtcOccluded1(impl_->top, &ctx.rtc, &ray);
    return ray.tfar < 0.f;  // Embree sets tfar to -inf on a hit
}

uint64_t EmbreeScene::intersectCount() const {
    uint64_t n = 0;
    for (const ThreadRecord &r : impl_->threads) n += r.intersects;
    return n;
}

uint64_t EmbreeScene::occludedCount() const {
    uint64_t n = 0;
    for (const ThreadRecord &r : impl_->threads) n += r.occludeds;
    return n;
}

void EmbreeScene::startRecording(unsigned every) {
    for (ThreadRecord &r : impl_->threads) {
        r.seen = 0;
        r.rays.clear();
    }
    impl_->recordEvery = std::max(1u, every);
    impl_->recording = true;
}

void EmbreeScene::record(ThreadRecord &r, const RecordedRay &ray) const {
    if (r.seen++ % impl_->recordEvery == 0) r.rays.push_back(ray);
}

std::vector<RecordedRay> EmbreeScene::stopRecording() {
    impl_->recording = false;
    std::vector<RecordedRay> all;
    for (ThreadRecord &r : impl_->threads) {
        all.insert(all.end(), r.rays.begin(), r.rays.end());
        r.rays = {};
    }
    return all;
}

uint64_t EmbreeScene::retrace(const RecordedRay *rays, size_t count) const {
    uint64_t hits = 0;
    Context ctx;
    ctx.instances = &impl_->scene->instances;
    for (size_t k = 0; k < count; ++k) {
        const RecordedRay &r = rays[k];
        rtcInitIntersectContext(&ctx.rtc);
        ctx.worldDir = r.d;
        if (r.shadow) {
            RTCRay ray;
            initRay(ray, r.o, r.d, r.tmin, r.tmax);
            rtcOccluded1(impl_->top, &ctx.rtc, &ray);
            hits += ray.tfar < 0.f;
        } else {
            RTCRayHit rh;
            initRay(rh.ray, r.o, r.d, r.tmin, r.tmax);
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(impl_->top, &ctx.rtc, &rh);
            hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
        }
    }
    return hits;
}

glm::vec3 offsetRayOrigin(glm::vec3 p, glm::vec3 n) {
    // Waechter and Binder 2019, listing 6-1: offset by a fixed number of ULPs in integer
    // space (robust far from the origin), and by a small float near the origin, where the
    // ULP is tiny and the absolute error of the intersection dominates.
    constexpr float origin = 1.f / 32.f, floatScale = 1.f / 65536.f, intScale = 256.f;
    glm::vec3 out;
    for (int k = 0; k < 3; ++k) {
        int32_t offset = int32_t(intScale * n[k]);
        int32_t bits;
        std::memcpy(&bits, &p[k], sizeof bits);
        bits += (p[k] < 0.f) ? -offset : offset;
        float moved;
        std::memcpy(&moved, &bits, sizeof moved);
        out[k] = std::fabs(p[k]) < origin ? p[k] + floatScale * n[k] : moved;
    }
    return out;
}

}  // namespace plumb
