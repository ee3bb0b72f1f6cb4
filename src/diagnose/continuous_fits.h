// The diagnosis's three continuous forms (docs/DIAGNOSIS.md "Diagnosis", step 3), each the
// best of its family under the error measure: exposure-scale (output = s x reference, s in
// closed form), output-gamma (output = reference^p, golden-section search) and
// effective-alpha (alpha = roughness^p in D, over a grid of p).
#pragma once

#include <optional>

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

// texture-units-swapped as a family: the role -> texture assignment that explains the most,
// built greedily from the scored single substitutions (role r reads texture t) that each
// lower the error below `errorBefore`, best first, one per role, each kept only if it lowers
// the error further (a swap both ways is two substitutions, a cycle of three textures three).
// Null when fewer than two substitutions help or their combination explains no more than
// the best alone.
std::optional<ScoredHypothesis> fitTextureBindings(const std::vector<ScoredHypothesis> &scored,
                                                   double errorBefore, const ScoreFunction &score);

}  // namespace plumb::diagnose_detail
