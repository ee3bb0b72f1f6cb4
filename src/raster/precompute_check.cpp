#include "raster/precompute_check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace plumb {

namespace {

const char *kFaceNames[6] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};

// Keeps the `count` largest errors, largest first.
void keepWorst(std::vector<TexelError> &worst, const TexelError &e, int count) {
    if (count <= 0) return;
    if (int(worst.size()) == count && e.error <= worst.back().error) return;
    worst.insert(std::upper_bound(
                     worst.begin(), worst.end(), e,
                     [](const TexelError &a, const TexelError &b) { return a.error > b.error; }),
                 e);
    if (int(worst.size()) > count) worst.pop_back();
}

TableCheck failed(const std::string &table, const char *measure, double tolerance,
                  double meanTolerance, const std::string &why) {
    TableCheck c;
    c.table = table + " (" + why + ")";
    c.measure = measure;
    c.tolerance = tolerance;
    c.meanTolerance = meanTolerance;
    c.maxError = INFINITY;
    c.meanError = INFINITY;
    return c;
}

}  // namespace

std::string TableCheck::toString() const {
    char buf[512];
    auto bound = [](double t) {
        if (t >= kNoTolerance) return std::string(" (not judged)");
        char b[48];
        std::snprintf(b, sizeof b, " (tolerance %.3g)", t);
        return std::string(b);
    };
    std::snprintf(buf, sizeof buf, "%-11s %s  max %s error %.3g", table.c_str(),
                  pass ? "PASS" : "FAIL", measure == "relative" ? "rel." : "abs.", maxError);
    std::string s = buf + bound(tolerance);
    std::snprintf(buf, sizeof buf, ", mean %.3g", meanError);
    s += buf + bound(meanTolerance);
    if (levelMaxError.size() > 1) {
        s += ", per level";
        for (double e : levelMaxError) {
            std::snprintf(buf, sizeof buf, " %.3g", e);
            s += buf;
        }
    }
    if (!worst.empty()) {
        const TexelError &w = worst.front();
        if (w.face >= 0)
            std::snprintf(buf, sizeof buf,
                          "; worst %s level %d (%d, %d): %.4g %.4g %.4g vs %.4g %.4g %.4g",
                          kFaceNames[w.face], w.level, w.x, w.y, w.value.x, w.value.y, w.value.z,
                          w.reference.x, w.reference.y, w.reference.z);
        else
            std::snprintf(buf, sizeof buf, "; worst (%d, %d): %.4g %.4g vs %.4g %.4g", w.x, w.y,
                          w.value.x, w.value.y, w.reference.x, w.reference.y);
        s += buf;
    }
    return s;
}

TableCheck compareCubemaps(const std::string &table, const Cubemap &gpu, const Cubemap &cpu,
                           double tolerance, double meanTolerance, int worstCount) {
    if (gpu.size() != cpu.size() || gpu.levels() != cpu.levels())
        return failed(table, "relative", tolerance, meanTolerance,
                      "size " + std::to_string(gpu.size()) + " x " + std::to_string(gpu.levels()) +
                          " levels, expected " + std::to_string(cpu.size()) + " x " +
                          std::to_string(cpu.levels()));
    TableCheck c;
    c.table = table;
    c.measure = "relative";
    c.tolerance = tolerance;
    c.meanTolerance = meanTolerance;
    double sum = 0;
    for (int level = 0; level < cpu.levels(); ++level) {
        const int n = cpu.levelSize(level);
        // The floor: 1e-2 x the level's mean texel (file comment).
        double mean = 0;
        for (int f = 0; f < 6; ++f)
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    const glm::vec3 b = cpu.texel(f, level, x, y);
                    mean += std::abs(b.x) + std::abs(b.y) + std::abs(b.z);
                }
        mean /= 6.0 * n * n;
        const double floor = std::max(1e-2 * mean, 1e-12);
        double levelMax = 0;
        for (int f = 0; f < 6; ++f)
            for (int y = 0; y < n; ++y)
                for (int x = 0; x < n; ++x) {
                    const glm::vec3 a = gpu.texel(f, level, x, y), b = cpu.texel(f, level, x, y);
                    double num = 0, den = 0;
                    for (int k = 0; k < 3; ++k) {
                        num += std::abs(double(a[k]) - double(b[k]));
                        den += std::abs(double(b[k]));
                    }
                    // A NaN texel is an infinite error, never a pass.
                    const double e = std::isfinite(num) ? num / std::max(den, floor) : INFINITY;
                    sum += e;
                    ++c.texels;
                    levelMax = std::max(levelMax, e);
                    keepWorst(c.worst, {f, level, x, y, e, a, b}, worstCount);
                }
        c.levelMaxError.push_back(levelMax);
        c.maxError = std::max(c.maxError, levelMax);
    }
    c.meanError = c.texels ? sum / double(c.texels) : 0;
    c.pass = c.maxError <= tolerance && c.meanError <= meanTolerance;
    return c;
}

TableCheck compareImages(const std::string &table, const Image &gpu, const Image &cpu,
                         double tolerance, double meanTolerance, int worstCount) {
    if (gpu.width != cpu.width || gpu.height != cpu.height)
        return failed(table, "absolute", tolerance, meanTolerance,
                      "size " + std::to_string(gpu.width) + " x " + std::to_string(gpu.height) +
                          ", expected " + std::to_string(cpu.width) + " x " +
                          std::to_string(cpu.height));
    TableCheck c;
    c.table = table;
    c.measure = "absolute";
    c.tolerance = tolerance;
    c.meanTolerance = meanTolerance;
    const int nc = std::min({gpu.channels, cpu.channels, 3});
    double sum = 0;
    for (int y = 0; y < cpu.height; ++y)
        for (int x = 0; x < cpu.width; ++x) {
            const float *a = gpu.at(x, y), *b = cpu.at(x, y);
            double e = 0;
            glm::vec3 va(0.f), vb(0.f);
            for (int k = 0; k < nc; ++k) {
                const double d = std::abs(double(a[k]) - double(b[k]));
                e = std::isfinite(d) ? std::max(e, d) : INFINITY;
                va[k] = a[k];
                vb[k] = b[k];
            }
            sum += e;
            ++c.texels;
            c.maxError = std::max(c.maxError, e);
            keepWorst(c.worst, {-1, 0, x, y, e, va, vb}, worstCount);
        }
    c.meanError = c.texels ? sum / double(c.texels) : 0;
    c.pass = c.maxError <= tolerance && c.meanError <= meanTolerance;
    return c;
}

std::vector<TableCheck> checkIblTables(const IblTables &gpu, const IblTables &cpu,
                                       const PrecomputeTolerances &t) {
    return {
        compareCubemaps("irradiance", gpu.irradiance, cpu.irradiance, t.irradianceMax,
                        t.irradianceMean),
        compareCubemaps("prefilter", gpu.prefilter, cpu.prefilter, t.prefilterMax, t.prefilterMean),
        compareImages("brdfLUT", gpu.brdfLut, cpu.brdfLut, t.brdfLutMax, t.brdfLutMean)};
}

}  // namespace plumb
