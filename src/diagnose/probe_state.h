// One probe's state in the diagnosis (docs/DIAGNOSIS.md "Diagnosis", steps 2 and 3): the
// program's image on it, the pixels the error measure reads, the reference and the
// hypothesis renders, over one shared buffer of camera hits.
#pragma once

#include <map>
#include <memory>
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

// The pixels the error measure reads: geometry in both images, finite, not clipped. Indexed
// by the probe's own pixels (ProbeState::fullPixel).
struct ProbeMask {
    std::vector<uint8_t> on;
    size_t count = 0;
};

// A probe's images (test, reference, renders) and shading points hold its own pixels: the
// user's image, or for a coarse probe its grid (every stride-th pixel in x and y, the centre
// one of each stride x stride cell), row-major; fullPixel maps them to the user's image
// (the camera sub-samples, the objects).
struct ProbeState {
    Probe probe;
    std::shared_ptr<const IblTables> tables;  // shared by the probes of one environment
    int stride = 1;
    std::vector<size_t> fullPixel;  // per own pixel, its index in the user's image
    Image test;                     // RGB, the program's
    ProbeMask mask;
    Image reference;                      // RGB, the reference with no switch
    std::vector<ShadingPoint> refPoints;  // per own pixel's sub-sample, lazily built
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

// Sets ps.stride, ps.fullPixel, ps.test, ps.mask and ps.failure from the program's RGBA
// `beauty` and its `clipped` layer (null when there is none), against the camera sub-samples
// `subs` (k x k per pixel, row-major pixels of the user's image). The test image and the mask
// are the grid's of `stride`; the outright failures are counted on every pixel.
void readProgramImage(ProbeState &ps, const Image &beauty, const Image *clipped,
                      const std::vector<SubSample> &subs, int k, int stride = 1);

}  // namespace plumb::diagnose_detail
