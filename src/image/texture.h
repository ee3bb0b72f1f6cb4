// A material texture as both renderers see it: a linear float RGBA image (level 0 only),
// glTF wrap modes, and GL_LINEAR filtering (docs/CONVENTIONS.md "Colour and textures": glTF
// min/mag filters are recorded for `plumb info` but not honoured).
#pragma once

#include <glm/glm.hpp>
#include <memory>
#include <string>

#include "image/image.h"

namespace plumb {

// glTF sampler wrap modes (glTF 2.0 section 5.26, values are the GL enums).
enum class Wrap { Repeat = 10497, ClampToEdge = 33071, MirroredRepeat = 33648 };

// How the stored texels were encoded: sRGB colour (baseColor, emissive) or linear data
// (normal, metallic-roughness, occlusion). The float image is always already linear.
enum class TextureEncoding { Srgb, Linear };

struct Texture {
    std::string name;                    // source file, or "<file>#image N" for embedded images
    std::shared_ptr<const Image> image;  // RGBA, linear, decoded on the CPU
    // The stored 8-bit (or 16-bit) texels as read from the file, before any sRGB
    // decoding, scaled to [0, 1]; kept for `--texture-format native` uploads.
    std::shared_ptr<const Image> stored;
    TextureEncoding encoding = TextureEncoding::Linear;
    int bitsPerChannel = 8;  // of the source file
    Wrap wrapS = Wrap::Repeat, wrapT = Wrap::Repeat;
    int minFilter = -1, magFilter = -1;  // glTF values, -1 when unset; not honoured
};

// GL_LINEAR lookup at level 0, as GL 4.6 section 8.14.2 defines it: u' = u W - 1/2,
// i0 = floor(u'), alpha = frac(u'), each of the four texel indices wrapped by the
// sampler's mode (section 8.14.2, Table 8.20), then weighted bilinearly. uv (0, 0) is the
// top-left of the image (glTF 2.0 section 3.6.2.1; images are uploaded unflipped).
glm::vec4 sampleBilinear(const Texture &texture, glm::vec2 uv);
glm::vec4 sampleBilinear(const Image &image, Wrap wrapS, Wrap wrapT, glm::vec2 uv);

// Index wrapping of one texel coordinate for a texture of `size` texels.
int wrapTexelIndex(int i, int size, Wrap wrap);

}  // namespace plumb

namespace plumb {

// The texels of `src` (1 to 4 channels) as RGBA: grey -> rgb, grey+alpha -> rgb+alpha, a
// missing alpha = 1 (glTF 2.0 section 3.9.2 reads colour from RGB, alpha from A).
Image expandToRgba(const Image &src);

// A Texture from a file's stored texel values (as readImage returns them): expanded to
// RGBA (grey -> rgb, missing alpha = 1), and decoded from sRGB on the CPU with the exact
// piecewise function when `encoding` is Srgb (before any filtering, docs/CONVENTIONS.md
// "Colour and textures").
Texture makeTexture(const std::string &name, const Image &stored, int bitsPerChannel,
                    TextureEncoding encoding);

}  // namespace plumb
