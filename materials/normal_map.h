// Tangent-space normal mapping, identical on both sides (docs/CONVENTIONS.md "Normal mapping").
// GLSL twin: normal_map.glsl. Tangent space is OpenGL's (+Y up in the image), as glTF 2.0
// specifies for normalTexture (section 3.9.3).
#pragma once

#include <glm/glm.hpp>

#include "materials/mistakes.h"

namespace plumb {

// The shading normal from a normal-map texel (rgb in [0, 1], linear), the interpolated
// (unnormalised) vertex normal N and tangent T with handedness w, and normalScale.
// glTF 2.0 section 3.9.3: n_ts = normalize((texel * 2 - 1) * vec3(scale, scale, 1)).
// The frame: N normalised, T Gram-Schmidt orthogonalised against N, B = w cross(N, T),
// n = normalize(T n_ts.x + B n_ts.y + N n_ts.z).
// The tangent-space switches (materials/mistakes.h) sit at the lines they change, as the
// `#ifdef PLUMB_MISTAKE_*` of normal_map.glsl do.
template <class M = NoMistakes>
glm::vec3 perturbNormal(glm::vec3 texel, float normalScale, glm::vec3 N, glm::vec3 T, float w,
                        const M &m = M()) {
    using Id = MistakeId;
    if (m[Id::NormalGreenFlipped]) texel.y = 1.f - texel.y;
    glm::vec3 t = m[Id::NormalMapNotRemapped] ? texel : texel * 2.f - 1.f;
    t.x *= normalScale;
    t.y *= normalScale;
    glm::vec3 nts = glm::normalize(t);
    N = glm::normalize(N);
    T = m[Id::TbnNotOrthogonalized] ? glm::normalize(T) : glm::normalize(T - N * glm::dot(N, T));
    glm::vec3 B = (m[Id::TangentHandednessIgnored] ? 1.f : w) * glm::cross(N, T);
    // transpose(mat3(T, B, N)) * n_ts: the rows T, B, N dotted with n_ts.
    if (m[Id::TbnTransposed])
        return glm::normalize(glm::vec3(glm::dot(T, nts), glm::dot(B, nts), glm::dot(N, nts)));
    return glm::normalize(T * nts.x + B * nts.y + N * nts.z);
}

}  // namespace plumb
