// The diagnosis's three continuous forms (docs/DIAGNOSIS.md "Diagnosis", step 3), each the
// best of its family under the error measure: exposure-scale (output = s x reference, s in
// closed form), output-gamma (output = reference^p, golden-section search) and
// effective-alpha (alpha = roughness^p in D, over a grid of p).
#pragma once

#include <string>
#include <vector>

#include "diagnose/hypothesis_scoring.h"
#include "diagnose/probe_state.h"

namespace plumb::diagnose_detail {

// Whether hypothesis `id` is one of the continuous forms (a finding only where no discrete
// entry explains as much).
bool isContinuousFit(const std::string &id);

// exposure-scale: the least-squares s of test ~ s ref over every probe's measured pixels,
// scored.
ScoredHypothesis fitExposure(const std::vector<ProbeState> &probes, float cap,
                             const ScoreFunction &score);

// output-gamma: p in [0.2, 3].
ScoredHypothesis fitOutputPower(const ScoreFunction &score);

// effective-alpha: alpha = r^p, p off the catalogue's discrete 1 and 4 (roughness-not-
// squared, roughness-squared-twice) and the reference's 2.
ScoredHypothesis fitAlphaPower(const ScoreFunction &score);

}  // namespace plumb::diagnose_detail
