#include "diagnose/ranking.h"

#include "diagnose/continuous_fits.h"

namespace plumb::diagnose_detail {

Hypothesis combined(const Hypothesis &a, const Hypothesis &b) {
    return Hypothesis{a.id + " + " + b.id, "", merged(a.m, b.m), a.rerender || b.rerender};
}

// A continuous fit is a finding only where no discrete entry already explains as much
// (alpha = r^1 is roughness-not-squared; output^(1/2.2) is double-gamma; the Lambert lobe
// x pi is diffuse-missing-inv-pi): it must leave less than 0.7 of the best discrete entry's
// error, and by more than `margin` (both at float noise, the named entry stays).
std::vector<ScoredHypothesis> candidatesOf(const std::vector<ScoredHypothesis> &scored,
                                           double errorBefore, double margin) {
    double bestDiscrete = errorBefore;
    for (const auto &hs : scored)
        if (!isContinuousFit(hs.first.id)) bestDiscrete = std::min(bestDiscrete, hs.second.error);
    std::vector<ScoredHypothesis> candidates;
    std::vector<std::string> seen;
    for (const auto &hs : scored) {
        if (isContinuousFit(hs.first.id) &&
            (hs.second.error > 0.7 * bestDiscrete || bestDiscrete - hs.second.error <= margin))
            continue;
        if (std::find(seen.begin(), seen.end(), hs.first.id) != seen.end()) continue;
        seen.push_back(hs.first.id);
        candidates.push_back(hs);
    }
    return candidates;
}

std::vector<HypothesisScore> rankingOf(const std::vector<ScoredHypothesis> &candidates,
                                       const std::vector<ScoredPair> &pairs) {
    std::vector<HypothesisScore> ranking;
    for (size_t i = 0; i < std::min(kRankingShown, candidates.size()); ++i)
        ranking.push_back(candidates[i].second);
    for (size_t i = 0; i < std::min(kPairsShown, pairs.size()); ++i) {
        HypothesisScore s = pairs[i].second;
        s.id = pairs[i].first.first.id + " + " + pairs[i].first.second.id;
        ranking.push_back(s);
    }
    std::stable_sort(ranking.begin(), ranking.end(),
                     [](const auto &a, const auto &b) { return a.error < b.error; });
    return ranking;
}

}  // namespace plumb::diagnose_detail
