// Renders for tests, set up as src/cli/render.cpp does (Scene -> Camera -> EmbreeScene ->
// EnvSampler / IblTables -> integrator), and the film helpers failing tests use.
#pragma once

#include <memory>
#include <string>

#include "accel/embree_scene.h"
#include "env/env_sampling.h"
#include "image/image_io.h"
#include "integrators/integrator.h"
#include "test_util.h"

namespace plumb::test {

// Renders `scene` with `integrator` (quietly). `tables` are passed to integrators that
// read them; the environment sampler is built when the integrator asks for one.
inline Film renderFilm(const Scene &scene, const std::string &integrator, RenderOptions o,
                       RenderStats *stats = nullptr, const IblTables *tables = nullptr) {
    o.quiet = true;
    const std::unique_ptr<Integrator> in = makeIntegrator(integrator, o);
    EXPECT_TRUE(in) << "no integrator " << integrator;
    const Camera camera(scene.camera, scene.width, scene.height, scene.worldBounds());
    const EmbreeScene accel(scene);
    std::unique_ptr<EnvSampler> envSampler;
    if (in->needsEnvSampler()) envSampler = std::make_unique<EnvSampler>(scene.environment);
    const RenderContext ctx{scene, camera, accel, envSampler.get(), tables};
    RenderStats s;
    Film film = in->render(ctx, o, s);
    if (stats) *stats = s;
    return film;
}

// The film's layer `name` ("" for beauty); a test failure (and a black image) without it.
inline const Image &filmLayer(const Film &film, const std::string &name) {
    for (const ExrLayer &l : film.layers())
        if (l.name == name) return l.image;
    ADD_FAILURE() << "the film has no layer '" << name << "'";
    static const Image none(film.width(), film.height(), 4, 0.f);
    return none;
}

// Writes the film as test-output/<folder>/<name>.exr and returns the path, for failure
// messages.
inline std::string dumpFilm(const Film &film, const std::string &folder, const std::string &name) {
    const std::string path = outputDir(folder) + "/" + name + ".exr";
    writeExr(path, film.layers());
    return path;
}

}  // namespace plumb::test
