#include "scene/camera.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/matrix_transform.hpp>

namespace plumb {

namespace {
// Orthonormalised camera-to-world: glTF camera nodes may carry scale, which must not
// leak into ray directions or the view matrix.
glm::mat4 rigid(const glm::mat4 &m) {
    glm::vec3 back = glm::normalize(glm::vec3(m[2]));
    glm::vec3 right = glm::normalize(glm::cross(glm::vec3(m[1]), back));
    glm::vec3 up = glm::cross(back, right);
    glm::mat4 r(1.f);
    r[0] = glm::vec4(right, 0.f);
    r[1] = glm::vec4(up, 0.f);
    r[2] = glm::vec4(back, 0.f);
    r[3] = glm::vec4(glm::vec3(m[3]), 1.f);
    return r;
}
}  // namespace

Camera::Camera(const CameraDesc &desc, int width, int height, const Bounds &bounds)
    : cameraToWorld_(rigid(desc.cameraToWorld)), width_(width), height_(height), yfov_(desc.yfov) {
    tanHalfFov_ = std::tan(0.5f * yfov_);
    aspect_ = float(width_) / float(height_);
    view_ = glm::inverse(cameraToWorld_);
    znear_ = desc.znear;
    zfar_ = desc.zfar;
    if (znear_ <= 0.f || zfar_ <= znear_) {
        // Derive the clip range from the bounds as seen along the view axis: the scene
        // lies within [d - r, d + r] of the camera, where d is the distance of the
        // bounds' centre along the view direction and r their radius. A margin keeps
        // the bounds' own surface inside the range; near never collapses to zero, which
        // would waste depth precision.
        float r = bounds.empty() ? 1.f : std::max(bounds.radius(), 1e-6f);
        float d = bounds.empty() ? 0.f : glm::dot(bounds.center() - position(), forward());
        float farDist = std::max(d + 1.05f * r, 1e-3f);
        if (zfar_ <= 0.f) zfar_ = farDist;
        if (znear_ <= 0.f) znear_ = std::max(d - 1.05f * r, zfar_ * 1e-4f);
        if (zfar_ <= znear_) zfar_ = std::max(farDist, znear_ * 2.f);
    }
    projection_ = glm::perspective(yfov_, aspect_, znear_, zfar_);
    viewD_ = glm::inverse(glm::dmat4(cameraToWorld_));
    projectionD_ = glm::perspective(double(yfov_), double(width_) / double(height_), double(znear_),
                                    double(zfar_));
}

Ray Camera::generateRay(float px, float py) const {
    // Film to camera space: NDC x = 2 px / W - 1, y = 1 - 2 py / H (row 0 at the top),
    // scaled by the frustum's half extents at distance 1 along -Z.
    float xc = (2.f * px / float(width_) - 1.f) * tanHalfFov_ * aspect_;
    float yc = (1.f - 2.f * py / float(height_)) * tanHalfFov_;
    glm::vec3 dirCamera(xc, yc, -1.f);
    Ray ray;
    ray.origin = position();
    ray.dir = glm::normalize(glm::vec3(cameraToWorld_ * glm::vec4(dirCamera, 0.f)));
    // The near plane is at camera-space z = -near: along dir, t = near / dot(dir, fwd).
    ray.tmin = znear_ / glm::dot(ray.dir, forward());
    return ray;
}

glm::vec2 Camera::project(glm::dvec3 world) const {
    const glm::dvec4 clip = projectionD_ * viewD_ * glm::dvec4(world, 1.0);
    const glm::dvec2 ndc = glm::dvec2(clip) / clip.w;
    // GL viewport: window x = (ndc.x + 1) W / 2, window y = (ndc.y + 1) H / 2 with row 0
    // at the bottom; the image is read back and flipped, so film y = H - window y.
    return glm::vec2((ndc.x + 1.0) * 0.5 * width_, (1.0 - ndc.y) * 0.5 * height_);
}

float Camera::viewDepth(glm::vec3 world) const {
    return float(-(viewD_ * glm::dvec4(glm::dvec3(world), 1.0)).z);
}

CameraDesc frameBounds(const Bounds &bounds, float yfov, int width, int height) {
    CameraDesc desc;
    desc.yfov = yfov;
    desc.source = "framed on bounds";
    glm::vec3 c = bounds.empty() ? glm::vec3(0.f) : bounds.center();
    float r = bounds.empty() ? 1.f : std::max(bounds.radius(), 1e-6f);
    // The half-angle available to the sphere is that of the narrower image axis.
    float halfV = 0.5f * yfov;
    float halfH = std::atan(std::tan(halfV) * float(width) / float(height));
    float half = std::min(halfV, halfH);
    float dist = 1.1f * r / std::sin(half);
    desc.cameraToWorld = glm::translate(glm::mat4(1.f), c + glm::vec3(0.f, 0.f, dist));
    return desc;
}

}  // namespace plumb
