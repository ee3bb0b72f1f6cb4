// A float image in memory: `channels` interleaved floats per pixel, row 0 at the top (the
// decoded file's first row; docs/CONVENTIONS.md "Pixels and samples"). Colour data is
// linear Rec.709 once loaded: sRGB decoding happens where a texture's role is known
// (color.h).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace plumb {

struct Image {
    int width = 0, height = 0, channels = 0;
    std::vector<float> pixels;

    Image() = default;
    Image(int w, int h, int c, float fill = 0.f)
        : width(w), height(h), channels(c), pixels(size_t(w) * h * c, fill) {}

    bool empty() const { return pixels.empty(); }
    float *at(int x, int y) { return &pixels[(size_t(y) * width + x) * channels]; }
    const float *at(int x, int y) const { return &pixels[(size_t(y) * width + x) * channels]; }
};

}  // namespace plumb
