// `path`: unidirectional path tracing, the ground truth of plumb (Kajiya 1986; the
// structure of pbrt-v4's PathIntegrator): next-event estimation of punctual lights and of
// the environment, multiple importance sampling (power heuristic, Veach 1997 ch. 9) between
// environment and BRDF sampling, Russian roulette after three bounces, `maxDepth` bounces.
// Light kinds: learnopengl's k_Direct for punctual lights only; the environment and every
// indirect bounce use k_IBL (brdf.h LightKind), whichever strategy found the direction.
// Occlusion textures are not applied: the path tracer computes occlusion itself.
#pragma once

#include "integrators/integrator.h"

namespace plumb {

class PathIntegrator : public Integrator {
  public:
    explicit PathIntegrator(const RenderOptions &o) : spp_(o.spp), maxDepth_(o.maxDepth) {}
    std::string toString() const override;
    bool needsEnvSampler() const override { return true; }
    Film render(const RenderContext &ctx, const RenderOptions &options,
                RenderStats &stats) const override;

    // The radiance along one camera ray (exposed for tests); `hitGeometry` tells whether
    // the camera ray hit a surface.
    // `frame`: frameInputs(ctx, all inputs), made once per render (its lights).
    glm::vec3 Li(const RenderContext &ctx, const FrameInputs &frame, const Ray &ray, class Rng &rng,
                 bool &hitGeometry) const;

  private:
    int spp_, maxDepth_;
};

// Veach 1997, eq. 9.13 (beta = 2): the weight of a sample from a strategy of density fPdf
// combined with one of density gPdf.
inline float powerHeuristic(float fPdf, float gPdf) {
    const float f = fPdf * fPdf, g = gPdf * gPdf;
    return f + g > 0.f ? f / (f + g) : 0.f;
}

}  // namespace plumb
