// The GL state at one call, as `glretrace -D CALL --dump-format=json TRACE` writes it: the
// current program's shader sources and active uniforms with their values, every texture
// image bound per unit (base64 PNG for 8-bit formats, PFM for float ones), the framebuffer
// after the call, and the fixed-function parameters. The shader sources hold raw control
// characters, which strict JSON forbids: the reader escapes them first.
#pragma once

#include <map>
#include <optional>
#include <string>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>
#include <vector>

#include "image/image.h"

namespace plumb {

struct DumpImage {
    int width = 0, height = 0;
    std::string format;   // "GL_SRGB8", "GL_RGB", "GL_DEPTH_COMPONENT"
    std::string encoded;  // the file (PNG or PFM), decoded from base64
    // glretrace writes texture images bottom row first (GL's t = 0 at the bottom of the
    // file), framebuffers top row first.
    bool bottomUp = false;
    // The pixels, 8-bit files as stored (0..1, not colour-decoded), float files as they are;
    // row 0 is the first row the application uploaded (a texture) or the top of the window
    // (a framebuffer).
    Image decode(const std::string &name) const;
};

struct StateDump {
    std::map<std::string, std::string> shaders;  // "GL_VERTEX_SHADER" -> source
    nlohmann::json uniforms = nlohmann::json::object();
    nlohmann::json parameters = nlohmann::json::object();
    // "vertices": the vertices the draw reads, each the vertex shader's inputs by name.
    nlohmann::json buffers = nlohmann::json::object();
    // Keyed as the dump keys them: "GL_TEXTURE0, GL_TEXTURE_2D, level = 0".
    std::map<std::string, DumpImage> textures;
    std::map<std::string, DumpImage> framebuffer;  // "GL_BACK", "GL_COLOR_ATTACHMENT0", ...

    // The image bound to `unit` for `imageTarget` (a cube face's target for a cube map) at
    // `level`, nullptr when the dump has none.
    const DumpImage *texture(int unit, const std::string &imageTarget, int level) const;
    // How many consecutive levels from 0 the dump holds for that unit and target.
    int levels(int unit, const std::string &imageTarget) const;
    // The value of uniform `name` (an array's first element appears as "name[0]"), nullptr
    // when the dump has none.
    const nlohmann::json *uniform(const std::string &name) const;
    // The colour buffer the call drew into (the first colour attachment, or the back or
    // front buffer), nullptr when the dump has none.
    const DumpImage *colourBuffer() const;
};

// A uniform's numbers in the dump's order (a matrix column by column, as uploaded); the
// non-finite ones, which the reader quotes, as NaN and infinities.
std::vector<double> uniformNumbers(const nlohmann::json &value);
// A mat4 uniform (16 numbers); a mat3 one (9, or a mat4's upper-left 3x3).
std::optional<glm::dmat4> uniformMat4(const nlohmann::json &value);
std::optional<glm::dmat3> uniformMat3(const nlohmann::json &value);

// Reads the dump; InputError naming `path` when it is not one.
StateDump readStateDump(const std::string &path);
StateDump parseStateDump(const std::string &text, const std::string &name);

// Standard base64 (RFC 4648 section 4), white space ignored; nullopt on any other character.
std::optional<std::string> decodeBase64(const std::string &text);

}  // namespace plumb
