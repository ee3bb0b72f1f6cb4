#include "diagnose/continuous_fits.h"

#include <algorithm>
#include <cmath>
#include <iterator>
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
    return id == "exposure-scale" || id == "output-gamma" || id == "effective-alpha" ||
           id == "lambert-scale" || id == "irradiance-scale" || id == "light-attenuation-exponent";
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

std::optional<ScoredHypothesis> fitCombination(
    const std::string &id, const std::vector<ScoredHypothesis> &scored, double errorBefore,
    const ScoreFunction &score,
    const std::function<bool(const Mistakes &best, const Mistakes &add)> &disjoint,
    const std::function<std::string(const Mistakes &)> &detail) {
    std::vector<const ScoredHypothesis *> subs;
    for (const ScoredHypothesis &h : scored)
        if (h.first.id == id && h.second.error < errorBefore) subs.push_back(&h);
    if (subs.size() < 2) return std::nullopt;
    std::stable_sort(subs.begin(), subs.end(), [](const auto *a, const auto *b) {
        return a->second.error < b->second.error;
    });
    ScoredHypothesis best = *subs[0];
    bool combined = false;
    for (size_t i = 1; i < subs.size(); ++i) {
        const Mistakes &add = subs[i]->first.m;
        if (!disjoint(best.first.m, add)) continue;
        Hypothesis h{id, "", merged(best.first.m, add), true};
        h.detail = detail(h.m);
        const HypothesisScore s = score(h);
        if (s.error < best.second.error) {
            best = {h, s};
            combined = true;
        }
    }
    if (!combined) return std::nullopt;
    return best;
}

std::optional<ScoredHypothesis> fitTextureBindings(const std::vector<ScoredHypothesis> &scored,
                                                   double errorBefore, const ScoreFunction &score) {
    const auto disjoint = [](const Mistakes &best, const Mistakes &add) {
        for (int r = 0; r < kTextureRoles; ++r)
            if (int(add.textureRead[r]) != r && int(best.textureRead[r]) != r) return false;
        return true;
    };
    return fitCombination("texture-units-swapped", scored, errorBefore, score, disjoint,
                          textureBindingsDetail);
}

std::optional<ScoredHypothesis> fitOrmChannels(const std::vector<ScoredHypothesis> &scored,
                                               double errorBefore, const ScoreFunction &score) {
    const auto disjoint = [](const Mistakes &best, const Mistakes &add) {
        for (int v = 0; v < kOrmValues; ++v) {
            const int ref = ormReferenceChannel(OrmValue(v));
            if (add.ormChannel[v] != ref && best.ormChannel[v] != ref) return false;
        }
        return true;
    };
    return fitCombination("orm-channels-swapped", scored, errorBefore, score, disjoint,
                          ormChannelsDetail);
}

LinearTerm onBase(const LinearTerm &t, const Mistakes &base) {
    LinearTerm o = t;
    o.at0 = merged(base, t.at0);
    o.at1 = merged(base, t.at1);
    o.make = [make = t.make, base](double v) {
        Hypothesis h = make(v);
        h.m = merged(base, h.m);
        return h;
    };
    return o;
}

std::optional<ScoredHypothesis> fitLinearTerm(const LinearTerm &t, std::vector<ProbeState> &probes,
                                              const RenderFunction &render,
                                              const ScoreFunction &score) {
    const std::optional<JointFit> f = fitLinearTermsJointly({t}, Mistakes(), probes, render);
    if (!f) return std::nullopt;
    const Hypothesis h = t.make(f->values[0]);
    return ScoredHypothesis{h, score(h)};
}

