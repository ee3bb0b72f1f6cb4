// brdf_lut_quadrature: the split-sum DFG table (Karis 2013, "Real Shading in Unreal Engine
// 4"), the brdfLUT of docs/CONVENTIONS.md "Image-based lighting", by deterministic
// quadrature, written as the known-answer tables tests/data/brdf_lut_<profile>.csv
// (docs/CODE_STYLE.md 10). It shares no code with materials/ (nor with
// albedo_quadrature.cpp: each tool is one self-contained program).
//
//   A(NoV, r) = int (1 - (1 - VoH)^5) f_spec / F NoL dl   (the scale on F0: LUT channel R)
//   B(NoV, r) = int (1 - VoH)^5 f_spec / F NoL dl         (the bias: LUT channel G)
//   f_spec / F = D(h) G(v, l) / (4 NoV NoL),  alpha = r^2, with the profile's G:
//   learnopengl: G = G1(NoV) G1(NoL), G1(x) = x / (x (1 - k) + k), k = alpha / 2;
//   gltf:        G = 1 / (1 + Lambda(v) + Lambda(l)) (height-correlated Smith, Heitz 2014
//                eq. 99), Lambda = (-1 + sqrt(1 + alpha^2 tan^2 theta)) / 2 (eq. 72).
// so that F0 A + B = int F_Schlick(F0, VoH) f_spec / F NoL dl, and A + B is the F = 1 albedo
// (tests/data/albedo_<profile>.csv).
//
// The texels: the LUT of docs/CONVENTIONS.md "Image-based lighting: the tables" is
// 512 x 512, texel (i, j) at NoV = (i + 0.5) / 512 and r = (j + 0.5) / 512 (GL row j = roughness,
// row 0 = roughness 0; R = A, G = B). The tables hold a subset of those very texel centres:
// i, j in {0, 8, 24, 40, ..., 504, 511} (every 16th texel from 8, and both edges), 34 x 34
// texels per profile.
//
// Method (as albedo_quadrature.cpp). Over half vectors h (l = 2 (v.h) h - v, dl = 4 (v.h) dh,
// Walter et al. 2007 eq. 14), v = (sin theta_v, 0, cos theta_v), h = (sin t cos phi,
// sin t sin phi, cos t), the symmetry phi -> -phi:
//   int g f_spec / F NoL dl = 2 int_0^pi dphi int_0^theta*(phi) g D G VoH / NoV sin t dt,
// with the horizon in closed form, NoL = R cos(2t - delta), delta = atan2(sin(theta_v)
// cos(phi), cos(theta_v)): NoL > 0 for t < theta* = (delta + pi/2) / 2, where the integrand
// vanishes smoothly (G ~ NoL). Composite Gauss-Legendre: t on panels graded geometrically up
// from alpha/16 (D's width) and down towards theta* (G's fall to 0 there), phi on panels
// graded around pi/2 (theta* turns over ~cot(theta_v) there).
// Convergence is checked by doubling the points per panel; the largest change is printed
// and written in the header (the tables hold the doubled rule).
//
// Usage: brdf_lut_quadrature [--out DIR] [--points N] [--eval PROFILE NoV R]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;

enum class Model { LearnOpenGL, Gltf };

const char *modelName(Model m) {
    return m == Model::Gltf ? "gltf" : "learnopengl";
}

// ---- Gauss-Legendre rule on [-1, 1], by Newton's iteration on P_n ------------------------
struct Rule {
    std::vector<double> x, w;
};

