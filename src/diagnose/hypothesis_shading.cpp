#include "diagnose/hypothesis_shading.h"

#include <cmath>

#include "image/color.h"
#include "raster/raster_renderer.h"

namespace plumb {

using M = MistakeId;

glm::vec3 shadeHypothesis(ShadingModel model, const FrameInputs &frame, const ShadingPoint &sp,
                          glm::vec3 v, const Mistakes &m) {
    return shadeProgram(model, frame, sp, v, m);
}

const char *hypothesisBuildStamp() {
    return __DATE__ " " __TIME__;
}

bool hasOutputMistakes(const Mistakes &m) {
    return m[M::DoubleGamma] || m[M::Gamma22VsSrgb] || m[M::TonemapNotDisabled] ||
           m.exposure != 1.f || m.outputPower != 1.f;
}

glm::vec3 applyOutputMistakes(glm::vec3 c, const Mistakes &m) {
    if (!hasOutputMistakes(m)) return c;
    const float g = 1.f / 2.2f;
    for (int i = 0; i < 3; ++i) {
        float x = c[i];
        if (m[M::TonemapNotDisabled]) x = x / (1.f + x);
        if (m[M::DoubleGamma] && m.doubleGammaAfter) {
            const OutputEncoding e = OutputEncoding(m.doubleGammaAfter);
            x = decodeOutput(e, std::pow(encodeOutput(e, x), g));
        } else if (m[M::DoubleGamma]) {
            x = std::pow(std::max(x, 0.f), g);
        }
        if (m[M::Gamma22VsSrgb]) x = srgbToLinear(std::pow(std::max(x, 0.f), g));
        x *= m.exposure;
        if (m.outputPower != 1.f) x = std::pow(std::max(x, 0.f), m.outputPower);
        c[i] = x;
    }
    return c;
}

}  // namespace plumb
