#include "integrators/film.h"

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <algorithm>

#include "core/progress.h"

namespace plumb {

int Film::addLayer(const std::string &name, std::vector<std::string> channels) {
    ExrLayer layer;
    layer.name = name;
    layer.image = Image(width_, height_, int(channels.size()), 0.f);
    layer.channels = std::move(channels);
    layers_.push_back(std::move(layer));
    return int(layers_.size()) - 1;
}

Crop resolveCrop(const Crop &crop, int width, int height) {
    Crop c = crop;
    if (c.x1 < 0) c = {0, 0, width, height};
    c.x0 = std::clamp(c.x0, 0, width);
    c.x1 = std::clamp(c.x1, c.x0, width);
    c.y0 = std::clamp(c.y0, 0, height);
    c.y1 = std::clamp(c.y1, c.y0, height);
    return c;
}

void forEachPixel(int width, int height, const Crop &crop, Progress &progress,
                  const std::function<void(int x, int y)> &shade) {
    const Crop c = resolveCrop(crop, width, height);
    tbb::parallel_for(tbb::blocked_range2d<int>(c.y0, c.y1, 16, c.x0, c.x1, 16),
                      [&](const tbb::blocked_range2d<int> &tile) {
                          for (int y = tile.rows().begin(); y < tile.rows().end(); ++y) {
                              for (int x = tile.cols().begin(); x < tile.cols().end(); ++x)
                                  shade(x, y);
                              progress.advance(uint64_t(tile.cols().size()));
                          }
                      });
}

}  // namespace plumb
