// Importance sampling of the environment for the path tracer (docs/CONVENTIONS.md "Sampling in the
// path tracer"): directions drawn with a density proportional to a bound of the radiance, so
// that every direction where the environment's bilinear radiance is nonzero has density.
//
// The distribution (Pharr, Jakob, Humphreys, pbrt-v4 section 12.5 "Image Infinite Lights",
// piecewise-constant 2D sampling, here on the six faces of the cube map):
//  - Cells: the bilinear cells of level 0, i.e. the squares between four texel centres. On a
//    face of N texels, cell (i, j), i, j in [0, N], covers s in [(i - 1/2)/N, (i + 1/2)/N] and
//    t likewise, clipped to the face (cells on the face's border are half or quarter cells).
//    Inside cell (i, j) the seamless bilinear radiance (GL_TEXTURE_CUBE_MAP_SEAMLESS, as
//    Cubemap::sampleBilinear computes it) is a convex combination of exactly the four texels
//    (i - 1 .. i, j - 1 .. j), those outside the face read through Cubemap::seamlessTexel.
//  - Weight of a cell: the largest Rec. 709 luminance Y of those four texels times the cell's
//    solid angle. Y is linear and its coefficients are positive, so Y(bilinear) <= that
//    maximum, and a direction where the bilinear radiance is nonzero lies in a cell of
//    positive weight: the estimator stays unbiased for any radiance the cube map holds.
//  - Sampling: a cell from the discrete distribution (marginal over the 6 (N + 1) rows, then
//    the row's conditional over its N + 1 cells, by binary search in double CDFs narrowed
//    by guide tables: deterministic given u), then a uniform point (s, t) in the cell,
//    reusing the remainders of the two uniforms; the direction is
//    normalize(cubeDirection(face, s, t)).
//  - Density over solid angle: p(omega) = P(cell) / A_st(cell) * |d(s,t) / d omega|, with
//    A_st the cell's area in (s, t) and the per-point Jacobian of the cube projection
//        |d(s,t) / d omega| = (1/4) (1 + u^2 + v^2)^(3/2),  u = 2 s - 1, v = 2 t - 1:
//    a patch dA of the face plane at distance 1 from the centre, at distance
//    r = sqrt(1 + u^2 + v^2), seen at cos theta = 1 / r, subtends d omega = dA cos / r^2 =
//    dA / (1 + u^2 + v^2)^(3/2); and ds dt = du dv / 4 = dA / 4.
// The sampler works on the cube map's radiance without `intensity`: callers multiply the
// radiance by Environment::intensity (the pdf does not depend on it). An environment that is
// black everywhere has no distribution: sample() returns pdf 0 and pdf() 0, and callers skip
// environment sampling. A Kind::Constant environment is sampled uniformly over the sphere.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <memory>
#include <vector>

#include "env/environment.h"

namespace plumb {

struct EnvSample {
    glm::vec3 dir{0.f};  // unit, pointing away from the shading point towards the environment
    float pdf = 0.f;     // over solid angle; 0 = no sample (black environment)
    bool valid() const { return pdf > 0.f; }
};

class EnvSampler {
  public:
    EnvSampler() = default;
    // Builds the distribution of `env` (level 0 of its cube map; constant: uniform).
    explicit EnvSampler(const Environment &env);
    // The same for a bare cube map (tests).
    explicit EnvSampler(const Cubemap &cube);

    // True when the environment is black everywhere (nothing to sample).
    bool isBlack() const { return black_; }

    // A direction for the two uniforms u in [0, 1)^2, with pdf(dir) computed from the
    // returned direction (so that MIS weights computed from either agree exactly).
    EnvSample sample(glm::vec2 u) const;
    // The density over solid angle of sample() at a (not necessarily unit) direction.
    float pdf(glm::vec3 dir) const;

    // Uniform sphere sampling (a Kind::Constant environment's strategy): pdf 1 / (4 pi).
    static EnvSample sampleUniformSphere(glm::vec2 u);
    static float pdfUniformSphere() { return 0.25f / 3.14159265358979f; }
    // Cosine sampling about unit normal n (an alternative for constant environments, whose
    // radiance times NoL is then sampled exactly): pdf max(n.l, 0) / pi.
    static EnvSample sampleCosine(glm::vec3 n, glm::vec2 u);
    static float pdfCosine(glm::vec3 n, glm::vec3 dir);

    // The cell grid, for tests: the weight (max luminance x solid angle) and the (s, t)
    // rectangle of cell (i, j) of `face`, i, j in [0, N].
    int faceSize() const { return n_; }
    double cellWeight(int face, int i, int j) const;
    void cellRect(int i, int j, float &s0, float &s1, float &t0, float &t1) const;

  private:
    // Entry k of a row: its CDF up to cell k beside cell k's weight, so that pdf() of a
    // sampled direction reads the cache line the search has just read.
    struct Bin {
        double cdf;     // weight of cells 0 .. k - 1
        double weight;  // max luminance x solid angle of cell k; 0 in the last entry (k = N + 1)
    };
    void build(const Cubemap &cube);
    int cellsPerRow() const { return n_ + 1; }

    bool constant_ = false, black_ = true;
    int n_ = 0;                        // face size N
    std::vector<Bin> rows_;            // 6 (N + 1) rows of N + 2 entries (N + 1 cells)
    std::vector<double> marginalCdf_;  // 6 (N + 1) + 1 entries, 0 .. total
    std::vector<double> rowTotals_;    // each row's last CDF entry, compact (cache)
    double total_ = 0;
    // Guide tables (env_sampling.cpp): the marginal's, and one per row.
    std::vector<int32_t> marginalGuide_, rowGuides_;
};

}  // namespace plumb
