#include "compare/regions.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace plumb {

size_t Mask::count() const {
    return size_t(std::count(in.begin(), in.end(), uint8_t(1)));
}

const Mask *Regions::find(const std::string &name) const {
    for (const Mask &m : masks)
        if (m.name == name) return &m;
    return nullptr;
}

const ExrLayer *findLayer(const std::vector<ExrLayer> &layers, const std::string &name) {
    for (const ExrLayer &l : layers)
        if (l.name == name) return &l;
    return nullptr;
}

int channelIndex(const ExrLayer &layer, const std::string &channel) {
    for (size_t i = 0; i < layer.channels.size(); ++i)
        if (layer.channels[i] == channel) return int(i);
    return -1;
}

namespace {

// One scalar channel of a layer, or empty when the side lacks it.
std::vector<float> plane(const std::vector<ExrLayer> &layers, const std::string &name,
                         const std::string &channel) {
    const ExrLayer *l = findLayer(layers, name);
    if (!l) return {};
    const int c = channelIndex(*l, channel);
    if (c < 0) return {};
    std::vector<float> out(size_t(l->image.width) * l->image.height);
    for (size_t p = 0; p < out.size(); ++p) out[p] = l->image.pixels[p * l->image.channels + c];
    return out;
}

bool depthStep(float a, float b) {
    if (std::isinf(a) != std::isinf(b)) return true;
    if (!std::isfinite(a) || !std::isfinite(b)) return false;
    return std::abs(a - b) > kDepthStep * std::min(std::abs(a), std::abs(b));
}

// Silhouette pixels as one side's layers show them (see regions.h).
void markSilhouettes(const std::vector<ExrLayer> &side, int w, int h, std::vector<uint8_t> &out) {
    const auto depth = plane(side, "depth", "Z"), id = plane(side, "objectId", "Y"),
               alpha = plane(side, "", "A");
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t p = size_t(y) * w + x;
            bool edge = !alpha.empty() && alpha[p] > 1e-6f && alpha[p] < 1.f - 1e-6f;
            const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
            for (int k = 0; k < 4 && !edge; ++k) {
                if (nx[k] < 0 || ny[k] < 0 || nx[k] >= w || ny[k] >= h) continue;
                const size_t q = size_t(ny[k]) * w + nx[k];
                if (!depth.empty() && depthStep(depth[p], depth[q])) edge = true;
                if (!id.empty() && id[p] != id[q]) edge = true;
            }
            if (edge) out[p] = 1;
        }
}

}  // namespace

