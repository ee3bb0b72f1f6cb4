#include "diagnose/hypothesis_scoring.h"

#include <algorithm>
#include <cmath>

namespace plumb::diagnose_detail {

float outputCap(OutputEncoding e) {
    return e == OutputEncoding::Linear ? std::numeric_limits<float>::infinity()
                                       : decodeOutput(e, 1.f);
}

double relativeError(const Image &test, const Image &hyp, const ProbeMask &mask, const Mistakes &m,
                     float cap) {
    double num = 0, den = 0;
    for (size_t i = 0; i < mask.on.size(); ++i) {
        if (!mask.on[i]) continue;
        const float *p = &hyp.pixels[i * 3];
        const glm::vec3 h = outputView({p[0], p[1], p[2]}, m, cap);
        for (int c = 0; c < 3; ++c) {
            const double t = test.pixels[i * 3 + c];
            num += std::abs(t - double(h[c]));
            den += std::abs(double(h[c]));
        }
    }
    return den > 0 ? num / den : (num > 0 ? 1.0 : 0.0);
}

Image withOutput(const Image &ref, const Mistakes &m, float cap) {
    Image out = ref;
    for (size_t i = 0; i < out.pixels.size(); i += 3) {
        float *p = &out.pixels[i];
        const glm::vec3 c = outputView({p[0], p[1], p[2]}, m, cap);
        p[0] = c.x;
        p[1] = c.y;
        p[2] = c.z;
    }
    return out;
}

HypothesisScore scoreHypothesis(const Hypothesis &h, std::vector<ProbeState> &probes,
                                HypothesisRenderer &renders, float cap, bool exact) {
    HypothesisScore s{h.id, h.detail, 0, 0, {}};
    int stereo = 0;
    for (const ProbeState &ps : probes) stereo += ps.probe.stereo ? 1 : 0;
    double weights = 0;
    for (ProbeState &ps : probes) {
        const Image &base = h.rerender && mayChange(h.m, ps.probe.scene)
                                ? renders.render(ps, h.m, exact)
                                : ps.reference;
        const double e = relativeError(ps.test, base, ps.mask, h.m, cap);
        const double w = ps.probe.stereo ? 1.0 / stereo : 1.0;
        s.perProbe.push_back(e);
        s.error += w * e;
        s.worst = std::max(s.worst, e);
        weights += w;
    }
    if (weights > 0) s.error /= weights;
    return s;
}

}  // namespace plumb::diagnose_detail
