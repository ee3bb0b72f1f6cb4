// The findings of the diagnosis in words (docs/DIAGNOSIS.md "Diagnosis", step 4): what a
// hypothesis changes on each probe, where the error lives on the scene, and the finding
// records built from the scores.
#pragma once

#include <string>
#include <vector>

#include "diagnose/diagnosis.h"
#include "diagnose/hypotheses.h"
#include "diagnose/probe_state.h"

namespace plumb::diagnose_detail {

// "1.23%" (two significant digits under 1%, three above).
std::string percent(double e);

// The catalogue's words for `h` and its error by probe, `baseline` (the reference) -> `s`.
std::string evidence(const Hypothesis &h, const HypothesisScore &s, const HypothesisScore &baseline,
                     const std::vector<ProbeState> &probes);

// Where the error of `hyp` against the program lives on probe `ps` (its reference shading
// points built), in plain words: grazing versus facing pixels, rough versus smooth, metal
// versus dielectric; "" when nowhere stands out past `budget`.
std::string whereErrorLives(const ProbeState &ps, const Image &hyp,
                            const std::vector<SubSample> &subs, int k, double budget);

// The finding of `h` scored `s`, against the error `before` and the reference's score
// `baseline` (the probes it makes worse).
Finding makeFinding(const Hypothesis &h, const HypothesisScore &s, double before,
                    const std::string &evidence, const HypothesisScore &baseline,
                    const std::vector<ProbeState> &probes);

// emissive-missing for a program that reads no emission input: `withEmission` against the
// reference with emission, `baseline` without.
Finding emissionFinding(const HypothesisScore &withEmission, const HypothesisScore &baseline);

}  // namespace plumb::diagnose_detail
