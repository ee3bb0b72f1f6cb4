#include "diagnose/hypothesis_cache.h"

#include <Imath/half.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "env/cubemap.h"
#include "env/ibl_tables.h"

namespace plumb {

namespace fs = std::filesystem;

namespace {

struct Fnv {
    uint64_t h = 1469598103934665603ull;
    void bytes(const void *p, size_t n) {
        const unsigned char *c = static_cast<const unsigned char *>(p);
        for (size_t i = 0; i < n; ++i) {
            h ^= c[i];
            h *= 1099511628211ull;
        }
    }
    template <class T>
    void vec(const std::vector<T> &v) {
        const uint64_t n = v.size();
        bytes(&n, sizeof n);
        if (n) bytes(v.data(), n * sizeof(T));
    }
    template <class T>
    void pod(const T &v) {
        bytes(&v, sizeof v);
    }
    void image(const Image *img) {
        if (!img) return pod(0);
        pod(img->width);
        pod(img->height);
        pod(img->channels);
        vec(img->pixels);
    }
};

// Values are stored as sign(x) |x|^(1/2.2) in half floats: half's 11-bit mantissa then
// gives about 1e-3 relative precision from 1e-9 to 1e9, where plain halves lose dark
// values to subnormals (an output mistake such as double-gamma raises them to the power
// 1/2.2, which made a 1e-6 pixel's 6% quantisation a 1% error of the whole image).
constexpr float kStoredPower = 1.f / 2.2f;

float encodeStored(float x) {
    if (!std::isfinite(x)) return x;
    const float e = std::pow(std::abs(x), kStoredPower);
    return std::copysign(std::min(e, 65504.f), x);
}

float decodeStored(float e) {
    if (!std::isfinite(e)) return e;
    return std::copysign(std::pow(std::abs(e), 1.f / kStoredPower), e);
}

std::string hex(uint64_t v) {
    std::ostringstream s;
    s << std::hex << v;
    return s.str();
}

}  // namespace

uint64_t hashSceneContent(const Scene &scene) {
    Fnv f;
    for (const Mesh &m : scene.meshes) {
        f.vec(m.positions);
        f.vec(m.normals);
        f.vec(m.tangents);
        f.vec(m.uv0);
        f.vec(m.indices);
        f.pod(m.material);
    }
    for (const Material &m : scene.materials) {
        f.pod(m.baseColorFactor);
        f.pod(m.metallicFactor);
        f.pod(m.roughnessFactor);
        f.pod(m.normalScale);
        f.pod(m.occlusionStrength);
        f.pod(m.emissiveFactor);
        f.pod(m.emissiveStrength);
        f.pod(m.specularFactor);
        for (const TextureRef &t : {m.baseColorTexture, m.metallicRoughnessTexture, m.normalTexture,
                                    m.occlusionTexture, m.emissiveTexture})
            f.pod(t.texture);
        f.pod(m.doubleSided);
        f.pod(m.alphaMode);
        f.pod(m.alphaCutoff);
    }
    for (const Texture &t : scene.textures) {
        f.image(t.image.get());
        f.pod(t.wrapS);
        f.pod(t.wrapT);
    }
    for (const Instance &i : scene.instances) {
        f.pod(i.mesh);
        f.pod(i.model);
        f.pod(i.objectId);
    }
    for (const Light &l : scene.lights) {
        f.pod(l.type);
        f.pod(l.color);
        f.pod(l.intensity);
        f.pod(l.position);
        f.pod(l.direction);
        f.pod(l.innerConeAngle);
        f.pod(l.outerConeAngle);
    }
    const Environment &e = scene.environment;
    f.pod(e.kind);
    f.pod(e.constant);
    f.pod(e.intensity);
    if (e.cubemap)
        for (int face = 0; face < 6; ++face) f.image(&e.cubemap->face(face, 0));
    f.pod(scene.camera.cameraToWorld);
    f.pod(scene.camera.yfov);
    f.pod(scene.camera.znear);
    f.pod(scene.camera.zfar);
    f.pod(scene.width);
    f.pod(scene.height);
    f.pod(scene.profile);
    return f.h;
}

HypothesisCache::HypothesisCache(bool enabled, const std::string &dir)
    : enabled_(enabled), dir_(dir) {
    if (!enabled_) return;
    if (dir_.empty()) {  // beside the IBL tables' cache: $PLUMB_CACHE_DIR, XDG, ~/.cache
        const std::string base = defaultIblCacheDir();
        if (!base.empty()) dir_ = (fs::path(base) / "diagnose").string();
    }
    std::error_code ec;
    if (dir_.empty() || (fs::create_directories(dir_, ec), !fs::is_directory(dir_)))
        enabled_ = false;
}

namespace {
// The storage is part of the key: a table stored exactly never reads a half file.
std::string storedKey(const std::string &key, HypothesisCache::Stored stored) {
    return stored == HypothesisCache::Stored::Exact ? key + " float32" : key;
}
}  // namespace

std::string HypothesisCache::path(const std::string &key) const {
    Fnv f;
    f.bytes(key.data(), key.size());
    return (fs::path(dir_) / (hex(f.h) + ".bin")).string();
}

std::optional<Image> HypothesisCache::load(const std::string &key, int width, int height,
                                           Stored stored) const {
    if (!enabled_) return std::nullopt;
    const std::string k = storedKey(key, stored);
    std::ifstream in(path(k), std::ios::binary);
    if (!in) return std::nullopt;
    std::string header;
    std::getline(in, header);
    if (header != k) return std::nullopt;
    Image img(width, height, 3);
    if (stored == Stored::Exact) {
        in.read(reinterpret_cast<char *>(img.pixels.data()),
                std::streamsize(img.pixels.size() * sizeof(float)));
        if (!in) return std::nullopt;
        return img;
    }
    std::vector<Imath::half> h(img.pixels.size());
    in.read(reinterpret_cast<char *>(h.data()), std::streamsize(h.size() * sizeof(Imath::half)));
    if (!in) return std::nullopt;
    for (size_t i = 0; i < h.size(); ++i) img.pixels[i] = decodeStored(float(h[i]));
    return img;
}

void HypothesisCache::store(const std::string &key, const Image &rgb, Stored stored) const {
    if (!enabled_) return;
    const std::string k = storedKey(key, stored);
    const std::string p = path(k);
    const std::string tmp = p + ".tmp" + std::to_string(::getpid());
    {
        std::ofstream out(tmp, std::ios::binary);
        if (!out) return;
        out << k << '\n';
        if (stored == Stored::Exact) {
            out.write(reinterpret_cast<const char *>(rgb.pixels.data()),
                      std::streamsize(rgb.pixels.size() * sizeof(float)));
        } else {
            std::vector<Imath::half> h(rgb.pixels.size());
            for (size_t i = 0; i < h.size(); ++i) h[i] = Imath::half(encodeStored(rgb.pixels[i]));
            out.write(reinterpret_cast<const char *>(h.data()),
                      std::streamsize(h.size() * sizeof(Imath::half)));
        }
        if (!out) {
            out.close();
            std::error_code ec;
            fs::remove(tmp, ec);
            return;
        }
    }
    std::error_code ec;
    fs::rename(tmp, p, ec);
    if (ec) fs::remove(tmp, ec);
}

}  // namespace plumb
