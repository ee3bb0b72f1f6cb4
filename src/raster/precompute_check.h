// Table against table: the GPU-precomputed split-sum tables (gpu_precompute.h, the
// reference shaders or the user's) against the CPU tables (src/env/ibl_tables.h), each with
// its own tolerance (docs/CONVENTIONS.md "Image-based lighting"). Used by `plumb raster
// --gpu-precompute` and tests/precompute_test.cpp, and meant for `plumb furnace`.
//
// Error measures:
//   cubes (irradiance, every prefilter level): per texel, relative
//       e = sum_c |gpu_c - cpu_c| / max(sum_c |cpu_c|, floor),
//       floor = 1e-2 x the level's mean sum_c |cpu_c| (a near-black texel of a bright
//       environment is judged against the environment's scale, not divided by ~0);
//   LUT: per texel, absolute, max(|A_gpu - A_cpu|, |B_gpu - B_cpu|).
// A table passes when its maximum texel error is within `tolerance` AND its mean texel
// error within `meanTolerance`.
//
// Tolerances are set from what the reference shaders achieve with GpuPrecomputeOptions'
// sample counts, measured by tests/precompute_test.cpp on the bundled studio HDR at 64^2
// (irradiance 32^2, prefilter 64^2 x 5, LUT 64^2), with a margin:
//   irradiance  texel sum over level 0 / the 64^2 mip   measured max 3.2e-2, mean 6.3e-4
//               -> max 5e-2, mean 1e-2
//   prefilter   4096 GGX samples, filtered importance   measured max 0.96 (roughness 0.25,
//               sampling                                 next to a small bright light),
//                                                        mean 1.95e-2
//               -> mean 3e-2; the max is reported, not judged: a sampled prefilter's worst
//                  texel is noise that no correct implementation avoids at this cost
//   brdfLUT     4096 VNDF samples                        measured max 2.8e-4 -> max 1e-3
// A wrong term is far outside: a missing 1/pi gives mean 2.1, alpha = roughness in the
// prefilter mean 0.92, the punctual k or swapped axes in the LUT max > 0.1.
#pragma once

#include <string>
#include <vector>

#include "env/ibl_tables.h"

namespace plumb {

inline constexpr double kNoTolerance = 1e300;  // a measure that is reported, not judged

struct TexelError {
    int face = -1, level = 0, x = 0, y = 0;  // face -1 for the LUT
    double error = 0;
    glm::vec3 value{0.f}, reference{0.f};
};

struct TableCheck {
    std::string table;    // "irradiance", "prefilter", "brdfLUT"
    std::string measure;  // "relative" or "absolute"
    double tolerance = kNoTolerance, meanTolerance = kNoTolerance;  // on max and mean
    double maxError = 0, meanError = 0;
    size_t texels = 0;
    bool pass = false;
    std::vector<double> levelMaxError;  // cubes: per level
    std::vector<TexelError> worst;      // the largest errors, largest first
    // One line: "irradiance  PASS  max rel. error 0.0031 (tolerance 0.05), mean 0.0008
    // (tolerance 0.01); worst +X level 0 (3, 7): 0.512 0.47 0.44 vs 0.511 0.47 0.44".
    std::string toString() const;
};

// Every level of `gpu` against `cpu` (same face size and level count; a mismatch is a
// failed check that says so). `worstCount` worst texels are kept.
TableCheck compareCubemaps(const std::string &table, const Cubemap &gpu, const Cubemap &cpu,
                           double tolerance, double meanTolerance, int worstCount = 3);
// Two images of the same size, absolute per-texel error over the first min(channels)
// channels (the LUT: RG).
TableCheck compareImages(const std::string &table, const Image &gpu, const Image &cpu,
                         double tolerance, double meanTolerance, int worstCount = 3);

struct PrecomputeTolerances {  // max, mean (see the file comment)
    double irradianceMax = 5e-2, irradianceMean = 1e-2;
    double prefilterMax = kNoTolerance, prefilterMean = 3e-2;
    double brdfLutMax = 1e-3, brdfLutMean = kNoTolerance;
};

// The three checks, in the order irradiance, prefilter, brdfLUT.
std::vector<TableCheck> checkIblTables(const IblTables &gpu, const IblTables &cpu,
                                       const PrecomputeTolerances &tolerances = {});

}  // namespace plumb
