// The diagnosis's candidate list (docs/DIAGNOSIS.md "Diagnosis", step 3): the catalogue
// entries that can change what a program draws, given what it reads, with their variants
// (cube remaps, texture swaps), and what each switch set touches.
#pragma once

#include <string>
#include <vector>

#include "diagnose/program_reading.h"
#include "materials/mistakes.h"
#include "raster/raster_renderer.h"
#include "scene/scene.h"

namespace plumb::diagnose_detail {

struct Hypothesis {
    std::string id, detail;
    Mistakes m;
    bool rerender = true;  // false: an output transform of the reference render
    // A second entry the switches include, reported as a finding of its own beside `id`
    // (light-color-ignored fitted with the falloff missing too: two bugs, one fit).
    std::string with = {};
};

// Entries that transform the finished colour, so need no render of their own.
bool outputOnly(MistakeId id);

// Whether the catalogue entry can change what a program that reads `r` draws.
bool applicable(MistakeId id, const ProgramReading &r);

// One hypothesis per applicable entry and variant, for output encoding `enc` and the scene's
// `profile`.
std::vector<Hypothesis> singleHypotheses(const ProgramReading &r, OutputEncoding enc,
                                         Profile profile);

// The switches of both (b's parameters where b sets them).
Mistakes merged(const Mistakes &a, const Mistakes &b);

// orm-channels-swapped's detail: each value read from another channel, as
// "metallic = metallicRoughnessTexture.g (glTF: .b)".
std::string ormChannelsDetail(const Mistakes &m);
// prefilter-lod-mapping's detail: the fitted form, "lod = 4 x roughness^2 (...)".
std::string prefilterLodDetail(const Mistakes &m);
// ambient-constant-term's detail: the constant, and ambientStrength unread or unused.
std::string ambientDetail(const ProgramReading &r, float c);
// light-color-ignored's detail: the uniform never read and the fitted white, with its
// 1 / d^2 where `falloff`.
std::string lightColorDetail(const ProgramReading &r, float scale, bool falloff);
// texture-units-swapped's detail: each role that reads another's texture, as
// "texture(normalTexture) where texture(colorTexture) belongs".
std::string textureBindingsDetail(const Mistakes &m);

// Whether `m` changes the shading point itself (its normal, UV or material inputs), so the
// reference's shading points cannot be reused.
bool touchesShadingPoint(const Mistakes &m);
// Whether every switch of `m` acts in makeShadingPoint (integrators/shading_point.cpp) and
// nowhere else: then the kernels see the reference's inputs wherever the shading points are
// the reference's.
bool actsOnlyOnShadingPoints(const Mistakes &m);

// A stable text of the switches that change a render (the cache key's hypothesis part).
std::string renderKey(const Mistakes &m);

// Whether switches `m` can change the reference on a probe with scene `probe`; a probe
// they cannot change reuses the reference render.
bool mayChange(const Mistakes &m, const Scene &probe);

}  // namespace plumb::diagnose_detail
