// The furnace's independent quadrature (quadrature.h). It shares no code with materials/
// or src/env/: the microfacet terms are written below from the papers, and the method
// (globally adaptive Gauss-Kronrod over the GGX sampling variable) differs from both
// tools/albedo_quadrature.cpp (graded Gauss-Legendre panels in theta) and
// src/env/ibl_tables.cpp (graded panels and a cut band).
//
// ---- The specular integrals A and B ------------------------------------------------------
//
// Over half vectors h (l = 2 (v.h) h - v, dl = 4 VoH dh: Walter et al. 2007, "Microfacet
// Models for Refraction through Rough Surfaces", eq. 14), with GGX's sampling variables
// (eq. 35, 36: tan^2 theta = alpha^2 xi / (1 - xi), phi = 2 pi zeta), in which the measure
// D(h) NoH dh is d xi d zeta: f_spec NoL dl = D G F / (4 NoV NoL) NoL 4 VoH dh
//   = G F VoH / (NoV NoH) d xi d phi / (2 pi).
// xi = u^2 takes away the square root of sin theta = alpha u / sqrt(1 - xi + alpha^2 xi)
// at xi = 0. With v = (sin theta_v, 0, mu) and the symmetry phi -> -phi,
//   int F Gvis NoL dl = (1 / pi) int_0^pi dphi int_0^u*(phi) 2 u G F VoH / (mu NoH) du.
// The horizon NoL = 0 in closed form: NoL = 2 VoH NoH - mu = R cos(2 theta - delta),
// delta = atan2(sin theta_v cos phi, mu), so NoL > 0 exactly for theta < theta* =
// (delta + pi / 2) / 2, and u*^2 = xi* = sin^2 theta* / (alpha^2 cos^2 theta* +
// sin^2 theta*). G vanishes there, so every inner integrand is continuous; the adaptive
// rule finds G's turn-over layer at grazing mu (height-correlated Smith: NoL ~ mu alpha)
// and theta*'s turn-over about phi = pi / 2 by itself.
//
// ---- The Lambert lobe's Fresnel moment Dd ------------------------------------------------
//
// Over l in spherical coordinates about n: Dd = (2 / pi) int_0^pi dphi int_0^{pi/2}
// (1 - VoH)^5 cos t sin t dt, VoH = sqrt((1 + v.l) / 2) (the half vector's definition).
//
// Accuracy: relative tolerance 1e-10 inner, 1e-9 outer; measured against the tools' tables
// in tests/furnace_cli_test.cpp (FurnaceQuadrature.*).
#include "furnace/quadrature.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <vector>

