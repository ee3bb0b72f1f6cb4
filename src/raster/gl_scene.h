// The scene uploaded to GL once (docs/CONVENTIONS.md "Colour and textures", "Cubemaps",
// "Transforms, normals, tangents", "Shader contract"):
//  - one VAO per mesh, in object space, with the contract's attribute locations (0
//  position
//    vec3, 1 normal vec3, 2 tangent vec4, 3 uv0 vec2); instances keep their own model
//    matrix (never pre-flattened) and are drawn by drawInstance();
//  - material textures as CPU-decoded linear floats (RGBA32F), level 0 only, GL_LINEAR,
//  the
//    glTF wrap modes; or, with TextureFormat::Native, the stored 8-bit texels as
//    GL_SRGB8_ALPHA8 (colour) / GL_RGBA8 (data), as an application uploads them;
//  - 1x1 float defaults for missing textures: white, and exactly (0.5, 0.5, 1) for
//  normals;
//  - the environment (level 0, GL_LINEAR) and the CPU split-sum tables: irradiance (one
//    level), prefilter (all levels, GL_LINEAR_MIPMAP_LINEAR), brdfLUT (RG32F, clamp,
//    linear); cube faces unflipped (face image row 0 = GL t = 0), 2D images likewise;
//    GL_TEXTURE_CUBE_MAP_SEAMLESS on. Cubes are uploaded times Environment::intensity
//    (the tables are built without it, ibl_tables.h), since the contract has no intensity
//    uniform; a constant environment is a 1x1 cube of its colour.
#pragma once

#include <epoxy/gl.h>

#include <cstddef>
#include <vector>

#include "scene/scene.h"

namespace plumb {

struct IblTables;

enum class TextureFormat { Float, Native };

class GlScene {
  public:
    // Uploads everything; `tables` may be null (the IBL samplers then get dummies, with a
    // warning from the renderer when a program reads them). The GL context must be
    // current. `decodeSrgb` false (--texture-decode manual) uploads the textures of
    // baseColor slots as stored (sRGB values as floats), for programs that apply pow(2.2)
    // themselves.
    GlScene(const Scene &scene, const IblTables *tables, TextureFormat format, Warnings &warnings,
            bool decodeSrgb = true);
    ~GlScene();
    GlScene(const GlScene &) = delete;
    GlScene &operator=(const GlScene &) = delete;

    const Scene &scene() const { return scene_; }

    // Draws instance `i`: front face by sign(det M) (CCW when det > 0, CW when det < 0),
    // back faces culled for single-sided materials, none culled for double-sided ones.
    // The caller has set the program's per-instance uniforms and textures.
    void drawInstance(int i) const;
    // Draws the unit cube of the skybox (36 vertices, attribute 0), culling off.
    void drawSkyboxCube() const;
    // The vertices that drawing every instance once sends down the pipeline (3 per
    // triangle: what transform feedback captures).
    size_t drawnVertexCount() const;

    // GL texture of scene texture `t`.
    GLuint texture(int t) const { return textures_[size_t(t)]; }
    GLuint white() const { return white_; }
    GLuint flatNormal() const { return flatNormal_; }
    GLuint dummy2D() const { return dummy2D_; }
    GLuint dummyCube() const { return dummyCube_; }
    GLuint environment() const { return environment_; }
    GLuint irradiance() const { return irradiance_; }  // 0 without tables
    GLuint prefilter() const { return prefilter_; }    // 0 without tables
    GLuint brdfLut() const { return brdfLut_; }        // 0 without tables
    int prefilterLevels() const { return prefilterLevels_; }

  private:
    struct MeshBuffers {
        GLuint vao = 0, ebo = 0;
        GLuint vbo[4] = {0, 0, 0, 0};
        GLsizei count = 0;
    };
    const Scene &scene_;
    std::vector<MeshBuffers> meshes_;
    std::vector<GLuint> textures_;
    GLuint white_ = 0, flatNormal_ = 0, dummy2D_ = 0, dummyCube_ = 0;
    GLuint environment_ = 0, irradiance_ = 0, prefilter_ = 0, brdfLut_ = 0;
    GLuint skyboxVao_ = 0, skyboxVbo_ = 0;
    int prefilterLevels_ = 0;
};

}  // namespace plumb
