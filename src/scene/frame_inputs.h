// What one frame gives a program, computed once from the scene: plumb raster uploads it as
// the contract's uniforms (src/raster/raster_renderer.cpp, docs/CONTRACT.md "Uniforms") and
// the C++ kernels (materials/pbr_ibl.h and the other course levels) read the same fields, so
// no factor is applied on one side in setup and on the other in shading:
//   lights            colour x intensity, and the direction towards a directional light,
//                     formed here (lightColors, lightPositions);
//   singleLight       which of them the course's lightPosition / lightColor are;
//   prefilterMaxLod   levels - 1 of the prefilter table actually bound;
//   Blinn-Phong constants (ambientStrength, specularStrength, shininess).
// The environment's intensity is the one factor both sides apply at a different place, by
// the contract: a user's program reads skybox, irradianceMap and prefilterMap already times
// intensity (the upload multiplies, src/raster/gl_scene.cpp), so the C++ reads below
// multiply at the lookup by the same environmentIntensity.
#pragma once

#include <vector>

#include "materials/blinn_phong.h"
#include "materials/lights.h"
#include "materials/profile.h"
#include "materials/shading_point.h"

namespace plumb {

struct Scene;
struct Light;
struct IblTables;
class Image;

struct FrameInputs {
    Profile profile = Profile::LearnOpenGL;      // profile
    std::vector<FrameLight> lights;              // lightCount and the light arrays
    int singleLight = -1;                        // lightPosition, lightColor; -1: none (black)
    const Scene *scene = nullptr;                // skybox: scene->environment
    float environmentIntensity = 1.f;            // the factor on every environment read
    const IblTables *tables = nullptr;           // irradianceMap, prefilterMap, brdfLUT
    bool diffuseIbl = true, specularIbl = true;  // which tables the program reads
    float prefilterMaxLod = 4.f;                 // prefilterMaxLod: levels - 1
    float ambientStrength = kBlinnPhongAmbientStrength;  // the phong-normalmap constants
    float specularStrength = kBlinnPhongSpecularStrength;
    float shininess = kBlinnPhongShininess;
    // k-direct-under-ibl's (A, B), integrated with the lights' k (the diagnosis sets it).
    const Image *brdfLutKDirect = nullptr;

    // The environment or its split-sum tables read as a program's texture() calls read
    // them: texture(skybox, d), texture(irradianceMap, n), textureLod(prefilterMap, r, lod),
    // texture(brdfLUT, vec2(s, t)).rg. A table the program does not read gives 0.
    glm::vec3 skybox(glm::vec3 d) const;
    glm::vec3 irradiance(glm::vec3 n) const;
    glm::vec3 prefiltered(glm::vec3 r, float lod) const;
    glm::vec2 brdfLut(float s, float t, bool kDirect = false) const;
    // Whether the program reads an IBL table that is there (C++ only: the GLSL pbr-ibl
    // program always reads both, pbr-direct none).
    bool hasIbl() const { return tables && (diffuseIbl || specularIbl); }
};

// The frame of `scene` for a program reading `inputs`, with `tables` (null: none) whose
// prefilter has `prefilterLevels` levels (0: none bound).
FrameInputs frameInputs(const Scene &scene, const IblTables *tables, int prefilterLevels,
                        const ShadeInputs &inputs = {});
// A scene light as uploaded.
FrameLight frameLight(const Light &light);
// The scene's lights as uploaded, and in `singleLight` the index of the first point light
// (-1: none).
std::vector<FrameLight> frameLights(const std::vector<Light> &lights, int &singleLight);

}  // namespace plumb