Rule gaussLegendre(int n) {
    Rule r;
    r.x.resize(n);
    r.w.resize(n);
    for (int i = 0; i < n; ++i) {
        double x = std::cos(kPi * (i + 0.75) / (n + 0.5));  // Tricomi's initial guess
        double dp = 0;
        for (int it = 0; it < 100; ++it) {
            double p0 = 1, p1 = x;  // P_0, P_1, then the three-term recurrence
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
        r.x[i] = x;
        r.w[i] = 2 / ((1 - x * x) * dp * dp);
    }
    return r;
}

// ---- The microfacet terms, textbook forms (not the renderer's) --------------------------

// Walter et al. 2007 eq. 33: D = 1 / (pi alpha^2 cos^4 t (1 + tan^2 t / alpha^2)^2), written
// with sin and cos so that it is exact near t = 0 for tiny alpha.
double ggxD(double cosT, double sinT, double alpha) {
    const double a2 = alpha * alpha;
    const double d = a2 * cosT * cosT + sinT * sinT;  // = cos^2 t (alpha^2 + tan^2 t)
    return a2 / (kPi * d * d);
}

// Heitz 2014 eq. 72.
double smithLambda(double cosX, double alpha) {
    const double tan2 = (1 - cosX * cosX) / (cosX * cosX);
    return 0.5 * (-1 + std::sqrt(1 + alpha * alpha * tan2));
}

// G(v, l), with NoV, NoL > 0.
double maskingShadowing(Model m, double NoV, double NoL, double alpha) {
    if (m == Model::Gltf) return 1 / (1 + smithLambda(NoV, alpha) + smithLambda(NoL, alpha));
    const double k = alpha / 2;
    const double g1v = NoV / (NoV * (1 - k) + k);
    const double g1l = NoL / (NoL * (1 - k) + k);
    return g1v * g1l;
}

// ---- The quadrature -------------------------------------------------------------------------

struct Quadrature {
    Rule rule;
    int refine = 1;  // every panel split in `refine` equal parts (the convergence check)
};

// Integrates g over [a, b] on the given panel boundaries (inside [a, b]).
// A pair of integrals computed in one pass (A and B share every evaluation).
struct AB {
    double A = 0, B = 0;
    AB &operator+=(const AB &o) {
        A += o.A;
        B += o.B;
        return *this;
    }
};
AB operator*(double s, const AB &v) {
    return AB{s * v.A, s * v.B};
}

// Integrates g (returning T: double or AB) over the panels between consecutive bounds.
template <class T, class G>
T integratePanels(const std::vector<double> &bounds, const Quadrature &q, G &&g) {
    T sum{};
    for (size_t p = 0; p + 1 < bounds.size(); ++p) {
        for (int s = 0; s < q.refine; ++s) {
            const double a = bounds[p] + (bounds[p + 1] - bounds[p]) * s / q.refine;
            const double b = bounds[p] + (bounds[p + 1] - bounds[p]) * (s + 1) / q.refine;
            const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
            for (size_t i = 0; i < q.rule.x.size(); ++i)
                sum += (half * q.rule.w[i]) * g(mid + half * q.rule.x[i]);
        }
    }
    return sum;
}

// Panel boundaries on [0, tMax] for the inner (theta of h) integral: graded geometrically
// up from 0 at D's width alpha, and down towards the horizon cut tMax at the width of G's
// fall to 0 there (NoL ~ alpha / 2 for Schlick-GGX; NoL ~ min(NoV, alpha) for the
// height-correlated G, whose Lambda(v) is ~alpha / (2 NoV) at grazing v), where
// dNoL / dt = 2 R >= 2 NoV.
std::vector<double> thetaPanels(double alpha, double mu, double tMax) {
    std::vector<double> b = {0, tMax};
    for (double t = alpha / 16; t < tMax; t *= 2) b.push_back(t);
    for (double d = std::min(alpha, mu) / 64; d < tMax / 2; d *= 2) b.push_back(tMax - d);
    std::sort(b.begin(), b.end());
    std::vector<double> out;
    for (double t : b)
        if (out.empty() || t > out.back() * (1 + 1e-12) + 1e-300) out.push_back(t);
    return out;
}

// A and B at (NoV, r).
AB dfg(Model m, double mu, double r, const Quadrature &q) {
    const double alpha = r * r;
    const double sinV = std::sqrt(std::max(0.0, 1 - mu * mu));
    // phi panels: uniform eighths, plus a geometric grading towards pi/2 at the scale w.
    const double w = mu / std::max(sinV, 1e-12);
    std::vector<double> phiBounds = {0, kPi / 2, kPi};
    for (int i = 1; i < 8; ++i) phiBounds.push_back(kPi * i / 8);
    for (double d = w / 4; d < kPi / 2; d *= 2) {
        phiBounds.push_back(kPi / 2 - d);
        phiBounds.push_back(kPi / 2 + d);
    }
    std::sort(phiBounds.begin(), phiBounds.end());

    auto inner = [&](double phi) {
        const double cosPhi = std::cos(phi);
        const double delta = std::atan2(sinV * cosPhi, mu);
        const double tMax = 0.5 * (delta + kPi / 2);
        const std::vector<double> tBounds = thetaPanels(alpha, mu, tMax);
        return integratePanels<AB>(tBounds, q, [&](double t) {
            const double cosT = std::cos(t), sinT = std::sin(t);
            const double VoH = sinV * sinT * cosPhi + mu * cosT;
            const double NoL = 2 * VoH * cosT - mu;
            if (NoL <= 0 || VoH <= 0) return AB{};
            const double fc = std::pow(1 - VoH, 5);  // the weights 1 - fc (A) and fc (B)
            const double f =
                ggxD(cosT, sinT, alpha) * maskingShadowing(m, mu, NoL, alpha) / (4 * mu * NoL);
            const double e = f * NoL * 4 * VoH * sinT;  // f NoL dl / dh, times sin t
            return AB{(1 - fc) * e, fc * e};
        });
    };
    return 2.0 * integratePanels<AB>(phiBounds, q, inner);
}

// The 512 LUT's texel indices in the tables: 0, every 16th from 8, and 511.
std::vector<int> texelSubset() {
    std::vector<int> s = {0};
    for (int i = 8; i < 512; i += 16) s.push_back(i);
    s.push_back(511);
    return s;
}

constexpr int kLutSize = 512;

}  // namespace

