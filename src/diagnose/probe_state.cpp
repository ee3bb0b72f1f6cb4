#include "diagnose/probe_state.h"

#include <algorithm>
#include <cmath>

#include "compare/regions.h"

namespace plumb::diagnose_detail {

void readProgramImage(ProbeState &ps, const Image &beauty, const Image *clipped,
                      const std::vector<SubSample> &subs, int k, int stride) {
    const int w = beauty.width, h = beauty.height;
    // The grid: pixels stride / 2, stride / 2 + stride, ... of each axis.
    const int gw = std::max(1, (w - stride / 2 + stride - 1) / stride),
              gh = std::max(1, (h - stride / 2 + stride - 1) / stride);
    ps.stride = stride;
    ps.fullPixel.resize(size_t(gw) * gh);
    for (int y = 0; y < gh; ++y)
        for (int x = 0; x < gw; ++x)
            ps.fullPixel[size_t(y) * gw + x] =
                size_t(std::min(y * stride + stride / 2, h - 1)) * w +
                size_t(std::min(x * stride + stride / 2, w - 1));
    ps.test = Image(gw, gh, 3);
    ps.mask.on.assign(ps.fullPixel.size(), 0);
    ps.mask.count = 0;
    auto measurable = [&](size_t i, bool &geometry, bool &finite, bool &negative, int &surfaces) {
        const float *p = &beauty.pixels[i * size_t(beauty.channels)];
        surfaces = 0;
        for (int s2 = 0; s2 < k * k; ++s2) surfaces += subs[i * k * k + s2].surface;
        geometry = p[3] >= 0.999f && surfaces == k * k;
        finite = std::isfinite(p[0] + p[1] + p[2]);
        negative = finite && std::min({p[0], p[1], p[2]}) < -float(kNegativeTolerance);
    };
    // Outright failures, as plumb compare counts them (regions.h), on every pixel: the
    // covered sub-sample counts differ, or the program wrote NaN, Inf or a negative value
    // where the reference has a surface.
    for (size_t i = 0; i < size_t(w) * h; ++i) {
        bool geometry, finite, negative;
        int surfaces;
        measurable(i, geometry, finite, negative, surfaces);
        ps.failure.referencePixels += surfaces > 0;
        if (std::lround(double(beauty.pixels[i * size_t(beauty.channels) + 3]) * k * k) != surfaces)
            ++ps.failure.coverage;
        else if (surfaces > 0 && (!finite || negative))
            ++ps.failure.nonFinite;
    }
    for (size_t g = 0; g < ps.fullPixel.size(); ++g) {
        const size_t i = ps.fullPixel[g];
        const float *p = &beauty.pixels[i * size_t(beauty.channels)];
        for (int c = 0; c < 3; ++c) ps.test.pixels[g * 3 + c] = p[c];
        bool geometry, finite, negative;
        int surfaces;
        measurable(i, geometry, finite, negative, surfaces);
        const bool clip = clipped && clipped->pixels[i * clipped->channels] > 0.f;
        if (geometry && finite && !negative && !clip) {
            ps.mask.on[g] = 1;
            ++ps.mask.count;
        }
    }
}

}  // namespace plumb::diagnose_detail
