#include "diagnose/diagnosis_images.h"

#include "diagnose/hypothesis_scoring.h"

namespace plumb::diagnose_detail {

ProbeImages probeImages(const ProbeState &ps, const Image &bestRender, const Mistakes &best,
                        float cap) {
    ProbeImages pi;
    pi.name = ps.probe.name;
    pi.description = ps.probe.description;
    pi.test = ps.test;
    pi.reference = withOutput(ps.reference, Mistakes{}, cap);
    pi.best = withOutput(bestRender, best, cap);
    pi.errorBefore = relativeError(ps.test, pi.reference, ps.mask);
    pi.errorAfter = relativeError(ps.test, pi.best, ps.mask);
    if (ps.probe.decodesNormals) {
        pi.normalTest = Image(ps.test.width, ps.test.height, 3);
        pi.normalReference = Image(ps.test.width, ps.test.height, 3);
        for (size_t i = 0; i < ps.mask.on.size(); ++i) {
            if (!ps.mask.on[i]) continue;
            auto decode = [&](const Image &img, Image &out) {
                const glm::vec3 n = decodeLinearEnvNormal(
                    {img.pixels[i * 3], img.pixels[i * 3 + 1], img.pixels[i * 3 + 2]});
                for (int c = 0; c < 3; ++c) out.pixels[i * 3 + c] = 0.5f + 0.5f * n[c];
            };
            decode(ps.test, pi.normalTest);
            decode(pi.reference, pi.normalReference);
        }
    }
    for (Image *img : {&pi.test, &pi.reference, &pi.best})  // the background: not measured
        for (size_t i = 0; i < ps.mask.on.size(); ++i)
            if (!ps.mask.on[i] && i * 3 + 2 < img->pixels.size())
                for (int c = 0; c < 3; ++c) img->pixels[i * 3 + c] = 0.f;
    pi.showImages = !ps.probe.stereo;
    return pi;
}

ProbeImages stereoImages(const StereoNormals &test, const StereoNormals &reference) {
    ProbeImages pi;
    pi.name = "stereo";
    pi.description =
        "shading normals recovered by photometric stereo from the six "
        "stereo probes (RGB = 0.5 + 0.5 n)";
    pi.normalTest = stereoNormalsImage(test);
    pi.normalReference = stereoNormalsImage(reference);
    pi.summaryOnly = true;
    return pi;
}

}  // namespace plumb::diagnose_detail