int main(int argc, char **argv) {
    std::string outDir = std::string(PLUMB_SOURCE_DIR) + "/tests/data";
    int points = 12;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--out" && i + 1 < argc) {
            outDir = argv[++i];
        } else if (a == "--points" && i + 1 < argc) {
            points = std::atoi(argv[++i]);
        } else if (a == "--eval" && i + 3 < argc) {
            const std::string p = argv[++i];
            const double mu = std::atof(argv[++i]), r = std::atof(argv[++i]);
            const Model m = p == "gltf" ? Model::Gltf : Model::LearnOpenGL;
            const Quadrature q{gaussLegendre(points), 1}, q2{gaussLegendre(2 * points), 1};
            const AB v = dfg(m, mu, r, q), v2 = dfg(m, mu, r, q2);
            std::printf("%s(NoV=%g, r=%g): A = %.10f B = %.10f (check %.10f %.10f)\n", modelName(m),
                        mu, r, v.A, v.B, v2.A, v2.B);
            return 0;
        } else {
            std::fprintf(stderr,
                         "usage: brdf_lut_quadrature [--out DIR] [--points N] "
                         "[--eval learnopengl|gltf NoV R]\n");
            return 2;
        }
    }
    const Quadrature q{gaussLegendre(points), 1};
    const Quadrature q2{gaussLegendre(2 * points), 1};  // the convergence check

    for (Model m : {Model::LearnOpenGL, Model::Gltf}) {
        double maxDiff = 0;
        std::string rows;
        for (int j : texelSubset()) {
            for (int i : texelSubset()) {
                const double mu = (i + 0.5) / kLutSize, r = (j + 0.5) / kLutSize;
                const AB v = dfg(m, mu, r, q), v2 = dfg(m, mu, r, q2);
                maxDiff = std::max({maxDiff, std::abs(v.A - v2.A), std::abs(v.B - v2.B)});
                char line[128];
                std::snprintf(line, sizeof line, "%d,%d,%.10f,%.10f,%.9f,%.9f\n", i, j, mu, r, v2.A,
                              v2.B);
                rows += line;
            }
        }
        const std::string path = outDir + "/brdf_lut_" + modelName(m) + ".csv";
        FILE *f = std::fopen(path.c_str(), "w");
        if (!f) {
            std::fprintf(stderr, "brdf_lut_quadrature: cannot write %s\n", path.c_str());
            return 1;
        }
        std::fprintf(f,
                     "# Split-sum DFG table (Karis 2013), profile %s: %s.\n"
                     "# A = int (1 - (1 - VoH)^5) f_spec/F NoL dl (LUT R), B = int (1 - VoH)^5 "
                     "f_spec/F NoL dl (LUT G).\n"
                     "# Texels (i, j) of DESIGN.md's 512 x 512 brdfLUT: NoV = (i + 0.5) / 512, "
                     "perceptualRoughness = (j + 0.5) / 512\n"
                     "# (alpha = r^2; GL row j, row 0 = roughness 0); i, j in {0, 8, 24, ..., "
                     "504, 511}.\n"
                     "# Generated by tools/brdf_lut_quadrature.cpp (shares no code with "
                     "materials/): composite\n"
                     "# Gauss-Legendre over the half vector's (theta, phi), graded panels, %d "
                     "points per panel;\n"
                     "# values are from the doubled rule (%d points per panel); max |change| "
                     "from the base rule %.2e.\n"
                     "i,j,NoV,perceptualRoughness,A,B\n",
                     modelName(m),
                     m == Model::Gltf
                         ? "height-correlated Smith G = 1 / (1 + Lambda(v) + Lambda(l)) (Heitz "
                           "2014 eq. 99)"
                         : "separable Schlick-GGX G = G1(NoV) G1(NoL), k = alpha / 2",
                     points, 2 * points, maxDiff);
        std::fputs(rows.c_str(), f);
        std::fclose(f);
        std::printf("%s: wrote %s (max |change| on doubling %.2e)\n", modelName(m), path.c_str(),
                    maxDiff);
    }
    return 0;
}
