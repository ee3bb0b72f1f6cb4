// The environment: radiance arriving from infinitely far away, L(dir) = intensity x the
// cube map's bilinear radiance (or a constant). Equirectangular sources are converted to a
// cube map once, at load (equirect.h), so both renderers see one cube map.
#pragma once

#include <glm/glm.hpp>
#include <memory>
#include <string>
#include <vector>

#include "env/cubemap.h"

namespace plumb {

struct Environment {
    enum class Kind { Cubemap, Equirect, Constant };
    Kind kind = Kind::Constant;
    glm::vec3 constant{1.f};                 // Kind::Constant
    std::shared_ptr<const Cubemap> cubemap;  // Kind::Cubemap and Kind::Equirect
    float intensity = 1.f;
    std::vector<std::string> sources;       // the files it came from
    bool sourceIsSrgb = false;              // LDR faces decoded from sRGB
    int sourceWidth = 0, sourceHeight = 0;  // of the source image(s) before resampling

    // Radiance arriving along -dir, i.e. seen when looking towards `dir` (level 0,
    // seamless bilinear), times intensity.
    glm::vec3 radiance(glm::vec3 dir) const {
        if (kind == Kind::Constant) return constant * intensity;
        return cubemap->sampleBilinear(dir, 0) * intensity;
    }
};

}  // namespace plumb
