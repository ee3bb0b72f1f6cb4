#include "image/texture.h"

#include <algorithm>
#include <cmath>

namespace plumb {

int wrapTexelIndex(int i, int size, Wrap wrap) {
    switch (wrap) {
        case Wrap::Repeat: {
            int m = i % size;
            return m < 0 ? m + size : m;
        }
        case Wrap::ClampToEdge:
            return std::clamp(i, 0, size - 1);
        case Wrap::MirroredRepeat: {
            // GL 4.6 Table 8.20: mirror(a) = a >= 0 ? a : -(1 + a), applied to
            // (size - 1) - (i mod 2 size) folding.
            int period = 2 * size;
            int m = i % period;
            if (m < 0) m += period;
            return m < size ? m : period - 1 - m;
        }
    }
    return 0;
}

glm::vec4 sampleBilinear(const Image &image, Wrap wrapS, Wrap wrapT, glm::vec2 uv) {
    const int w = image.width, h = image.height;
    const float u = uv.x * w - 0.5f, v = uv.y * h - 0.5f;
    const float fu = std::floor(u), fv = std::floor(v);
    const float a = u - fu, b = v - fv;
    const int i0 = wrapTexelIndex(int(fu), w, wrapS), i1 = wrapTexelIndex(int(fu) + 1, w, wrapS);
    const int j0 = wrapTexelIndex(int(fv), h, wrapT), j1 = wrapTexelIndex(int(fv) + 1, h, wrapT);
    auto fetch = [&](int i, int j) {
        const float *p = image.at(i, j);
        glm::vec4 c(0.f, 0.f, 0.f, 1.f);
        for (int k = 0; k < std::min(image.channels, 4); ++k) c[k] = p[k];
        if (image.channels == 1) c = glm::vec4(p[0], p[0], p[0], 1.f);
        return c;
    };
    return (1 - a) * (1 - b) * fetch(i0, j0) + a * (1 - b) * fetch(i1, j0) +
           (1 - a) * b * fetch(i0, j1) + a * b * fetch(i1, j1);
}

glm::vec4 sampleBilinear(const Texture &texture, glm::vec2 uv) {
    return sampleBilinear(*texture.image, texture.wrapS, texture.wrapT, uv);
}

}  // namespace plumb

#include "core/memory_budget.h"
#include "image/color.h"

namespace plumb {

Image expandToRgba(const Image &src) {
    Image out(src.width, src.height, 4, 1.f);
    const int c = src.channels;
    for (size_t i = 0; i < size_t(src.width) * src.height; ++i) {
        const float *s = &src.pixels[i * c];
        float *d = &out.pixels[i * 4];
        if (c <= 2) {
            d[0] = d[1] = d[2] = s[0];
            if (c == 2) d[3] = s[1];
        } else {
            for (int k = 0; k < std::min(c, 4); ++k) d[k] = s[k];
        }
    }
    return out;
}

Texture makeTexture(const std::string &name, const Image &stored, int bitsPerChannel,
                    TextureEncoding encoding) {
    // The RGBA float copies (the stored texels, and their sRGB decode for colour) on top of
    // the decode itself, held to the memory budget like the decode (core/memory_budget.h).
    const uint64_t copies = encoding == TextureEncoding::Srgb ? 2 : 1;
    checkMemoryBudget(name,
                      "texture " + std::to_string(stored.width) + "x" +
                          std::to_string(stored.height) + " as RGBA float (" +
                          std::to_string(copies) + (copies == 1 ? " copy" : " copies") +
                          " beside the decode)",
                      saturatingProduct({uint64_t(stored.width), uint64_t(stored.height),
                                         4 * sizeof(float), copies}) +
                          stored.pixels.size() * sizeof(float));
    Image rgba = expandToRgba(stored);
    Texture t;
    t.name = name;
    t.encoding = encoding;
    t.bitsPerChannel = bitsPerChannel;
    t.stored = std::make_shared<const Image>(std::move(rgba));
    t.image = encoding == TextureEncoding::Srgb
                  ? std::make_shared<const Image>(decodeSrgb(*t.stored))
                  : t.stored;
    return t;
}

}  // namespace plumb
