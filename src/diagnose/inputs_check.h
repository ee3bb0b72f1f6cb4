// Diagnosis stage 1 (docs/DIAGNOSIS.md "Diagnosis"): the harness's AOV pass (what GL was
// given: the mesh as rasterised, its UVs, normals and tangent frames) against the path
// tracer's `aov` layers. A difference here is an input problem (a mesh, UV or tangent
// difference between the two renderers), reported as such before any formula is blamed.
#pragma once

#include <vector>

#include "diagnose/finding.h"
#include "raster/raster_renderer.h"

namespace plumb {

class EmbreeScene;
class GlContext;
class Warnings;
struct IblTables;

// Mismatch tolerances per pixel, and the share of geometry pixels past them that makes a
// finding (silhouette pixels may differ by GL's rasterisation rules on exact edges).
struct InputTolerances {
    double normalDegrees = 1.0, tangentDegrees = 2.0, uv = 1e-3, depthRelative = 1e-3;
    double share = 0.005;
};

// Findings with ids mesh-mismatch, normal-mismatch, tangent-mismatch, uv-mismatch (stage
// "inputs"), empty when both renderers were given the same inputs.
std::vector<Finding> checkInputs(const GlContext &gl, const Scene &scene, const Camera &camera,
                                 const EmbreeScene &accel, const IblTables *tables,
                                 const RasterOptions &raster, Warnings &warnings,
                                 const InputTolerances &tol = {});

}  // namespace plumb
