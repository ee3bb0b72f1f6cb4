#include "env/radiance_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace plumb {

namespace {

bool bad(float v) {
    return !std::isfinite(v) || v < 0.f;
}

std::string valueText(float v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", double(v));
    return buf;
}

}  // namespace

int radianceChannels(const Image &image) {
    return image.channels >= 3 ? 3 : 1;
}

BadTexels findBadTexels(const Image &image) {
    BadTexels b;
    const int c = image.channels, used = radianceChannels(image);
    const size_t n = size_t(image.width) * image.height;
    for (size_t p = 0; p < n; ++p) {
        const float *t = &image.pixels[p * c];
        int first = -1;
        for (int k = 0; k < used && first < 0; ++k)
            if (bad(t[k])) first = k;
        if (first < 0) continue;
        if (b.count++ == 0) {
            b.x = int(p % size_t(image.width));
            b.y = int(p / size_t(image.width));
            b.channel = first;
            b.value = t[first];
        }
    }
    return b;
}

std::string describeBadTexels(const BadTexels &bad) {
    static const char *names[] = {"R", "G", "B"};
    const std::string channel =
        bad.channel >= 0 && bad.channel < 3 ? names[bad.channel] : std::to_string(bad.channel);
    return std::to_string(bad.count) + (bad.count == 1 ? " texel is" : " texels are") +
           " NaN, Inf or negative (the first at x " + std::to_string(bad.x) + ", y " +
           std::to_string(bad.y) + ", channel " + channel + ": " + valueText(bad.value) + ")";
}

BadTexels clampBadTexels(Image &image) {
    const BadTexels found = findBadTexels(image);
    if (!found.any()) return found;
    const int c = image.channels, used = radianceChannels(image);
    const size_t n = size_t(image.width) * image.height;
    float brightest = 0.f;
    for (size_t p = 0; p < n; ++p)
        for (int k = 0; k < used; ++k) {
            const float v = image.pixels[p * c + k];
            if (std::isfinite(v)) brightest = std::max(brightest, v);
        }
    for (size_t p = 0; p < n; ++p)
        for (int k = 0; k < used; ++k) {
            float &v = image.pixels[p * c + k];
            if (std::isnan(v) || v < 0.f)
                v = 0.f;
            else if (std::isinf(v))
                v = brightest;
        }
    return found;
}

}  // namespace plumb
