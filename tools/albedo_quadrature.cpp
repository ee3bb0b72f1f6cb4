// albedo_quadrature: the directional albedo of the GGX specular lobe of each profile, by
// deterministic quadrature, written as the known-answer tables tests/data/albedo_<profile>.csv
// (docs/CODE_STYLE.md 10). It shares no code with materials/: D, G and V are written again
// below, in textbook forms different from the renderer's.
//
//   E(mu, r) = int_{H^2} f_spec(v, l) NoL dl,   mu = NoV,  F = 1 (an F0 = 1 metal),
//   f_spec = D(h) G(v, l) / (4 NoV NoL),  alpha = r^2,
//   learnopengl: G = G1(NoV) G1(NoL), G1(x) = x / (x (1 - k) + k), k = alpha / 2 (the
//                environment's and all indirect light's k; docs/CONVENTIONS.md "Shading models");
//   gltf:        G = 1 / (1 + Lambda(v) + Lambda(l)) (height-correlated Smith, Heitz 2014
//                eq. 99), Lambda = (-1 + sqrt(1 + alpha^2 tan^2 theta)) / 2 (eq. 72).
//
// Method. Over half vectors h (l = 2 (v.h) h - v, dl = 4 (v.h) dh, Walter et al. 2007 eq. 14):
//   E = int D(h) G / (4 NoV NoL) NoL 4 VoH dh = 2 int_0^pi dphi int_0^theta*(phi) D G VoH /
//       NoV sin(theta) dtheta,
// with v = (sin theta_v, 0, cos theta_v), h = (sin t cos phi, sin t sin phi, cos t) and the
// symmetry phi -> -phi. The horizon NoL = 0 is a closed form:
//   NoL = 2 VoH NoH - NoV = cos(theta_v) cos 2t + sin(theta_v) cos(phi) sin 2t
//       = R cos(2t - delta),  delta = atan2(sin(theta_v) cos(phi), cos(theta_v)),
// so NoL > 0 exactly for t < theta*(phi) = (delta + pi/2) / 2; the integrand vanishes smoothly
// there (G ~ NoL), and each inner integral is over a smooth function. Both integrals are
// composite Gauss-Legendre: theta on panels graded geometrically up from alpha/16 (D's width
// is ~alpha) and down towards theta* (G's fall to 0 there), phi on panels graded around
// pi/2, where theta* turns over a width ~cot(theta_v). Convergence is checked by doubling
// the points per panel; the largest change over the whole table is printed and written in
// the header (the tables hold the doubled rule).
//
// r = 0 is the mirror limit, E = 1 exactly (brdf.h derives the delta lobe's weight
// G(NoV, NoV) F = 1 with F = 1).
//
// Anchors (printed): E(mu = 1, r = 1) = 1 - ln 2 for every Smith form. At alpha = 1, D = 1/pi
// and G1(x) = 2x / (1 + x) both for Schlick-GGX with k = 1/2 and exactly for Smith
// (Lambda = (1/x - 1) / 2); at NoV = 1, Lambda(v) = 0, so separable and height-correlated G
// are both 2 NoL / (1 + NoL): E = 2 pi int_0^1 (1/pi) 2 mu / (4 (1 + mu)) dmu = int_0^1
// mu / (1 + mu) dmu = 1 - ln 2 = 0.306853.
//
// Usage: albedo_quadrature [--out DIR] [--points N] [--eval PROFILE MU R]
//   --out DIR    where the two CSV files go (default: <source>/tests/data)
//   --points N   Gauss-Legendre points per panel (default 12; the check uses 2N)
//   --eval ...   print one value and exit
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
template <class G>
double integratePanels(const std::vector<double> &bounds, const Quadrature &q, G &&g) {
    double sum = 0;
    for (size_t p = 0; p + 1 < bounds.size(); ++p) {
        for (int s = 0; s < q.refine; ++s) {
            const double a = bounds[p] + (bounds[p + 1] - bounds[p]) * s / q.refine;
            const double b = bounds[p] + (bounds[p + 1] - bounds[p]) * (s + 1) / q.refine;
            const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
            for (size_t i = 0; i < q.rule.x.size(); ++i)
                sum += half * q.rule.w[i] * g(mid + half * q.rule.x[i]);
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

// E(mu, r) for F = 1.
double albedo(Model m, double mu, double r, const Quadrature &q) {
    if (r == 0) return 1;  // the mirror limit (see the header)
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
        return integratePanels(tBounds, q, [&](double t) {
            const double cosT = std::cos(t), sinT = std::sin(t);
            const double VoH = sinV * sinT * cosPhi + mu * cosT;
            const double NoL = 2 * VoH * cosT - mu;
            if (NoL <= 0 || VoH <= 0) return 0.0;
            const double f =
                ggxD(cosT, sinT, alpha) * maskingShadowing(m, mu, NoL, alpha) / (4 * mu * NoL);
            return f * NoL * 4 * VoH * sinT;  // f NoL dl / dh, times the sphere's sin t
        });
    };
    return 2 * integratePanels(phiBounds, q, inner);
}

std::vector<double> roughnessGrid() {
    return {0, 0.05, 0.1, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.7, 0.75, 0.8, 0.9, 1.0};
}

std::vector<double> muGrid() {  // mu = i / 32, i = 1..32 (mu = 0 has E = 0 and no direction)
    std::vector<double> g;
    for (int i = 1; i <= 32; ++i) g.push_back(i / 32.0);
    return g;
}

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
            std::printf("E_%s(mu=%g, r=%g) = %.10f (check %.10f)\n", modelName(m), mu, r,
                        albedo(m, mu, r, q), albedo(m, mu, r, q2));
            return 0;
        } else {
            std::fprintf(stderr,
                         "usage: albedo_quadrature [--out DIR] [--points N] "
                         "[--eval learnopengl|gltf MU R]\n");
            return 2;
        }
    }
    const Quadrature q{gaussLegendre(points), 1};
    const Quadrature q2{gaussLegendre(2 * points), 1};  // the convergence check

    for (Model m : {Model::LearnOpenGL, Model::Gltf}) {
        double maxDiff = 0, maxE = 0;
        std::string rows;
        for (double r : roughnessGrid()) {
            for (double mu : muGrid()) {
                const double e = albedo(m, mu, r, q);
                const double e2 = albedo(m, mu, r, q2);
                maxDiff = std::max(maxDiff, std::abs(e - e2));
                maxE = std::max(maxE, e);
                char line[96];
                std::snprintf(line, sizeof line, "%.5f,%.2f,%.9f\n", mu, r, e2);
                rows += line;
            }
        }
        const std::string path = outDir + "/albedo_" + modelName(m) + ".csv";
        FILE *f = std::fopen(path.c_str(), "w");
        if (!f) {
            std::fprintf(stderr, "albedo_quadrature: cannot write %s\n", path.c_str());
            return 1;
        }
        std::fprintf(f,
                     "# Directional albedo E(mu, r) = int f_spec(v, l) NoL dl of the GGX specular "
                     "lobe with F = 1\n"
                     "# (an F0 = 1 metal), profile %s: %s.\n"
                     "# mu = NoV, r = perceptualRoughness, alpha = r^2. r = 0 is the mirror limit "
                     "E = 1.\n"
                     "# Generated by tools/albedo_quadrature.cpp (shares no code with "
                     "materials/): composite\n"
                     "# Gauss-Legendre over the half vector's (theta, phi), graded panels, %d "
                     "points per panel;\n"
                     "# values are from the doubled rule (%d points per panel); max |change| "
                     "from the base rule %.2e.\n"
                     "# Anchor: E(1, 1) = 1 - ln 2 = 0.306853 for every Smith form.\n"
                     "mu,perceptualRoughness,E\n",
                     modelName(m),
                     m == Model::Gltf
                         ? "height-correlated Smith G = 1 / (1 + Lambda(v) + Lambda(l)) (Heitz "
                           "2014 eq. 99)"
                         : "separable Schlick-GGX G = G1(NoV) G1(NoL), k = alpha / 2",
                     points, 2 * points, maxDiff);
        std::fputs(rows.c_str(), f);
        std::fclose(f);
        std::printf("%s: wrote %s (max |change| on doubling %.2e, max E %.6f)\n", modelName(m),
                    path.c_str(), maxDiff, maxE);
    }

    std::printf("anchors:\n");
    for (Model m : {Model::LearnOpenGL, Model::Gltf}) {
        std::printf("  %-11s E(1, 1)    = %.6f  (1 - ln 2 = %.6f)\n", modelName(m),
                    albedo(m, 1.0, 1.0, q2), 1 - std::log(2.0));
        std::printf("  %-11s E(0.5, 0.75) = %.6f\n", modelName(m), albedo(m, 0.5, 0.75, q2));
    }
    return 0;
}
