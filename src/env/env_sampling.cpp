// Environment importance sampling: see env_sampling.h for the distribution, its support
// guarantee and the cube-projection Jacobian.
#include "env/env_sampling.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "materials/sampling.h"

namespace plumb {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Solid angle of the rectangle [s0, s1] x [t0, t1] of a face: with u = 2 s - 1, v = 2 t - 1,
// F(u1, v1) - F(u0, v1) - F(u1, v0) + F(u0, v0), F(u, v) = atan2(u v, sqrt(u^2 + v^2 + 1)),
// the antiderivative of d omega = du dv / (1 + u^2 + v^2)^(3/2) (as cubeTexelSolidAngle).
double rectSolidAngle(double s0, double s1, double t0, double t1) {
    auto F = [](double u, double v) { return std::atan2(u * v, std::sqrt(u * u + v * v + 1)); };
    const double u0 = 2 * s0 - 1, u1 = 2 * s1 - 1, v0 = 2 * t0 - 1, v1 = 2 * t1 - 1;
    return F(u1, v1) - F(u0, v1) - F(u1, v0) + F(u0, v0);
}

// Rec. 709 Y of a radiance with negative channels (not physical) read as 0.
// Negative texels (none pass the loaders' radiance check; clamp: true zeroes them) weigh 0.
float nonNegativeLuminance(glm::vec3 c) {
    return luminance(glm::max(c, glm::vec3(0.f)));
}

// A CDF's entries through one interface: the marginal's plain doubles, a row's Bins.
struct PlainCdf {
    const double *p;
    double operator()(int k) const { return p[k]; }
};
template <class Bin>
struct BinCdf {
    const Bin *p;
    double operator()(int k) const { return p[k].cdf; }
};

// The first index in [lo, hi) whose entry exceeds x, else hi: std::upper_bound's algorithm
// (for a nondecreasing CDF the answer is unique, so any range that holds it gives it).
template <class Cdf>
int upperBound(const Cdf &cdf, int lo, int hi, double x) {
    for (int len = hi - lo; len > 0;) {
        const int half = len / 2;
        if (!(x < cdf(lo + half))) {
            lo += half + 1;
            len -= half + 1;
        } else {
            len = half;
        }
    }
    return lo;
}

// Guide tables (Chen and Asau 1974, "On generating random variates from an empirical
// distribution"): with step = total / B, entry b < B of a table of B buckets is the first
// CDF index above b x step, and entry B is count + 1. For b x step <= x < (b + 1) x step
// (or x >= b x step in the last bucket) the CDF is monotone, so the first index above x lies
// in [guide[b], guide[b + 1]]: searching that range gives exactly what the full search gives,
// in a few steps instead of log2(count). step is computed the same way in both places.
template <class Cdf>
void buildGuide(const Cdf &cdf, int count, int buckets, int32_t *guide) {
    const double step = cdf(count) / double(buckets);
    for (int b = 0; b < buckets; ++b) guide[b] = upperBound(cdf, 0, count + 1, double(b) * step);
    guide[buckets] = count + 1;
}

template <class Cdf>
int guidedUpperBound(const Cdf &cdf, int count, double total, const int32_t *guide, int buckets,
                     double x) {
    const double step = total / double(buckets);
    if (!(step > 0.0 && std::isfinite(step) && x >= 0.0 && x < total))
        return upperBound(cdf, 0, count + 1, x);  // not a case the guide covers
    int b = std::min(int(x / step), buckets - 1);
    while (b > 0 && x < double(b) * step) --b;  // x / step rounded up past a boundary
    while (b < buckets - 1 && !(x < double(b + 1) * step)) ++b;  // ... or down
    return upperBound(cdf, guide[b], guide[b + 1], x);
}

// Index k with cdf(k) <= x < cdf(k + 1) among `count` bins (cdf has count + 1 entries,
// nondecreasing from 0), never a bin of zero width; `frac` receives the position of x inside
// it, in [0, 1). x at or past the end picks the last bin of positive width. `total` is
// cdf(count), passed in from a compact copy; `guide` (buckets + 1 entries, buildGuide) only
// speeds up the search.
template <class Cdf>
int pickBin(const Cdf &cdf, int count, double total, const int32_t *guide, int buckets, double x,
            double &frac) {
    int k = guidedUpperBound(cdf, count, total, guide, buckets, x) - 1;
    if (k >= count || k < 0 || !(cdf(k + 1) > cdf(k))) {
        // x rounded onto or past the total (or below 0): the last (first) nonempty bin.
        k = std::clamp(k, 0, count - 1);
        if (x >= total) k = count - 1;
        while (k > 0 && !(cdf(k + 1) > cdf(k))) --k;
        while (k < count - 1 && !(cdf(k + 1) > cdf(k))) ++k;
    }
    const double width = cdf(k + 1) - cdf(k);
    frac = width > 0 ? std::clamp((x - cdf(k)) / width, 0.0, std::nextafter(1.0, 0.0)) : 0.0;
    return k;
}

// Buckets of a row's guide table (its N + 1 cells: about 8 cells a bucket).
int rowBuckets(int cellsPerRow) {
    return std::max(1, cellsPerRow / 8);
}

}  // namespace

