// What one captured draw call drew, rebuilt as a plumb scene (a scene file and a glTF), so that
// plumb's own renderers and the diagnosis run on the application's own inputs: the mesh from
// the bound vertex and index buffers (the attributes by the vertex shader's locations, or its
// names), the object transform from the model matrix, the camera from the view and
// projection matrices, the point light from the light uniforms, the textures from their units,
// and the environment from the application's skybox cube map. Uniform names come from the
// bindings file (contract names onto the program's), then the contract's own names, then the
// words of the program's names ("light_position", "view_position" as the course report
// writes them).
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>

#include "capture/app_findings.h"
#include "image/image.h"

namespace plumb {

struct DrawScene {
    bool ok = false;
    std::string reason;         // why it could not be rebuilt, when !ok
    std::string scene;          // the scene file
    std::string vert, frag;     // the program's sources as the trace holds them
    int width = 0, height = 0;  // the framebuffer's
    std::string uniformsUsed;   // "model = model, view = view, ..." for the report
};

// Writes the scene of `draw` into `dir`. `indices` are the draw's indices (none for
// glDrawArrays); `sky` the six faces of the application's environment cube map as uploaded
// (sRGB-encoded 8-bit), none when it has none.
DrawScene exportDrawScene(const CapturedDraw &draw,
                          const std::map<std::string, std::string> &bindings,
                          const std::optional<std::vector<uint32_t>> &indices,
                          const std::optional<std::array<Image, 6>> &sky, const std::string &dir);

// The indices of an indexed draw read from the element buffer's contents `blob`: `type`
// GL_UNSIGNED_INT / SHORT / BYTE, `count` of them from byte `offset`. None (with `reason`)
// when the blob is too short or the type unknown.
std::optional<std::vector<uint32_t>> readIndices(const std::string &blob, const std::string &type,
                                                 long long count, long long offset,
                                                 std::string *reason);

}  // namespace plumb
