#include "diagnose/continuous_fits.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "diagnose/hypotheses.h"

namespace plumb::diagnose_detail {

namespace {

// alpha = r^p candidates for effective-alpha (p = 2 is the reference; 1 and 4 are the
// catalogue's discrete entries, scored separately).
const float kAlphaPowers[] = {0.5f, 0.75f, 1.25f, 1.5f, 1.75f, 2.5f, 3.f, 5.f};

double exposureScale(const std::vector<ProbeState> &probes, float cap) {
    double tr = 0, rr = 0;
    for (const ProbeState &ps : probes)
        for (size_t i = 0; i < ps.mask.on.size(); ++i) {
            if (!ps.mask.on[i]) continue;
            for (int c = 0; c < 3; ++c) {
                const double r = std::min(ps.reference.pixels[i * 3 + c], cap);
                tr += ps.test.pixels[i * 3 + c] * r;
                rr += r * r;
            }
        }
    return rr > 0 ? tr / rr : 1.0;
}

}  // namespace

bool isContinuousFit(const std::string &id) {
    return id == "exposure-scale" || id == "output-gamma" || id == "effective-alpha";
}

ScoredHypothesis fitExposure(const std::vector<ProbeState> &probes, float cap,
                             const ScoreFunction &score) {
    Hypothesis h{"exposure-scale", "", {}, false};
    h.m.exposure = float(exposureScale(probes, cap));
    std::ostringstream detail;
    detail.precision(3);
    detail << "output = " << h.m.exposure << " x reference";
    h.detail = detail.str();
    return {h, score(h)};
}

ScoredHypothesis fitOutputPower(const ScoreFunction &score) {
    auto at = [&](double p) {
        Hypothesis h{"output-gamma", "", {}, false};
        h.m.outputPower = float(p);
        return std::make_pair(h, score(h));
    };
    double a = 0.2, b = 3.0;
    const double g = (std::sqrt(5.0) - 1) / 2;
    double c = b - g * (b - a), e = a + g * (b - a);
    auto fc = at(c), fe = at(e);
    for (int i = 0; i < 24; ++i) {
        if (fc.second.error < fe.second.error) {
            b = e, e = c, fe = fc, c = b - g * (b - a), fc = at(c);
        } else {
            a = c, c = e, fc = fe, e = a + g * (b - a), fe = at(e);
        }
    }
    auto best = fc.second.error < fe.second.error ? fc : fe;
    std::ostringstream detail;
    detail.precision(3);
    detail << "output = reference^" << best.first.m.outputPower;
    best.first.detail = detail.str();
    return best;
}

ScoredHypothesis fitAlphaPower(const ScoreFunction &score) {
    ScoredHypothesis best;
    best.second.error = std::numeric_limits<double>::infinity();
    for (float p : kAlphaPowers) {
        Hypothesis h{"effective-alpha", "", {}, true};
        h.m.alphaPower = p;
        std::ostringstream detail;
        detail << "alpha = roughness^" << p << " in D";
        h.detail = detail.str();
        HypothesisScore s = score(h);
        if (s.error < best.second.error) best = {h, s};
    }
    return best;
}

std::optional<ScoredHypothesis> fitTextureBindings(const std::vector<ScoredHypothesis> &scored,
                                                   double errorBefore, const ScoreFunction &score) {
    std::vector<const ScoredHypothesis *> subs;
    for (const ScoredHypothesis &h : scored)
        if (h.first.id == "texture-units-swapped" && h.second.error < errorBefore)
            subs.push_back(&h);
    if (subs.size() < 2) return std::nullopt;
    std::stable_sort(subs.begin(), subs.end(), [](const auto *a, const auto *b) {
        return a->second.error < b->second.error;
    });
    ScoredHypothesis best = *subs[0];
    bool combined = false;
    for (size_t i = 1; i < subs.size(); ++i) {
        const Mistakes &add = subs[i]->first.m;
        bool freeRole = true;  // its role is not rebound yet
        for (int r = 0; r < kTextureRoles; ++r)
            if (int(add.textureRead[r]) != r && int(best.first.m.textureRead[r]) != r)
                freeRole = false;
        if (!freeRole) continue;
        Hypothesis h{"texture-units-swapped", "", merged(best.first.m, add), true};
        h.detail = textureBindingsDetail(h.m);
        const HypothesisScore s = score(h);
        if (s.error < best.second.error) {
            best = {h, s};
            combined = true;
        }
    }
    if (!combined) return std::nullopt;
    return best;
}

}  // namespace plumb::diagnose_detail
