// The furnace's expected curves, by quadrature independent of the renderers
// (docs/CODE_STYLE.md 10): D, G, V and Fresnel are written again in quadrature.cpp from the
// papers, and nothing here calls materials/ or src/env/. tests/furnace_cli_test.cpp holds
// them against the tables of tools/albedo_quadrature.cpp and tools/brdf_lut_quadrature.cpp
// (tests/data).
//
// In a constant environment of radiance 1 (docs/CONVENTIONS.md "Image-based lighting"), a convex
// object never sees itself, so a pixel of material m at mu = n.v shows
//   exact (what `path` computes, at any depth):  E(mu) = int f(v, l) NoL dl
//   split-sum (what a correct GL program computes on correct tables, irradiance = 1 and
//   every prefiltered value = 1): the profile's composition (docs/CONVENTIONS.md
//   "Image-based lighting: the tables") on (A, B).
// Both reduce to three integrals of mu (and perceptual roughness r, alpha = r^2), with
// Fc = (1 - VoH)^5 and Gvis = f_spec / F = D G / (4 NoV NoL):
//   A(mu, r)  = int (1 - Fc) Gvis NoL dl       the LUT's R (scale on F0)
//   B(mu, r)  = int Fc Gvis NoL dl             the LUT's G (bias)
//   Dd(mu)    = int Fc NoL / pi dl             the Lambert lobe's Fresnel moment
// For a grey material (baseColor c, metallic m, specularFactor s, F0 = mix(0.04, c, m)):
//   learnopengl exact  (1 - m) c (1 - s F0 - s (1 - F0) Dd) + s (F0 A + B)
//   gltf exact         (1 - m) [c (1 - s (0.04 + 0.96 Dd)) + s (0.04 A + B)] + m s (c A + B)
//                      (docs/CONVENTIONS.md 1: s scales the metal's Fresnel too)
//   learnopengl split  kD c + s (Fr A + B), Fr = F0 + (max(1 - r, F0) - F0)(1 - mu)^5,
//                      kD = (1 - s Fr)(1 - m)
//   gltf split         mix((1 - Ed) c + Ed, s (kS(c) A + B), m), Ed = s (kS(0.04) A + B),
//                      kS(f0) = f0 + (max(1 - r, f0) - f0)(1 - mu)^5
// An F0 = 1 metal has E = A + B on both sides: the split sum is exact for it in a white
// environment, and 1 - E is the energy the single-scattering model loses (shaded in the
// plots). roughness 0 is the mirror: A = 1 - Fc(mu), B = Fc(mu) (the renderers treat
// roughness < 1e-3 as one, docs/CONVENTIONS.md "Shading models"; the furnace's mirror is
// exactly 0).
#pragma once

#include <string>
#include <vector>

#include "materials/profile.h"

namespace plumb::furnace {

struct DfgIntegrals {
    double A = 0, B = 0;
};

// (A, B) at mu = NoV in (0, 1] and perceptual roughness r in [0, 1], with the profile's
// Smith term (learnopengl: separable Schlick-GGX, k = alpha / 2; gltf: height-correlated).
DfgIntegrals dfgIntegrals(Profile profile, double mu, double roughness);
// Dd(mu) = int (1 - VoH)^5 NoL / pi dl over the hemisphere.
double diffuseFresnelMoment(double mu);

// A grey furnace material (the scene's Material with baseColor (c, c, c, 1)).
struct FurnaceMaterial {
    std::string name;   // "metal-r0.25", "dielectric-r0.50", "lambert"
    std::string label;  // "F0 = 1 metal, roughness 0.25"
    float baseColor = 1.f, metallic = 1.f, roughness = 0.5f, specularFactor = 1.f;
};

// The three integrals at one mu, combined (see the file comment).
double exactAlbedo(Profile profile, const FurnaceMaterial &m, const DfgIntegrals &dfg, double Dd);
double splitSumValue(Profile profile, const FurnaceMaterial &m, const DfgIntegrals &dfg, double mu,
                     double irradiance = 1, double prefiltered = 1);

// A curve of mu tabulated at kCurveNodes nodes mu_i = i / (kCurveNodes - 1) (mu_0 = 1e-4
// instead of 0) and read with 4-point Lagrange interpolation (error below 2e-6 for mu >=
// kMinMu = 0.1; 1e-5 at 0.05 for roughness 0.25; tests/furnace_cli_test.cpp).
inline constexpr int kCurveNodes = 129;
class Curve {
  public:
    Curve() = default;
    explicit Curve(std::vector<double> values) : values_(std::move(values)) {}
    double operator()(double mu) const;
    static double node(int i);
    bool empty() const { return values_.empty(); }

  private:
    std::vector<double> values_;
};

struct ExpectedCurves {
    Curve exact, splitSum;
};

// Both curves of every material (in parallel over the nodes). The split-sum curve is what
// a program computes on a lutSize^2 LUT: GL's bilinear lookup with CLAMP_TO_EDGE cannot
// go past the outer texel centres, so (A, B) are taken at NoV and roughness clamped to
// [0.5 / lutSize, 1 - 0.5 / lutSize] (at roughness 1 and a 64^2 LUT that is 2% of the
// metal's albedo; 0.3% at 512^2), the Fresnel terms at the true NoV and roughness.
// lutSize 0: no clamping.
std::vector<ExpectedCurves> expectedCurves(Profile profile,
                                           const std::vector<FurnaceMaterial> &materials,
                                           int lutSize = 0);

}  // namespace plumb::furnace
