// Photometric stereo on the diagnosis's stereo-1..6 probes (probes.h): the shading normals
// a program used, recovered from its images under six point lights, against the
// reference's (Woodham 1980, with an ambient term for Blinn-Phong's).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "diagnose/probe_state.h"

namespace plumb::diagnose_detail {

// Per pixel, unit n or zero where the fit fails.
struct StereoNormals {
    std::vector<glm::vec3> n;  // per pixel of the stereo probes (their grid), row-major
    int width = 0, height = 0;
    size_t valid = 0;
};

// The normals of the images `image` gives for the stereo probes among `probes` (one grid),
// whose pixels' camera sub-samples (k x k per pixel of the user's image) are in `subs`.
StereoNormals fitStereoNormals(std::vector<ProbeState> &probes, const std::vector<SubSample> &subs,
                               int k, const std::function<Image(ProbeState &)> &image);

// The mean angle between the program's normals `test` and the reference's `ref`, and
// between `test` and `hyp` (the reference with finding `name`), in words.
std::string stereoEvidence(const StereoNormals &test, const StereoNormals &ref,
                           const StereoNormals &hyp, const std::string &name);

// The normals as RGB = 0.5 + 0.5 n (black where the fit failed), on their grid.
Image stereoNormalsImage(const StereoNormals &s);

}  // namespace plumb::diagnose_detail
