// One camera model for both renderers: the path tracer's rays at any sub-pixel position
// and GL's view and projection matrices come from the same numbers, so a world point
// projected by GL lands on the pixel whose ray passes through it (tests/camera_test.cpp).
//
// Pixels (docs/CONVENTIONS.md "Pixels and samples"): (x, y) with x right, y down, row 0 at
// the top, pixel centres at +0.5. Rays start at the near plane, since GL clips there.
#pragma once

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace plumb {

struct Ray {
    glm::vec3 origin;
    glm::vec3 dir;     // unit length
    float tmin = 0.f;  // distance to the near plane along dir
};

class Camera {
  public:
    // Builds the camera from the scene's description at the scene's image size. Near and
    // far not given by the scene are derived from its bounds (see camera.cpp).
    Camera(const CameraDesc &desc, int width, int height, const Bounds &bounds);

    // The ray through film position (px, py) in pixel units (px in [0, width]).
    Ray generateRay(float px, float py) const;

    // GL matrices: view = inverse(cameraToWorld); projection = the standard perspective
    // matrix with vertical fov `yfov`, aspect width / height, near and far (glm's
    // perspective, right-handed, clip z in [-1, 1]).
    glm::mat4 view() const { return view_; }
    glm::mat4 projection() const { return projection_; }

    // The film position (pixel units) at which a world point projects, through the GL
    // matrices (evaluated in double) and the GL viewport transform with image rows flipped
    // to row 0 at the top.
    glm::vec2 project(glm::dvec3 world) const;
    glm::vec2 project(glm::vec3 world) const { return project(glm::dvec3(world)); }

    glm::vec3 position() const { return glm::vec3(cameraToWorld_[3]); }
    glm::vec3 forward() const { return -glm::normalize(glm::vec3(cameraToWorld_[2])); }
    // View-space depth of a world point: distance along -Z of the camera (depth layer).
    float viewDepth(glm::vec3 world) const;

    int width() const { return width_; }
    int height() const { return height_; }
    float yfov() const { return yfov_; }
    float znear() const { return znear_; }
    float zfar() const { return zfar_; }
    const glm::mat4 &cameraToWorld() const { return cameraToWorld_; }

  private:
    glm::mat4 cameraToWorld_, view_, projection_;
    // The same matrices in double, so that project() and viewDepth() measure the camera
    // model rather than float round-off (tests check agreement to 1e-4 pixel).
    glm::dmat4 viewD_, projectionD_;
    int width_, height_;
    float yfov_, znear_, zfar_, tanHalfFov_, aspect_;
};

// A camera description framing `bounds` from the +Z side, looking down -Z, with vertical
// fov `yfov`: the bounding sphere fits the narrower of the two image axes.
CameraDesc frameBounds(const Bounds &bounds, float yfov, int width, int height);

}  // namespace plumb
