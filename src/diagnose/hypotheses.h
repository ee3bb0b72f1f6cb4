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
};

// Entries that transform the finished colour, so need no render of their own.
bool outputOnly(MistakeId id);

// Whether the catalogue entry can change what a program that reads `r` draws.
bool applicable(MistakeId id, const ProgramReading &r);

// One hypothesis per applicable entry and variant, for output encoding `enc`.
std::vector<Hypothesis> singleHypotheses(const ProgramReading &r, OutputEncoding enc);

// The switches of both (b's parameters where b sets them).
Mistakes merged(const Mistakes &a, const Mistakes &b);

// Whether a program reading `in` samples texture `t` (its sampler is active).
bool readsTexture(const ShadeInputs &in, TextureRole t);
// texture-units-swapped's detail: each role that reads another's texture, as
// "texture(normalTexture) where texture(colorTexture) belongs".
std::string textureBindingsDetail(const Mistakes &m);

// Whether `m` changes the shading point itself (its normal, UV or material inputs), so the
// reference's shading points cannot be reused.
bool touchesShadingPoint(const Mistakes &m);

// A stable text of the switches that change a render (the cache key's hypothesis part).
std::string renderKey(const Mistakes &m);

// Whether switches `m` can change the reference on a probe with scene `probe`; a probe
// they cannot change reuses the reference render.
bool mayChange(const Mistakes &m, const Scene &probe);

}  // namespace plumb::diagnose_detail
