// A chi-square goodness-of-fit test of a direction sampler against its pdf, for any
// distribution over the sphere (BRDF lobes here; environment sampling later).
//
// After pbrt-v3's `Chi2Test` (src/tests/bsdfs.cpp) and Mitsuba's `ChiSquareTest`
// (mitsuba/python/chi2.py), written anew:
//  1. Bin the sphere in (cos theta, phi) of a chosen frame: equal-area cells, since
//     d(omega) = d(cos theta) d(phi). Pick the frame so that a peak of the pdf lies on the
//     frame's equator, not its pole, where cells are widest in angle (GgxSampling does this),
//     and so that discontinuities of the pdf (the horizon) fall on cell edges.
//  2. Draw N samples; count the valid ones per cell. Invalid samples (the sampler returns
//     nothing: a direction below the horizon, or a delta lobe's sample) are in no cell: the
//     pdf must not integrate them either, so that sum_cells expected = N int pdf.
//  3. Expected counts: N times the integral of the pdf over each cell, by composite Simpson in
//     (cos theta, phi) with `simpsonIntervals` intervals per cell and axis, refined adaptively
//     (2 x 2 splits) where a peak or a discontinuity inside the cell makes the rule disagree
//     with itself.
//  4. Sort cells by expected count and pool those below `minExpected` (5, the textbook rule)
//     into one cell, together with the next ones until the pool reaches `minExpected`.
//     A cell expected empty (< 1e-12 N) that got more than N 1e-5 samples fails at once.
//  5. chi2 = sum (observed - expected)^2 / expected, dof = cells - 1 (no fitted parameters),
//     p-value = Q(dof / 2, chi2 / 2), Q the regularized upper incomplete gamma function.
//  6. Reject when p < 1 - (1 - significance)^(1 / numTests) (Sidak's correction: numTests
//     independent tests at an overall significance level).
#pragma once

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <numeric>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace plumb::test {

// PCG32 (O'Neill 2014, "PCG: A Family of Simple Fast Space-Efficient Statistically Good
// Algorithms for Random Number Generation", pcg32 XSH RR): deterministic across platforms.
class Pcg32 {
  public:
    explicit Pcg32(uint64_t seed = 1, uint64_t stream = 0x853c49e6748fea9bULL)
        : inc_((stream << 1u) | 1u) {
        next();
        state_ += seed;
        next();
    }
    uint32_t next() {
        const uint64_t old = state_;
        state_ = old * 6364136223846793005ULL + inc_;
        const uint32_t xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
        const uint32_t rot = static_cast<uint32_t>(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
    }
    // Uniform in [0, 1): 24 random bits, exactly representable (never 1).
    float uniform() { return static_cast<float>(next() >> 8) * (1.f / 16777216.f); }
    glm::vec2 uniform2() {
        const float a = uniform();
        return glm::vec2(a, uniform());
    }

  private:
    uint64_t state_ = 0;
    uint64_t inc_;
};

// Q(a, x) = Gamma(a, x) / Gamma(a), the regularized upper incomplete gamma function: the
// series of P = 1 - Q for x < a + 1, else Legendre's continued fraction for Q evaluated by
// the modified Lentz method (Press et al., Numerical Recipes, 3rd ed., section 6.2).
inline double regularizedGammaQ(double a, double x) {
    if (x <= 0) return 1;
    const double logPrefactor = -x + a * std::log(x) - std::lgamma(a);
    if (x < a + 1) {
        // P(a, x) = e^-x x^a / Gamma(a) sum_n x^n / (a (a + 1) ... (a + n)).
        double term = 1 / a, sum = term;
        for (int n = 1; n < 100000; ++n) {
            term *= x / (a + n);
            sum += term;
            if (std::abs(term) < std::abs(sum) * 1e-16) break;
        }
        return std::max(0.0, 1 - sum * std::exp(logPrefactor));
    }
    // Q(a, x) = e^-x x^a / Gamma(a) * 1 / (x + 1 - a - 1 (1 - a) / (x + 3 - a - ...)).
    const double tiny = 1e-300;
    double b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
    for (int i = 1; i < 100000; ++i) {
        const double an = -i * (i - a);
        b += 2;
        d = an * d + b;
        if (std::abs(d) < tiny) d = tiny;
        c = b + an / c;
        if (std::abs(c) < tiny) c = tiny;
        d = 1 / d;
        const double delta = d * c;
        h *= delta;
        if (std::abs(delta - 1) < 1e-16) break;
    }
    return std::exp(logPrefactor) * h;
}

// The chi-square distribution's upper tail: P(X >= chi2) for `dof` degrees of freedom.
inline double chi2PValue(double chi2, int dof) {
    return regularizedGammaQ(0.5 * dof, 0.5 * chi2);
}

struct Chi2Options {
    int cosThetaBins = 64;  // cells in cos theta over [-1, 1] (even: theta = 90 deg an edge)
    int phiBins = 128;      // cells in phi over [0, 2 pi) (a multiple of 4: quadrant edges)
    int64_t samples = 1000000;
    int simpsonIntervals = 4;           // per cell and axis (even)
    double quadratureTolerance = 1e-8;  // absolute, per refined sub-rectangle (of probability)
    int maxRefinement = 8;              // levels of 2 x 2 splits of a cell
    double minExpected = 5;
    double significance = 0.01;
    int numTests = 1;  // how many chi-square tests the suite runs (Sidak)
    uint64_t seed = 1;
    // The binning frame: columns are its x, y and z (the pole) axes in the sampler's space.
    glm::dmat3 frame{1.0};
};

struct Chi2Result {
    bool passed = false;
    double chi2 = 0, pValue = 0, threshold = 0;
    int dof = 0;
    int64_t validSamples = 0;
    double pdfIntegral = 0;  // int pdf over the sphere (should be validSamples / samples)
    std::string message;     // parameters, statistics and the worst cells; for failures
};

// sample: draws one direction from the sampler under test using the given generator, or
// nothing for an invalid sample. pdf: its density over solid angle at a unit direction.
using Chi2Sampler = std::function<std::optional<glm::vec3>(Pcg32 &)>;
using Chi2Pdf = std::function<double(const glm::vec3 &)>;

// Simpson's rule with m x m intervals on [z0, z1] x [p0, p1] of (cos theta, phi) in opt's
// frame. The nodes on the rectangle's edges are moved inside by 1e-6 of its size: a
// discontinuity of the pdf that lies on an edge (the horizon on a cell edge) is then
// integrated as its one-sided limit from inside, not as whatever value the pdf has on it.
inline double simpsonRect(const Chi2Pdf &pdf, const glm::dmat3 &frame, double z0, double z1,
                          double p0, double p1, int m) {
    const double inset = 1e-6;
    double sum = 0;
    for (int a = 0; a <= m; ++a) {
        const double fa = std::clamp(static_cast<double>(a) / m, inset, 1 - inset);
        const double z = z0 + (z1 - z0) * fa;
        const double wz = (a == 0 || a == m) ? 1 : (a % 2 ? 4 : 2);
        const double sinTheta = std::sqrt(std::max(0.0, 1 - z * z));
        for (int b = 0; b <= m; ++b) {
            const double fb = std::clamp(static_cast<double>(b) / m, inset, 1 - inset);
            const double phi = p0 + (p1 - p0) * fb;
            const double wp = (b == 0 || b == m) ? 1 : (b % 2 ? 4 : 2);
            const glm::dvec3 local(sinTheta * std::cos(phi), sinTheta * std::sin(phi), z);
            sum += wz * wp * pdf(glm::vec3(frame * local));
        }
    }
    return sum * ((z1 - z0) / (3 * m)) * ((p1 - p0) / (3 * m));
}

// Adaptive refinement of simpsonRect: a rectangle whose four quarters disagree with the
// whole by more than `tol` is split, down to `depth` levels (peaks narrower than a cell, and
// the pdf's discontinuities inside cells, such as a lobe's support boundary).
inline double adaptiveRect(const Chi2Pdf &pdf, const glm::dmat3 &frame, double z0, double z1,
                           double p0, double p1, int m, double whole, double tol, int depth) {
    const double zm = 0.5 * (z0 + z1), pm = 0.5 * (p0 + p1);
    const double q[4] = {
        simpsonRect(pdf, frame, z0, zm, p0, pm, m), simpsonRect(pdf, frame, zm, z1, p0, pm, m),
        simpsonRect(pdf, frame, z0, zm, pm, p1, m), simpsonRect(pdf, frame, zm, z1, pm, p1, m)};
    const double sum = q[0] + q[1] + q[2] + q[3];
    if (depth <= 0 || std::abs(sum - whole) <= tol) return sum;
    return adaptiveRect(pdf, frame, z0, zm, p0, pm, m, q[0], tol, depth - 1) +
           adaptiveRect(pdf, frame, zm, z1, p0, pm, m, q[1], tol, depth - 1) +
           adaptiveRect(pdf, frame, z0, zm, pm, p1, m, q[2], tol, depth - 1) +
           adaptiveRect(pdf, frame, zm, z1, pm, p1, m, q[3], tol, depth - 1);
}

// The integral of pdf over each cell of opt's binning (row-major: cos theta, then phi), by
// adaptive composite Simpson in (cos theta, phi) (opt.simpsonIntervals per cell and axis,
// refined to opt.quadratureTolerance per sub-rectangle). Their sum is int pdf over the sphere.
inline std::vector<double> integratePdfOverCells(const Chi2Pdf &pdf, const Chi2Options &opt) {
    const int nc = opt.cosThetaBins, np = opt.phiBins;
    const double twoPi = 2 * 3.14159265358979323846;
    const int m = std::max(2, opt.simpsonIntervals + opt.simpsonIntervals % 2);
    std::vector<double> cells(static_cast<size_t>(nc) * np, 0.0);
    const double dz = 2.0 / nc, dphi = twoPi / np;
    for (int ic = 0; ic < nc; ++ic) {
        for (int ip = 0; ip < np; ++ip) {
            const double z0 = -1 + dz * ic, z1 = z0 + dz, p0 = dphi * ip, p1 = p0 + dphi;
            const double whole = simpsonRect(pdf, opt.frame, z0, z1, p0, p1, m);
            cells[ic * np + ip] = adaptiveRect(pdf, opt.frame, z0, z1, p0, p1, m, whole,
                                               opt.quadratureTolerance, opt.maxRefinement);
        }
    }
    return cells;
}

inline double integratePdfOverSphere(const Chi2Pdf &pdf, const Chi2Options &opt) {
    const std::vector<double> cells = integratePdfOverCells(pdf, opt);
    return std::accumulate(cells.begin(), cells.end(), 0.0);
}

inline Chi2Result chi2Test(const std::string &description, const Chi2Sampler &sample,
                           const Chi2Pdf &pdf, const Chi2Options &opt = Chi2Options()) {
    const int nc = opt.cosThetaBins, np = opt.phiBins, cells = nc * np;
    const double twoPi = 2 * 3.14159265358979323846;
    const glm::dmat3 toFrame = glm::transpose(opt.frame);
    Chi2Result res;

    // 2. Histogram of the samples.
    std::vector<double> observed(cells, 0.0);
    Pcg32 rng(opt.seed);
    for (int64_t i = 0; i < opt.samples; ++i) {
        const std::optional<glm::vec3> d = sample(rng);
        if (!d) continue;
        const glm::dvec3 w = toFrame * glm::normalize(glm::dvec3(*d));
        double phi = std::atan2(w.y, w.x);
        if (phi < 0) phi += twoPi;
        const int ic = std::clamp(static_cast<int>((w.z + 1) * 0.5 * nc), 0, nc - 1);
        const int ip = std::clamp(static_cast<int>(phi / twoPi * np), 0, np - 1);
        observed[ic * np + ip] += 1;
        ++res.validSamples;
    }

    // 3. Expected counts: composite Simpson over each cell in (cos theta, phi).
    std::vector<double> expected = integratePdfOverCells(pdf, opt);
    for (double &e : expected) {
        res.pdfIntegral += e;
        e *= static_cast<double>(opt.samples);
    }
    const double dz = 2.0 / nc, dphi = twoPi / np;

    auto cellName = [&](int c) {
        std::ostringstream s;
        const int ic = c / np, ip = c % np;
        s << "cos theta [" << -1 + dz * ic << ", " << -1 + dz * (ic + 1) << "), phi [" << dphi * ip
          << ", " << dphi * (ip + 1) << ")";
        return s.str();
    };
    std::ostringstream msg;
    msg << "chi-square test of " << description << ": " << opt.samples << " samples ("
        << res.validSamples << " valid), " << nc << " x " << np
        << " cells, int pdf = " << res.pdfIntegral << " vs valid fraction "
        << static_cast<double>(res.validSamples) / opt.samples;

    // 4. Pool the cells of low expected count; catch samples where none are expected.
    std::vector<int> order(cells);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return expected[a] < expected[b]; });
    double pooledObs = 0, pooledExp = 0, chi2 = 0;
    int dof = 0;
    for (int c : order) {
        if (expected[c] < 1e-12 * opt.samples) {
            if (observed[c] > 1e-5 * opt.samples) {
                msg << "\n  " << observed[c] << " samples in a cell of expected count "
                    << expected[c] << ": " << cellName(c);
                res.message = msg.str();
                return res;
            }
            pooledObs += observed[c];  // a few strays: pooled, the pool's chi2 judges them
        } else if (expected[c] < opt.minExpected ||
                   (pooledExp > 0 && pooledExp < opt.minExpected)) {
            pooledObs += observed[c];
            pooledExp += expected[c];
        } else {
            const double diff = observed[c] - expected[c];
            chi2 += diff * diff / expected[c];
            ++dof;
        }
    }
    if (pooledExp > 0 || pooledObs > 0) {
        const double diff = pooledObs - pooledExp;
        chi2 += diff * diff / std::max(pooledExp, 1e-300);
        ++dof;
    }
    dof -= 1;

    // 5, 6. The p-value against the Sidak-corrected significance.
    res.chi2 = chi2;
    res.dof = dof;
    res.pValue = dof > 0 ? chi2PValue(chi2, dof) : 1.0;
    res.threshold = 1 - std::pow(1 - opt.significance, 1.0 / std::max(1, opt.numTests));
    res.passed = dof > 0 && std::isfinite(res.pValue) && res.pValue >= res.threshold;
    msg << "\n  chi2 = " << chi2 << ", dof = " << dof << ", p-value = " << res.pValue
        << ", rejected below " << res.threshold << " (significance " << opt.significance
        << ", Sidak over " << opt.numTests << " tests)";
    if (dof <= 0) msg << "\n  too few cells with enough expected samples";
    // The cells that contribute most, to say where the sampler and the pdf part.
    std::vector<int> worst(cells);
    std::iota(worst.begin(), worst.end(), 0);
    auto contribution = [&](int c) {
        return expected[c] > 0
                   ? (observed[c] - expected[c]) * (observed[c] - expected[c]) / expected[c]
                   : observed[c];
    };
    std::partial_sort(worst.begin(), worst.begin() + std::min(cells, 5), worst.end(),
                      [&](int a, int b) { return contribution(a) > contribution(b); });
    for (int i = 0; i < std::min(cells, 5); ++i) {
        const int c = worst[i];
        msg << "\n  " << cellName(c) << ": observed " << observed[c] << ", expected "
            << expected[c];
    }
    res.message = msg.str();
    // PLUMB_CHI2_VERBOSE=1 prints every test's statistics, passed or not.
    if (const char *verbose = std::getenv("PLUMB_CHI2_VERBOSE"); verbose && *verbose != '0')
        std::printf("%s\n", res.message.c_str());
    return res;
}

}  // namespace plumb::test