EnvSampler::EnvSampler(const Environment &env) {
    if (env.kind == Environment::Kind::Constant || !env.cubemap) {
        constant_ = true;
        const glm::vec3 c = env.kind == Environment::Kind::Constant ? env.constant : glm::vec3(0.f);
        black_ = !(nonNegativeLuminance(c) > 0.f);
        return;
    }
    build(*env.cubemap);
}

EnvSampler::EnvSampler(const Cubemap &cube) {
    build(cube);
}

void EnvSampler::cellRect(int i, int j, float &s0, float &s1, float &t0, float &t1) const {
    const float n = float(n_);
    s0 = std::max(0.f, (i - 0.5f) / n), s1 = std::min(1.f, (i + 0.5f) / n);
    t0 = std::max(0.f, (j - 0.5f) / n), t1 = std::min(1.f, (j + 0.5f) / n);
}

double EnvSampler::cellWeight(int face, int i, int j) const {
    if (constant_) return 0;
    return rows_[(size_t(face) * cellsPerRow() + j) * (cellsPerRow() + 1) + i].weight;
}

void EnvSampler::build(const Cubemap &cube) {
    PLUMB_CHECK(cube.size() > 0, "environment sampler on an empty cube map");
    constant_ = false;
    n_ = cube.size();
    const int N = n_, C = cellsPerRow(), rows = 6 * C, RB = rowBuckets(C);
    // Luminance of every texel the seamless filter can read: indices -1 .. N per axis.
    const int P = N + 2;
    std::vector<float> lum(size_t(6) * P * P);
    tbb::parallel_for(tbb::blocked_range<int>(0, 6 * P), [&](const tbb::blocked_range<int> &r) {
        for (int row = r.begin(); row < r.end(); ++row) {
            const int face = row / P, y = row % P - 1;
            for (int x = -1; x <= N; ++x)
                lum[(size_t(face) * P + (y + 1)) * P + (x + 1)] =
                    nonNegativeLuminance(cube.seamlessTexel(face, 0, x, y));
        }
    });
    // Cell (i, j): max Y of texels (i - 1 .. i, j - 1 .. j), i.e. lum indices (i .. i + 1).
    rows_.assign(size_t(rows) * (C + 1), Bin{0.0, 0.0});
    rowGuides_.assign(size_t(rows) * (RB + 1), 0);
    tbb::parallel_for(tbb::blocked_range<int>(0, rows), [&](const tbb::blocked_range<int> &r) {
        for (int row = r.begin(); row < r.end(); ++row) {
            const int face = row / C, j = row % C;
            const float *l0 = &lum[(size_t(face) * P + j) * P];
            const float *l1 = l0 + P;
            Bin *bins = &rows_[size_t(row) * (C + 1)];
            for (int i = 0; i < C; ++i) {
                const float m = std::max({l0[i], l0[i + 1], l1[i], l1[i + 1]});
                float s0, s1, t0, t1;
                cellRect(i, j, s0, s1, t0, t1);
                bins[i].weight = m > 0.f ? double(m) * rectSolidAngle(s0, s1, t0, t1) : 0.0;
                bins[i + 1].cdf = bins[i].cdf + bins[i].weight;
            }
            buildGuide(BinCdf<Bin>{bins}, C, RB, &rowGuides_[size_t(row) * (RB + 1)]);
        }
    });
    marginalCdf_.assign(size_t(rows) + 1, 0.0);
    rowTotals_.assign(size_t(rows), 0.0);
    for (int row = 0; row < rows; ++row) {
        rowTotals_[row] = rows_[size_t(row) * (C + 1) + C].cdf;
        marginalCdf_[row + 1] = marginalCdf_[row] + rowTotals_[row];
    }
    total_ = marginalCdf_[rows];
    black_ = !(total_ > 0);
    marginalGuide_.assign(size_t(rows) + 1, 0);
    buildGuide(PlainCdf{marginalCdf_.data()}, rows, rows, marginalGuide_.data());
}

