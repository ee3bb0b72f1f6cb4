#include "capture/cube_seams.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "env/cubemap.h"

namespace plumb {

namespace {

// One directed seam: the border texels of face `from` and, for each, the texel just across
// the edge on face `to`.
struct Seam {
    int from = 0, to = 0;
    std::vector<std::array<int, 4>> pairs;  // x, y on `from`; x, y on `to`
};

std::vector<Seam> seams(int size) {
    std::vector<Seam> out;
    for (int face = 0; face < 6; ++face)
        for (int edge = 0; edge < 4; ++edge) {
            Seam seam;
            seam.from = face;
            for (int i = 0; i < size; ++i) {
                // Border texel of this edge, and a point half a texel beyond it.
                int x = i, y = i;
                float s = (i + 0.5f) / size, t = (i + 0.5f) / size;
                switch (edge) {
                    case 0:
                        x = 0, s = -0.5f / size;
                        break;
                    case 1:
                        x = size - 1, s = 1.0f + 0.5f / size;
                        break;
                    case 2:
                        y = 0, t = -0.5f / size;
                        break;
                    default:
                        y = size - 1, t = 1.0f + 0.5f / size;
                        break;
                }
                if (edge < 2)
                    t = (y + 0.5f) / size;
                else
                    s = (x + 0.5f) / size;
                const CubeCoord c = cubeFaceSelect(cubeDirection(face, s, t));
                if (c.face == face) continue;
                seam.to = c.face;
                const int xt = std::clamp(int(c.s * size), 0, size - 1);
                const int yt = std::clamp(int(c.t * size), 0, size - 1);
                seam.pairs.push_back({x, y, xt, yt});
            }
            out.push_back(std::move(seam));
        }
    return out;
}

double compressed(float v) {
    return v > 0.f ? double(v) / (1.0 + double(v)) : 0.0;
}

}  // namespace

CubeSeamFit fitCubeFaces(const std::array<Image, 6> &faces) {
    CubeSeamFit fit;
    const int size = faces[0].width;
    const int channels = std::min({3, faces[0].channels});
    const std::vector<Seam> all = seams(size);
    // cost[s][i][j]: seam s with uploaded face i on its `from` side and j on its `to` side.
    std::vector<std::array<std::array<double, 6>, 6>> cost(all.size());
    for (size_t s = 0; s < all.size(); ++s)
        for (int i = 0; i < 6; ++i)
            for (int j = 0; j < 6; ++j) {
                double sum = 0;
                for (const auto &p : all[s].pairs)
                    for (int c = 0; c < channels; ++c)
                        sum += std::fabs(compressed(faces[i].at(p[0], p[1])[c]) -
                                         compressed(faces[j].at(p[2], p[3])[c]));
                cost[s][i][j] = sum / double(std::max<size_t>(1, all[s].pairs.size() * channels));
            }
    const auto total = [&](const std::array<int, 6> &p) {
        double sum = 0;
        for (size_t s = 0; s < all.size(); ++s) sum += cost[s][p[all[s].from]][p[all[s].to]];
        return sum / double(all.size());
    };
    std::array<int, 6> p = {0, 1, 2, 3, 4, 5};
    fit.uploadedCost = fit.bestCost = total(p);
    do {
        const double c = total(p);
        if (c < fit.bestCost) fit.bestCost = c, fit.best = p;
    } while (std::next_permutation(p.begin(), p.end()));
    fit.misplaced = fit.uploadedCost >= kMisplacedRatio * fit.bestCost &&
                    fit.uploadedCost - fit.bestCost >= kMisplacedMargin;
    return fit;
}

}  // namespace plumb
