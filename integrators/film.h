// The film: the named layers an integrator writes (docs/CONVENTIONS.md "Layers both renderers
// write"), one float image each, and the parallel pixel loop that fills them.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "image/image_io.h"

namespace plumb {

// A rectangle of pixels [x0, x1) x [y0, y1); the film stays full size, pixels outside the
// crop stay 0.
struct Crop {
    int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  // x1 < 0: the whole image
};

class Film {
  public:
    Film(int width, int height) : width_(width), height_(height) {}
    // Adds a layer named as it appears in the EXR ("" for beauty) and returns its index.
    int addLayer(const std::string &name, std::vector<std::string> channels);
    float *pixel(int layer, int x, int y) { return layers_[layer].image.at(x, y); }
    const std::vector<ExrLayer> &layers() const { return layers_; }
    int width() const { return width_; }
    int height() const { return height_; }

  private:
    int width_, height_;
    std::vector<ExrLayer> layers_;
};

// Calls shade(x, y) once for every pixel of the crop, in parallel over 16x16 tiles (oneTBB).
// Each pixel is independent, so the result does not depend on the thread count. Advances
// `progress` by one per finished row of a tile (progress counts pixels).
class Progress;
void forEachPixel(int width, int height, const Crop &crop, Progress &progress,
                  const std::function<void(int x, int y)> &shade);

// The crop clamped to the image (x1 < 0 meaning the whole image).
Crop resolveCrop(const Crop &crop, int width, int height);

}  // namespace plumb
