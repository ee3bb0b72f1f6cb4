// The diagnosis's error measure (docs/DIAGNOSIS.md "Diagnosis", "Error measure"): the
// relative L1 error of the program's image against a hypothesis render seen through the
// program's output (its output mistakes, then the display encoding's clamp), over the
// measured pixels, and its mean over the probes.
#pragma once

#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include "diagnose/diagnosis.h"
#include "diagnose/hypotheses.h"
#include "diagnose/hypothesis_renders.h"
#include "diagnose/probe_state.h"

namespace plumb::diagnose_detail {

using ScoredHypothesis = std::pair<Hypothesis, HypothesisScore>;
using ScoreFunction = std::function<HypothesisScore(const Hypothesis &)>;

// The program's view of a linear colour after a display encoding's clamp (the harness
// clamps display values to [0, 1] before decoding them).
float outputCap(OutputEncoding e);

// Relative L1 error of `test` against outputView(`hyp`) over the mask (RGB).
double relativeError(const Image &test, const Image &hyp, const ProbeMask &mask,
                     const Mistakes &m = {}, float cap = std::numeric_limits<float>::infinity());

// `ref` through outputView, every pixel.
Image withOutput(const Image &ref, const Mistakes &m, float cap);

// The error of `h`: the weighted mean of the probes' errors, the stereo probes counting
// as one probe together (they are one experiment), and the worst probe's error. `exact`:
// shaded renders only (HypothesisRenderer::render).
HypothesisScore scoreHypothesis(const Hypothesis &h, std::vector<ProbeState> &probes,
                                HypothesisRenderer &renders, float cap, bool exact);

}  // namespace plumb::diagnose_detail
