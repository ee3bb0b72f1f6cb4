// plumb furnace: white-furnace and white-environment energy tests of both renderers and of
// the user's program (issue 7; docs/CONVENTIONS.md "Image-based lighting", "Shading models").
//
// Each material of furnaceMaterials() is a unit sphere alone in a constant environment of
// radiance 1, seen from +Z, and rendered by
//   path       the path tracer, max depth 1 (a convex object never sees itself, so this
//              is the whole light transport) -> held to the exact curve E(mu)
//   reference  the reference GL program pbr-ibl on the CPU split-sum tables -> held to
//              the split-sum curve
//   user       the user's program (--vert/--frag) on the CPU tables, or on the user's own
//              precomputed tables when --irradiance/--prefilter/--brdf-lut are given (the
//              reference program when only those are given) -> the split-sum curve
// Both curves come from furnace/quadrature.h, independent of the renderers' code. A pixel is
// judged when the sphere covers it fully and every sub-sample has mu = n.v >= kMinMu (the
// silhouette's tessellation and coverage are not what is tested). Its expected value is
// the curve averaged over the positions the renderer shades in it (GL: the k x k sub-sample
// centres; path: an 8 x 8 grid standing for its uniform jitter), mu from the analytic
// sphere. The radial profile is the judged pixels binned by mu (bins of kBinWidth from
// kMinMu to 1); a curve passes when every bin's mean is within
//   |mean value - mean expected| <= tolerance x mean expected + sigmas x the bin's noise
// (tolerance kPathTolerance with kPathSigmas standard errors for path, kGlTolerance and no
// noise term for GL) and no judged pixel is NaN or infinite.
//
// The white-environment test of the IBL precompute: the reference GPU precompute
// (raster/gpu_precompute.h) and the user's precompute shaders against the CPU tables of the
// white environment, texel by texel (raster/precompute_check.h): the irradiance and every
// prefiltered level must be 1, the LUT the CPU table; failing user tables are explained by
// the precompute mistakes of the catalogue (diagnose/precompute_findings.h).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "diagnose/finding.h"
#include "env/ibl_tables.h"
#include "furnace/quadrature.h"
#include "image/image.h"
#include "raster/precompute_check.h"
#include "raster/raster_renderer.h"

namespace plumb::furnace {

inline constexpr double kMinMu = 0.1;
inline constexpr double kBinWidth = 0.05;
inline constexpr double kPathTolerance = 0.005;  // relative, plus kPathSigmas x the noise
inline constexpr double kPathSigmas = 5;
// Relative ("well under 1%", docs/CONVENTIONS.md "The one rule").
inline constexpr double kGlTolerance = 0.005;

struct FurnaceOptions {
    Profile profile = Profile::LearnOpenGL;
    // The user's surface program (docs/CONTRACT.md "Shader contract"); "" = none.
    std::string vert, frag;
    std::map<std::string, std::string> bindings;
    OutputEncoding outputEncoding = OutputEncoding::Linear;
    // The user's precompute shaders; "" = none.
    std::string irradiance, prefilter, brdfLut;
    int size = 128;              // image width and height
    int ssaa = 4;                // GL's k x k
    int spp = 128;               // path samples per pixel
    int lutSize = kBrdfLutSize;  // the LUT's size (CPU and GPU tables)
    uint64_t seed = 1;
    bool quiet = false;

    bool hasUserProgram() const { return !frag.empty(); }
    bool hasUserPrecompute() const {
        return !irradiance.empty() || !prefilter.empty() || !brdfLut.empty();
    }
};

// F0 = 1 metal at roughness 0, 0.25, 0.5, 0.75, 1; the profile's dielectric (baseColor 1,
// metallic 0, roughness 0.5, s = 1); the Lambertian (specularFactor 0).
std::vector<FurnaceMaterial> furnaceMaterials();

struct ProfileBin {
    double muLow = 0, muHigh = 0;
    double mu = 0;        // mean mu of its pixels
    double value = 0;     // mean pixel value (RGB mean)
    double expected = 0;  // mean expected value
    double sigma = 0;     // standard error of `value` (path), 0 for GL
    double allowed = 0;   // the allowed |value - expected|
    int pixels = 0;
    double relativeError() const { return expected != 0 ? (value - expected) / expected : 0; }
    bool pass() const { return !(std::abs(value - expected) > allowed); }
};

struct CurveCheck {
    std::string renderer;  // "path", "reference", "user"
    std::string curve;     // "exact" or "split-sum"
    double tolerance = 0, sigmas = 0;
    bool judged = true;  // false: left out (see note)
    std::string note;    // why it is not judged, or what it failed on
    bool pass = false;
    int pixels = 0, nonFinite = 0;
    double worstError = 0, worstMu = 0;  // the bin of largest |relative error|
    double meanError = 0;                // mean relative error over the judged pixels
    std::vector<ProfileBin> bins;
    std::vector<std::string> causes;  // finding ids that explain a failure (user side)
    // "metal-r0.25  user split-sum  FAIL  worst bin mu 0.12: -12.3% (tolerance 0.5%)"
    std::string toString(const std::string &material) const;
};

struct MaterialRun {
    FurnaceMaterial material;
    ExpectedCurves curves;
    std::vector<CurveCheck> checks;       // path, reference, then user when given
    std::map<std::string, Image> beauty;  // by renderer ("path", ...): RGBA
};

struct TableRun {
    std::string program;  // "reference" (the GPU precompute shaders) or "user"
    TableCheck check;
};

struct FurnaceResult {
    FurnaceOptions options;
    std::vector<MaterialRun> materials;
    std::vector<TableRun> tables;
    std::vector<Finding> findings;                    // explaining the user's failing tables
    std::string gl;                                   // the GL context's description
    std::string referencePrecompute, userPrecompute;  // programs run
    std::string userProgram;  // "vert + frag" of the user's program, "" = none
    bool userReadsSpecularFactor = true;
    double seconds = 0, quadratureSeconds = 0, pathSeconds = 0, rasterSeconds = 0,
           precomputeSeconds = 0;
    bool pass = false;
    std::vector<std::string> failures;  // one line per failed curve or table
    std::vector<std::string> warnings;
};

// Runs everything (GL context, tables, renders, checks). Throws InputError for a user
// shader that does not compile or link, or a contract type mismatch (naming the file).
FurnaceResult runFurnace(const FurnaceOptions &options);

// Writes DIR/index.html, one plot per material (plot_<name>.svg), previews of every render
// (<renderer>_<name>.png), every file atomically; DIR is created.
void writeFurnaceReport(const std::string &dir, const FurnaceResult &result);
// Every figure as JSON text (the format is in README "plumb furnace").
std::string furnaceJson(const FurnaceResult &result);

}  // namespace plumb::furnace
