// Cube maps built in code for tests: from a function of the texel, or of its centre
// direction; and the environment that holds one.
#pragma once

#include <array>
#include <functional>
#include <memory>

#include "env/cubemap.h"
#include "env/environment.h"

namespace plumb::test {

// A cube of `size` texels per side (RGB, one level), texel (face, x, y) = texel(face, x, y).
inline Cubemap cubeFromTexels(int size, const std::function<glm::vec3(int, int, int)> &texel) {
    std::array<Image, 6> faces;
    for (int f = 0; f < 6; ++f) {
        faces[f] = Image(size, size, 3);
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                const glm::vec3 v = texel(f, x, y);
                float *p = faces[f].at(x, y);
                p[0] = v.x, p[1] = v.y, p[2] = v.z;
            }
    }
    return Cubemap(std::move(faces));
}

// The same with each texel = radiance(its centre direction).
inline Cubemap cubeFromDirections(int size, const std::function<glm::vec3(glm::vec3)> &radiance) {
    return cubeFromTexels(
        size, [&](int f, int x, int y) { return radiance(cubeTexelDirection(f, x, y, size)); });
}

// An environment of kind Cubemap holding `cube` (with `mips`, its box-filtered chain).
inline Environment cubeEnvironment(Cubemap cube, bool mips = false) {
    if (mips) cube.buildMipChain();
    Environment env;
    env.kind = Environment::Kind::Cubemap;
    env.cubemap = std::make_shared<const Cubemap>(std::move(cube));
    return env;
}

}  // namespace plumb::test
