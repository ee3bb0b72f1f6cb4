// glTF 2.0 (.gltf and .glb) through tinygltf, into the scene model.
#pragma once

#include <glm/glm.hpp>
#include <string>

#include "scene/scene.h"

namespace plumb {

// Appends the default scene of the glTF file at `path` (or scene 0, or every root node
// when there is no scene) to `scene`: one Mesh per triangle primitive (shared by every
// node that uses it), one Instance per (node, primitive) with the node's world matrix
// pre-multiplied by `rootTransform`, materials, textures (decoded by role), lights
// (KHR_lights_punctual) and cameras (into scene.gltfCameras). Missing normals and
// tangents are generated (tangents.h). Unsupported features are reported once each in
// scene.warnings. Throws InputError naming the file for anything malformed.
void loadGltf(const std::string &path, Scene &scene,
              const glm::mat4 &rootTransform = glm::mat4(1.f));

}  // namespace plumb
