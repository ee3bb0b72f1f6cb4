#include "raster/gl_scene.h"

#include <array>
#include <cmath>

#include "core/error.h"
#include "env/ibl_tables.h"
#include "raster/gl_errors.h"

namespace plumb {

namespace {

GLint glWrap(Wrap w) {
    return GLint(w);
}  // the glTF values are the GL enums

// A 2D texture of `rgba` (4 floats per texel, Image row 0 = GL row 0 = uv v = 0), level 0
// only, GL_LINEAR.
GLuint upload2D(const Image &img, GLint wrapS, GLint wrapT) {
    PLUMB_CHECK(img.channels == 4 || img.channels == 2, "2D uploads take RGBA or RG floats");
    GLuint t = 0;
    glGenTextures(1, &t);
    glBindTexture(GL_TEXTURE_2D, t);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    const bool rg = img.channels == 2;
    glTexImage2D(GL_TEXTURE_2D, 0, rg ? GL_RG32F : GL_RGBA32F, img.width, img.height, 0,
                 rg ? GL_RG : GL_RGBA, GL_FLOAT, img.pixels.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrapS);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrapT);
    return t;
}

// The stored 8-bit texels, as an application uploads them: GL_SRGB8_ALPHA8 for colour (GL
// decodes), GL_RGBA8 for data.
GLuint upload2DNative(const Image &stored, bool srgb, GLint wrapS, GLint wrapT) {
    std::vector<unsigned char> bytes(stored.pixels.size());
    for (size_t i = 0; i < bytes.size(); ++i) {
        const float v = std::min(std::max(stored.pixels[i], 0.f), 1.f);
        bytes[i] = static_cast<unsigned char>(std::lround(v * 255.f));
    }
    GLuint t = 0;
    glGenTextures(1, &t);
    glBindTexture(GL_TEXTURE_2D, t);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8, stored.width, stored.height,
                 0, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_BASE_LEVEL, 0);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrapS);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrapT);
    return t;
}

GLuint constant2D(glm::vec4 c) {
    Image img(1, 1, 4);
    for (int k = 0; k < 4; ++k) img.pixels[size_t(k)] = c[k];
    return upload2D(img, GL_REPEAT, GL_REPEAT);
}

// A cube texture from `levels` levels of `cube`, times `scale`; faces in GL order, face
// image row 0 = t = 0 (passed to glTexImage2D as is: docs/CONVENTIONS.md "Cubemaps").
GLuint uploadCube(const Cubemap &cube, int levels, float scale) {
    GLuint t = 0;
    glGenTextures(1, &t);
    glBindTexture(GL_TEXTURE_CUBE_MAP, t);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    std::vector<float> rgba;
    for (int level = 0; level < levels; ++level)
        for (int f = 0; f < 6; ++f) {
            const Image &face = cube.face(f, level);
            rgba.assign(size_t(face.width) * face.height * 4, 1.f);
            for (size_t p = 0; p < size_t(face.width) * face.height; ++p)
                for (int k = 0; k < 3; ++k)
                    rgba[p * 4 + k] = face.pixels[p * face.channels + size_t(k)] * scale;
            glTexImage2D(GLenum(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f), level, GL_RGBA32F, face.width,
                         face.height, 0, GL_RGBA, GL_FLOAT, rgba.data());
        }
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER,
                    levels > 1 ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_BASE_LEVEL, 0);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAX_LEVEL, levels - 1);
    for (GLenum w : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
        glTexParameteri(GL_TEXTURE_CUBE_MAP, w, GL_CLAMP_TO_EDGE);
    return t;
}

GLuint constantCube(glm::vec3 c) {
    std::array<Image, 6> faces;
    for (Image &f : faces) {
        f = Image(1, 1, 3);
        f.pixels = {c.x, c.y, c.z};
    }
    return uploadCube(Cubemap(std::move(faces)), 1, 1.f);
}

}  // namespace

