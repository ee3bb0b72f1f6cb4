#include "diagnose/stereo_fit.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "materials/lights.h"
#include "scene/frame_inputs.h"

namespace plumb::diagnose_detail {

namespace {

// One light's equation for one pixel: c = g . (E l) + a, with a = (E l, 1), x = (g, a).
struct Row {
    glm::dvec4 a;
    double c;
    bool use = true;
};

// Least squares over the rows in use; false when fewer than four or singular.
bool leastSquares(const std::vector<Row> &rows, glm::dvec4 &x) {
    glm::dmat4 ata(0.0);
    glm::dvec4 atc(0.0);
    int n = 0;
    for (const Row &r : rows) {
        if (!r.use) continue;
        ata += glm::outerProduct(r.a, r.a);
        atc += r.a * r.c;
        ++n;
    }
    if (n < 4 || std::abs(glm::determinant(ata)) < 1e-12) return false;
    x = glm::inverse(ata) * atc;
    return true;
}

// Lights the fit puts below the horizon (g . l_k < 0, where the clamp breaks linearity)
// are dropped, then the light with the largest residual when it is past 3 times the
// median (a specular highlight); then refitted.
bool robustFit(std::vector<Row> &rows, glm::dvec4 &x) {
    if (!leastSquares(rows, x)) return false;
    bool dropped = false;
    for (Row &r : rows)
        if (glm::dot(glm::dvec3(x), glm::dvec3(r.a)) < 0.0) r.use = false, dropped = true;
    if (dropped && !leastSquares(rows, x)) return false;
    std::vector<double> res;
    for (const Row &r : rows)
        if (r.use) res.push_back(std::abs(glm::dot(x, r.a) - r.c));
    if (res.size() > 4) {
        std::vector<double> sorted = res;
        std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
        const double median = sorted[sorted.size() / 2];
        size_t worst = 0, j = 0;
        double worstRes = -1;
        for (size_t r = 0; r < rows.size(); ++r)
            if (rows[r].use) {
                if (res[j] > worstRes) worstRes = res[j], worst = r;
                ++j;
            }
        if (worstRes > 3 * median && worstRes > 1e-6) {
            rows[worst].use = false;
            if (!leastSquares(rows, x)) return false;
        }
    }
    return true;
}

double meanAngle(const StereoNormals &a, const StereoNormals &b) {
    double sum = 0;
    size_t n = 0;
    for (size_t i = 0; i < a.n.size(); ++i) {
        if (a.n[i] == glm::vec3(0.f) || b.n[i] == glm::vec3(0.f)) continue;
        sum += glm::degrees(std::acos(double(glm::clamp(glm::dot(a.n[i], b.n[i]), -1.f, 1.f))));
        ++n;
    }
    return n ? sum / double(n) : 0.0;
}

}  // namespace

// Woodham 1980, "Photometric method for determining surface orientation from multiple
// images": with lights of known direction l_k and irradiance E_k, a Lambertian pixel is
// c_k = g . (E_k l_k) with g = albedo n / pi; an ambient term a (Blinn-Phong's) makes it
// c_k = g . (E_k l_k) + a, four unknowns from six lights, solved by least squares on the
// mean of RGB, robustly (robustFit). Fewer than four lights left: no normal.
StereoNormals fitStereoNormals(std::vector<ProbeState> &probes, const std::vector<SubSample> &subs,
                               int k, const std::function<Image(ProbeState &)> &image) {
    std::vector<ProbeState *> set;
    for (ProbeState &ps : probes)
        if (ps.probe.stereo) set.push_back(&ps);
    StereoNormals out;
    if (set.empty()) return out;
    out.width = set[0]->test.width;
    out.height = set[0]->test.height;
    out.n.assign(set[0]->fullPixel.size(), glm::vec3(0.f));
    if (set.size() < 4) return out;
    std::vector<Image> images;
    for (ProbeState *ps : set) images.push_back(image(*ps));
    const size_t kk = size_t(k) * k;
    for (size_t i = 0; i < out.n.size(); ++i) {
        bool all = true;
        for (ProbeState *ps : set) all = all && ps->mask.on[i];
        if (!all) continue;
        const glm::vec3 p = subs[set[0]->fullPixel[i] * kk].p;
        std::vector<Row> rows;
        for (size_t l = 0; l < set.size(); ++l) {
            const LightSample ls = illuminate(frameLight(set[l]->probe.scene.lights[0]), p);
            const glm::dvec3 el = glm::dvec3(ls.l) * double(ls.E.x);
            const float *c = &images[l].pixels[i * 3];
            rows.push_back({glm::dvec4(el, 1.0), (double(c[0]) + c[1] + c[2]) / 3.0});
        }
        glm::dvec4 x;
        if (!robustFit(rows, x)) continue;
        const glm::dvec3 g(x);
        const double len = glm::length(g);
        if (len > 1e-9) {
            out.n[i] = glm::vec3(g / len);
            ++out.valid;
        }
    }
    return out;
}

std::string stereoEvidence(const StereoNormals &test, const StereoNormals &ref,
                           const StereoNormals &hyp, const std::string &name) {
    const double before = meanAngle(test, ref), after = meanAngle(test, hyp);
    std::ostringstream e;
    e.precision(2);
    e << std::fixed << "Photometric stereo (six point lights) recovers the program's shading "
      << "normals on " << test.valid << " pixels: they differ from the reference's by " << before
      << " degrees on average";
    if (!name.empty()) e << ", by " << after << " degrees with " << name;
    e << ".";
    return e.str();
}

Image stereoNormalsImage(const StereoNormals &s) {
    Image img(std::max(s.width, 1), std::max(s.height, 1), 3);
    for (size_t i = 0; i < s.n.size(); ++i)
        if (s.n[i] != glm::vec3(0.f))
            for (int c = 0; c < 3; ++c) img.pixels[i * 3 + c] = 0.5f + 0.5f * s.n[i][c];
    return img;
}

}  // namespace plumb::diagnose_detail
