// What a run of captured draw calls drew, rebuilt as one plumb scene (a scene file and a glTF),
// so that plumb's own renderers and the diagnosis run on the application's own inputs. The
// draws of a run share their program, camera, lights and framebuffer (frameSetupKey); each is
// one node: its mesh from the bound vertex and index buffers (triangles, strips or fans; the
// attributes by the names of the vertex shader's inputs, then the contract's locations), its
// transform from the model matrix, its material from the factor uniforms (base colour,
// metallic, roughness) and the textures on its units. The camera comes from the view and
// projection matrices, the point lights from the light uniforms (one, or arrays), the
// environment from the application's skybox cube map. Uniform names come from the bindings
// file (contract names onto the program's), then the contract's own names, then the words
// of the program's names ("light_position", "view_position" as the course report writes
// them, LearnOpenGL's "albedo", "camPos").
#pragma once

#include <array>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include "capture/app_findings.h"

#include "image/image.h"

namespace plumb {

struct DrawScene {
    bool ok = false;
    std::string reason;         // why it could not be rebuilt, when !ok
    std::string scene;          // the scene file
    std::string vert, frag;     // the program's sources as the trace holds them
    int width = 0, height = 0;  // the framebuffer's
    std::string bindings;       // the bindings file for the program (the user's + the names found)
    std::string uniformsUsed;   // "model = model, view = view, ..." for the report
    // The uniforms the application set that no contract role takes: the numbers are given
    // to the harness as the application set them (`constants`, the bindings file's
    // "uniforms"); samplers of no role and non-finite values cannot be (`unmodelled`: the
    // harness leaves them 0 or binds a white texture, so a difference they make is not the
    // shader's).
    std::vector<std::string> constants, unmodelled;
};

// What the draws of one scene must share: the program's sources, every uniform but the
// per-object ones (model and normal matrices, material factors, colour and normal
// textures), and the framebuffer's size. Consecutive draws with equal keys make one scene.
std::string frameSetupKey(const CapturedDraw &draw,
                          const std::map<std::string, std::string> &bindings);

// What one draw reads beyond its state dump.
struct DrawGeometry {
    std::optional<std::vector<uint32_t>> indices;  // none for glDrawArrays
    // The vertices as the dump's "vertices" lists them (vertex 0 is index 0, or glDrawArrays'
    // `first`), when the dump holds fewer than the draw reads (glretrace lists 4096 at most);
    // none: the dump's.
    std::shared_ptr<const nlohmann::json> vertices;
};

// Writes the scene of `draws` (one run, `geometry` for each) into `dir`; `sky` the six faces
// of the application's environment cube map as uploaded (sRGB-encoded 8-bit), none when it
// has none.
DrawScene exportDrawScene(const std::vector<const CapturedDraw *> &draws,
                          const std::vector<DrawGeometry> &geometry,
                          const std::map<std::string, std::string> &bindings,
                          const std::optional<std::array<Image, 6>> &sky, const std::string &dir);

// Where the draw's listed vertices land in clip space, when its vertex shader's gl_Position
// is the product of the projection, view and model uniforms it names (the names found as
// for the scene) with the position input: none when it is not, or a matrix is missing.
std::optional<std::vector<glm::dvec4>> clipPositions(
    const CapturedDraw &d, const std::map<std::string, std::string> &bindings);

// The vertices `base` to `base + count - 1` of draw `d`, in the dump's form, decoded from
// the contents of the array buffers its vertex array reads (`blob(call)`: the data of the
// glBufferData call `call`, nullptr when unknown). Each input of the dump is matched to the
// attribute array whose first vertices hold the dump's values for it, so that no location
// rule is assumed. None, with `why`, when an input matches no array (a type other than
// GL_FLOAT, a buffer not uploaded with glBufferData) or the buffer is too short.
std::optional<nlohmann::json> verticesFromBuffers(
    const CapturedDraw &d, uint32_t base, size_t count,
    const std::function<const std::string *(uint64_t)> &blob, std::string *why);

// The indices of an indexed draw read from the element buffer's contents `blob`: `type`
// GL_UNSIGNED_INT / SHORT / BYTE, `count` of them from byte `offset`. None (with `reason`)
// when the blob is too short or the type unknown.
std::optional<std::vector<uint32_t>> readIndices(const std::string &blob, const std::string &type,
                                                 long long count, long long offset,
                                                 std::string *reason);

}  // namespace plumb