GlScene::GlScene(const Scene &scene, const IblTables *tables, TextureFormat format,
                 Warnings &warnings, bool decodeSrgb)
    : scene_(scene) {
    glEnable(GL_TEXTURE_CUBE_MAP_SEAMLESS);

    // 1. Meshes: one VAO each, one buffer per attribute, 32-bit indices.
    for (const Mesh &mesh : scene.meshes) {
        MeshBuffers b;
        glGenVertexArrays(1, &b.vao);
        glBindVertexArray(b.vao);
        glGenBuffers(4, b.vbo);
        auto attribute = [&](int location, const void *data, size_t bytes, int components) {
            glBindBuffer(GL_ARRAY_BUFFER, b.vbo[location]);
            glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(bytes), data, GL_STATIC_DRAW);
            glEnableVertexAttribArray(GLuint(location));
            glVertexAttribPointer(GLuint(location), components, GL_FLOAT, GL_FALSE, 0, nullptr);
        };
        const size_t n = mesh.positions.size();
        PLUMB_CHECK(mesh.normals.size() == n && mesh.tangents.size() == n && mesh.uv0.size() == n,
                    "every mesh attribute has one entry per vertex (scene.h)");
        attribute(0, mesh.positions.data(), n * sizeof(glm::vec3), 3);
        attribute(1, mesh.normals.data(), n * sizeof(glm::vec3), 3);
        attribute(2, mesh.tangents.data(), n * sizeof(glm::vec4), 4);
        attribute(3, mesh.uv0.data(), n * sizeof(glm::vec2), 2);
        glGenBuffers(1, &b.ebo);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, b.ebo);
        glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.indices.size() * sizeof(uint32_t)),
                     mesh.indices.data(), GL_STATIC_DRAW);
        b.count = GLsizei(mesh.indices.size());
        glBindVertexArray(0);
        meshes_.push_back(b);
    }

    // 2. Material textures.
    bool nativeFellBack = false;
    std::vector<bool> baseColor(scene.textures.size(), false);
    for (const Material &m : scene.materials)
        if (m.baseColorTexture.valid()) baseColor[size_t(m.baseColorTexture.texture)] = true;
    for (size_t i = 0; i < scene.textures.size(); ++i) {
        const Texture &t = scene.textures[i];
        const GLint s = glWrap(t.wrapS), tt = glWrap(t.wrapT);
        if (!decodeSrgb && baseColor[i] && t.stored && format == TextureFormat::Float) {
            textures_.push_back(upload2D(*t.stored, s, tt));  // as stored: the program decodes
        } else if (!decodeSrgb && baseColor[i] && t.stored) {
            textures_.push_back(upload2DNative(*t.stored, false, s, tt));
        } else if (format == TextureFormat::Native && t.stored && t.bitsPerChannel <= 8) {
            textures_.push_back(
                upload2DNative(*t.stored, t.encoding == TextureEncoding::Srgb, s, tt));
        } else {
            nativeFellBack |= format == TextureFormat::Native;
            textures_.push_back(upload2D(*t.image, s, tt));
        }
    }
    if (nativeFellBack)
        warnings.add(
            "--texture-format native: textures with more than 8 bits per channel "
            "are uploaded as float");
    white_ = constant2D(glm::vec4(1.f));
    flatNormal_ = constant2D(glm::vec4(0.5f, 0.5f, 1.f, 1.f));
    dummy2D_ = constant2D(glm::vec4(0.f, 0.f, 0.f, 1.f));
    dummyCube_ = constantCube(glm::vec3(0.f));

    // 3. The environment and the split-sum tables, times intensity.
    const Environment &env = scene.environment;
    if (env.kind == Environment::Kind::Constant || !env.cubemap)
        environment_ =
            constantCube((env.kind == Environment::Kind::Constant ? env.constant : glm::vec3(0.f)) *
                         env.intensity);
    else
        environment_ = uploadCube(*env.cubemap, 1, env.intensity);
    if (tables) {
        irradiance_ = uploadCube(tables->irradiance, 1, env.intensity);
        prefilterLevels_ = tables->prefilter.levels();
        prefilter_ = uploadCube(tables->prefilter, prefilterLevels_, env.intensity);
        brdfLut_ = upload2D(tables->brdfLut, GL_CLAMP_TO_EDGE, GL_CLAMP_TO_EDGE);
    }

    // 4. The skybox cube: 12 triangles of the unit cube about the origin.
    static const float v[] = {
        -1, 1,  -1, -1, -1, -1, 1,  -1, -1, 1,  -1, -1, 1,  1,  -1, -1, 1,  -1,  // -Z
        -1, -1, 1,  -1, -1, -1, -1, 1,  -1, -1, 1,  -1, -1, 1,  1,  -1, -1, 1,   // -X
        1,  -1, -1, 1,  -1, 1,  1,  1,  1,  1,  1,  1,  1,  1,  -1, 1,  -1, -1,  // +X
        -1, -1, 1,  -1, 1,  1,  1,  1,  1,  1,  1,  1,  1,  -1, 1,  -1, -1, 1,   // +Z
        -1, 1,  -1, 1,  1,  -1, 1,  1,  1,  1,  1,  1,  -1, 1,  1,  -1, 1,  -1,  // +Y
        -1, -1, -1, -1, -1, 1,  1,  -1, -1, 1,  -1, -1, -1, -1, 1,  1,  -1, 1};  // -Y
    glGenVertexArrays(1, &skyboxVao_);
    glBindVertexArray(skyboxVao_);
    glGenBuffers(1, &skyboxVbo_);
    glBindBuffer(GL_ARRAY_BUFFER, skyboxVbo_);
    glBufferData(GL_ARRAY_BUFFER, sizeof v, v, GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glBindVertexArray(0);
    // GL_OUT_OF_MEMORY from any upload above ends the command (a device error).
    checkGlErrors("uploading the scene (" + std::to_string(scene.meshes.size()) + " meshes, " +
                  std::to_string(scene.textures.size()) +
                  " textures, the environment and its tables)");
}

