// The diagnosis's fitted families (docs/DIAGNOSIS.md "Diagnosis", step 3), each the best of
// its family under the error measure: exposure-scale (output = s x reference, s in closed
// form), output-gamma (output = reference^p, golden-section search), effective-alpha
// (alpha = roughness^p in D, over a grid of p), the linear terms (a scale in closed form),
// the falloff (a grid), and the combinations of single switches (texture bindings, packed
// channels).
#pragma once

#include <functional>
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

// A family fitted as a combination of its single members (each one switch of the family on
// one slot), built greedily from the scored members with id `id` that each lower the error
// below `errorBefore`, best first, one per slot (`disjoint`: whether `add` changes only
// slots `best` leaves alone), each kept only if it lowers the error further. `detail` names
// the combination. Null when fewer than two members help or their combination explains no
// more than the best alone.
//   texture-units-swapped: a swap both ways is two substitutions, a cycle of three textures
//   three (fitTextureBindings); orm-channels-swapped: metallic and roughness swapped is
//   two channel reads (fitOrmChannels).
std::optional<ScoredHypothesis> fitCombination(
    const std::string &id, const std::vector<ScoredHypothesis> &scored, double errorBefore,
    const ScoreFunction &score,
    const std::function<bool(const Mistakes &best, const Mistakes &add)> &disjoint,
    const std::function<std::string(const Mistakes &)> &detail);
std::optional<ScoredHypothesis> fitTextureBindings(const std::vector<ScoredHypothesis> &scored,
                                                   double errorBefore, const ScoreFunction &score);
std::optional<ScoredHypothesis> fitOrmChannels(const std::vector<ScoredHypothesis> &scored,
                                               double errorBefore, const ScoreFunction &score);

// A render of a probe with switches `m` (the reference where `m` cannot change it).
using RenderFunction = std::function<const Image &(ProbeState &, const Mistakes &)>;

// A family the image is linear in, through one constant: the switches with the constant at 0
// (`at0`) and at 1 (`at1`), and `make(s)`, the hypothesis with the constant at s.
//   lambert-scale (the lights' diffuse x s), irradiance-scale (the diffuse IBL x s),
//   ambient-constant-term (c albedo ao, or c where ambientStrength belongs),
//   light-color-ignored (E = s (1, 1, 1) falloff; `with` light-attenuation-missing when the
//   falloff is fitted away with it).
struct LinearTerm {
    std::string id, with;
    Mistakes at0, at1;
    std::function<Hypothesis(double)> make;
};

// `t` on top of the switches `base` (the bugs found before): at0, at1 and make's switches
// merged onto it.
LinearTerm onBase(const LinearTerm &t, const Mistakes &base);

// `t` fitted in closed form: with h0 the render at `at0` and h1 at `at1`, the s of least
// squares
//     test ~ h0 + s (h1 - h0)
// over every probe's measured pixels (linear values, before the output encoding), then
// `make(s)` scored. Null when the term changes no measured pixel.
std::optional<ScoredHypothesis> fitLinearTerm(const LinearTerm &t, std::vector<ProbeState> &probes,
                                              const RenderFunction &render,
                                              const ScoreFunction &score);

// Several terms fitted together on `base` (the image is linear in all their constants at
// once): with h0 the render with every constant at 0 and h_k with the k-th at 1, the s of
// least squares test ~ h0 + sum_k s_k (h_k - h0), the normal equations solved by Gaussian
// elimination. The hypothesis carries base with every term at its s_k. Null when the
// system is singular (two terms that change the same pixels alike).
struct JointFit {
    Hypothesis hypothesis;
    std::vector<double> values;  // s_k, in the order of `terms`
};
std::optional<JointFit> fitLinearTermsJointly(const std::vector<LinearTerm> &terms,
                                              const Mistakes &base, std::vector<ProbeState> &probes,
                                              const RenderFunction &render);

// light-attenuation-exponent: the falloff 1 / d^p over a grid of p (0 is
// light-attenuation-missing, 2 the reference), and LearnOpenGL's 1 / (1 + kl d + kq d^2)
// over the rows of its table ("Light casters", after the Ogre3D wiki).
ScoredHypothesis fitAttenuation(const ScoreFunction &score);

}  // namespace plumb::diagnose_detail