EnvSample EnvSampler::sample(glm::vec2 u) const {
    if (black_) return {};
    if (constant_) return sampleUniformSphere(u);
    const int C = cellsPerRow(), rows = 6 * C, RB = rowBuckets(C);
    // 1. The row (face, j) from the marginal, then the cell i from the row's conditional; the
    //    remainders place the point uniformly in the cell.
    double fu, fv;
    const int row = pickBin(PlainCdf{marginalCdf_.data()}, rows, total_, marginalGuide_.data(),
                            rows, double(u.x) * total_, fu);
    const double rowTotal = rowTotals_[row];
    const int i = pickBin(BinCdf<Bin>{&rows_[size_t(row) * (C + 1)]}, C, rowTotal,
                          &rowGuides_[size_t(row) * (RB + 1)], RB, double(u.y) * rowTotal, fv);
    const int face = row / C, j = row % C;
    float s0, s1, t0, t1;
    cellRect(i, j, s0, s1, t0, t1);
    const float s = float(s0 + fv * (s1 - s0)), t = float(t0 + fu * (t1 - t0));
    // 2. The direction, and its density computed from the direction itself.
    EnvSample out;
    out.dir = glm::normalize(cubeDirection(face, s, t));
    out.pdf = pdf(out.dir);
    return out;
}

float EnvSampler::pdf(glm::vec3 dir) const {
    if (black_) return 0.f;
    if (constant_) return pdfUniformSphere();
    if (!(std::isfinite(dir.x) && std::isfinite(dir.y) && std::isfinite(dir.z))) return 0.f;
    if (dir == glm::vec3(0.f)) return 0.f;
    const CubeCoord c = cubeFaceSelect(dir);
    const int N = n_;
    const int i = std::clamp(int(std::floor(c.s * N + 0.5f)), 0, N);
    const int j = std::clamp(int(std::floor(c.t * N + 0.5f)), 0, N);
    const double w = cellWeight(c.face, i, j);
    if (!(w > 0)) return 0.f;
    float s0, s1, t0, t1;
    cellRect(i, j, s0, s1, t0, t1);
    const double area = double(s1 - s0) * double(t1 - t0);
    // p(omega) = P(cell) / A_st * (1/4) (1 + u^2 + v^2)^(3/2) (env_sampling.h).
    const double u = 2.0 * c.s - 1, v = 2.0 * c.t - 1;
    const double jacobian = 0.25 * std::pow(1 + u * u + v * v, 1.5);
    return float(w / total_ / area * jacobian);
}

EnvSample EnvSampler::sampleUniformSphere(glm::vec2 u) {
    const float z = 1.f - 2.f * u.x;
    const float r = std::sqrt(std::max(0.f, 1.f - z * z));
    const float phi = 2.f * float(kPi) * u.y;
    return {glm::vec3(r * std::cos(phi), r * std::sin(phi), z), pdfUniformSphere()};
}

EnvSample EnvSampler::sampleCosine(glm::vec3 n, glm::vec2 u) {
    const glm::vec3 l = Frame::fromNormal(n).toWorld(sampleCosineHemisphere(u));
    return {l, pdfCosine(n, l)};
}

float EnvSampler::pdfCosine(glm::vec3 n, glm::vec3 dir) {
    return std::max(glm::dot(n, dir), 0.f) / float(kPi);
}

}  // namespace plumb
