// The split-sum IBL tables (docs/CONVENTIONS.md "Image-based lighting: the tables"; Karis
// 2013, "Real Shading in Unreal Engine 4"), their cache and their GL-equivalent samplers.
//
// ---- The cube tables: one quadrature for both ------------------------------------------------
//
// Both cube tables are integrals over the sphere of the environment's radiance L (seamless
// bilinear of level 0, as GL and the path tracer read it) against a kernel that depends on
// l only through mu = n.l (a zonal kernel about the texel's direction n):
//   irradiance:  (1/pi) int L max(mu, 0) dl                         w(mu) = mu / pi
//   prefilter:   int L D NoL dl / int D NoL dl, with n = v, so       w(mu) = D(mu) mu
//                NoH^2 = (1 + mu) / 2 and D_GGX becomes D(mu) = alpha^2 / (pi q^2),
//                q(mu) = ((1 + mu) alpha^2 + 1 - mu) / 2 = a + b mu,
//                a = (1 + alpha^2) / 2, b = (alpha^2 - 1) / 2
// (D_GGX at alpha = 1 is 1/pi: the irradiance is the same integral with alpha = 1.)
//
// Method: a hierarchical, deterministic quadrature with moment expansions (the Barnes-Hut
// idea applied to a smooth kernel). Sampling (importance or filtered importance sampling)
// is not used: it cannot reach 0.1% at the narrow lobes at a bearable cost.
//  1. A quadtree of cells over each face, down to leaves of kLeafCells^2 per face (finer
//     than the source when the source is small). For every cell, the moments of the
//     bilinear radiance about the cell's centre direction c, per channel:
//        E = int L dw,   M = int L (l - c) dw,   S = int L (l - c)(l - c)^T dw.
//     Leaves integrate each bilinear piece (the bilinear interpolant is a polynomial between
//     texel centres) by 2x2 Gauss-Legendre in (s, t) with dw = 4 ds dt / (1 + u^2 + v^2)^1.5:
//     exact for the bilinear radiance up to the curvature of the projection, O(h^4).
//     Parents sum their children with the parallel-axis shift.
//  2. For an output direction n, the kernel expanded to second order in mu about the cell's
//     luminance-weighted mean mu_m (from E and n.M; exact for a point source), with the
//     first and second moments of mu - mu_m from n.M and n^T S n:
//        int_cell L w dl = w(mu_m) E + w'(mu_m) m1 + w''(mu_m)/2 m2 + O(dmu^3),
//     exact when w is linear (irradiance: any cell fully above the horizon is exact).
//     A cell is used when its spread of mu, dmu (from the cell's bounding cap), is small
//     against the scale q/|b| of D:  dmu |b| <= kappa q(mu_max); else its children are
//     visited. kappa = 0.35 for roughness <= 0.5, 0.2 for the broad lobes (few texels), set
//     from the measured errors (below): the remainder behaves as the fourth-order term of a
//     symmetric cell, ~ kappa^4 / 16 of the cell's contribution.
//  3. Cells the horizon mu = 0 cuts (w has a kink there) are split down to level kDeferLevel,
//     then deferred until the texel's value from the other cells is known. A deferred cell
//     whose largest possible contribution w(mu_max) E is within kHorizonTolerance x (that
//     value) x its share rho / pi of the horizon circle (at a leaf: kBrightFactor times
//     that) is estimated from its moments: mu uniform with the cell's mean and variance,
//     w integrated over the part above the horizon (4-point Gauss); a larger one is split;
//     a larger leaf (a sun on the horizon) takes 8x8 samples of the bilinear radiance.
//  4. A cell that holds more than kDominantShare (2%) of the texel's value (a sun, mostly)
//     is redone with kappa / 4: the error of the expansion scales with its cell's share.
//  5. Prefilter: the numerator divided by int D NoL dl in closed form:
//        2 pi int_0^1 D(mu) mu dmu = (2 alpha^2 / b^2) (ln(alpha^2 / a) + a / alpha^2 - 1).
//     Not normalising by the quadrature's own weights keeps the white-environment test an
//     honest check of the numerator.
// Measured errors (tests/ibl_tables_test.cpp, and a brute-force check on venice_sunset_1k
// with its sun at 64^2, 128^2 and 512^2): white environment, max |value - 1| 3.3e-6
// (irradiance) and 3.5e-5 (prefilter, 256^2 and 32^2 cubes); L = 1 + 0.5 d.y against its
// closed forms 1.2e-5 / 3.9e-5; against brute force with a bright patch, max relative error
// 2.2e-6 (irradiance) and 1.9e-5 (prefilter); venice_sunset max 3.3e-5 (prefilter texels
// next to the sun, on its lobe's shoulder and far from it; irradiance texels facing the sun
// and with the sun on their horizon 2e-6). The 0.1% of docs/CONVENTIONS.md "Image-based
// lighting: the tables" holds with a margin of about 30.
//
// ---- The LUT ------------------------------------------------------------------------------------
//
// A = int (1 - Fc) G_vis NoL dl, B = int Fc G_vis NoL dl, Fc = (1 - VoH)^5, where
// G_vis = f_spec / F: learnopengl D G_Smith_Schlick(k_IBL) / (4 NoV NoL), gltf
// D V_SmithGGXCorrelated (materials/ggx.h: the renderer's own terms). Over half vectors h
// (l = reflect(-v, h), dl = 4 VoH dh; Walter et al. 2007 eq. 14), in the measure
// D NoH dh = p(theta) dtheta dphi with p = alpha^2 cos sin / (pi (alpha^2 cos^2 + sin^2)^2)
// (D_GGX written with sin^2 theta so that it is exact for tiny alpha):
//   learnopengl: G_vis NoL dl = p dtheta dphi G VoH / (NoH NoV)
//   gltf:        G_vis NoL dl = p dtheta dphi 4 V NoL VoH / NoH.
// With v = (sin tv, 0, cos tv): NoL = 2 VoH NoH - NoV > 0 for every phi while
// theta < pi/4 - tv/2, for no phi beyond pi/4 + tv/2, and in between for
// |phi| < acos(-cot(tv) cot(2 theta)). Composite Gauss-Legendre: theta panels graded
// geometrically from alpha/8 (ratio 4) and away from both ends of the cut band (where phi_max
// turns over, on the scale pi/4 - tv/2: tiny at grazing NoV), the band's panels with a
// cosine clustering at both ends (phi_max has square-root ends there); phi over [0, pi]
// (symmetry) or [0, phi_max], clustered towards phi_max, where gltf's V NoL turns over within
// NoL ~ NoV. Measured: within 7.7e-6 of tools/brdf_lut_quadrature's tables (both profiles,
// their 34 x 34 texels) and within 8.5e-6 of this rule with 4x the points on a 72 x 72
// subset that includes the first 8 rows and columns.
#include "env/ibl_tables.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "core/error.h"
#include "core/luminance.h"
#include "core/progress.h"
#include "core/warnings.h"
#include "image/image_io.h"
#include "materials/ggx.h"

