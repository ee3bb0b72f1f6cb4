// The JSON scene file of README.md "Scenes".
#pragma once

#include <string>

#include "scene/scene.h"

namespace plumb {

// Loads a scene file (.json), or a glTF (.gltf/.glb) directly as a scene with default
// settings. Unknown keys, wrong types, bad values and missing files throw InputError
// naming the file, the key and the problem.
Scene loadScene(const std::string &path);

}  // namespace plumb
