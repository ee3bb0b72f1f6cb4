// The GL side of plumb: renders a scene with a reference program (materials/glsl/) into
// the same EXR layers as the reference renderer (docs/CONVENTIONS.md "Pixels and samples", "Layers
// both renderers write").
//
// Beauty: an RGBA32F framebuffer of k W x k H with a depth buffer; the program's objects,
// then the skybox behind them (the environment at level 0, depth = far); box-filtered k x
// k on the CPU, so that the sub-sample centres are (x + (a + 0.5) / k, y + (b + 0.5) / k)
// as the comparison integrators shade them; rows flipped to image order (row 0 at the
// top). A = coverage (the fraction of sub-samples that hit geometry, from the depth
// buffer). Other layers: the harness's AOV program (materials/glsl/aov.frag) in a
// separate 1x pass at pixel centres, never averaged: N, Ng, T, uv, baseColor, metallic,
// roughness, occlusion, depth (+inf for the background), objectId, materialId (-1 for the
// background), with the names and channels of integrators/aov.cpp.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "image/image_io.h"
#include "raster/gl_scene.h"
#include "scene/camera.h"
#include "scene/frame_inputs.h"

namespace plumb {

class GlContext;
struct IblTables;

// The reference programs, by their --shader name.
std::vector<std::string> rasterShaderNames();
// Whether reference program `shader` reads the split-sum tables (the CLI builds them only
// then).
bool rasterShaderNeedsIblTables(const std::string &shader);
// Whether reference program `shader` draws the scene's objects (the skybox draws only the
// environment: its reference is `plumb render --no-objects`).
bool rasterShaderDrawsObjects(const std::string &shader);

// What a user's program writes (docs/CONTRACT.md "Shader contract": --output-encoding). Display
// encodings are clamped to [0, 1] (as an 8-bit framebuffer would) and inverted per
// sub-sample before the box filter; sub-samples at 1 are counted in a `clipped.Y` layer.
enum class OutputEncoding { Linear, Srgb, Gamma22, ReinhardGamma22 };
std::vector<std::string> outputEncodingNames();  // linear, srgb, gamma2.2, reinhard-gamma2.2
OutputEncoding parseOutputEncoding(const std::string &name);  // InputError when unknown
// The linear value behind one clamped display-encoded channel value (Reinhard's inverse
// x / (1 - x) capped at x = 1 - 1/4096, i.e. 4095, where the display value is clipped).
float decodeOutput(OutputEncoding e, float value);
// What a program that writes encoding `e` writes for the linear value `value` (the inverse of
// decodeOutput below the clip).
float encodeOutput(OutputEncoding e, float value);

struct RasterOptions {
    std::string shader = "pbr-ibl";  // one of rasterShaderNames(), when no vert/frag is given
    // The user's own program (docs/CONTRACT.md "Shader contract"), replacing `shader`.
    std::string vertPath, fragPath;
    std::map<std::string, std::string> bindings;  // contract name -> the program's name
    OutputEncoding outputEncoding = OutputEncoding::Linear;
    bool decodeSrgbTextures = true;  // false: --texture-decode manual
    int ssaa = 4;                    // k
    TextureFormat textureFormat = TextureFormat::Float;
    bool layers = true;  // run the AOV pass
    // The loop guard on the user's program (raster/loop_guard.h); false compiles it as it
    // is (tests hold the guard's images to the plain program's, bit for bit).
    bool guardLoops = true;
};

struct RasterResult {
    std::vector<ExrLayer> layers;   // beauty first, then the AOV layers
    std::string program;            // "surface.vert + pbr-ibl.frag"
    std::string explanation;        // what the program consumes (--explain)
    bool readsFrontFacing = false;  // its fragment shader reads gl_FrontFacing
    double seconds = 0;             // GL work and readback
};

// renderRaster's beauty pass, for a caller that draws it repeatedly (tools/bench_raster):
// the constructor does renderRaster's setup (programs, contract check, tables, scene upload,
// the k W x k H framebuffer; same arguments, errors and warnings); draw() clears that
// framebuffer and draws one frame into it; readBeauty() reads it back as renderRaster's
// beauty layer (+ `clipped` for a display encoding), or throws ProgramDidNotFinish when the
// user's program did not finish the frame (loop_guard.h); finish() does that once more, frees
// the framebuffer and returns a RasterResult with the beauty, program and explanation (no
// draw() after it). `scene` and `camera` must outlive the object.
class RasterFrame {
  public:
    RasterFrame(const GlContext &context, const Scene &scene, const Camera &camera,
                const std::function<const IblTables *()> &tables, const RasterOptions &options,
                Warnings &warnings);
    ~RasterFrame();
    RasterFrame(const RasterFrame &) = delete;
    RasterFrame &operator=(const RasterFrame &) = delete;

    void draw();
    std::vector<ExrLayer> readBeauty() const;
    RasterResult finish();
    const GlScene &glScene() const;  // the uploaded scene (renderRaster's AOV passes)

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Renders `scene` through `camera` (its size is the image size). `tables` is called
// (once) only when the linked program reads an IBL table, so a caller builds them only
// then; it may return null. Warnings (more than 8 lights, missing tables, unknown
// uniforms, native texture fall-backs) go to `warnings`. Throws InputError for an unknown
// shader, a program that does not compile or link (naming its file and line), or a
// contract type mismatch; ProgramDidNotFinish when the user's program did not finish a
// sample (loop_guard.h: the frame is never returned); DeviceError on a GL error.
class GlProgram;

// Uploads the lights to the program's contract uniforms (lightCount, lightTypes,
// lightPositions = the direction towards a directional light, lightDirections, lightColors =
// colour x intensity, lightInnerCone, lightOuterCone; lightPosition and lightColor of the
// first point light); uniforms the program does not declare are skipped.
void setLightUniforms(const GlProgram &p, const std::vector<FrameLight> &lights, int singleLight);

RasterResult renderRaster(const GlContext &context, const Scene &scene, const Camera &camera,
                          const std::function<const IblTables *()> &tables,
                          const RasterOptions &options, Warnings &warnings);
// The same with tables already built (or null).
RasterResult renderRaster(const GlContext &context, const Scene &scene, const Camera &camera,
                          const IblTables *tables, const RasterOptions &options,
                          Warnings &warnings);

}  // namespace plumb
