#include "scene/scene.h"

namespace plumb {

Bounds Scene::worldBounds() const {
    Bounds b;
    for (const Instance &inst : instances) {
        for (const glm::vec3 &p : meshes[inst.mesh].positions)
            b.extend(glm::vec3(inst.model * glm::vec4(p, 1.f)));
    }
    return b;
}

size_t Scene::triangleCount() const {
    size_t n = 0;
    for (const Instance &inst : instances) n += meshes[inst.mesh].triangleCount();
    return n;
}

}  // namespace plumb