std::optional<JointFit> fitLinearTermsJointly(const std::vector<LinearTerm> &terms,
                                              const Mistakes &base, std::vector<ProbeState> &probes,
                                              const RenderFunction &render) {
    const size_t n = terms.size();
    if (n == 0) return std::nullopt;
    // Every constant at 0; then the k-th at 1 and the others at 0 (merged() keeps a value
    // that a later switch leaves at its default, so the k-th is never set to 0 there).
    Mistakes zero = base;
    for (const LinearTerm &t : terms) zero = merged(zero, t.at0);
    std::vector<Mistakes> ones(n, base);
    for (size_t k = 0; k < n; ++k) {
        for (size_t j = 0; j < n; ++j)
            if (j != k) ones[k] = merged(ones[k], terms[j].at0);
        ones[k] = merged(ones[k], terms[k].at1);
    }
    std::vector<double> a(n * n, 0.0), b(n, 0.0);
    std::vector<const Image *> hk(n);
    for (ProbeState &ps : probes) {
        const Image &h0 = render(ps, zero);
        bool changes = false;
        for (size_t k = 0; k < n; ++k) {
            hk[k] = &render(ps, ones[k]);
            changes = changes || hk[k] != &h0;
        }
        if (!changes) continue;
        for (size_t i = 0; i < ps.mask.on.size(); ++i) {
            if (!ps.mask.on[i]) continue;
            for (int c = 0; c < 3; ++c) {
                const size_t p = i * 3 + c;
                const double r = double(ps.test.pixels[p]) - h0.pixels[p];
                double d[8];
                for (size_t k = 0; k < n && k < 8; ++k)
                    d[k] = double(hk[k]->pixels[p]) - h0.pixels[p];
                for (size_t j = 0; j < n && j < 8; ++j) {
                    b[j] += r * d[j];
                    for (size_t k = 0; k < n && k < 8; ++k) a[j * n + k] += d[j] * d[k];
                }
            }
        }
    }
    // Gaussian elimination with partial pivoting; a pivot below 1e-12 of the largest diagonal
    // is a term that changes nothing the others do not.
    double scaleOf = 0;
    for (size_t k = 0; k < n; ++k) scaleOf = std::max(scaleOf, a[k * n + k]);
    if (!(scaleOf > 0)) return std::nullopt;
    std::vector<size_t> order(n);
    for (size_t k = 0; k < n; ++k) order[k] = k;
    for (size_t col = 0; col < n; ++col) {
        size_t pivot = col;
        for (size_t r = col + 1; r < n; ++r)
            if (std::abs(a[r * n + col]) > std::abs(a[pivot * n + col])) pivot = r;
        if (std::abs(a[pivot * n + col]) <= 1e-12 * scaleOf) return std::nullopt;
        if (pivot != col) {
            for (size_t k = 0; k < n; ++k) std::swap(a[pivot * n + k], a[col * n + k]);
            std::swap(b[pivot], b[col]);
        }
        for (size_t r = col + 1; r < n; ++r) {
            const double f = a[r * n + col] / a[col * n + col];
            for (size_t k = col; k < n; ++k) a[r * n + k] -= f * a[col * n + k];
            b[r] -= f * b[col];
        }
    }
    JointFit fit;
    fit.values.assign(n, 0.0);
    for (size_t r = n; r-- > 0;) {
        double v = b[r];
        for (size_t k = r + 1; k < n; ++k) v -= a[r * n + k] * fit.values[k];
        fit.values[r] = v / a[r * n + r];
        if (!std::isfinite(fit.values[r])) return std::nullopt;
    }
    fit.hypothesis = Hypothesis{terms[0].id, "", base, true};
    for (size_t k = 0; k < n; ++k)
        fit.hypothesis.m = merged(fit.hypothesis.m, terms[k].make(fit.values[k]).m);
    return fit;
}

ScoredHypothesis fitAttenuation(const ScoreFunction &score) {
    // Two ordered families: 1 / d^p, and LearnOpenGL "Light casters"' 1 / (1 + kl d + kq d^2)
    // for its ranges 7 to 3250, then 1 / (1 + d^2). Coarse first (every other power, every
    // third row), then the best coarse member's neighbours in its family.
    static const float kPowers[] = {0.5f, 1.f, 1.5f, 2.5f, 3.f, 4.f};
    static const float kTable[][2] = {{0.7f, 1.8f},      {0.35f, 0.44f},    {0.22f, 0.20f},
                                      {0.14f, 0.07f},    {0.09f, 0.032f},   {0.07f, 0.017f},
                                      {0.045f, 0.0075f}, {0.027f, 0.0028f}, {0.022f, 0.0019f},
                                      {0.014f, 0.0007f}, {0.007f, 0.0002f}, {0.0014f, 0.000007f},
                                      {0.f, 1.f}};
    const int powers = int(std::size(kPowers)), rows = int(std::size(kTable));
    auto member = [&](bool table, int i) {
        Hypothesis h{"light-attenuation-exponent", "", {}, true};
        std::ostringstream detail;
        if (table) {
            h.m.attenuationLinear = kTable[i][0];
            h.m.attenuationQuadratic = kTable[i][1];
            detail << "radiance = lightColor / (1 + " << kTable[i][0] << " d + " << kTable[i][1]
                   << " d^2) (LearnOpenGL's attenuation)";
        } else {
            h.m.attenuationPower = kPowers[i];
            detail << "radiance = lightColor / distance^" << kPowers[i];
        }
        h.detail = detail.str();
        return h;
    };
    ScoredHypothesis best;
    best.second.error = std::numeric_limits<double>::infinity();
    bool bestTable = false;
    int bestIndex = -1;
    std::vector<std::pair<bool, int>> tried;
    auto consider = [&](bool table, int i) {
        if (i < 0 || i >= (table ? rows : powers)) return;
        if (std::find(tried.begin(), tried.end(), std::make_pair(table, i)) != tried.end()) return;
        tried.push_back({table, i});
        const Hypothesis h = member(table, i);
        const HypothesisScore s = score(h);
        if (s.error < best.second.error) best = {h, s}, bestTable = table, bestIndex = i;
    };
    for (int i = 1; i < powers; i += 3) consider(false, i);  // 1, 3
    for (int i = 0; i < rows; i += 3) consider(true, i);     // 7, 32, 100, 600, 1 + d^2
    const bool table = bestTable;
    const int at = bestIndex;
    for (int d : {-2, -1, 1, 2})
        if (table || std::abs(d) == 1) consider(table, at + d);
    return best;
}

}  // namespace plumb::diagnose_detail
