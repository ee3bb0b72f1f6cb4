// `plumb diagnose`: from "it looks wrong" to "which line" (docs/DIAGNOSIS.md "Diagnosis"; issue
// 6).
//
//  1. Inputs. The harness's AOV pass against the path tracer's `aov` (mesh, UV, normal
//  and
//     tangent frame, reported as such), and the scene inputs the program does not read
//     (`unused-input`), from its active uniforms.
//  2. Probes (probes.h): the user's program on controlled inputs, the same inputs given
//  to
//     the reference.
//  3. Hypotheses: every catalogue entry (materials/mistakes.h) that fits what the program
//     reads, as a switch in the reference kernels (diagnose/hypothesis_shading.h),
//     plus the 47 remapped cube lookups, the texture swaps, and three continuous forms
//     fitted by least squares (exposure in closed form, an output power and alpha = r^p
//     by 1-D search). Each is scored by the error left between the program's image and
//     the reference with that switch on, over all probes; pairs among the five best
//     singles are tried when no single one explains the image.
//  4. Findings: the singles (or the pair) that remove at least kExplainedShare of the
//     error, most explained first, then precomputation and unused-input findings. No
//     finding when the program matches the reference within `budget`. Where the best
//     leaves more than the budget, the next bugs are found greedily on the residual (the
//     chain: Finding::step), up to kChainSteps.
//
// Error measure: on each probe, over pixels that are geometry in both images (coverage
// 1), finite and not clipped, the relative L1 error sum |test - hyp| / sum |hyp| over
// RGB; the total is the mean over probes. Hypothesis renders depend on (scene, probe,
// hypothesis), not on the program: they re-shade one buffer of camera hits and are cached
// on disk (hypothesis_cache.h).
#pragma once

#include <string>
#include <vector>

#include "diagnose/finding.h"
#include "image/image.h"
#include "integrators/integrator.h"
#include "raster/raster_renderer.h"