Regions buildRegions(const std::vector<ExrLayer> &test, const std::vector<ExrLayer> &reference,
                     bool excludeBackfaces, int testSsaa, int referenceSsaa) {
    const Image &tb = findLayer(test, "")->image, &rb = findLayer(reference, "")->image;
    Regions r;
    r.width = rb.width;
    r.height = rb.height;
    const size_t n = size_t(r.width) * r.height;
    auto finiteRgb = [](const Image &im, size_t p) {
        const float *c = &im.pixels[p * im.channels];
        return std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2]);
    };
    auto negativeRgb = [](const Image &im, size_t p) {
        const float *c = &im.pixels[p * im.channels];
        return std::min({c[0], c[1], c[2]}) < -kNegativeTolerance;
    };
    // A clipped pixel's value is a lower bound of the program's (display encodings clamp
    // at 1): it is explained by the clip when no channel is above the reference's.
    auto clippedBelowReference = [](const Image &t, const Image &ref, size_t p) {
        const float *a = &t.pixels[p * t.channels], *b = &ref.pixels[p * ref.channels];
        for (int c = 0; c < 3; ++c)
            if (double(a[c]) - b[c] > kClipSlack * (std::abs(double(b[c])) + 0.01)) return false;
        return true;
    };
    Mask all{"all", std::vector<uint8_t>(n, 0)};
    r.valid.assign(n, 0);
    r.nonFinite.assign(n, 0);
    r.coverageFailed.assign(n, 0);
    const auto clipped = plane(test, "clipped", "Y");
    for (size_t p = 0; p < n; ++p) {
        const bool t = finiteRgb(tb, p), ref = finiteRgb(rb, p);
        const bool clip = !clipped.empty() && clipped[p] > 0.f;
        r.nanTest += !t;
        r.nanReference += !ref;
        r.clippedTest += t && clip;
        if (!ref) continue;  // cannot be judged: the comparison says so
        const bool negative = t && negativeRgb(tb, p);
        r.negativeTest += negative;
        // Left out only where the reference is at or above the clipped value too
        // (regions.h).
        const bool leaveOut = t && clip && clippedBelowReference(tb, rb, p);
        r.clippedExcluded += leaveOut;
        all.in[p] = !leaveOut;
        r.nonFinite[p] = !t || negative;
        r.valid[p] = t && !leaveOut;
    }

    // Coverage per sub-sample (regions.h): counts of a k x k grid when both sides say k.
    const auto alphaTest = plane(test, "", "A"), alphaRef = plane(reference, "", "A");
    r.coverageBySubsample = testSsaa > 0 && testSsaa == referenceSsaa;
    if (!alphaTest.empty() && !alphaRef.empty()) {
        const double kk = double(testSsaa) * testSsaa;
        for (size_t p = 0; p < n; ++p) {
            if (!all.in[p]) continue;
            const double at = alphaTest[p], ar = alphaRef[p];
            bool differ;
            if (!std::isfinite(at) || !std::isfinite(ar))
                differ = std::isfinite(at) != std::isfinite(ar);
            else if (r.coverageBySubsample)
                differ = std::lround(at * kk) != std::lround(ar * kk);
            else
                differ = std::abs(at - ar) > 0.5;
            r.coverageFailed[p] = differ;
        }
    }

    // Background from the reference's layers, else the test's.
    auto pick = [&](const std::string &layer, const std::string &channel) {
        auto v = plane(reference, layer, channel);
        return v.empty() ? plane(test, layer, channel) : v;
    };
    const auto depth = pick("depth", "Z"), objectId = pick("objectId", "Y"),
               materialId = pick("materialId", "Y"), alpha = pick("", "A");
    Mask background{"background", std::vector<uint8_t>(n, 0)};
    Mask geometry{"geometry", std::vector<uint8_t>(n, 0)};
    for (size_t p = 0; p < n; ++p) {
        if (!all.in[p]) continue;
        bool bg = false;
        if (!depth.empty()) bg = bg || std::isinf(depth[p]) || std::isnan(depth[p]);
        if (!objectId.empty()) bg = bg || objectId[p] == -1.f;
        if (!alpha.empty()) bg = bg || alpha[p] == 0.f;
        background.in[p] = bg;
        geometry.in[p] = !bg;
    }
    Mask silhouette{"silhouette", std::vector<uint8_t>(n, 0)};
    markSilhouettes(reference, r.width, r.height, silhouette.in);
    markSilhouettes(test, r.width, r.height, silhouette.in);
    Mask interior{"interior", std::vector<uint8_t>(n, 0)};
    for (size_t p = 0; p < n; ++p) {
        silhouette.in[p] = silhouette.in[p] && all.in[p];
        interior.in[p] = geometry.in[p] && !silhouette.in[p];
    }
    r.masks = {all, background, geometry, interior, silhouette};

    // Back faces, from either side's frontFacing layer (0 = back; NaN = background).
    const auto ffTest = plane(test, "frontFacing", "Y"),
               ffRef = plane(reference, "frontFacing", "Y");
    r.hasFrontFacing = !ffTest.empty() || !ffRef.empty();
    if (r.hasFrontFacing) {
        Mask backface{"backface", std::vector<uint8_t>(n, 0)};
        for (size_t p = 0; p < n; ++p)
            backface.in[p] = all.in[p] && ((!ffTest.empty() && ffTest[p] == 0.f) ||
                                           (!ffRef.empty() && ffRef[p] == 0.f));
        r.backfacesExcluded = excludeBackfaces;
        if (excludeBackfaces) {
            for (Mask &m : r.masks)
                for (size_t p = 0; p < n; ++p) m.in[p] = m.in[p] && !backface.in[p];
            for (size_t p = 0; p < n; ++p) {
                geometry.in[p] = geometry.in[p] && !backface.in[p];
                interior.in[p] = interior.in[p] && !backface.in[p];
            }
        }
        r.masks.push_back(std::move(backface));
    }

    // Per id, over geometry.
    auto perId = [&](const std::vector<float> &ids, const std::string &prefix) {
        std::map<long, Mask> byId;
        for (size_t p = 0; p < ids.size(); ++p) {
            if (!interior.in[p] || !std::isfinite(ids[p]) || ids[p] < 0) continue;
            const long id = std::lround(ids[p]);
            Mask &m = byId[id];
            if (m.in.empty()) m = {prefix + std::to_string(id), std::vector<uint8_t>(n, 0)};
            m.in[p] = 1;
        }
        for (auto &e : byId) r.masks.push_back(std::move(e.second));
    };
    perId(objectId, "object:");
    perId(materialId, "material:");
    return r;
}

}  // namespace plumb
