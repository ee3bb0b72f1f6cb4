// The hypothesis renders (docs/DIAGNOSIS.md "Diagnosis", step 3): the reference with a set
// of catalogue switches on, re-shading one buffer of camera hits per probe; from memory,
// else from the disk cache (hypothesis_cache.h), else shaded. Every call the diagnosis
// makes into the hypothesis shading (hypothesis_shading.h: the kernels with a run-time Mistakes) is
// in this file's .cpp, so a change of that interface is one edit here.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "diagnose/hypothesis_cache.h"
#include "diagnose/probe_state.h"
#include "integrators/integrator.h"

namespace plumb::diagnose_detail {

class HypothesisRenderer {
  public:
    // Traces the camera's k x k sub-samples per pixel once (every probe has the user's
    // geometry and camera) and gets the tables the switches read. `options`: the
    // reference's model and inputs.
    HypothesisRenderer(const Scene &scene, const Camera &camera, const EmbreeScene &accel,
                       const RenderOptions &options, int k, HypothesisCache cache);

    const std::vector<SubSample> &subsamples() const { return subs_; }
    // The render of `ps` with switches `m`. `exact` asks for a shaded one (the reference,
    // the findings' figures and images, the stereo fit): cached values would put their
    // ~1e-3 quantisation into a figure that is otherwise ~1e-6.
    const Image &render(ProbeState &ps, const Mistakes &m, bool exact = false);
    // Builds ps.refPoints, the reference's shading points, unless built.
    void buildReferencePoints(ProbeState &ps) const;
    // emissive-missing: shade emission although the program reads none, to measure what
    // is missing.
    void setWithEmission(bool on) { withEmission_ = on; }
    int cachedRenders() const { return cached_; }
    int computedRenders() const { return computed_; }
    // Renders that needed no shading: their shading points were the reference's.
    int unchangedRenders() const { return unchanged_; }

  private:
    void traceSubsamples();
    void prepareLutKDirect();
    // The render of `ps` with `m`; none where it is the reference's exactly (shadeAll's
    // comment says when that is known without shading).
    std::optional<Image> shadeAll(ProbeState &ps, const Mistakes &m);

    const Scene &scene_;
    const Camera &camera_;
    const EmbreeScene &accel_;
    RenderOptions options_;
    HypothesisCache cache_;
    int w_, h_, k_;
    std::vector<SubSample> subs_;
    std::string keyBase_;  // the cache key's part common to every render
    Image lutKDirect_;
    bool withEmission_ = false;
    std::vector<ShadingPoint> points_;  // a remade render's shading points (reused)
    int cached_ = 0, computed_ = 0, unchanged_ = 0;
};

// A reference colour as the program with output mistakes `m` writes it, after the clamp
// at `cap` (outputCap).
glm::vec3 outputView(glm::vec3 c, const Mistakes &m, float cap);

}  // namespace plumb::diagnose_detail
