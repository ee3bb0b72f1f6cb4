// The user's precomputation shaders against the reference tables, and the precompute
// mistakes that explain them (precompute_findings.h).
#include "diagnose/precompute_findings.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "core/warnings.h"
#include "materials/mistakes.h"
#include "raster/gpu_precompute.h"

namespace plumb {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kExplainsShare = 0.5;  // a finding removes at least this share of the error

std::string fmt(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
}

Cubemap scaled(const Cubemap &c, float k) {
    std::vector<std::array<Image, 6>> levels;
    for (int l = 0; l < c.levels(); ++l) {
        std::array<Image, 6> faces;
        for (int f = 0; f < 6; ++f) {
            faces[f] = c.face(f, l);
            for (float &v : faces[f].pixels) v *= k;
        }
        levels.push_back(std::move(faces));
    }
    Cubemap out;
    out.setLevels(std::move(levels));
    return out;
}

Image transposed(const Image &lut) {
    Image t(lut.height, lut.width, lut.channels);
    for (int y = 0; y < lut.height; ++y)
        for (int x = 0; x < lut.width; ++x)
            for (int c = 0; c < lut.channels; ++c) t.at(y, x)[c] = lut.at(x, y)[c];
    return t;
}

// The prefilter table with the mistake's weighting, at the reference's size and levels.
Cubemap unweightedPrefilter(const Environment &env, const Cubemap &reference) {
    if (env.kind == Environment::Kind::Constant || !env.cubemap)
        return reference;  // a constant L averages to L whatever the weights
    return computePrefilterMap(*env.cubemap, reference.size(), reference.levels(), true,
                               PrefilterWeighting::Unweighted);
}

// One candidate mistake of one table: its table, compared with the user's as `check` was.
struct Candidate {
    MistakeId id;
    std::function<TableCheck()> compare;  // the user's table against the mistake's
};

}  // namespace

std::vector<Finding> explainPrecomputeTables(const IblTables &user, const IblTables &reference,
                                             const std::vector<TableCheck> &checks,
                                             const Environment &env,
                                             const PrecomputeTolerances &t) {
    std::vector<Finding> findings;
    std::vector<double> explained;  // share of the error removed, per finding
    for (const TableCheck &check : checks) {
        if (check.pass) continue;
        std::vector<Candidate> candidates;
        if (check.table == "irradiance") {
            candidates.push_back({MistakeId::IrradianceMissingInvPi, [&] {
                                      return compareCubemaps(
                                          "irradiance", user.irradiance,
                                          scaled(reference.irradiance, float(kPi)), t.irradianceMax,
                                          t.irradianceMean);
                                  }});
        } else if (check.table == "prefilter") {
            candidates.push_back({MistakeId::PrefilterWeightingWrong, [&] {
                                      return compareCubemaps(
                                          "prefilter", user.prefilter,
                                          unweightedPrefilter(env, reference.prefilter),
                                          t.prefilterMax, t.prefilterMean);
                                  }});
        } else if (check.table == "brdfLUT") {
            candidates.push_back({MistakeId::LutUsesKDirect, [&] {
                                      return compareImages(
                                          "brdfLUT", user.brdfLut,
                                          computeBrdfLut(reference.profile, reference.brdfLut.width,
                                                         true, LutSmith::KDirect),
                                          t.brdfLutMax, t.brdfLutMean);
                                  }});
            candidates.push_back({MistakeId::LutAxesSwappedPrecompute, [&] {
                                      return compareImages("brdfLUT", user.brdfLut,
                                                           transposed(reference.brdfLut),
                                                           t.brdfLutMax, t.brdfLutMean);
                                  }});
        }
        const double before = check.meanError;
        for (const Candidate &c : candidates) {
            const TableCheck after = c.compare();
            if (!(before > 0) || !(after.meanError <= kExplainsShare * before)) continue;
            const MistakeInfo &info = mistakeInfo(c.id);
            Finding f;
            f.id = info.name;
            f.detail = check.table;
            f.errorBefore = before;
            f.errorAfter = after.meanError;
            f.stage = mistakeStageName(info.stage);
            f.evidence = "your " + check.table + " table is off the reference by a mean " +
                         check.measure + " texel error of " + fmt(before) + " (max " +
                         fmt(check.maxError) + "); the reference computed with this mistake (" +
                         info.wrong + ") matches it to " + fmt(after.meanError) + " (max " +
                         fmt(after.maxError) + "); the right code: " + info.right;
            findings.push_back(std::move(f));
            explained.push_back(1 - after.meanError / before);
        }
    }
    // Most explained first (stable: the catalogue's order among equals).
    std::vector<size_t> order(findings.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return explained[a] > explained[b]; });
    std::vector<Finding> sorted;
    for (size_t i : order) sorted.push_back(findings[i]);
    return sorted;
}

PrecomputeDiagnosis diagnosePrecompute(const GlContext &context, const Environment &env,
                                       Profile profile, const PrecomputeShaders &shaders,
                                       const IblTables &reference, Warnings &warnings,
                                       const IblTables *referenceGpu,
                                       const PrecomputeTolerances &tolerances) {
    GpuPrecomputeOptions o = precomputeOptionsLike(reference);
    o.irradianceShader = shaders.irradiance;
    o.prefilterShader = shaders.prefilter;
    o.brdfLutShader = shaders.brdfLut;
    // Tables the reference GPU run already holds are computed at the smallest size only
    // (gpuPrecomputeIblTables always draws all three) and replaced below.
    if (referenceGpu) {
        if (shaders.irradiance.empty()) o.irradianceSize = 1;
        if (shaders.prefilter.empty()) o.prefilterBaseSize = 1, o.prefilterLevels = 1;
        if (shaders.brdfLut.empty()) o.brdfLutSize = 1;
    }
    GpuPrecomputeResult gpu = gpuPrecomputeIblTables(context, env, profile, o, warnings);
    PrecomputeDiagnosis d;
    d.tables = std::move(gpu.tables);
    d.programs = gpu.programs;
    d.seconds = gpu.irradianceSeconds + gpu.prefilterSeconds + gpu.brdfLutSeconds;
    if (referenceGpu) {
        if (shaders.irradiance.empty()) d.tables.irradiance = referenceGpu->irradiance;
        if (shaders.prefilter.empty()) d.tables.prefilter = referenceGpu->prefilter;
        if (shaders.brdfLut.empty()) d.tables.brdfLut = referenceGpu->brdfLut;
    }
    for (const TableCheck &c : checkIblTables(d.tables, reference, tolerances)) {
        const bool given = (c.table == "irradiance" && !shaders.irradiance.empty()) ||
                           (c.table == "prefilter" && !shaders.prefilter.empty()) ||
                           (c.table == "brdfLUT" && !shaders.brdfLut.empty());
        if (given) d.checks.push_back(c);
    }
    d.findings = explainPrecomputeTables(d.tables, reference, d.checks, env, tolerances);
    return d;
}

}  // namespace plumb
