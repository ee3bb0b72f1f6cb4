// One probe's state in the diagnosis (docs/DIAGNOSIS.md "Diagnosis", steps 2 and 3): the
// program's image on it, the pixels the error measure reads, the reference and the
// hypothesis renders, over one shared buffer of camera hits.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "diagnose/diagnosis.h"
#include "diagnose/probes.h"
#include "env/ibl_tables.h"
#include "image/image.h"
#include "integrators/shading_point.h"

namespace plumb::diagnose_detail {

// One camera sub-sample: what it hits (the same on every probe).
struct SubSample {
    Hit hit;
    glm::vec3 dir;
    glm::vec3 p{0.f};  // the hit's world position
    bool surface = false;
};

// The pixels the error measure reads: geometry in both images, finite, not clipped, on the
// probe's grid (every stride-th pixel in x and y, the centre one of each stride x stride cell).
struct ProbeMask {
    std::vector<uint8_t> on;
    size_t count = 0;
    int stride = 1;
};

struct ProbeState {
    Probe probe;
    IblTables tables;
    bool hasTables = false;
    Image test;  // RGB, the program's
    ProbeMask mask;
    Image reference;                      // RGB, the reference with no switch
    std::vector<ShadingPoint> refPoints;  // per sub-sample, lazily built
    struct Render {
        Image image;             // RGB before the output transform
        bool exact = false;      // shaded in this run (not from the half-precision cache)
        bool reference = false;  // the reference's image (ProbeState::reference), not shaded
    };
    std::map<std::string, Render> renders;  // by renderKey
    std::string contentHash;                // of probe.scene, for the disk cache's keys
    // Fail closed (docs/VERDICTS.md): pixels the program gets wrong outright, outside the
    // measured mask, so no hypothesis can explain them away.
    ProbeFailure failure;
};

// Sets ps.test, ps.mask and ps.failure from the program's RGBA `beauty` and its
// `clipped` layer (null when there is none), against the camera sub-samples `subs` (k x k
// per pixel, row-major pixels). The mask keeps the grid of `stride`; the outright failures
// are counted on every pixel.
void readProgramImage(ProbeState &ps, const Image &beauty, const Image *clipped,
                      const std::vector<SubSample> &subs, int k, int stride = 1);

// Whether pixel (x, y) lies on the grid of `stride` (always, for stride 1).
inline bool onProbeGrid(int x, int y, int stride) {
    return x % stride == stride / 2 && y % stride == stride / 2;
}
// The pixels of `img` on the grid of `stride`, as an image of their own (itself for 1).
Image probeGridImage(const Image &img, int stride);

}  // namespace plumb::diagnose_detail
