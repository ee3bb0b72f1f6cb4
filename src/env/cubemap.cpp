// OpenGL's cube map: GL 4.6 section 8.13 (face selection, Table 8.19) and section 8.14.2
// with GL_TEXTURE_CUBE_MAP_SEAMLESS (filtering across faces). docs/CONVENTIONS.md "Cubemaps".
#include "env/cubemap.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "core/error.h"

namespace plumb {

namespace {

// GL 4.6 Table 8.19, one row per face: the world axis of the major axis ma and its sign,
// and the axis and sign that give sc and tc (sc = sSign * r[sAxis], tc = tSign * r[tAxis]).
struct FaceFrame {
    int maAxis, maSign;
    int sAxis, sSign;
    int tAxis, tSign;
};
constexpr FaceFrame kFrames[6] = {
    {0, +1, 2, -1, 1, -1},  // +X: sc = -rz, tc = -ry, ma = rx
    {0, -1, 2, +1, 1, -1},  // -X: sc = +rz, tc = -ry, ma = rx
    {1, +1, 0, +1, 2, +1},  // +Y: sc = +rx, tc = +rz, ma = ry
    {1, -1, 0, +1, 2, -1},  // -Y: sc = +rx, tc = -rz, ma = ry
    {2, +1, 0, +1, 1, -1},  // +Z: sc = +rx, tc = -ry, ma = rz
    {2, -1, 0, -1, 1, -1},  // -Z: sc = -rx, tc = -ry, ma = rz
};

// The major axis of r, ties resolved in the order X, Y, Z (Mesa's order).
template <typename V>
int majorAxis(const V &r) {
    using std::abs;
    const auto ax = abs(r[0]), ay = abs(r[1]), az = abs(r[2]);
    if (ax >= ay && ax >= az) return 0;
    if (ay >= az) return 1;
    return 2;
}

// The face and texel that the seamless filter reads for a texel index one step outside
// the face across exactly one edge. Exact integer arithmetic: the texel centre, scaled by
// N, is the integer point P = N * cubeDirection(face, (x + 1/2)/N, (y + 1/2)/N) on the
// face's extended plane; its component beyond the edge has magnitude N + 1, so it names
// the neighbouring face, and re-projecting onto that face (|ma'| = N + 1) gives
// x' = floor((sc' / |ma'| + 1) / 2 * N). The along-edge index is preserved and the
// perpendicular one lands on the neighbour's edge row or column (checked in the tests).
std::pair<int, glm::ivec2> acrossEdge(int face, int x, int y, int n) {
    const FaceFrame &f = kFrames[face];
    glm::ivec3 p(0);
    p[f.maAxis] = f.maSign * n;
    p[f.sAxis] = f.sSign * (2 * x + 1 - n);
    p[f.tAxis] = f.tSign * (2 * y + 1 - n);
    const int axis = majorAxis(p);
    const int nf = 2 * axis + (p[axis] < 0 ? 1 : 0);
    const FaceFrame &g = kFrames[nf];
    const long ma = std::abs(p[axis]);
    const long sc = long(g.sSign) * p[g.sAxis];
    const long tc = long(g.tSign) * p[g.tAxis];
    const int nx = int((sc + ma) * n / (2 * ma));
    const int ny = int((tc + ma) * n / (2 * ma));
    return {nf, glm::ivec2(std::clamp(nx, 0, n - 1), std::clamp(ny, 0, n - 1))};
}

// Faces are stored as RGB; RGBA drops alpha, grey (1 or 2 channels) is replicated.
Image toRgb(Image in) {
    if (in.channels == 3) return in;
    PLUMB_CHECK(in.channels >= 1 && in.channels <= 4, "cube face needs 1 to 4 channels");
    Image out(in.width, in.height, 3);
    const size_t count = size_t(in.width) * in.height;
    for (size_t p = 0; p < count; ++p) {
        const float *src = &in.pixels[p * in.channels];
        for (int k = 0; k < 3; ++k) out.pixels[p * 3 + k] = in.channels >= 3 ? src[k] : src[0];
    }
    return out;
}

void checkLevel(const std::array<Image, 6> &faces, int size) {
    for (const Image &face : faces)
        PLUMB_CHECK(face.width == size && face.height == size && face.channels == 3,
                    "cube faces must be square RGB and of one size");
}

// One axis of an area-weighted box reduction from n texels to m = max(1, n / 2): output
// texel i covers source [i n / m, (i + 1) n / m). For even n this is the 2x2 box of
// glGenerateMipmap; for odd n (GL leaves the filter of non-power-of-two chains to the
// implementation) every source texel is weighted by the length it shares with the output
// footprint, so each level keeps the mean of the one above it.
struct Tap {
    int index;
    float weight;
};
std::vector<std::vector<Tap>> boxTaps(int n, int m) {
    std::vector<std::vector<Tap>> taps(m);
    for (int i = 0; i < m; ++i) {
        const double lo = double(i) * n / m, hi = double(i + 1) * n / m;
        for (int j = int(std::floor(lo)); j < n && j < hi; ++j) {
            const double overlap = std::min(hi, j + 1.0) - std::max(lo, double(j));
            if (overlap > 0) taps[i].push_back({j, float(overlap * m / n)});
        }
    }
    return taps;
}

}  // namespace

CubeCoord cubeFaceSelect(glm::vec3 dir) {
    const int axis = majorAxis(dir);
    const int face = 2 * axis + (dir[axis] < 0.f ? 1 : 0);
    const FaceFrame &f = kFrames[face];
    const float ma = std::abs(dir[axis]);
    const float sc = float(f.sSign) * dir[f.sAxis];
    const float tc = float(f.tSign) * dir[f.tAxis];
    return {face, 0.5f * (sc / ma + 1.f), 0.5f * (tc / ma + 1.f)};
}

glm::vec3 cubeDirection(int face, float s, float t) {
    const FaceFrame &f = kFrames[face];
    glm::vec3 r;
    r[f.maAxis] = float(f.maSign);
    r[f.sAxis] = float(f.sSign) * (2.f * s - 1.f);
    r[f.tAxis] = float(f.tSign) * (2.f * t - 1.f);
    return r;
}

glm::vec3 cubeTexelDirection(int face, int x, int y, int size) {
    return glm::normalize(cubeDirection(face, (x + 0.5f) / size, (y + 0.5f) / size));
}

// The solid angle of the rectangle [x0, x1] x [y0, y1] on the plane at distance 1 is
// F(x1, y1) - F(x0, y1) - F(x1, y0) + F(x0, y0) with F(x, y) = atan2(x y, sqrt(x^2 + y^2 + 1)),
// the antiderivative of d omega = dx dy / (1 + x^2 + y^2)^(3/2) (e.g. Driscoll, "Cubemap
// texel solid angle", 2012).
double cubeTexelSolidAngle(int x, int y, int size) {
    auto area = [](double u, double v) { return std::atan2(u * v, std::sqrt(u * u + v * v + 1)); };
    const double x0 = 2.0 * x / size - 1, x1 = 2.0 * (x + 1) / size - 1;
    const double y0 = 2.0 * y / size - 1, y1 = 2.0 * (y + 1) / size - 1;
    return area(x1, y1) - area(x0, y1) - area(x1, y0) + area(x0, y0);
}

Cubemap::Cubemap(std::array<Image, 6> faces) {
    for (Image &face : faces) face = toRgb(std::move(face));
    size_ = faces[0].width;
    PLUMB_CHECK(size_ > 0, "cube faces must not be empty");
    checkLevel(faces, size_);
    levels_.clear();
    levels_.push_back(std::move(faces));
}

int Cubemap::levelSize(int level) const {
    return std::max(1, size_ >> level);
}

void Cubemap::buildMipChain() {
    PLUMB_CHECK(!levels_.empty(), "buildMipChain on an empty cube map");
    levels_.resize(1);
    for (int n = size_; n > 1;) {
        const int m = std::max(1, n / 2);
        const std::vector<std::vector<Tap>> taps = boxTaps(n, m);
        std::array<Image, 6> next;
        for (Image &face : next) face = Image(m, m, 3);
        const std::array<Image, 6> &prev = levels_.back();
        // One task per (face, output row); the six faces are independent (glGenerateMipmap
        // filters each face on its own, never across edges).
        tbb::parallel_for(tbb::blocked_range<int>(0, 6 * m), [&](const tbb::blocked_range<int> &r) {
            for (int job = r.begin(); job < r.end(); ++job) {
                const int face = job / m, y = job % m;
                float *q = next[face].at(0, y);
                if (n == 2 * m) {  // the 2x2 box, written out (the common, power-of-two case)
                    const float *r0 = prev[face].at(0, 2 * y), *r1 = prev[face].at(0, 2 * y + 1);
                    for (int i = 0; i < 3 * m; i += 3) {
                        const int j = 2 * i;
                        for (int k = 0; k < 3; ++k)
                            q[i + k] =
                                0.25f * ((r0[j + k] + r0[j + 3 + k]) + (r1[j + k] + r1[j + 3 + k]));
                    }
                    continue;
                }
                for (int x = 0; x < m; ++x) {
                    glm::vec3 sum(0.f);
                    for (const Tap &ty : taps[y])
                        for (const Tap &tx : taps[x]) {
                            const float *p = prev[face].at(tx.index, ty.index);
                            sum += (tx.weight * ty.weight) * glm::vec3(p[0], p[1], p[2]);
                        }
                    q[3 * x] = sum.x, q[3 * x + 1] = sum.y, q[3 * x + 2] = sum.z;
                }
            }
        });
        levels_.push_back(std::move(next));
        n = m;
    }
}

void Cubemap::setLevels(std::vector<std::array<Image, 6>> levels) {
    PLUMB_CHECK(!levels.empty(), "setLevels needs at least one level");
    for (auto &level : levels)
        for (Image &face : level) face = toRgb(std::move(face));
    size_ = levels[0][0].width;
    PLUMB_CHECK(size_ > 0, "cube faces must not be empty");
    for (size_t i = 0; i < levels.size(); ++i) checkLevel(levels[i], std::max(1, size_ >> i));
    levels_ = std::move(levels);
}

glm::vec3 Cubemap::texel(int face, int level, int x, int y) const {
    const float *p = levels_[level][face].at(x, y);
    return glm::vec3(p[0], p[1], p[2]);
}

glm::vec3 Cubemap::seamlessTexel(int face, int level, int x, int y) const {
    const int n = levelSize(level);
    const bool xIn = x >= 0 && x < n, yIn = y >= 0 && y < n;
    if (xIn && yIn) return texel(face, level, x, y);
    if (xIn != yIn) {
        const auto [nf, t] = acrossEdge(face, x, y, n);
        return texel(nf, level, t.x, t.y);
    }
    // Outside both edges: the average of the three texels that meet at the cube's corner
    // (this face's corner texel and the two neighbours' across each edge).
    const int cx = std::clamp(x, 0, n - 1), cy = std::clamp(y, 0, n - 1);
    const auto [fx, tx] = acrossEdge(face, x, cy, n);
    const auto [fy, ty] = acrossEdge(face, cx, y, n);
    return (texel(face, level, cx, cy) + texel(fx, level, tx.x, tx.y) +
            texel(fy, level, ty.x, ty.y)) /
           3.f;
}

// GL 4.6 section 8.14.2: u' = s N - 1/2, i0 = floor(u'), alpha = frac(u'), likewise for t;
// with seamless filtering the four texels may come from the neighbouring faces.
glm::vec3 Cubemap::sampleBilinear(glm::vec3 dir, int level) const {
    const CubeCoord c = cubeFaceSelect(dir);
    // A NaN or infinite direction (a caller's rare numeric event, counted there) reads
    // black rather than indexing outside the face.
    if (!(c.s >= 0.f && c.s <= 1.f && c.t >= 0.f && c.t <= 1.f)) return glm::vec3(0.f);
    const int n = levelSize(level);
    const float u = c.s * n - 0.5f, v = c.t * n - 0.5f;
    const float fu = std::floor(u), fv = std::floor(v);
    const int i0 = int(fu), j0 = int(fv);
    const float a = u - fu, b = v - fv;
    glm::vec3 t00, t10, t01, t11;
    if (i0 >= 0 && j0 >= 0 && i0 + 1 < n && j0 + 1 < n) {
        t00 = texel(c.face, level, i0, j0), t10 = texel(c.face, level, i0 + 1, j0);
        t01 = texel(c.face, level, i0, j0 + 1), t11 = texel(c.face, level, i0 + 1, j0 + 1);
    } else {
        t00 = seamlessTexel(c.face, level, i0, j0);
        t10 = seamlessTexel(c.face, level, i0 + 1, j0);
        t01 = seamlessTexel(c.face, level, i0, j0 + 1);
        t11 = seamlessTexel(c.face, level, i0 + 1, j0 + 1);
    }
    return (1 - a) * (1 - b) * t00 + a * (1 - b) * t10 + (1 - a) * b * t01 + a * b * t11;
}

glm::vec3 Cubemap::sampleTrilinear(glm::vec3 dir, float lod) const {
    // Clamped to [0, levels - 1]; NaN reads level 0.
    lod = lod > 0.f ? std::min(lod, float(levels() - 1)) : 0.f;
    const int l0 = int(std::floor(lod));
    const float f = lod - float(l0);
    const glm::vec3 c0 = sampleBilinear(dir, l0);
    if (f == 0.f) return c0;
    return (1 - f) * c0 + f * sampleBilinear(dir, std::min(l0 + 1, levels() - 1));
}

}  // namespace plumb
