// The half vector of a light and a view direction. C++ twin of half_vector.glsl (same
// name, arguments and doc line; keep the two side by side when editing either).
#pragma once

#include <glm/glm.hpp>

namespace plumb {

// h = (v + l) / |v + l| (Walter et al. 2007, eq. 13, for reflection), v and l unit and
// pointing away from the surface; `fallback` (the shading normal) where v + l vanishes
// (l = -v: then NoL or NoV is 0 after clamping, so the term it enters is 0 anyway, and no
// NaN leaves here). Written as a division by the square root, not normalize(), so that
// both languages round alike.
inline glm::vec3 halfVector(glm::vec3 v, glm::vec3 l, glm::vec3 fallback) {
    const glm::vec3 vl = v + l;
    const float len2 = glm::dot(vl, vl);
    return len2 > 1e-12f ? vl / glm::sqrt(len2) : fallback;
}

}  // namespace plumb
