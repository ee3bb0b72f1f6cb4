// Equirectangular maps to cube maps (docs/CONVENTIONS.md "Cubemaps"):
// u = 0.5 + atan2(d.x, -d.z)/(2 pi), v = acos(d.y)/pi, v = 0 the image's top row; -Z is the
// image centre, +X at u = 3/4.
#include "env/equirect.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace plumb {

namespace {

constexpr float kPi = 3.14159265358979323846f;

// GL_LINEAR-style lookup of an equirect image: x' = u W - 1/2, y' = v H - 1/2, the four
// texels weighted bilinearly; columns wrap (longitude is periodic), rows clamp (the poles).
glm::vec3 sampleEquirect(const Image &img, glm::vec2 uv) {
    const int w = img.width, h = img.height, c = img.channels;
    const float x = uv.x * w - 0.5f, y = uv.y * h - 0.5f;
    const float fx = std::floor(x), fy = std::floor(y);
    const float a = x - fx, b = y - fy;
    auto wrap = [w](int i) { return ((i % w) + w) % w; };
    const int x0 = wrap(int(fx)), x1 = wrap(int(fx) + 1);
    const int y0 = std::clamp(int(fy), 0, h - 1), y1 = std::clamp(int(fy) + 1, 0, h - 1);
    auto at = [&](int i, int j) {
        const float *p = img.at(i, j);
        return c >= 3 ? glm::vec3(p[0], p[1], p[2]) : glm::vec3(p[0]);
    };
    return (1 - a) * (1 - b) * at(x0, y0) + a * (1 - b) * at(x1, y0) + (1 - a) * b * at(x0, y1) +
           a * b * at(x1, y1);
}

}  // namespace

glm::vec2 equirectUV(glm::vec3 dir) {
    const float u = 0.5f + std::atan2(dir.x, -dir.z) / (2 * kPi);
    const float v = std::acos(std::clamp(dir.y, -1.f, 1.f)) / kPi;
    return {u, v};
}

// With phi = 2 pi (u - 1/2) and theta = pi v: d = (sin theta sin phi, cos theta,
// -sin theta cos phi), so that atan2(d.x, -d.z) = phi and acos(d.y) = theta.
glm::vec3 equirectDirection(glm::vec2 uv) {
    const float phi = 2 * kPi * (uv.x - 0.5f), theta = kPi * uv.y;
    const float st = std::sin(theta);
    return {st * std::sin(phi), std::cos(theta), -st * std::cos(phi)};
}

int equirectFaceSize(int equirectWidth) {
    const int quarter = std::max(1, (equirectWidth + 3) / 4);
    int size = 1;
    while (size < quarter) size *= 2;
    return size;
}

Cubemap equirectToCubemap(const Image &equirect, int faceSize) {
    PLUMB_CHECK(equirect.width > 0 && equirect.height > 0, "equirect image is empty");
    PLUMB_CHECK(faceSize > 0, "cube face size must be positive");
    std::array<Image, 6> faces;
    for (Image &face : faces) face = Image(faceSize, faceSize, 3);
    // One bilinear source lookup at each cube texel's centre direction.
    tbb::parallel_for(tbb::blocked_range<int>(0, 6 * faceSize),
                      [&](const tbb::blocked_range<int> &r) {
                          for (int job = r.begin(); job < r.end(); ++job) {
                              const int face = job / faceSize, y = job % faceSize;
                              for (int x = 0; x < faceSize; ++x) {
                                  const glm::vec3 d = cubeTexelDirection(face, x, y, faceSize);
                                  const glm::vec3 c = sampleEquirect(equirect, equirectUV(d));
                                  float *p = faces[face].at(x, y);
                                  p[0] = c.x, p[1] = c.y, p[2] = c.z;
                              }
                          }
                      });
    return Cubemap(std::move(faces));
}

}  // namespace plumb
