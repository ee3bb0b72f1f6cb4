#include "diagnose/probe_state.h"

#include <algorithm>
#include <cmath>

#include "compare/regions.h"

namespace plumb::diagnose_detail {

void readProgramImage(ProbeState &ps, const Image &beauty, const Image *clipped,
                      const std::vector<SubSample> &subs, int k) {
    const int w = beauty.width, h = beauty.height;
    ps.test = Image(w, h, 3);
    ps.mask.on.assign(size_t(w) * h, 0);
    ps.mask.count = 0;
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
            if (geometry && finite && !negative && !clip) {
                ps.mask.on[i] = 1;
                ++ps.mask.count;
            }
        }
}

}  // namespace plumb::diagnose_detail
