// The disk cache of hypothesis renders (docs/DIAGNOSIS.md "Diagnosis", step 4: they depend on the
// scene, the probe and the hypothesis, not on the user's program). One file per render,
// ~/.cache/plumb/diagnose/<key>.bin: a header line, then RGB as 16-bit floats of
// sign(x) |x|^(1/2.2) (about 1e-3 relative precision over 18 decades;
// hypothesis_cache.cpp). Keys hash the scene's content (meshes, materials, textures,
// environment, lights, camera, profile), the image size, sub-samples, model, inputs,
// probe and hypothesis; a file whose header does not match its key is recomputed.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "image/image.h"
#include "scene/scene.h"

namespace plumb {

// A 64-bit FNV-1a hash of everything in `scene` that shading reads.
uint64_t hashSceneContent(const Scene &scene);

class HypothesisCache {
  public:
    // dir "" = defaultIblCacheDir()/diagnose ($PLUMB_CACHE_DIR, else $XDG_CACHE_HOME/plumb,
    // else ~/.cache/plumb); disabled caches load nothing and store nothing.
    HypothesisCache(bool enabled, const std::string &dir);
    // Half: renders that only rank hypotheses (the figures reported are re-shaded).
    // Exact: float32, for data that enters a reported figure (a table a hypothesis reads):
    // a cached value must never change a figure (docs/VERDICTS.md).
    enum class Stored { Half, Exact };
    std::optional<Image> load(const std::string &key, int width, int height,
                              Stored stored = Stored::Half) const;
    // Failures are silent.
    void store(const std::string &key, const Image &rgb, Stored stored = Stored::Half) const;

  private:
    std::string path(const std::string &key) const;
    bool enabled_;
    std::string dir_;
};

}  // namespace plumb
