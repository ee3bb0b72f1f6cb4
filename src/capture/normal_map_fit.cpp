#include "capture/normal_map_fit.h"

#include <cmath>

namespace plumb {

NormalMapFit normalMapFit(const Image &stored) {
    NormalMapFit fit;
    if (stored.channels < 3) return fit;
    size_t fits = 0;
    for (int y = 0; y < stored.height; ++y)
        for (int x = 0; x < stored.width; ++x) {
            const float *c = stored.at(x, y);
            const double nx = 2.0 * c[0] - 1.0, ny = 2.0 * c[1] - 1.0, nz = 2.0 * c[2] - 1.0;
            const double length = std::sqrt(nx * nx + ny * ny + nz * nz);
            fits += std::fabs(length - 1.0) <= kNormalLengthTolerance && nz > 0.0;
            ++fit.texels;
        }
    fit.fraction = fit.texels ? double(fits) / double(fit.texels) : 0.0;
    return fit;
}

}  // namespace plumb
