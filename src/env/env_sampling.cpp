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
float luminance(glm::vec3 c) { return luminanceRec709(glm::max(c, glm::vec3(0.f))); }

// Index k with cdf[k] <= x < cdf[k + 1] among `count` bins (cdf has count + 1 entries,
// nondecreasing from 0), never a bin of zero width; `frac` receives the position of x inside
// it, in [0, 1). x at or past the end picks the last bin of positive width.
int pickBin(const double *cdf, int count, double x, double &frac) {
    int k = int(std::upper_bound(cdf, cdf + count + 1, x) - cdf) - 1;
    if (k >= count || k < 0 || !(cdf[k + 1] > cdf[k])) {
        // x rounded onto or past the total (or below 0): the last (first) nonempty bin.
        k = std::clamp(k, 0, count - 1);
        if (x >= cdf[count]) k = count - 1;
        while (k > 0 && !(cdf[k + 1] > cdf[k])) --k;
        while (k < count - 1 && !(cdf[k + 1] > cdf[k])) ++k;
    }
    const double width = cdf[k + 1] - cdf[k];
    frac = width > 0 ? std::clamp((x - cdf[k]) / width, 0.0, std::nextafter(1.0, 0.0)) : 0.0;
    return k;
}

}  // namespace

EnvSampler::EnvSampler(const Environment &env) {
    if (env.kind == Environment::Kind::Constant || !env.cubemap) {
        constant_ = true;
        const glm::vec3 c = env.kind == Environment::Kind::Constant ? env.constant : glm::vec3(0.f);
        black_ = !(luminance(c) > 0.f);
        return;
    }
    build(*env.cubemap);
}

EnvSampler::EnvSampler(const Cubemap &cube) { build(cube); }

void EnvSampler::cellRect(int i, int j, float &s0, float &s1, float &t0, float &t1) const {
    const float n = float(n_);
    s0 = std::max(0.f, (i - 0.5f) / n), s1 = std::min(1.f, (i + 0.5f) / n);
    t0 = std::max(0.f, (j - 0.5f) / n), t1 = std::min(1.f, (j + 0.5f) / n);
}

double EnvSampler::cellWeight(int face, int i, int j) const {
    if (constant_) return 0;
    return weight_[(size_t(face) * cellsPerRow() + j) * cellsPerRow() + i];
}

void EnvSampler::build(const Cubemap &cube) {
    PLUMB_CHECK(cube.size() > 0, "environment sampler on an empty cube map");
    constant_ = false;
    n_ = cube.size();
    const int N = n_, C = cellsPerRow(), rows = 6 * C;
    // Luminance of every texel the seamless filter can read: indices -1 .. N per axis.
    const int P = N + 2;
    std::vector<float> lum(size_t(6) * P * P);
    tbb::parallel_for(tbb::blocked_range<int>(0, 6 * P), [&](const tbb::blocked_range<int> &r) {
        for (int row = r.begin(); row < r.end(); ++row) {
            const int face = row / P, y = row % P - 1;
            for (int x = -1; x <= N; ++x)
                lum[(size_t(face) * P + (y + 1)) * P + (x + 1)] =
                    luminance(cube.seamlessTexel(face, 0, x, y));
        }
    });
    // Cell (i, j): max Y of texels (i - 1 .. i, j - 1 .. j), i.e. lum indices (i .. i + 1).
    weight_.assign(size_t(rows) * C, 0.0);
    rowCdf_.assign(size_t(rows) * (C + 1), 0.0);
    tbb::parallel_for(tbb::blocked_range<int>(0, rows), [&](const tbb::blocked_range<int> &r) {
        for (int row = r.begin(); row < r.end(); ++row) {
            const int face = row / C, j = row % C;
            const float *l0 = &lum[(size_t(face) * P + j) * P];
            const float *l1 = l0 + P;
            double *w = &weight_[size_t(row) * C];
            double *cdf = &rowCdf_[size_t(row) * (C + 1)];
            for (int i = 0; i < C; ++i) {
                const float m = std::max({l0[i], l0[i + 1], l1[i], l1[i + 1]});
                float s0, s1, t0, t1;
                cellRect(i, j, s0, s1, t0, t1);
                w[i] = m > 0.f ? double(m) * rectSolidAngle(s0, s1, t0, t1) : 0.0;
                cdf[i + 1] = cdf[i] + w[i];
            }
        }
    });
    marginalCdf_.assign(size_t(rows) + 1, 0.0);
    for (int row = 0; row < rows; ++row)
        marginalCdf_[row + 1] = marginalCdf_[row] + rowCdf_[size_t(row) * (C + 1) + C];
    total_ = marginalCdf_[rows];
    black_ = !(total_ > 0);
}

EnvSample EnvSampler::sample(glm::vec2 u) const {
    if (black_) return {};
    if (constant_) return sampleUniformSphere(u);
    const int C = cellsPerRow(), rows = 6 * C;
    // 1. The row (face, j) from the marginal, then the cell i from the row's conditional; the
    //    remainders place the point uniformly in the cell.
    double fu, fv;
    const int row = pickBin(marginalCdf_.data(), rows, double(u.x) * total_, fu);
    const double *cdf = &rowCdf_[size_t(row) * (C + 1)];
    const int i = pickBin(cdf, C, double(u.y) * cdf[C], fv);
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
    const double r2 = 1 + u * u + v * v;
    const double jacobian = 0.25 * r2 * std::sqrt(r2);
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