namespace plumb {

class GlContext;
class Warnings;

// A single must remove at least this share of the error to be a finding.
inline constexpr double kExplainedShare = 0.3;
// Several bugs (docs/DIAGNOSIS.md "Several bugs"): at most kChainSteps, each found on the
// residual of the ones before; a step must remove at least kChainStepShare of the error
// before the first step and kChainResidualShare of what is left.
inline constexpr int kChainSteps = 5;
inline constexpr double kChainStepShare = 0.03, kChainResidualShare = 0.2;
// An object is judged on its own from this many measured pixels (fewer: its silhouette
// would be most of it).
inline constexpr size_t kObjectMinPixels = 16;

struct DiagnoseOptions {
    // The program: the user's files (raster.vertPath, fragPath, bindings, outputEncoding,
    // decodeSrgbTextures) or a reference program (raster.shader).
    RasterOptions raster;
    int width = 0, height = 0;  // 0: the scene's
    // The user's precomputation shaders ("" = not given), checked table against table.
    std::string irradianceShader, prefilterShader, brdfLutShader;
    // The model the program implements; unset: inferred from what it reads.
    bool modelGiven = false;
    ShadingModel model = ShadingModel::Pbr;
    // Relative error under which the program matches; 0 = the default for the texture
    // format, defaultBudget().
    double budget = 0;
    bool useCache = true;
    std::string cacheDir;  // "" = ~/.cache/plumb/diagnose
    bool quiet = false;
    // Locate the findings in the user's shaders and verify an edit by diagnosing the edited
    // copy (glsl_edit.h).
    bool proposeFixes = true;
    // That nested diagnosis of an edited copy: it proposes no edit and lists nothing a
    // passing run could not see (only its findings and error are read).
    bool verifyingEdit = false;
    // The bindings file raster.bindings was read from ("" when none): an edit may be there
    // (texture-units-swapped: the contract's samplers given to the wrong names).
    std::string bindingsPath;
};

struct ProbeImages {
    std::string name, description;
    Image test, reference, best;        // RGB, linear
    Image normalTest, normalReference;  // decoded normals as RGB = 0.5 + 0.5 n (or empty)
    double errorBefore = 0, errorAfter = 0;
    bool showImages = true;    // false: listed with its errors only (the stereo-k probes)
    bool summaryOnly = false;  // the stereo normals: decoded images only, no errors
};

// Pixels of one probe that fail outright (docs/VERDICTS.md): no error measure is taken
// over them, and none may be left for the program to match.
struct ProbeFailure {
    std::string probe;
    size_t referencePixels = 0;  // pixels where the reference sees a surface
    size_t nonFinite = 0;        // the program wrote NaN, Inf or negative there
    size_t coverage = 0;         // covered sub-sample counts differ
};

struct HypothesisScore {
    std::string id, detail;
    double error = 0;  // weighted mean over probes (the ranking's measure)
    double worst = 0;  // the largest probe error
    std::vector<double> perProbe;
};

struct Diagnosis {
    std::string program;     // "my.vert + my.frag"
    std::string model;       // shadingModelName
    std::string reads;       // one line: what the reference shades with
    double errorBefore = 0;  // the weighted mean over probes (HypothesisScore::error)
    double errorWorst = 0;   // the worst probe's
    // The budget is judged per object too (docs/DIAGNOSIS.md decision 10): the largest
    // relative error of one object (an instance with at least kObjectMinPixels measured
    // pixels) on one probe, and where.
    double errorWorstObject = 0;
    std::string worstObject, worstObjectProbe;
    double budget = 0;
    std::vector<Finding> inputFindings;  // stage 1: harness vs path tracer layers
    // The vertex stage on its own (vertex_stage.h): what gl_Position and each varying equal,
    // or why it was not judged. Its findings (Finding::vertexStage) lead `findings`.
    bool vertexJudged = false;
    std::string vertexPosition, vertexNote;
    std::vector<std::string> vertexVaryings;
    // false: gl_Position is wrong, so the images show other surfaces than the reference's
    // and no shading hypothesis was scored on them.
    bool shadingJudged = true;
    std::vector<Finding> findings;         // ranked bugs, then precompute, then unused-input
    std::vector<HypothesisScore> ranking;  // the best singles and pairs, best first
    // For a program that matches: the applicable entries no probe of this run can tell
    // from the reference (each changes every probe by less than the budget).
    std::vector<std::string> indistinguishable;
    std::vector<ProbeImages> probes;
    int hypotheses = 0;  // hypotheses scored (singles, fits, pairs)
    int cachedRenders = 0, computedRenders = 0;
    int unchangedRenders = 0;  // the reference's shading points: its image, not shaded
    double seconds = 0;
    // Per probe with outright failures (empty when there are none).
    std::vector<ProbeFailure> failures;
    // The share of a probe's surface pixels whose coverage may differ (GL's rasterization
    // rules against ray hits at silhouettes): plumb compare's calibrated default.
    double coverageShare = 0;
    // Pixels that fail outright past what a correct program leaves: NaN, Inf or negative
    // values anywhere, coverage past coverageShare on some probe.
    bool failsOutright() const;
    // The program matches when every probe is within the budget (a bug that one probe
    // shows is a bug, however small the mean) and no pixel fails outright.
    // A vertex-stage finding is a bug whatever the images show (it is in the program, and
    // another scene shows it).
    bool vertexBug() const {
        for (const Finding &f : findings)
            if (f.vertexStage) return true;
        return !shadingJudged;
    }
    bool match() const {
        return errorWorst <= budget && errorWorstObject <= budget && !failsOutright();
    }
};

// Runs the diagnosis of the program of `o` on `scene`. Throws InputError for programs
// that do not compile, bad bindings, unreadable shaders.
// The default budget: a correct program leaves about 2e-4 on llvmpipe with float textures
// (the same tables, GL's filtering, float rounding; docs/DIAGNOSIS.md), so 5e-3 leaves room
// for a GPU's coarser filtering; with native 8-bit textures GL filters the 8-bit texels
// with its own fixed-point weights, which measured up to 4.4e-3 on the tangent scene's
// checker and normal map: 1e-2.
double defaultBudget(TextureFormat format);

Diagnosis diagnose(const GlContext &gl, const Scene &scene, const DiagnoseOptions &o,
                   Warnings &warnings);

}  // namespace plumb
