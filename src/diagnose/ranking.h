// The diagnosis's ranking (docs/DIAGNOSIS.md "Diagnosis", steps 3 and 4): which scored
// hypotheses are candidates, the exact re-scoring of those the report can show, and the
// ranking the report lists.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "diagnose/hypothesis_scoring.h"

namespace plumb::diagnose_detail {

// How many singles and pairs the ranking shows (each re-scored exactly).
inline constexpr size_t kRankingShown = 8, kPairsShown = 3;

using HypothesisPair = std::pair<Hypothesis, Hypothesis>;
using ScoredPair = std::pair<HypothesisPair, HypothesisScore>;

// Both switch sets of a pair as one hypothesis, "a + b".
Hypothesis combined(const Hypothesis &a, const Hypothesis &b);

// `scored` (sorted, best first) less the continuous fits that a discrete entry explains
// as well (to 0.7 of its error, or within `margin`), one entry per id.
std::vector<ScoredHypothesis> candidatesOf(const std::vector<ScoredHypothesis> &scored,
                                           double errorBefore, double margin);

// The cache ranks; what is reported is shaded afresh (a cached half float must never
// change a figure, docs/VERDICTS.md): every entry of `list` (sorted, best first) that the
// cached order could have put among the first n (within the half floats' precision of the
// n-th) is re-scored with `scoreExact(hypothesisOf(entry))`; entries that change nothing
// against `errorBefore` are left out; ties are broken by id, so the list does not depend
// on the cache.
template <class Entry, class HypothesisOf>
void rescoreExactly(std::vector<Entry> &list, size_t n, HypothesisOf hypothesisOf,
                    const ScoreFunction &scoreExact, double errorBefore) {
    if (list.empty()) return;
    const double cut = list[std::min(n, list.size()) - 1].second.error * 1.01 + 1e-4;
    size_t m = 0;
    while (m < list.size() && (m < n || list[m].second.error <= cut)) ++m;
    list.resize(m);
    for (auto &entry : list) {
        const std::string id = entry.second.id, detail = entry.second.detail;
        entry.second = scoreExact(hypothesisOf(entry));
        entry.second.id = id;
        entry.second.detail = detail;
    }
    list.erase(std::remove_if(list.begin(), list.end(),
                              [&](const auto &e) {
                                  return std::abs(e.second.error - errorBefore) <=
                                         1e-6 * errorBefore;
                              }),
               list.end());
    std::stable_sort(list.begin(), list.end(), [](const auto &a, const auto &b) {
        if (a.second.error != b.second.error) return a.second.error < b.second.error;
        if (a.second.id != b.second.id) return a.second.id < b.second.id;
        return a.second.detail < b.second.detail;
    });
}

// The best kRankingShown candidates and kPairsShown pairs, best first.
std::vector<HypothesisScore> rankingOf(const std::vector<ScoredHypothesis> &candidates,
                                       const std::vector<ScoredPair> &pairs);

}  // namespace plumb::diagnose_detail