size_t GlScene::drawnVertexCount() const {
    size_t n = 0;
    for (const Instance &inst : scene_.instances) n += size_t(meshes_[size_t(inst.mesh)].count);
    return n;
}

GlScene::~GlScene() {
    for (MeshBuffers &b : meshes_) {
        glDeleteBuffers(4, b.vbo);
        glDeleteBuffers(1, &b.ebo);
        glDeleteVertexArrays(1, &b.vao);
    }
    if (!textures_.empty()) glDeleteTextures(GLsizei(textures_.size()), textures_.data());
    for (GLuint t : {white_, flatNormal_, dummy2D_, dummyCube_, environment_, irradiance_,
                     prefilter_, brdfLut_})
        if (t) glDeleteTextures(1, &t);
    glDeleteBuffers(1, &skyboxVbo_);
    glDeleteVertexArrays(1, &skyboxVao_);
}

void GlScene::drawInstance(int i) const {
    const Instance &inst = scene_.instances[size_t(i)];
    const Material &mat = scene_.materials[size_t(scene_.meshes[size_t(inst.mesh)].material)];
    // A mirroring model matrix turns the object's counter-clockwise triangles clockwise
    // on screen: GL's front face follows sign(det M) (docs/CONVENTIONS.md "Transforms, normals,
    // tangents").
    glFrontFace(glm::determinant(glm::mat3(inst.model)) < 0.f ? GL_CW : GL_CCW);
    if (mat.doubleSided) {
        glDisable(GL_CULL_FACE);
    } else {
        glEnable(GL_CULL_FACE);
        glCullFace(GL_BACK);
    }
    const MeshBuffers &b = meshes_[size_t(inst.mesh)];
    glBindVertexArray(b.vao);
    glDrawElements(GL_TRIANGLES, b.count, GL_UNSIGNED_INT, nullptr);
    glBindVertexArray(0);
}

void GlScene::drawSkyboxCube() const {
    glDisable(GL_CULL_FACE);
    glBindVertexArray(skyboxVao_);
    glDrawArrays(GL_TRIANGLES, 0, 36);
    glBindVertexArray(0);
}

}  // namespace plumb
