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

const char *cubeFaceOrientationName(int o) {
    static const char *kNames[kFaceOrientations] = {"as uploaded",
                                                    "flipped vertically",
                                                    "flipped horizontally",
                                                    "rotated 180 degrees",
                                                    "rotated 90 degrees clockwise",
                                                    "rotated 90 degrees counter-clockwise",
                                                    "mirrored across its main diagonal",
                                                    "mirrored across its other diagonal"};
    return kNames[o];
}

std::array<int, 2> cubeFaceOrientationSource(int o, int x, int y, int n) {
    switch (o) {
        case 1:
            return {x, n - 1 - y};
        case 2:
            return {n - 1 - x, y};
        case 3:
            return {n - 1 - x, n - 1 - y};
        case 4:  // the new top-left is the old bottom-left
            return {y, n - 1 - x};
        case 5:
            return {n - 1 - y, x};
        case 6:
            return {y, x};
        case 7:
            return {n - 1 - y, n - 1 - x};
        default:
            return {x, y};
    }
}

CubeSeamFit fitCubeFaces(const std::array<Image, 6> &faces) {
    CubeSeamFit fit;
    const int size = faces[0].width;
    const int channels = std::min({3, faces[0].channels});
    const std::vector<Seam> all = seams(size);
    constexpr int kChoices = 6 * kFaceOrientations;  // uploaded face x orientation
    // side[s][c][k]: the values along seam s's `from` side (k even) and `to` side for choice
    // c = face * 8 + orientation placed on that side.
    const auto along = [&](const Seam &seam, int choice, bool to) {
        std::vector<double> v;
        const Image &img = faces[size_t(choice / kFaceOrientations)];
        for (const auto &p : seam.pairs) {
            const std::array<int, 2> at = cubeFaceOrientationSource(
                choice % kFaceOrientations, p[to ? 2 : 0], p[to ? 3 : 1], size);
            for (int c = 0; c < channels; ++c) v.push_back(compressed(img.at(at[0], at[1])[c]));
        }
        return v;
    };
    // cost[s][a][b]: seam s with choice a on its `from` side and b on its `to` side.
    std::vector<std::vector<double>> cost(all.size(), std::vector<double>(kChoices * kChoices));
    for (size_t s = 0; s < all.size(); ++s) {
        std::vector<std::vector<double>> from(kChoices), to(kChoices);
        for (int c = 0; c < kChoices; ++c) from[size_t(c)] = along(all[s], c, false);
        for (int c = 0; c < kChoices; ++c) to[size_t(c)] = along(all[s], c, true);
        for (int a = 0; a < kChoices; ++a)
            for (int b = 0; b < kChoices; ++b) {
                double sum = 0;
                for (size_t k = 0; k < from[size_t(a)].size(); ++k)
                    sum += std::fabs(from[size_t(a)][k] - to[size_t(b)][k]);
                cost[s][size_t(a * kChoices + b)] =
                    sum / double(std::max<size_t>(1, from[size_t(a)].size()));
            }
    }
    const auto total = [&](const std::array<int, 6> &p, const std::array<int, 6> &o) {
        double sum = 0;
        for (size_t s = 0; s < all.size(); ++s) {
            const int a = p[size_t(all[s].from)] * kFaceOrientations + o[size_t(all[s].from)];
            const int b = p[size_t(all[s].to)] * kFaceOrientations + o[size_t(all[s].to)];
            sum += cost[s][size_t(a * kChoices + b)];
        }
        return sum / double(all.size());
    };
    const std::array<int, 6> none = {0, 0, 0, 0, 0, 0};
    fit.uploadedCost = total(fit.best, none);
    struct Placement {
        std::array<int, 6> p, o;
        double cost;
    };
    // Face by face from a start: another orientation for one face, or two faces swapped,
    // while the seams improve.
    const auto refine = [&](Placement x) {
        for (bool better = true; better;) {
            better = false;
            for (int t = 0; t < 6; ++t)
                for (int o = 0; o < kFaceOrientations; ++o) {
                    std::array<int, 6> turned = x.o;
                    turned[size_t(t)] = o;
                    if (const double c = total(x.p, turned); c < x.cost - 1e-12)
                        x = {x.p, turned, c}, better = true;
                }
            for (int t = 0; t < 6; ++t)
                for (int u = t + 1; u < 6; ++u) {
                    std::array<int, 6> p = x.p, o = x.o;
                    std::swap(p[size_t(t)], p[size_t(u)]);
                    std::swap(o[size_t(t)], o[size_t(u)]);
                    if (const double c = total(p, o); c < x.cost - 1e-12)
                        x = {p, o, c}, better = true;
                }
        }
        return x;
    };
    // Every permutation under one orientation shared by all faces (a loader's flip turns
    // them all), refined; and the upload refined (one face turned).
    Placement global{fit.best, none, fit.uploadedCost};
    for (int g = 0; g < kFaceOrientations; ++g) {
        std::array<int, 6> p = {0, 1, 2, 3, 4, 5};
        const std::array<int, 6> o = {g, g, g, g, g, g};
        do {
            if (const double c = total(p, o); c < global.cost - 1e-12) global = {p, o, c};
        } while (std::next_permutation(p.begin(), p.end()));
    }
    std::vector<Placement> found = {refine(global), refine({fit.best, none, fit.uploadedCost})};
    // The whole world turned or mirrored (48 ways, the cube's symmetries) meets at the seams
    // as well as the right one, up to sampling noise: of the placements within that noise of
    // the best, the one nearest the upload (fewest faces moved or turned) is kept.
    const auto changes = [](const Placement &x) {
        int n = 0;
        for (int t = 0; t < 6; ++t) n += x.p[size_t(t)] != t || x.o[size_t(t)] != 0;
        return n;
    };
    double lowest = found[0].cost;
    for (const Placement &x : found) lowest = std::min(lowest, x.cost);
    const Placement *kept = nullptr;
    for (const Placement &x : found)
        if (x.cost <= lowest * 1.05 + 1e-4 && (!kept || changes(x) < changes(*kept))) kept = &x;
    fit.best = kept->p, fit.orientation = kept->o, fit.bestCost = kept->cost;
    // The mirror image: target t takes what the best puts on t's mirror (+Y <-> -Y), turned
    // by that orientation after a vertical flip.
    const auto flippedAfter = [&](int o) {
        for (int q = 0; q < kFaceOrientations; ++q) {
            bool same = true;
            for (int y = 0; y < 3 && same; ++y)
                for (int x = 0; x < 3 && same; ++x)
                    same = cubeFaceOrientationSource(q, x, y, 3) ==
                           cubeFaceOrientationSource(o, x, 2 - y, 3);
            if (same) return q;
        }
        return o;
    };
    for (int t = 0; t < 6; ++t) {
        const int mirror = t == 2 ? 3 : t == 3 ? 2 : t;
        fit.mirrored[size_t(t)] = fit.best[size_t(mirror)];
        fit.mirroredOrientation[size_t(t)] = flippedAfter(fit.orientation[size_t(mirror)]);
    }
    if (changes({fit.mirrored, fit.mirroredOrientation, 0}) <
        changes({fit.best, fit.orientation, 0})) {
        std::swap(fit.best, fit.mirrored);
        std::swap(fit.orientation, fit.mirroredOrientation);
        fit.bestCost = total(fit.best, fit.orientation);
    }
    fit.misplaced = fit.uploadedCost >= kMisplacedRatio * fit.bestCost &&
                    fit.uploadedCost - fit.bestCost >= kMisplacedMargin;
    return fit;
}

}  // namespace plumb
