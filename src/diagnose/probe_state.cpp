#include "diagnose/probe_state.h"

#include <algorithm>
#include <cmath>

#include "compare/regions.h"

namespace plumb::diagnose_detail {

void readProgramImage(ProbeState &ps, const Image &beauty, const Image *clipped,
                      const std::vector<SubSample> &subs, int k, int stride) {
    const int w = beauty.width, h = beauty.height;
    ps.test = Image(w, h, 3);
    ps.mask.on.assign(size_t(w) * h, 0);
    ps.mask.count = 0;
    ps.mask.stride = stride;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t i = size_t(y) * w + x;
            const float *p = beauty.at(x, y);
            for (int c = 0; c < 3; ++c) ps.test.pixels[i * 3 + c] = p[c];
            int surfaces = 0;
            for (int s2 = 0; s2 < k * k; ++s2) surfaces += subs[i * k * k + s2].surface;
            const bool geometry = p[3] >= 0.999f && surfaces == k * k;
            const bool finite = std::isfinite(p[0] + p[1] + p[2]);
            const bool negative =
                finite && std::min({p[0], p[1], p[2]}) < -float(kNegativeTolerance);
            const bool clip = clipped && clipped->at(x, y)[0] > 0.f;
            // Outright failures, as plumb compare counts them (regions.h): the covered
            // sub-sample counts differ, or the program wrote NaN, Inf or a negative value
            // where the reference has a surface.
            ps.failure.referencePixels += surfaces > 0;
            if (std::lround(double(p[3]) * k * k) != surfaces)
                ++ps.failure.coverage;
            else if (surfaces > 0 && (!finite || negative))
                ++ps.failure.nonFinite;
            if (geometry && finite && !negative && !clip && onProbeGrid(x, y, stride)) {
                ps.mask.on[i] = 1;
                ++ps.mask.count;
            }
        }
}

Image probeGridImage(const Image &img, int stride) {
    if (stride <= 1) return img;
    const int w = (img.width - stride / 2 + stride - 1) / stride,
              h = (img.height - stride / 2 + stride - 1) / stride;
    Image out(std::max(w, 1), std::max(h, 1), img.channels);
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) {
            const int sx = std::min(x * stride + stride / 2, img.width - 1),
                      sy = std::min(y * stride + stride / 2, img.height - 1);
            std::copy_n(img.at(sx, sy), img.channels, out.at(x, y));
        }
    return out;
}

}  // namespace plumb::diagnose_detail
