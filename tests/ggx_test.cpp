// The microfacet and Fresnel terms of materials/ggx.h, fresnel.h, lambert.h against closed
// forms and normalisation integrals.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "materials/fresnel.h"
#include "materials/ggx.h"
#include "materials/lambert.h"

namespace plumb {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Composite Gauss-Legendre (8 points) of g over [a, b] in `panels` equal panels.
template <class G>
double gauss8(double a, double b, int panels, G &&g) {
    static const double x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                0.9602898564975363};
    static const double w[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                0.1012285362903763};
    double sum = 0;
    const double h = (b - a) / panels;
    for (int p = 0; p < panels; ++p) {
        const double mid = a + h * (p + 0.5), half = 0.5 * h;
        for (int i = 0; i < 4; ++i)
            sum += half * w[i] * (g(mid - half * x[i]) + g(mid + half * x[i]));
    }
    return sum;
}

// int_0^{pi/2} g(theta) dtheta on panels graded geometrically from alpha / 16 (D's width is
// ~alpha in theta), so that narrow lobes are resolved.
template <class G>
double gradedTheta(double alpha, double thetaMax, G &&g) {
    std::vector<double> b = {0};
    for (double t = alpha / 16; t < thetaMax; t *= 2) b.push_back(t);
    b.push_back(thetaMax);
    double sum = 0;
    for (size_t i = 0; i + 1 < b.size(); ++i) sum += gauss8(b[i], b[i + 1], 4, g);
    return sum;
}

// Walter et al. 2007 eq. 33 in its tan form, in double: the textbook D the renderer's
// rearranged D_GGX must equal.
double walterD(double theta, double alpha) {
    const double c = std::cos(theta), t = std::tan(theta), a2 = alpha * alpha;
    const double x = 1 + t * t / a2;
    return 1 / (kPi * a2 * c * c * c * c * x * x);
}

TEST(Ggx, DNormalized) {
    // int D(h) NoH dh = 1 (the projected microfacet area equals the macro area; Walter et al.
    // 2007 eq. 4). float D_GGX near NoH = 1 loses ~ulp(1) / sin^2(theta) relatively, hence
    // the looser tolerance at alpha = 0.01.
    for (float alpha : {0.01f, 0.05f, 0.1f, 0.3f, 0.6f, 1.0f}) {
        const double integral =
            2 * kPi * gradedTheta(alpha, kPi / 2, [&](double t) {
                return D_GGX(static_cast<float>(std::cos(t)), alpha) * std::cos(t) * std::sin(t);
            });
        const double tol = alpha < 0.05f ? 2e-3 : 2e-5;
        EXPECT_NEAR(integral, 1.0, tol) << "alpha = " << alpha;
    }
}

TEST(Ggx, DMatchesWalterTanForm) {
    for (double alpha : {0.02, 0.1, 0.5, 1.0}) {
        for (double theta = 0.01; theta < 1.5; theta += 0.07) {
            const double expected = walterD(theta, alpha);
            const double seen =
                D_GGX(static_cast<float>(std::cos(theta)), static_cast<float>(alpha));
            EXPECT_NEAR(seen / expected, 1.0, 2e-4)
                << "alpha = " << alpha << ", theta = " << theta << ": expected " << expected
                << ", seen " << seen;
        }
        // NoH = 1 exactly: D = 1 / (pi alpha^2), finite even where alpha^2 < float epsilon.
        EXPECT_NEAR(D_GGX(1.f, static_cast<float>(alpha)) * kPi * alpha * alpha, 1.0, 1e-5);
    }
    const float tiny = 1e-5f;  // alpha^2 = 1e-10, below float's epsilon
    EXPECT_TRUE(std::isfinite(D_GGX(1.f, tiny)));
    EXPECT_NEAR(D_GGX(1.f, tiny) * kPi * 1e-10, 1.0, 1e-4);
}

TEST(Ggx, VisibleNormalsNormalized) {
    // int G1(v) max(0, v.h) D(h) / NoV dh = 1 (Heitz 2014, the distribution of visible
    // normals): holds only with the exact Smith G1 of this D, so it checks G1_Smith against
    // D_GGX.
    for (float alpha : {0.1f, 0.3f, 0.6f, 1.0f}) {
        for (double thetaV : {0.0, 0.5, 1.0, 1.4}) {
            const glm::dvec3 v(std::sin(thetaV), 0, std::cos(thetaV));
            const float NoV = static_cast<float>(v.z);
            const double g1 = G1_Smith(NoV, alpha);
            // phi on [0, pi], doubled (symmetry); v.h > 0 for theta < theta_c(phi).
            const double integral =
                2 * gauss8(0, kPi, 64, [&](double phi) {
                    double thetaMax = kPi / 2;
                    const double c = std::sin(thetaV) * std::cos(phi);
                    if (c < 0) thetaMax = std::min(thetaMax, std::atan(v.z / -c));
                    return gradedTheta(alpha, thetaMax, [&](double t) {
                        const glm::dvec3 h(std::sin(t) * std::cos(phi), std::sin(t) * std::sin(phi),
                                           std::cos(t));
                        const double VoH = std::max(0.0, glm::dot(v, h));
                        return g1 * VoH * D_GGX(static_cast<float>(h.z), alpha) / v.z * std::sin(t);
                    });
                });
            EXPECT_NEAR(integral, 1.0, 2e-4)
                << "alpha = " << alpha << ", theta_v = " << thetaV << ", G1 = " << g1;
        }
    }
}

