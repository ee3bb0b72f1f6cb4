#include "diagnose/evidence.h"

#include <cmath>
#include <sstream>

namespace plumb::diagnose_detail {

std::string percent(double e) {
    std::ostringstream s;
    s.precision(e < 0.01 ? 2 : 3);
    s << e * 100 << "%";
    return s.str();
}

std::string evidence(const Hypothesis &h, const HypothesisScore &s, const HypothesisScore &baseline,
                     const std::vector<ProbeState> &probes) {
    std::ostringstream e;
    const MistakeInfo *info = findMistake(h.id);
    if (info) e << "The program behaves as if it does: " << info->wrong << ". ";
    if (!h.detail.empty()) e << "Variant: " << h.detail << ". ";
    e << "Error by probe, before -> after:";
    for (size_t i = 0; i < probes.size(); ++i)
        e << (i ? "," : "") << " " << probes[i].probe.name << " " << percent(baseline.perProbe[i])
          << " -> " << percent(s.perProbe[i]);
    e << ".";
    if (info) e << " Reference: " << info->right << ".";
    return e.str();
}

std::string whereErrorLives(const ProbeState &ps, const Image &hyp,
                            const std::vector<SubSample> &subs, int k, double budget) {
    const size_t kk = size_t(k) * k;
    struct Bin {
        double err = 0, val = 0;
        size_t n = 0;
    };
    Bin grazing, facing, rough, smooth, metal, dielectric;
    for (size_t i = 0; i < ps.mask.on.size(); ++i) {
        if (!ps.mask.on[i] || ps.refPoints.empty()) continue;
        const ShadingPoint &sp = ps.refPoints[i * kk];
        const float NoV = glm::dot(sp.n, -subs[ps.fullPixel[i] * kk].dir);
        double err = 0, val = 0;
        for (int c = 0; c < 3; ++c) {
            err += std::abs(ps.test.pixels[i * 3 + c] - hyp.pixels[i * 3 + c]);
            val += std::abs(hyp.pixels[i * 3 + c]);
        }
        auto add = [&](Bin &b) { b.err += err, b.val += val, ++b.n; };
        add(NoV < 0.3f ? grazing : facing);
        add(sp.perceptualRoughness >= 0.5f ? rough : smooth);
        add(sp.metallic >= 0.5f ? metal : dielectric);
    }
    auto rel = [](const Bin &b) { return b.val > 0 ? b.err / b.val : 0.0; };
    std::vector<std::string> parts;
    auto compare = [&](const Bin &a, const Bin &b, const char *aName, const char *bName) {
        if (a.n < 16 || b.n < 16) return;
        const double ra = rel(a), rb = rel(b);
        if (ra > 2 * rb && ra > budget)
            parts.push_back(std::string(aName) + " (" + percent(ra) + " against " + percent(rb) +
                            " " + bName + ")");
        else if (rb > 2 * ra && rb > budget)
            parts.push_back(std::string(bName) + " (" + percent(rb) + " against " + percent(ra) +
                            " " + aName + ")");
    };
    compare(grazing, facing, "towards grazing angles, n.v < 0.3", "facing the camera");
    compare(rough, smooth, "on rough surfaces, roughness >= 0.5", "on smooth ones");
    compare(metal, dielectric, "on metals", "on dielectrics");
    if (parts.empty()) return "";
    std::string s = "On the scene, the error lives ";
    for (size_t i = 0; i < parts.size(); ++i) s += (i ? "; and " : "") + parts[i];
    return s + ".";
}

Finding makeFinding(const Hypothesis &h, const HypothesisScore &s, double before,
                    const std::string &evidence, const HypothesisScore &baseline,
                    const std::vector<ProbeState> &probes) {
    Finding f;
    // A probe counts as made worse past float noise: 1% of its error and 1e-5 absolute.
    for (size_t i = 0; i < s.perProbe.size() && i < baseline.perProbe.size(); ++i)
        if (s.perProbe[i] > baseline.perProbe[i] * 1.01 + 1e-5)
            f.worsens.push_back(probes[i].probe.name);
    f.id = h.id;
    f.detail = h.detail;
    f.mistakes = h.m;
    f.errorBefore = before;
    f.errorAfter = s.error;
    f.evidence = evidence;
    const MistakeInfo *info = findMistake(h.id);
    f.stage = info ? mistakeStageName(info->stage) : "";
    return f;
}

Finding emissionFinding(const HypothesisScore &withEmission, const HypothesisScore &baseline) {
    Finding f;
    f.id = mistakeInfo(MistakeId::EmissiveMissing).name;
    f.stage = mistakeStageName(MistakeStage::Brdf);
    f.errorBefore = withEmission.error;
    f.errorAfter = baseline.error;
    f.evidence =
        "The scene has emissive materials, but the program reads neither "
        "emissiveFactor nor emissiveTexture: against the reference with emission the "
        "error is " +
        percent(withEmission.error) + ", without it " + percent(baseline.error) +
        ". Reference: " + mistakeInfo(MistakeId::EmissiveMissing).right + ".";
    return f;
}

}  // namespace plumb::diagnose_detail