namespace plumb {

namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

// ---- Quadrature parameters (their accuracy is measured in tests/ibl_tables_test.cpp) -------
constexpr int kLeafLevel = 8;  // leaves: 256 x 256 cells per face
constexpr int kLeafCells = 1 << kLeafLevel;
// Cell acceptance dmu |b| <= kappa q(mu_max): kKappa for roughness <= 0.5, kKappaBroad above
// (the broad lobes' error constant is larger; they have few texels).
constexpr double kKappa = 0.35;
constexpr double kKappaBroad = 0.2;
constexpr double kDominantShare = 0.02;     // cells above this share of the value ...
constexpr double kDominantRefine = 4;       // ... are redone at kappa / this
constexpr int kDeferLevel = 4;              // horizon cells coarser than this always split
constexpr double kHorizonTolerance = 1e-3;  // horizon cells: budget of their bound
constexpr double kBrightFactor = 10;        // above this x the budget: exact bilinear

// Gauss-Legendre nodes and weights on [0, 1] (Newton on P_n from Tricomi's guesses).
struct GaussRule {
    std::vector<double> x, w;
};
GaussRule gaussLegendre01(int n) {
    GaussRule r;
    for (int i = 0; i < n; ++i) {
        double x = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 1;
        for (int it = 0; it < 100; ++it) {
            double p0 = 1, p1 = x;
            for (int k = 2; k <= n; ++k) {
                const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (x * p1 - p0) / (x * x - 1);
            const double dx = p1 / dp;
            x -= dx;
            if (std::abs(dx) < 1e-15) break;
        }
        r.x.push_back(0.5 * (1 + x));
        r.w.push_back(1 / ((1 - x * x) * dp * dp));  // 2 / (...) halved for [0, 1]
    }
    return r;
}

// ---- The zonal kernel --------------------------------------------------------------------------

// w(mu) = D(mu) mu for mu >= 0 (see the file comment), with its first two derivatives.
struct Kernel {
    double alpha2, a, b;
    // false: w(mu) = D(mu), without the NoL weight (PrefilterWeighting::Unweighted, the
    // prefilter-weighting-wrong mistake; its jump at the horizon is met by the horizon
    // cells' moment estimate, step 3).
    bool weightNoL = true;
    explicit Kernel(double alpha)
        : alpha2(alpha * alpha), a(0.5 * (1 + alpha2)), b(0.5 * (alpha2 - 1)) {}
    double q(double mu) const { return a + b * mu; }
    double w(double mu) const {
        const double qq = q(mu);
        if (!weightNoL) return alpha2 / (kPi * qq * qq);
        return alpha2 / (kPi * qq * qq) * mu;
    }
    // w and its first two derivatives at mu: D' = -2 (b/q) D, D'' = 6 (b/q)^2 D;
    // w' = D + mu D', w'' = 2 D' + mu D''.
    void eval(double mu, double &w0, double &w1, double &w2) const {
        const double qq = q(mu), r = b / qq;
        const double D = alpha2 / (kPi * qq * qq);
        const double D1 = -2 * r * D, D2 = 6 * r * r * D;
        if (!weightNoL) {
            w0 = D, w1 = D1, w2 = D2;
            return;
        }
        w0 = D * mu;
        w1 = D + mu * D1;
        w2 = 2 * D1 + mu * D2;
    }
    // Step 2 of the file comment: a cell with mu in [muMin, muMax] is expanded, not split.
    bool accept(double muMin, double muMax, double kappa) const {
        return (muMax - muMin) * -b <= kappa * q(muMax);
    }
    double kappa = kKappa;
    // int w over mu > 0 = 2 pi int_0^1 D mu dmu, in closed form (series for |b/a| small).
    double normalisation() const {
        // Unweighted: 2 pi int_0^1 D dmu = 2 alpha^2 int_0^1 q^-2 dmu = 2 alpha^2 / (a (a + b))
        // = 4 / (1 + alpha^2).
        if (!weightNoL) return 2 * alpha2 / (a * (a + b));
        const double beta = b / a;
        double integral;  // int_0^1 mu / q^2 dmu
        if (std::abs(beta) < 0.05) {
            // (1/a^2) int_0^1 mu (1 + beta mu)^-2 = (1/a^2) sum_n (-1)^n (n + 1) beta^n / (n + 2)
            double sum = 0, p = 1;
            for (int n = 0; n < 40; ++n, p *= -beta) sum += p * (n + 1) / (n + 2);
            integral = sum / (a * a);
        } else {
            integral = (std::log(alpha2 / a) + a / alpha2 - 1) / (b * b);
        }
        return 2 * alpha2 * integral;  // 2 pi (alpha^2 / pi) int_0^1 mu / q^2 dmu
    }
};

// The prefilter's kernel at perceptual roughness r (alpha = r^2), with its acceptance kappa.
Kernel prefilterKernel(double r, PrefilterWeighting weighting = PrefilterWeighting::NoL) {
    Kernel k(alphaFromRoughness(r));
    k.kappa = r > 0.6 ? kKappaBroad : kKappa;
    k.weightNoL = weighting == PrefilterWeighting::NoL;
    return k;
}

// ---- The moment tree ---------------------------------------------------------------------------

struct CellMoments {
    float E[3];     // int L dw, per channel
    float M[3][3];  // int L (l - c) dw
    float S[3][6];  // int L (l - c)(l - c)^T dw: xx yy zz xy xz yz
};
struct CellGeom {
    glm::vec3 c;                // the centre direction (unit)
    float cosRho, sinRho, rho;  // the bounding cap about c (through the corners)
    float omega;                // solid angle
};

// cubeDirection in double: it is affine in (s, t), p = p(1/2, 1/2) + (s - 1/2) ds + (t - 1/2) dt.
glm::dvec3 faceBasis(int face, double s, double t) {
    struct Basis {
        glm::dvec3 p0, ds, dt;
    };
    static const std::array<Basis, 6> bases = [] {
        std::array<Basis, 6> b;
        for (int f = 0; f < 6; ++f)
            b[f] = {glm::dvec3(cubeDirection(f, 0.5f, 0.5f)),
                    glm::dvec3(cubeDirection(f, 1.f, 0.5f) - cubeDirection(f, 0.f, 0.5f)),
                    glm::dvec3(cubeDirection(f, 0.5f, 1.f) - cubeDirection(f, 0.5f, 0.f))};
        return b;
    }();
    const Basis &b = bases[face];
    return b.p0 + (s - 0.5) * b.ds + (t - 0.5) * b.dt;
}

// Double accumulator of one cell's moments.
struct MomentSum {
    double E[3] = {0, 0, 0}, M[3][3] = {}, S[3][6] = {};
    // Adds the geometric weights g = dw {1, d, d d^T} times radiance L.
    void add(const glm::dvec3 &L, double dw, const glm::dvec3 &d) {
        const double g[10] = {dw,
                              dw * d.x,
                              dw * d.y,
                              dw * d.z,
                              dw * d.x * d.x,
                              dw * d.y * d.y,
                              dw * d.z * d.z,
                              dw * d.x * d.y,
                              dw * d.x * d.z,
                              dw * d.y * d.z};
        for (int k = 0; k < 3; ++k) {
            E[k] += L[k] * g[0];
            for (int i = 0; i < 3; ++i) M[k][i] += L[k] * g[1 + i];
            for (int i = 0; i < 6; ++i) S[k][i] += L[k] * g[4 + i];
        }
    }
    // Adds a child's moments about its centre, shifted by delta = c_child - c_parent:
    // M += M_c + E_c delta, S += S_c + M_c delta^T + delta M_c^T + E_c delta delta^T.
    void addShifted(const CellMoments &m, const glm::dvec3 &dl) {
        static constexpr int ia[6] = {0, 1, 2, 0, 0, 1}, ib[6] = {0, 1, 2, 1, 2, 2};
        for (int k = 0; k < 3; ++k) {
            const double e = m.E[k];
            const double mc[3] = {m.M[k][0], m.M[k][1], m.M[k][2]};
            E[k] += e;
            for (int i = 0; i < 3; ++i) M[k][i] += mc[i] + e * dl[i];
            for (int i = 0; i < 6; ++i)
                S[k][i] += m.S[k][i] + mc[ia[i]] * dl[ib[i]] + dl[ia[i]] * mc[ib[i]] +
                           e * dl[ia[i]] * dl[ib[i]];
        }
    }
    CellMoments toFloat() const {
        CellMoments m;
        for (int k = 0; k < 3; ++k) {
            m.E[k] = float(E[k]);
            for (int i = 0; i < 3; ++i) m.M[k][i] = float(M[k][i]);
            for (int i = 0; i < 6; ++i) m.S[k][i] = float(S[k][i]);
        }
        return m;
    }
};

struct CellRef {
    int level, face, x, y;
};

class MomentTree {
  public:
    MomentTree(const Cubemap &env, int leafLevel) : env_(env), leafLevel_(leafLevel) {
        moments_.resize(leafLevel + 1);
        geom_.resize(leafLevel + 1);
        for (int l = 0; l <= leafLevel; ++l) {
            const int n = 1 << l;
            moments_[l].resize(size_t(6) * n * n);
            geom_[l].resize(size_t(6) * n * n);
            tbb::parallel_for(tbb::blocked_range<int>(0, 6 * n), [&](const auto &r) {
                for (int row = r.begin(); row < r.end(); ++row)
                    for (int x = 0; x < n; ++x)
                        geom_[l][index(l, row / n, x, row % n)] = makeGeom(row / n, x, row % n, n);
            });
        }
        buildLeaves();
        for (int l = leafLevel - 1; l >= 0; --l) buildParents(l);
    }

    int leafLevel() const { return leafLevel_; }
    const Cubemap &env() const { return env_; }
    static size_t index(int level, int face, int x, int y) {
        const size_t n = size_t(1) << level;
        return (size_t(face) * n + y) * n + x;
    }
    const CellMoments &moments(const CellRef &c) const {
        return moments_[c.level][index(c.level, c.face, c.x, c.y)];
    }
    const CellGeom &geom(const CellRef &c) const {
        return geom_[c.level][index(c.level, c.face, c.x, c.y)];
    }

  private:
    static CellGeom makeGeom(int face, int x, int y, int n) {
        CellGeom g;
        g.c = glm::normalize(cubeDirection(face, (x + 0.5f) / n, (y + 0.5f) / n));
        float minDot = 1.f;
        for (int cy = 0; cy <= 1; ++cy)
            for (int cx = 0; cx <= 1; ++cx)
                minDot = std::min(
                    minDot, glm::dot(g.c, glm::normalize(cubeDirection(face, float(x + cx) / n,
                                                                       float(y + cy) / n))));
        // A little margin for float rounding of the corners.
        g.rho = std::min(float(kPi), std::acos(std::clamp(minDot, -1.f, 1.f)) * 1.0001f + 1e-6f);
        g.cosRho = std::cos(g.rho);
        g.sinRho = std::sin(g.rho);
        g.omega = float(cubeTexelSolidAngle(x, y, n));
        return g;
    }

    // Each leaf: split at the texel centres (the bilinear interpolant's knots) inside it, and
    // integrate every piece by 2x2 Gauss-Legendre.
    void buildLeaves() {
        const int n = 1 << leafLevel_, N = env_.size();
        tbb::parallel_for(tbb::blocked_range<int>(0, 6 * n), [&](const auto &r) {
            std::vector<double> sb, tb;
            for (int row = r.begin(); row < r.end(); ++row) {
                const int face = row / n, y = row % n;
                knots(y, n, N, tb);
                for (int x = 0; x < n; ++x) {
                    knots(x, n, N, sb);
                    const glm::dvec3 c = geom_[leafLevel_][index(leafLevel_, face, x, y)].c;
                    MomentSum sum;
                    for (size_t j = 0; j + 1 < tb.size(); ++j)
                        for (size_t i = 0; i + 1 < sb.size(); ++i)
                            integratePiece(face, sb[i], sb[i + 1], tb[j], tb[j + 1], c, sum);
                    moments_[leafLevel_][index(leafLevel_, face, x, y)] = sum.toFloat();
                }
            }
        });
    }

    // Breakpoints of leaf cell `x` (of n) in face coordinates: its edges and the texel
    // centres (k + 0.5) / N strictly inside.
    static void knots(int x, int n, int N, std::vector<double> &out) {
        out.clear();
        const double s0 = double(x) / n, s1 = double(x + 1) / n;
        out.push_back(s0);
        for (int k = int(std::floor(s0 * N - 0.5)); k <= int(std::ceil(s1 * N - 0.5)); ++k) {
            const double c = (k + 0.5) / N;
            if (c > s0 && c < s1) out.push_back(c);
        }
        out.push_back(s1);
    }

    void integratePiece(int face, double s0, double s1, double t0, double t1, const glm::dvec3 &c,
                        MomentSum &sum) const {
        const int N = env_.size();
        const double sm = 0.5 * (s0 + s1), tm = 0.5 * (t0 + t1);
        const int i0 = int(std::floor(sm * N - 0.5)), j0 = int(std::floor(tm * N - 0.5));
        const glm::dvec3 t00 = env_.seamlessTexel(face, 0, i0, j0);
        const glm::dvec3 t10 = env_.seamlessTexel(face, 0, i0 + 1, j0);
        const glm::dvec3 t01 = env_.seamlessTexel(face, 0, i0, j0 + 1);
        const glm::dvec3 t11 = env_.seamlessTexel(face, 0, i0 + 1, j0 + 1);
        const double g = 0.5 / std::sqrt(3.0);  // 2-point Gauss nodes at the centre +- g
        const double ds = s1 - s0, dt = t1 - t0, wgt = 0.25 * ds * dt;
        for (int b = 0; b < 2; ++b) {
            const double t = tm + (b ? g : -g) * dt;
            const double fb = t * N - 0.5 - j0;
            for (int a = 0; a < 2; ++a) {
                const double s = sm + (a ? g : -g) * ds;
                const double fa = s * N - 0.5 - i0;
                const glm::dvec3 L = (1 - fa) * (1 - fb) * t00 + fa * (1 - fb) * t10 +
                                     (1 - fa) * fb * t01 + fa * fb * t11;
                const glm::dvec3 pd = faceBasis(face, s, t);
                const double r2 = glm::dot(pd, pd), r = std::sqrt(r2);
                const double dw = 4 * wgt / (r2 * r);  // d omega = dA / r^3, dA = 4 ds dt
                sum.add(L, dw, pd / r - c);
            }
        }
    }

    void buildParents(int l) {
        const int n = 1 << l;
        tbb::parallel_for(tbb::blocked_range<int>(0, 6 * n), [&](const auto &r) {
            for (int row = r.begin(); row < r.end(); ++row) {
                const int face = row / n, y = row % n;
                for (int x = 0; x < n; ++x) {
                    const glm::dvec3 c = geom_[l][index(l, face, x, y)].c;
                    MomentSum sum;
                    for (int b = 0; b < 2; ++b)
                        for (int a = 0; a < 2; ++a) {
                            const size_t ci = index(l + 1, face, 2 * x + a, 2 * y + b);
                            sum.addShifted(moments_[l + 1][ci], glm::dvec3(geom_[l + 1][ci].c) - c);
                        }
                    moments_[l][index(l, face, x, y)] = sum.toFloat();
                }
            }
        });
    }

    const Cubemap &env_;
    int leafLevel_;
    std::vector<std::vector<CellMoments>> moments_;
    std::vector<std::vector<CellGeom>> geom_;
};

// ---- The quadrature for one direction
// ------------------------------------------------------------

// A cell used by the expansion, kept when it may dominate the texel (step 4).
struct UsedCell {
    CellRef cell;
    glm::dvec3 value;
};

struct Scratch {
    std::vector<CellRef> stack, deferred;
    std::vector<UsedCell> dominant;
};

using plumb::luminance;  // core/luminance.h, beside the texel overload below
float luminance(const float e[3]) {
    return luminance(e[0], e[1], e[2]);
}

// int L(l) w(n.l) dl over the sphere (w = 0 below the horizon), per channel: steps 2 to 4
// of the file comment.
glm::dvec3 integrateZonal(const MomentTree &tree, const Kernel &kernel, const glm::dvec3 &n,
                          Scratch &scratch) {
    glm::dvec3 acc(0.0);
    const int leaf = tree.leafLevel();
    auto &stack = scratch.stack;
    auto &deferred = scratch.deferred;
    auto &dominant = scratch.dominant;
    stack.clear();
    deferred.clear();
    dominant.clear();

    // The range of mu = n.l over a cell's bounding cap.
    auto muRange = [&](const CellGeom &g, double &muC, double &muMin, double &muMax) {
        muC = glm::dot(n, glm::dvec3(g.c));
        const double sinT = std::sqrt(std::max(0.0, 1 - muC * muC));
        muMax = muC >= g.cosRho ? 1.0 : muC * g.cosRho + sinT * g.sinRho;
        muMin = muC <= -g.cosRho ? -1.0 : muC * g.cosRho - sinT * g.sinRho;
    };
    auto pushChildren = [&](const CellRef &c) {
        for (int b = 0; b < 2; ++b)
            for (int a = 0; a < 2; ++a)
                stack.push_back({c.level + 1, c.face, 2 * c.x + a, 2 * c.y + b});
    };
    // Step 2: the second-order expansion of a cell above the horizon.
    auto expansion = [&](const CellMoments &m, double muC) {
        double nM[3], nSn[3];
        for (int k = 0; k < 3; ++k) {
            nM[k] = n.x * m.M[k][0] + n.y * m.M[k][1] + n.z * m.M[k][2];
            nSn[k] = n.x * n.x * m.S[k][0] + n.y * n.y * m.S[k][1] + n.z * n.z * m.S[k][2] +
                     2 * (n.x * n.y * m.S[k][3] + n.x * n.z * m.S[k][4] + n.y * n.z * m.S[k][5]);
        }
        // About the luminance-weighted mean of mu (exact for a point source), with the
        // moments shifted to it: d = mean - mu_c.
        const double eLum = luminance(m.E);
        const double mLum = luminance(glm::dvec3(nM[0], nM[1], nM[2]));
        const double d = eLum > 0 ? std::clamp(mLum / eLum, -1 - muC, 1 - muC) : 0.0;
        double w0, w1, w2;
        kernel.eval(muC + d, w0, w1, w2);
        glm::dvec3 v;
        for (int k = 0; k < 3; ++k) {
            const double m1 = nM[k] - d * m.E[k];
            const double m2 = nSn[k] - 2 * d * nM[k] + d * d * m.E[k];
            v[k] = w0 * m.E[k] + w1 * m1 + 0.5 * w2 * m2;
        }
        return v;
    };
    // Step 3: a cell the horizon cuts, estimated from its moments (per channel: mu uniform
    // with the radiance-weighted mean and variance of mu, w integrated over its part above
    // the horizon by 4-point Gauss-Legendre).
    auto horizonEstimate = [&](const CellMoments &m, double muC) {
        static constexpr double gx[4] = {0.0694318442029737, 0.3300094782075719, 0.6699905217924281,
                                         0.9305681557970263};
        static constexpr double gw[4] = {0.1739274225687269, 0.3260725774312731, 0.3260725774312731,
                                         0.1739274225687269};
        glm::dvec3 v(0.0);
        for (int k = 0; k < 3; ++k) {
            if (!(m.E[k] > 0)) continue;
            const double m1 = (n.x * m.M[k][0] + n.y * m.M[k][1] + n.z * m.M[k][2]) / m.E[k];
            const double m2 =
                (n.x * n.x * m.S[k][0] + n.y * n.y * m.S[k][1] + n.z * n.z * m.S[k][2] +
                 2 * (n.x * n.y * m.S[k][3] + n.x * n.z * m.S[k][4] + n.y * n.z * m.S[k][5])) /
                m.E[k];
            const double mean = muC + m1, half = std::sqrt(3 * std::max(0.0, m2 - m1 * m1));
            const double lo = mean - half, hi = mean + half;
            if (hi <= 0) continue;
            double wMean;
            if (!(half > 0)) {
                wMean = kernel.w(std::max(mean, 0.0));
            } else {
                const double a = std::max(lo, 0.0);
                double sum = 0;
                for (int i = 0; i < 4; ++i) sum += gw[i] * kernel.w(a + (hi - a) * gx[i]);
                wMean = sum * (hi - a) / (hi - lo);
            }
            v[k] = m.E[k] * wMean;
        }
        return v;
    };
    // Cells above the horizon: expanded (kept in `dominant` when they may dominate) or
    // split; cells the horizon cuts: split down to kDeferLevel, then deferred.
    auto runStack = [&](double kappa, bool keepDominant) {
        while (!stack.empty()) {
            const CellRef c = stack.back();
            stack.pop_back();
            const CellGeom &g = tree.geom(c);
            double muC, muMin, muMax;
            muRange(g, muC, muMin, muMax);
            if (muMax <= 0) continue;
            if (muMin < 0) {
                if (c.level < kDeferLevel && c.level < leaf)
                    pushChildren(c);
                else
                    deferred.push_back(c);
                continue;
            }
            if (c.level < leaf && !kernel.accept(muMin, muMax, kappa)) {
                pushChildren(c);
                continue;
            }
            const glm::dvec3 v = expansion(tree.moments(c), muC);
            // Every cell holding kDominantShare of the final value holds at least that
            // share of the value so far.
            if (keepDominant && c.level < leaf && luminance(v) > kDominantShare * luminance(acc))
                dominant.push_back({c, v});
            acc += v;
        }
    };
    // Step 3: the deferred horizon cells, against a budget kHorizonTolerance x the value so far.
    const Cubemap &env = tree.env();
    auto runDeferred = [&]() {
        const double total = std::max(luminance(acc), 0.0);
        while (!deferred.empty()) {
            const CellRef c = deferred.back();
            deferred.pop_back();
            const CellGeom &g = tree.geom(c);
            const CellMoments &m = tree.moments(c);
            double muC, muMin, muMax;
            muRange(g, muC, muMin, muMax);
            const double bound = kernel.w(std::max(muMax, 0.0)) * std::max(0.f, luminance(m.E));
            const double budget = kHorizonTolerance * total * g.rho / kPi;
            if (bound <= budget || (c.level == leaf && bound <= kBrightFactor * budget)) {
                acc += horizonEstimate(m, muC);
            } else if (c.level < leaf) {
                pushChildren(c);
                runStack(kernel.kappa, false);
            } else {
                // A bright leaf on the horizon (a sun): 8x8 samples of the bilinear radiance.
                const int nl = 1 << c.level;
                const double subArea = 4.0 / (double(nl) * nl * 64);  // dA of one sub-cell
                for (int b = 0; b < 8; ++b)
                    for (int a = 0; a < 8; ++a) {
                        const glm::dvec3 p = faceBasis(c.face, (c.x + (a + 0.5) / 8) / nl,
                                                       (c.y + (b + 0.5) / 8) / nl);
                        const double r2 = glm::dot(p, p), r = std::sqrt(r2);
                        const double mu = glm::dot(n, p) / r;
                        if (mu <= 0) continue;
                        const glm::dvec3 L = env.sampleBilinear(glm::vec3(p), 0);
                        acc += L * (kernel.w(mu) * subArea / (r2 * r));
                    }
            }
        }
    };

    for (int f = 0; f < 6; ++f) stack.push_back({0, f, 0, 0});
    runStack(kernel.kappa, kernel.b != 0);
    runDeferred();
    // Step 4: cells that hold more than kDominantShare of the value (a sun, typically) are
    // redone at kappa / kDominantRefine.
    if (!dominant.empty()) {
        const double total = luminance(acc);
        for (const UsedCell &u : dominant) {
            if (!(luminance(u.value) > kDominantShare * total)) continue;
            acc -= u.value;
            pushChildren(u.cell);
            runStack(kernel.kappa / kDominantRefine, false);
        }
        runDeferred();
    }
    return acc;
}

std::array<Image, 6> makeFaces(int size) {
    std::array<Image, 6> faces;
    for (Image &f : faces) f = Image(size, size, 3);
    return faces;
}

// Fills `faces` (size^2 each) with value(direction of the texel centre), in parallel.
template <typename F>
void fillFaces(std::array<Image, 6> &faces, int size, Progress &progress, F value) {
    tbb::parallel_for(tbb::blocked_range<int>(0, 6 * size), [&](const auto &r) {
        Scratch scratch;
        for (int row = r.begin(); row < r.end(); ++row) {
            const int face = row / size, y = row % size;
            for (int x = 0; x < size; ++x) {
                const glm::dvec3 n = glm::dvec3(cubeTexelDirection(face, x, y, size));
                const glm::dvec3 v = value(n, scratch);
                float *p = faces[face].at(x, y);
                p[0] = float(v.x), p[1] = float(v.y), p[2] = float(v.z);
            }
            progress.advance(size);
        }
    });
}

// Level 0 of the prefilter map: the environment at `size` (box halving while the result
// stays >= size, then one seamless bilinear lookup per texel centre).
std::array<Image, 6> resampleLevel0(const Cubemap &env, int size) {
    std::array<Image, 6> faces;
    if (env.size() == size) {
        for (int f = 0; f < 6; ++f) faces[f] = env.face(f, 0);
        return faces;
    }
    std::array<Image, 6> base;
    for (int f = 0; f < 6; ++f) base[f] = env.face(f, 0);
    Cubemap chain(std::move(base));
    int level = 0;
    if (size < chain.size()) {
        chain.buildMipChain();
        while (level + 1 < chain.levels() && chain.levelSize(level + 1) >= size) ++level;
    }
    if (chain.levelSize(level) == size) {
        for (int f = 0; f < 6; ++f) faces[f] = chain.face(f, level);
        return faces;
    }
    faces = makeFaces(size);
    tbb::parallel_for(tbb::blocked_range<int>(0, 6 * size), [&](const auto &r) {
        for (int row = r.begin(); row < r.end(); ++row) {
            const int face = row / size, y = row % size;
            for (int x = 0; x < size; ++x) {
                const glm::vec3 v =
                    chain.sampleBilinear(cubeTexelDirection(face, x, y, size), level);
                float *p = faces[face].at(x, y);
                p[0] = v.x, p[1] = v.y, p[2] = v.z;
            }
        }
    });
    return faces;
}

float prefilterRoughness(int level, int levels) {
    return levels > 1 ? float(level) / float(levels - 1) : 0.f;
}

// ---- The LUT ------------------------------------------------------------------------------------

struct LutRules {
    GaussRule theta = gaussLegendre01(6);  // per graded theta panel
    GaussRule band = gaussLegendre01(8);   // per cut-band panel (after clustering)
    GaussRule phi = gaussLegendre01(10);   // per phi range
};

const LutRules &lutRules() {
    static const LutRules rules;
    return rules;
}

// (A, B) at one (NoV, roughness): see the file comment. LutSmith::KDirect (the
// lut-uses-k-direct mistake) integrates Schlick-GGX with the punctual k = (r + 1)^2 / 8
// whatever the profile.
glm::dvec2 lutTexel(Profile profile, double NoV, double roughness,
                    LutSmith smith = LutSmith::Profile) {
    const LutRules &R = lutRules();
    const double alpha = alphaFromRoughness(roughness), alpha2 = alpha * alpha;
    const bool kDirect = smith == LutSmith::KDirect;
    const float alphaF = float(alpha), kF = kDirect ? k_Direct(float(roughness)) : k_IBL(alphaF);
    const double sinV = std::sqrt(std::max(0.0, 1 - NoV * NoV));
    const double thetaV = std::acos(std::clamp(NoV, -1.0, 1.0));
    double A = 0, B = 0;
    // The integrand over phi in [0, phiMax] at theta (both halves phi -> -phi: x 2), times
    // the measure p(theta) and the theta weight.
    auto ring = [&](double theta, double phiMax, double weight) {
        const double st = std::sin(theta), ct = std::cos(theta);
        const double den = alpha2 * ct * ct + st * st;
        const double p = alpha2 * ct * st / (kPi * den * den);
        double a = 0, b = 0;
        for (size_t k = 0; k < R.phi.x.size(); ++k) {
            // phi = phiMax (1 - (1 - x)^3): clustered towards phiMax, where NoL -> 0 and
            // gltf's V NoL turns over within NoL ~ NoV (a thin layer at grazing NoV).
            const double y = 1 - R.phi.x[k];
            const double phi = phiMax * (1 - y * y * y), jacPhi = 3 * y * y;
            const double VoH = sinV * st * std::cos(phi) + NoV * ct;
            const double NoL = 2 * VoH * ct - NoV;
            if (!(NoL > 0) || !(VoH > 0)) continue;
            double g;  // G_vis NoL dl / (p dtheta dphi)
            if (profile == Profile::Gltf && !kDirect) {
                g = 4 * double(V_SmithGGXCorrelated(float(NoV), float(NoL), alphaF)) * NoL * VoH /
                    ct;
            } else {
                g = double(G_Smith_Schlick(float(NoV), float(NoL), kF)) * VoH / (ct * NoV);
            }
            const double m = 1 - VoH, m2 = m * m, fc = m2 * m2 * m;
            a += R.phi.w[k] * jacPhi * (1 - fc) * g;
            b += R.phi.w[k] * jacPhi * fc * g;
        }
        A += 2 * phiMax * weight * p * a;
        B += 2 * phiMax * weight * p * b;
    };
    // Theta panels graded geometrically from alpha / 8 (the scale of D), with edges at
    // thetaA and thetaB:
    // below thetaA the full ring (phi in [0, pi]), above it the cut band (phi in
    // [0, phiMax(theta)]), whose panels get a cosine clustering at both ends
    // (theta = t0 + (t1 - t0)(1 - cos(pi u)) / 2) for phiMax's square-root ends.
    const double thetaA = std::max(0.0, kPi / 4 - thetaV / 2), thetaB = kPi / 4 + thetaV / 2;
    std::vector<double> edges = {0};
    for (double e = alpha / 8; e < thetaB; e *= 4) edges.push_back(e);
    if (thetaA > 0 && thetaA < thetaB) edges.push_back(thetaA);
    // phiMax turns over on the scale of thetaA = pi/2 - thetaB next to both band ends (tiny
    // at grazing NoV): panels graded geometrically away from thetaA and thetaB.
    for (double e = thetaA; e > 0 && thetaA + e < thetaB - e; e *= 2) {
        edges.push_back(thetaA + e);
        edges.push_back(thetaB - e);
    }
    edges.push_back(thetaB);
    std::sort(edges.begin(), edges.end());
    const double cotV = sinV > 0 ? NoV / sinV : 0;
    for (size_t i = 0; i + 1 < edges.size(); ++i) {
        const double t0 = edges[i], t1 = edges[i + 1], dt = t1 - t0;
        if (!(dt > 0)) continue;
        if (t1 <= thetaA) {
            for (size_t k = 0; k < R.theta.x.size(); ++k)
                ring(t0 + dt * R.theta.x[k], kPi, dt * R.theta.w[k]);
            continue;
        }
        for (size_t k = 0; k < R.band.x.size(); ++k) {
            const double u = R.band.x[k];
            const double theta = t0 + dt * 0.5 * (1 - std::cos(kPi * u));
            const double jac = dt * 0.5 * kPi * std::sin(kPi * u);
            const double c0 = -cotV / std::tan(2 * theta);  // cos(phiMax)
            const double phiMax = std::acos(std::clamp(c0, -1.0, 1.0));
            if (phiMax > 0) ring(theta, phiMax, jac * R.band.w[k]);
        }
    }
    return glm::dvec2(A, B);
}

// ---- Cache files
// ----------------------------------------------------------------------------------

constexpr const char *kFaceNames[6] = {"px", "nx", "py", "ny", "pz", "nz"};

uint64_t fnv1a(const void *data, size_t bytes, uint64_t h = 1469598103934665603ull) {
    const unsigned char *p = static_cast<const unsigned char *>(data);
    for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 1099511628211ull;
    return h;
}

std::string hex64(uint64_t h) {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

void warn(const IblOptions &opt, const std::string &message) {
    if (opt.warnings)
        opt.warnings->add(message);
    else
        std::cerr << "plumb: warning: " << message << "\n";
}

std::vector<ExrLayer> faceLayers(const Cubemap &cube, int level) {
    std::vector<ExrLayer> layers;
    for (int f = 0; f < 6; ++f)
        layers.push_back({kFaceNames[f], {"R", "G", "B"}, cube.face(f, level)});
    return layers;
}

// The layers of cache file `path`; nullopt (with `why`) when it cannot be read or its
// "key" attribute is not `key`.
std::optional<std::vector<ExrLayer>> readKeyedLayers(const std::string &path,
                                                     const std::string &key, std::string &why) {
    std::map<std::string, std::string> meta;
    std::vector<ExrLayer> layers;
    try {
        layers = readExrLayers(path, &meta);
    } catch (const std::exception &e) {
        why = e.what();
        return std::nullopt;
    }
    if (meta["key"] != key) {
        why = "its key does not match";
        return std::nullopt;
    }
    return layers;
}

// Reads one cube level written by faceLayers; nullopt (with `why`) unless it has the key,
// six RGB faces of `size` and only finite values.
std::optional<std::array<Image, 6>> readFaces(const std::string &path, const std::string &key,
                                              int size, std::string &why) {
    auto read = readKeyedLayers(path, key, why);
    if (!read) return std::nullopt;
    std::vector<ExrLayer> &layers = *read;
    std::array<Image, 6> faces;
    for (int f = 0; f < 6; ++f) {
        auto it = std::find_if(layers.begin(), layers.end(),
                               [&](const ExrLayer &l) { return l.name == kFaceNames[f]; });
        if (it == layers.end() || it->channels != std::vector<std::string>{"R", "G", "B"} ||
            it->image.width != size || it->image.height != size) {
            why = std::string("face ") + kFaceNames[f] + " is missing or not " +
                  std::to_string(size) + "x" + std::to_string(size) + " RGB";
            return std::nullopt;
        }
        for (float v : it->image.pixels)
            if (!std::isfinite(v)) {
                why = "it holds a non-finite value";
                return std::nullopt;
            }
        faces[f] = std::move(it->image);
    }
    return faces;
}

std::optional<Image> readLut(const std::string &path, const std::string &key, int size,
                             std::string &why) {
    auto read = readKeyedLayers(path, key, why);
    if (!read) return std::nullopt;
    std::vector<ExrLayer> &layers = *read;
    if (layers.empty() || !layers[0].name.empty() ||
        layers[0].channels != std::vector<std::string>{"R", "G"} || layers[0].image.width != size ||
        layers[0].image.height != size) {
        why = "it is not a " + std::to_string(size) + "x" + std::to_string(size) + " RG table";
        return std::nullopt;
    }
    for (float v : layers[0].image.pixels)
        if (!std::isfinite(v)) {
            why = "it holds a non-finite value";
            return std::nullopt;
        }
    return std::move(layers[0].image);
}

// The cache folder, created; "" (with a warning) when it cannot be.
std::string prepareCacheDir(const IblOptions &opt) {
    const std::string dir = opt.cacheDir.empty() ? defaultIblCacheDir() : opt.cacheDir;
    if (dir.empty()) return "";
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (!fs::is_directory(dir, ec)) {
        warn(opt, "IBL cache folder " + dir + " cannot be created; tables are not cached");
        return "";
    }
    return dir;
}

void tryWrite(const IblOptions &opt, const std::string &path, const std::vector<ExrLayer> &layers,
              const std::map<std::string, std::string> &meta) {
    try {
        writeExr(path, layers, meta);
    } catch (const std::exception &e) {
        warn(opt, std::string("IBL cache: cannot write ") + path + ": " + e.what());
    }
}

Cubemap constantCube(glm::vec3 value, int size, int levels) {
    std::vector<std::array<Image, 6>> all;
    for (int l = 0; l < levels; ++l) {
        const int n = std::max(1, size >> l);
        std::array<Image, 6> faces = makeFaces(n);
        for (Image &f : faces)
            for (size_t i = 0; i < f.pixels.size(); i += 3)
                f.pixels[i] = value.x, f.pixels[i + 1] = value.y, f.pixels[i + 2] = value.z;
        all.push_back(std::move(faces));
    }
    Cubemap c;
    c.setLevels(std::move(all));
    return c;
}

}  // namespace

// ---- Public computations -----------------------------------------------------------------------

namespace {

Cubemap irradianceFromTree(const MomentTree &tree, int size, bool quiet) {
    const Kernel cosine(1.0);  // D = 1/pi: w = mu / pi, the (1/pi) int L max(n.l, 0) dl
    std::array<Image, 6> faces = makeFaces(size);
    Progress progress("irradiance map", uint64_t(6) * size * size, quiet);
    fillFaces(faces, size, progress,
              [&](const glm::dvec3 &n, Scratch &s) { return integrateZonal(tree, cosine, n, s); });
    progress.done();
    return Cubemap(std::move(faces));
}

// `tree` is built on demand (level 0 alone needs none).
Cubemap prefilterFromTree(const Cubemap &env, const std::function<const MomentTree &()> &tree,
                          int baseSize, int levels, bool quiet,
                          PrefilterWeighting weighting = PrefilterWeighting::NoL) {
    PLUMB_CHECK(env.size() > 0 && baseSize > 0 && levels > 0, "prefilter map parameters");
    const int base = std::min(baseSize, env.size());
    std::vector<std::array<Image, 6>> all;
    all.push_back(resampleLevel0(env, base));
    if (levels > 1) {
        const MomentTree &built = tree();  // built here, once, before the threads read it
        uint64_t work = 0;
        for (int l = 1; l < levels; ++l)
            work += uint64_t(6) * std::max(1, base >> l) * std::max(1, base >> l);
        Progress progress("prefilter map", work, quiet);
        for (int l = 1; l < levels; ++l) {
            const int n = std::max(1, base >> l);
            const float r = prefilterRoughness(l, levels);
            const Kernel kernel = prefilterKernel(r, weighting);
            const double norm = kernel.normalisation();
            std::array<Image, 6> faces = makeFaces(n);
            fillFaces(faces, n, progress, [&](const glm::dvec3 &dir, Scratch &s) {
                return integrateZonal(built, kernel, dir, s) / norm;
            });
            all.push_back(std::move(faces));
        }
        progress.done();
    }
    Cubemap c;
    c.setLevels(std::move(all));
    return c;
}

}  // namespace

Cubemap computeIrradianceMap(const Cubemap &env, int size, bool quiet) {
    PLUMB_CHECK(env.size() > 0 && size > 0, "irradiance map of an empty cube map");
    const MomentTree tree(env, kLeafLevel);
    return irradianceFromTree(tree, size, quiet);
}

Cubemap computePrefilterMap(const Cubemap &env, int baseSize, int levels, bool quiet,
                            PrefilterWeighting weighting) {
    std::unique_ptr<MomentTree> tree;
    return prefilterFromTree(
        env,
        [&]() -> const MomentTree & {
            if (!tree) tree = std::make_unique<MomentTree>(env, kLeafLevel);
            return *tree;
        },
        baseSize, levels, quiet, weighting);
}

glm::vec3 irradianceAt(const Cubemap &env, glm::vec3 n) {
    const MomentTree tree(env, kLeafLevel);
    Scratch s;
    return glm::vec3(integrateZonal(tree, Kernel(1.0), glm::normalize(glm::dvec3(n)), s));
}

glm::vec3 prefilteredAt(const Cubemap &env, glm::vec3 r, float roughness) {
    const MomentTree tree(env, kLeafLevel);
    const Kernel kernel = prefilterKernel(roughness);
    Scratch s;
    return glm::vec3(integrateZonal(tree, kernel, glm::normalize(glm::dvec3(r)), s) /
                     kernel.normalisation());
}

glm::vec2 brdfLutAt(Profile profile, float NoV, float roughness) {
    return glm::vec2(lutTexel(profile, NoV, roughness));
}

Image computeBrdfLut(Profile profile, int size, bool quiet, LutSmith smith) {
    Image lut(size, size, 2);
    Progress progress(std::string("BRDF LUT (") + profileName(profile) + ")", uint64_t(size),
                      quiet);
    tbb::parallel_for(tbb::blocked_range<int>(0, size), [&](const auto &r) {
        for (int j = r.begin(); j < r.end(); ++j) {
            // Row j = roughness (j + 0.5) / size (the file comment of ibl_tables.h).
            const double roughness = (j + 0.5) / size;
            for (int i = 0; i < size; ++i) {
                const glm::dvec2 ab = lutTexel(profile, (i + 0.5) / size, roughness, smith);
                float *p = lut.at(i, j);
                p[0] = float(ab.x), p[1] = float(ab.y);
            }
            progress.advance();
        }
    });
    progress.done();
    return lut;
}

// ---- Sampling
// ------------------------------------------------------------------------------------

glm::vec3 sampleIrradiance(const IblTables &t, glm::vec3 n) {
    return t.irradiance.sampleBilinear(n, 0);
}

glm::vec3 samplePrefilter(const IblTables &t, glm::vec3 r, float roughness) {
    return t.prefilter.sampleTrilinear(r, prefilterLod(roughness, t.prefilter.levels()));
}

glm::vec2 sampleBrdfLut(const Image &lut, float NoV, float roughness) {
    const int W = lut.width, H = lut.height;
    // GL 4.6 section 8.14.2 with CLAMP_TO_EDGE: i0 = floor(u'), u' = s W - 1/2.
    const float u = NoV * W - 0.5f, v = roughness * H - 0.5f;
    const float fu = std::floor(u), fv = std::floor(v);
    const float a = u - fu, b = v - fv;
    const int i0 = std::clamp(int(fu), 0, W - 1), i1 = std::clamp(int(fu) + 1, 0, W - 1);
    const int j0 = std::clamp(int(fv), 0, H - 1), j1 = std::clamp(int(fv) + 1, 0, H - 1);
    auto at = [&](int i, int j) { return glm::vec2(lut.at(i, j)[0], lut.at(i, j)[1]); };
    return (1 - a) * (1 - b) * at(i0, j0) + a * (1 - b) * at(i1, j0) + (1 - a) * b * at(i0, j1) +
           a * b * at(i1, j1);
}

// ---- Cache and files ---------------------------------------------------------------------------

std::string defaultIblCacheDir() {
    if (const char *d = std::getenv("PLUMB_CACHE_DIR"); d && *d) return d;
    if (const char *x = std::getenv("XDG_CACHE_HOME"); x && *x)
        return (fs::path(x) / "plumb").string();
    if (const char *h = std::getenv("HOME"); h && *h)
        return (fs::path(h) / ".cache" / "plumb").string();
    return "";
}

uint64_t hashCubemapContent(const Cubemap &env) {
    const int size = env.size();
    uint64_t h = fnv1a(&size, sizeof size);
    for (int f = 0; f < 6; ++f) {
        const Image &img = env.face(f, 0);
        h = fnv1a(img.pixels.data(), img.pixels.size() * sizeof(float), h);
    }
    return h;
}

IblTables buildIblTables(const Environment &env, Profile profile, const IblOptions &opt) {
    IblTables t;
    t.profile = profile;
    const std::string dir = opt.useCache ? prepareCacheDir(opt) : std::string();
    const std::string version = "plumb-ibl v" + std::to_string(kIblTablesVersion);

    // The LUT depends on the profile only.
    {
        const std::string key = version + " brdf-lut profile=" + profileName(profile) +
                                " size=" + std::to_string(opt.brdfLutSize);
        const std::string path =
            dir.empty() ? ""
                        : (fs::path(dir) / ("brdflut-" + std::string(profileName(profile)) + "-" +
                                            hex64(fnv1a(key.data(), key.size())) + ".exr"))
                              .string();
        std::string why;
        if (!path.empty() && fs::exists(path)) {
            if (auto lut = readLut(path, key, opt.brdfLutSize, why)) {
                t.brdfLut = std::move(*lut);
                t.brdfLutFromCache = true;
            } else {
                warn(opt, "IBL cache file " + path + " is unusable (" + why + "); recomputing");
            }
        }
        if (!t.brdfLutFromCache) {
            t.brdfLut = computeBrdfLut(profile, opt.brdfLutSize, opt.quiet);
            if (!path.empty())
                tryWrite(opt, path, {{"", {"R", "G"}, t.brdfLut}},
                         {{"key", key},
                          {"table", "brdfLUT"},
                          {"profile", profileName(profile)},
                          {"rows", "row j = roughness (j + 0.5) / size; column i = NoV"}});
        }
    }

    if (env.kind == Environment::Kind::Constant || !env.cubemap) {
        // L constant: both cubes equal the constant exactly. Without intensity (file comment).
        const glm::vec3 c = env.kind == Environment::Kind::Constant ? env.constant : glm::vec3(0.f);
        t.irradiance = constantCube(c, opt.irradianceSize, 1);
        t.prefilter = constantCube(c, std::min(opt.prefilterBaseSize, 16), opt.prefilterLevels);
        return t;
    }

    const Cubemap &cube = *env.cubemap;
    std::unique_ptr<MomentTree> tree;  // shared by both cubes, built only when one is computed
    auto getTree = [&]() -> const MomentTree & {
        if (!tree) tree = std::make_unique<MomentTree>(cube, kLeafLevel);
        return *tree;
    };
    const std::string envHash = hex64(hashCubemapContent(cube));
    const int base = std::min(opt.prefilterBaseSize, cube.size());

    // Irradiance.
    {
        const std::string key = version + " irradiance size=" + std::to_string(opt.irradianceSize) +
                                " env=" + envHash + " envSize=" + std::to_string(cube.size());
        const std::string path =
            dir.empty()
                ? ""
                : (fs::path(dir) / ("irradiance-" + hex64(fnv1a(key.data(), key.size())) + ".exr"))
                      .string();
        std::string why;
        if (!path.empty() && fs::exists(path)) {
            if (auto faces = readFaces(path, key, opt.irradianceSize, why)) {
                t.irradiance = Cubemap(std::move(*faces));
                t.irradianceFromCache = true;
            } else {
                warn(opt, "IBL cache file " + path + " is unusable (" + why + "); recomputing");
            }
        }
        if (!t.irradianceFromCache) {
            t.irradiance = irradianceFromTree(getTree(), opt.irradianceSize, opt.quiet);
            if (!path.empty())
                tryWrite(opt, path, faceLayers(t.irradiance, 0),
                         {{"key", key}, {"table", "irradianceMap"}});
        }
    }

    // Prefilter: one file per level (EXR layers of one part share a size).
    {
        const std::string key = version + " prefilter base=" + std::to_string(base) +
                                " levels=" + std::to_string(opt.prefilterLevels) +
                                " env=" + envHash + " envSize=" + std::to_string(cube.size());
        const std::string stem = "prefilter-" + hex64(fnv1a(key.data(), key.size()));
        std::vector<std::array<Image, 6>> levels;
        if (!dir.empty()) {
            for (int l = 0; l < opt.prefilterLevels; ++l) {
                const std::string path =
                    (fs::path(dir) / (stem + "-" + std::to_string(l) + ".exr")).string();
                if (!fs::exists(path)) break;
                std::string why;
                auto faces = readFaces(path, key + " level=" + std::to_string(l),
                                       std::max(1, base >> l), why);
                if (!faces) {
                    warn(opt, "IBL cache file " + path + " is unusable (" + why + "); recomputing");
                    break;
                }
                levels.push_back(std::move(*faces));
            }
        }
        if (int(levels.size()) == opt.prefilterLevels) {
            t.prefilter.setLevels(std::move(levels));
            t.prefilterFromCache = true;
        } else {
            t.prefilter = prefilterFromTree(cube, getTree, base, opt.prefilterLevels, opt.quiet);
            if (!dir.empty())
                for (int l = 0; l < opt.prefilterLevels; ++l)
                    tryWrite(opt,
                             (fs::path(dir) / (stem + "-" + std::to_string(l) + ".exr")).string(),
                             faceLayers(t.prefilter, l),
                             {{"key", key + " level=" + std::to_string(l)},
                              {"table", "prefilterMap"},
                              {"roughness",
                               std::to_string(prefilterRoughness(l, opt.prefilterLevels))}});
        }
    }
    return t;
}

void writeIblTables(const IblTables &t, const std::string &dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (!fs::is_directory(dir, ec))
        throw InputError(dir, "cannot create the folder for the IBL tables");
    const std::string conv = "GL cube face order +X -X +Y -Y +Z -Z; t = 0 is the face's top row";
    if (t.irradiance.levels() > 0)
        writeExr((fs::path(dir) / "irradiance.exr").string(), faceLayers(t.irradiance, 0),
                 {{"table", "irradianceMap"}, {"convention", conv}});
    for (int l = 0; l < t.prefilter.levels(); ++l)
        writeExr((fs::path(dir) / ("prefilter_" + std::to_string(l) + ".exr")).string(),
                 faceLayers(t.prefilter, l),
                 {{"table", "prefilterMap"},
                  {"convention", conv},
                  {"roughness", std::to_string(prefilterRoughness(l, t.prefilter.levels()))}});
    if (!t.brdfLut.empty())
        writeExr(
            (fs::path(dir) / ("brdf_lut_" + std::string(profileName(t.profile)) + ".exr")).string(),
            {{"", {"R", "G"}, t.brdfLut}},
            {{"table", "brdfLUT"},
             {"profile", profileName(t.profile)},
             {"rows", "file row 0 (top) = roughness 0; R = A, G = B"}});
}

}  // namespace plumb
