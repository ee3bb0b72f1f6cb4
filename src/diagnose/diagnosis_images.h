// The diagnosis's images for the report (diagnosis_report.h): per probe the program's, the
// reference's and the reference with the best finding, with their errors and the normals
// the linear-env probes decode to; and the photometric-stereo normals.
#pragma once

#include "diagnose/diagnosis.h"
#include "diagnose/probe_state.h"
#include "diagnose/stereo_fit.h"

namespace plumb::diagnose_detail {

// `bestRender`: the render of `ps` with switches `best`, before the output transform;
// `cap`: outputCap.
ProbeImages probeImages(const ProbeState &ps, const Image &bestRender, const Mistakes &best,
                        float cap);

// The stereo normals of the program (`test`) and the reference, on a w x h image.
ProbeImages stereoImages(const StereoNormals &test, const StereoNormals &reference, int w, int h);

}  // namespace plumb::diagnose_detail
