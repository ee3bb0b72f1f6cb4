// The directions a program looks its environment up in. C++ twin of environment_lookup.glsl
// (same names, arguments and doc lines; keep the two side by side when editing either).
#pragma once

#include <glm/glm.hpp>

#include "materials/mistakes.h"

namespace plumb {

// The mirror direction of the view: reflect(-v, n) = 2 (n.v) n - v, v unit and pointing away
// from the surface (GLSL's reflect takes the incident direction, towards the surface).
// reflect-wrong-incident: reflect(v, n) = -reflect(-v, n).
template <class M = NoMistakes>
glm::vec3 reflectView(glm::vec3 v, glm::vec3 n, const M &m = M()) {
    const glm::vec3 r = 2.f * glm::dot(n, v) * n - v;
    return m[MistakeId::ReflectWrongIncident] ? -r : r;
}

// The direction passed to texture(cube, d): d as it is (world space, GL's face table).
// cubemap-lookup-remapped: one of the 48 signed axis permutations (materials/mistakes.h).
template <class M = NoMistakes>
glm::vec3 cubeLookup(glm::vec3 d, const M &m = M()) {
    if (m.cubePermutation == 0) return d;
    const AxisPermutation a = cubePermutation(m.cubePermutation);
    return {a.sign[0] * d[a.axis[0]], a.sign[1] * d[a.axis[1]], a.sign[2] * d[a.axis[2]]};
}

}  // namespace plumb
