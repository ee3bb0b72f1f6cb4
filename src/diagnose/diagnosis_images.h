// The diagnosis's images for the report (diagnosis_report.h): per probe the program's, the
// reference's and the reference with the best finding, with their errors and the normals
// the linear-env probes decode to; and the photometric-stereo normals.
#pragma once

#include "diagnose/diagnosis.h"
#include "diagnose/probe_state.h"
#include "diagnose/stereo_fit.h"

namespace plumb::diagnose_detail {

// `bestRender`: the render of `ps` with switches `best`, before the output transform;
// `cap`: outputCap. A coarse probe's images are those of its grid (probe_state.h).
ProbeImages probeImages(const ProbeState &ps, const Image &bestRender, const Mistakes &best,
                        float cap);

// The stereo normals of the program (`test`) and the reference, on the stereo probes' grid.
ProbeImages stereoImages(const StereoNormals &test, const StereoNormals &reference);

}  // namespace plumb::diagnose_detail
