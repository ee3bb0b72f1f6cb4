// What a program reads, and so what the reference shades with (docs/CONTRACT.md "The reference
// shades with exactly the inputs the program reads"): its active uniforms after linking,
// through the bindings file, give the reference's inputs (lights if any light uniform;
// diffuse IBL if irradianceMap; specular IBL if prefilterMap; emission if emissiveFactor
// or emissiveTexture; each texture if sampled) and, unless given, its model (pbr when it
// reads an IBL table or a metallic / roughness input, else mirror when it reads skybox,
// else blinn-phong when it reads lights, else unlit). Used by `plumb diagnose` and `plumb
// check`.
#pragma once

#include <string>
#include <vector>

#include "diagnose/probes.h"
#include "integrators/integrator.h"
#include "raster/raster_renderer.h"

namespace plumb {

class GlContext;

struct ProgramReading {
    std::vector<std::string> reads;  // contract names of its active uniforms
    ProbeNeeds needs;                // what the probes need to fit it
    RenderOptions options;           // the reference's model and inputs
    std::string programName;         // "my.vert + my.frag"
    bool reads_(const std::string &name) const;
};

// Links the program of `raster` (the user's files, or the reference program
// raster.shader) and reads it. Throws InputError naming the file when it does not compile
// or link, or a uniform has a contract type mismatch.
ProgramReading readProgram(const GlContext &gl, const RasterOptions &raster, bool modelGiven,
                           ShadingModel model);

// One line: "pbr model; lights diffuse-IBL ... colorTexture".
std::string readsLine(const ProgramReading &r);

}  // namespace plumb