TEST(Ggx, G1IsOneOverOnePlusLambda) {
    for (float alpha : {0.01f, 0.2f, 0.7f, 1.0f}) {
        for (float NoX = 0.02f; NoX <= 1.f; NoX += 0.07f) {
            const float expected = 1.f / (1.f + Lambda_GGX(NoX, alpha));
            EXPECT_NEAR(G1_Smith(NoX, alpha), expected, 1e-5)
                << "alpha = " << alpha << ", NoX = " << NoX;
        }
        EXPECT_EQ(G1_Smith(0.f, alpha), 0.f);
        EXPECT_NEAR(G1_Smith(1.f, alpha), 1.f, 1e-6);
    }
}

TEST(Ggx, SchlickGgxAtAlphaOneIsExactSmith) {
    // At alpha = 1, Lambda = (1/x - 1) / 2, so G1 = 2x / (1 + x) = Schlick-GGX with k = 1/2.
    for (float NoX = 0.f; NoX <= 1.f; NoX += 0.05f) {
        EXPECT_NEAR(G_SchlickGGX(NoX, k_IBL(1.f)), G1_Smith(NoX, 1.f), 1e-6) << "NoX = " << NoX;
        EXPECT_NEAR(G_SchlickGGX(NoX, k_Direct(1.f)), G1_Smith(NoX, 1.f), 1e-6) << "NoX = " << NoX;
    }
}

TEST(Ggx, VCorrelatedIsHeitzEq99) {
    // V = G2 / (4 NoV NoL) with G2 = 1 / (1 + Lambda(v) + Lambda(l)).
    for (float alpha : {0.05f, 0.3f, 0.8f, 1.0f}) {
        for (float NoV = 0.05f; NoV <= 1.f; NoV += 0.15f) {
            for (float NoL = 0.05f; NoL <= 1.f; NoL += 0.15f) {
                const double g2 = 1.0 / (1.0 + Lambda_GGX(NoV, alpha) + Lambda_GGX(NoL, alpha));
                const double expected = g2 / (4.0 * NoV * NoL);
                const double seen = V_SmithGGXCorrelated(NoV, NoL, alpha);
                EXPECT_NEAR(seen / expected, 1.0, 1e-5)
                    << "alpha = " << alpha << ", NoV = " << NoV << ", NoL = " << NoL;
            }
        }
    }
    EXPECT_EQ(V_SmithGGXCorrelated(0.f, 0.f, 0.5f), 0.f);  // the guard
}

TEST(Ggx, SmithSchlickIsProductOfG1) {
    // Worked by hand, not through ggx.h: with k = 0.2, G1(0.3) = 0.3 / (0.3 x 0.8 + 0.2)
    // = 15/22 and G1(0.8) = 0.8 / (0.8 x 0.8 + 0.2) = 20/21, so G = 300/462 = 50/77.
    EXPECT_NEAR(G_Smith_Schlick(0.3f, 0.8f, 0.2f), 50.0 / 77.0, 1e-6);
    // k = 1/2 is alpha = 1, where Heitz 2014's Lambda = (1/x - 1) / 2 gives the exact Smith
    // G1 = 1 / (1 + Lambda) = 2x / (1 + x) (derived here, independent of ggx.h's forms): the
    // separable product is then 4 NoV NoL / ((1 + NoV)(1 + NoL)) for every pair.
    for (double NoV : {0.0, 0.05, 0.3, 0.6, 1.0})
        for (double NoL : {0.0, 0.1, 0.45, 0.8, 1.0}) {
            const double expected = 4 * NoV * NoL / ((1 + NoV) * (1 + NoL));
            EXPECT_NEAR(G_Smith_Schlick(float(NoV), float(NoL), 0.5f), expected, 1e-6)
                << "NoV = " << NoV << ", NoL = " << NoL;
        }
    EXPECT_FLOAT_EQ(k_Direct(0.f), 0.125f);
    EXPECT_FLOAT_EQ(k_Direct(1.f), 0.5f);
    EXPECT_FLOAT_EQ(k_IBL(0.5f), 0.25f);
}

TEST(BrdfTerms, FresnelSchlickEndpoints) {
    const glm::vec3 f0(0.04f, 0.5f, 1.f);
    const glm::vec3 atNormal = F_Schlick(f0, 1.f), atGrazing = F_Schlick(f0, 0.f);
    for (int c = 0; c < 3; ++c) {
        EXPECT_FLOAT_EQ(atNormal[c], f0[c]);
        EXPECT_FLOAT_EQ(atGrazing[c], 1.f);
    }
    EXPECT_FLOAT_EQ(F_Schlick(0.04f, 0.5f), 0.04f + 0.96f * 0.03125f);
    // The roughness form: r = 0 is plain Schlick at NoV; r = 1 keeps F0 at grazing.
    for (float NoV : {0.f, 0.3f, 1.f}) {
        EXPECT_FLOAT_EQ(F_SchlickRoughness(0.04f, NoV, 0.f), F_Schlick(0.04f, NoV));
        EXPECT_FLOAT_EQ(F_SchlickRoughness(f0, NoV, 0.f).g, F_Schlick(f0, NoV).g);
    }
    EXPECT_FLOAT_EQ(F_SchlickRoughness(0.04f, 0.f, 1.f), 0.04f);
    EXPECT_FLOAT_EQ(F_SchlickRoughness(0.04f, 0.f, 0.5f), 0.5f);
    EXPECT_FLOAT_EQ(Fd_Lambert(), static_cast<float>(1 / kPi));
}

}  // namespace
}  // namespace plumb