namespace plumb::furnace {

namespace {

constexpr double kPi = 3.14159265358979323846;

// ---- Globally adaptive Gauss-Kronrod (7-point Gauss, 15-point Kronrod) ---------------------
// Piessens et al. 1983, "QUADPACK", qk15 nodes and weights; the interval with the largest
// error estimate |K15 - G7| is bisected until the sum of the estimates meets the tolerance.

constexpr std::array<double, 8> kXgk = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.000000000000000000000000000000000};
constexpr std::array<double, 8> kWgk = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr std::array<double, 4> kWg = {  // at kXgk[1], kXgk[3], kXgk[5], kXgk[7]
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

struct Interval {
    double a, b, value, error;
};

template <class F>
Interval kronrod15(F &f, double a, double b) {
    const double c = 0.5 * (a + b), h = 0.5 * (b - a);
    const double fc = f(c);
    double k = kWgk[7] * fc, g = kWg[3] * fc;
    for (int j = 0; j < 7; ++j) {
        const double dx = h * kXgk[j];
        const double s = f(c - dx) + f(c + dx);
        k += kWgk[j] * s;
        if (j % 2 == 1) g += kWg[j / 2] * s;
    }
    return {a, b, k * h, std::abs((k - g) * h)};
}

template <class F>
double integrate(F &&f, double a, double b, double relTol, double absTol, int maxIntervals = 400) {
    if (!(b > a)) return 0;
    std::vector<Interval> parts = {kronrod15(f, a, b)};
    for (;;) {
        double value = 0, error = 0;
        size_t worst = 0;
        for (size_t i = 0; i < parts.size(); ++i) {
            value += parts[i].value;
            error += parts[i].error;
            if (parts[i].error > parts[worst].error) worst = i;
        }
        if (error <= std::max(absTol, relTol * std::abs(value)) ||
            int(parts.size()) >= maxIntervals)
            return value;
        const Interval w = parts[worst];
        const double m = 0.5 * (w.a + w.b);
        parts[worst] = kronrod15(f, w.a, m);
        parts.push_back(kronrod15(f, m, w.b));
    }
}

// ---- The microfacet terms, from the papers (not materials/) -------------------------------

// Schlick 1994, "An Inexpensive BRDF Model for Physically-based Rendering", eq. 15: the
// Fresnel weight (1 - cos)^5.
double schlickWeight(double VoH) {
    const double m = 1 - std::clamp(VoH, 0.0, 1.0);
    return m * m * m * m * m;
}

// Karis 2013, "Real Shading in Unreal Engine 4" (Schlick-GGX, k = alpha / 2 for image-based
// light; docs/CONVENTIONS.md "Shading models", learnopengl), separable: G = G1(NoV) G1(NoL),
// G1(x) = x / (x (1 - k) + k).
double smithSchlickSeparable(double NoV, double NoL, double alpha) {
    const double k = alpha / 2;
    return NoV / (NoV * (1 - k) + k) * (NoL / (NoL * (1 - k) + k));
}

// Heitz 2014, "Understanding the Masking-Shadowing Function in Microfacet-Based BRDFs",
// eq. 99 (height-correlated G2 = 1 / (1 + Lambda(v) + Lambda(l))) with eq. 72's GGX
// Lambda(x) = (sqrt(1 + alpha^2 tan^2) - 1) / 2, multiplied out:
// G2 = 2 NoV NoL / (NoL sqrt(alpha^2 + (1 - alpha^2) NoV^2) + NoV sqrt(alpha^2 + (1 -
// alpha^2) NoL^2)).
double smithHeightCorrelated(double NoV, double NoL, double alpha) {
    const double a2 = alpha * alpha;
    return 2 * NoV * NoL /
           (NoL * std::sqrt(a2 + (1 - a2) * NoV * NoV) +
            NoV * std::sqrt(a2 + (1 - a2) * NoL * NoL));
}

double smithG(Profile profile, double NoV, double NoL, double alpha) {
    return profile == Profile::Gltf ? smithHeightCorrelated(NoV, NoL, alpha)
                                    : smithSchlickSeparable(NoV, NoL, alpha);
}

constexpr double kInnerTol = 1e-10, kOuterTol = 1e-9;

}  // namespace

DfgIntegrals dfgIntegrals(Profile profile, double mu, double roughness) {
    mu = std::clamp(mu, 1e-6, 1.0);
    if (!(roughness > 0)) {  // the mirror: h = n, VoH = mu, G = 1
        const double fc = schlickWeight(mu);
        return {1 - fc, fc};
    }
    const double alpha = roughness * roughness, a2 = alpha * alpha;
    const double sinV = std::sqrt(std::max(0.0, 1 - mu * mu));
    // One inner integral per phi, for the weight (1 - Fc) (A) or Fc (B).
    auto inner = [&](double phi, bool bias) {
        const double cosPhi = std::cos(phi);
        const double thetaStar = 0.5 * (std::atan2(sinV * cosPhi, mu) + kPi / 2);
        const double st = std::sin(thetaStar), ct = std::cos(thetaStar);
        const double uStar = std::sqrt(st * st / (a2 * ct * ct + st * st));
        auto g = [&](double u) {
            const double xi = u * u, den = 1 - xi + a2 * xi;
            const double NoH = std::sqrt((1 - xi) / den), sinT = alpha * u / std::sqrt(den);
            const double VoH = sinV * sinT * cosPhi + mu * NoH;
            const double NoL = 2 * VoH * NoH - mu;
            if (!(NoL > 0) || !(VoH > 0) || !(NoH > 0)) return 0.0;
            const double fc = schlickWeight(VoH);
            const double w = bias ? fc : 1 - fc;
            return 2 * u * smithG(profile, mu, NoL, alpha) * w * VoH / (mu * NoH);
        };
        return integrate(g, 0.0, uStar, kInnerTol, 1e-14);
    };
    DfgIntegrals r;
    r.A =
        integrate([&](double phi) { return inner(phi, false); }, 0.0, kPi, kOuterTol, 1e-13) / kPi;
    r.B = integrate([&](double phi) { return inner(phi, true); }, 0.0, kPi, kOuterTol, 1e-13) / kPi;
    return r;
}

double diffuseFresnelMoment(double mu) {
    mu = std::clamp(mu, 0.0, 1.0);
    const double sinV = std::sqrt(std::max(0.0, 1 - mu * mu));
    auto inner = [&](double phi) {
        const double cosPhi = std::cos(phi);
        auto g = [&](double t) {
            const double ct = std::cos(t), st = std::sin(t);
            const double VoL = sinV * st * cosPhi + mu * ct;
            const double VoH = std::sqrt(std::max(0.0, 0.5 * (1 + VoL)));
            return schlickWeight(VoH) * ct * st;
        };
        return integrate(g, 0.0, kPi / 2, kInnerTol, 1e-14);
    };
    return 2 / kPi * integrate(inner, 0.0, kPi, kOuterTol, 1e-13);
}

double exactAlbedo(Profile profile, const FurnaceMaterial &m, const DfgIntegrals &dfg, double Dd) {
    const double c = m.baseColor, metal = m.metallic, s = m.specularFactor;
    if (profile == Profile::Gltf) {
        const double dielectric = c * (1 - s * (0.04 + 0.96 * Dd)) + s * (0.04 * dfg.A + dfg.B);
        const double conductor = s * (c * dfg.A + dfg.B);
        return (1 - metal) * dielectric + metal * conductor;
    }
    const double F0 = 0.04 + (c - 0.04) * metal;
    return (1 - metal) * c * (1 - s * F0 - s * (1 - F0) * Dd) + s * (F0 * dfg.A + dfg.B);
}

double splitSumValue(Profile profile, const FurnaceMaterial &m, const DfgIntegrals &dfg, double mu,
                     double irradiance, double prefiltered) {
    const double c = m.baseColor, metal = m.metallic, s = m.specularFactor, r = m.roughness;
    const double fc = std::pow(1 - std::clamp(mu, 0.0, 1.0), 5.0);
    // Lagarde 2011 / LearnOpenGL "Diffuse irradiance": Schlick with roughness.
    auto kS = [&](double f0) { return f0 + (std::max(1 - r, f0) - f0) * fc; };
    if (profile == Profile::Gltf) {  // the glTF Sample Viewer's single-scatter IBL
        const double Ed = s * (kS(0.04) * dfg.A + dfg.B);
        const double dielectric = (1 - Ed) * irradiance * c + Ed * prefiltered;
        const double conductor = s * (kS(c) * dfg.A + dfg.B) * prefiltered;
        return (1 - metal) * dielectric + metal * conductor;
    }
    const double F0 = 0.04 + (c - 0.04) * metal;
    const double Fr = kS(F0);
    const double kD = (1 - s * Fr) * (1 - metal);
    return kD * irradiance * c + s * prefiltered * (Fr * dfg.A + dfg.B);
}

double Curve::node(int i) {
    return i == 0 ? 1e-4 : double(i) / (kCurveNodes - 1);
}

double Curve::operator()(double mu) const {
    if (values_.empty()) return 0;
    const int n = int(values_.size());
    const double x = std::clamp(mu, 0.0, 1.0) * (n - 1);
    const int i0 = std::clamp(int(std::floor(x)) - 1, 0, n - 4);
    // 4-point Lagrange through nodes i0 .. i0 + 3 (node 0 sits at 1e-4, not 0: its
    // abscissa is used as is).
    double sum = 0;
    for (int j = 0; j < 4; ++j) {
        double w = 1;
        const double xj = node(i0 + j);
        for (int k = 0; k < 4; ++k)
            if (k != j) w *= (mu - node(i0 + k)) / (xj - node(i0 + k));
        sum += w * values_[i0 + j];
    }
    return sum;
}

std::vector<ExpectedCurves> expectedCurves(Profile profile,
                                           const std::vector<FurnaceMaterial> &materials,
                                           int lutSize) {
    const double edge = lutSize > 0 ? 0.5 / lutSize : 0.0;
    auto lutClamp = [&](double x) { return lutSize > 0 ? std::clamp(x, edge, 1 - edge) : x; };
    // The integrals needed, each once: (A, B) at every (roughness, mu) that the exact
    // curves read and at the LUT-clamped ones that the split-sum curves read; then Dd.
    std::map<std::pair<double, double>, size_t> index;
    std::vector<std::pair<double, double>> points;  // (roughness, mu)
    auto at = [&](double r, double mu) {
        const auto [it, added] = index.insert({{r, mu}, points.size()});
        if (added) points.push_back({r, mu});
        return it->second;
    };
    std::vector<std::vector<size_t>> exactAt(materials.size()), splitAt(materials.size());
    for (size_t j = 0; j < materials.size(); ++j)
        for (int i = 0; i < kCurveNodes; ++i) {
            exactAt[j].push_back(at(materials[j].roughness, Curve::node(i)));
            splitAt[j].push_back(at(lutClamp(materials[j].roughness), lutClamp(Curve::node(i))));
        }
    std::vector<DfgIntegrals> dfg(points.size());
    std::vector<double> Dd(kCurveNodes);
    const size_t P = points.size();
    tbb::parallel_for(tbb::blocked_range<size_t>(0, P + kCurveNodes), [&](const auto &range) {
        for (size_t k = range.begin(); k < range.end(); ++k) {
            if (k >= P)
                Dd[k - P] = diffuseFresnelMoment(Curve::node(int(k - P)));
            else
                dfg[k] = dfgIntegrals(profile, points[k].second, points[k].first);
        }
    });
    std::vector<ExpectedCurves> out;
    for (size_t j = 0; j < materials.size(); ++j) {
        const FurnaceMaterial &m = materials[j];
        std::vector<double> exact(kCurveNodes), split(kCurveNodes);
        for (int i = 0; i < kCurveNodes; ++i) {
            exact[i] = exactAlbedo(profile, m, dfg[exactAt[j][i]], Dd[i]);
            split[i] = splitSumValue(profile, m, dfg[splitAt[j][i]], Curve::node(i));
        }
        out.push_back({Curve(std::move(exact)), Curve(std::move(split))});
    }
    return out;
}

}  // namespace plumb::furnace
