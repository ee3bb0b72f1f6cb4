// The scene model: what both renderers read, loaded once (scene_file.cpp, gltf_loader.cpp,
// procedural.cpp). Every convention of docs/CONVENTIONS.md that concerns data lives here or in the
// loaders: meshes stay in object space with their per-instance model matrix (never
// flattened), tangents are present on every mesh (generated when the source has none),
// textures are decoded float images with their encoding known.
#pragma once

#include <glm/glm.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/warnings.h"
#include "env/environment.h"
#include "image/texture.h"
#include "materials/profile.h"

namespace plumb {

// One triangle primitive, in object space. All attribute arrays have one entry per vertex.
struct Mesh {
    std::string name;
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;   // unit length
    std::vector<glm::vec4> tangents;  // xyz unit, perpendicular to the normal; w = +-1
    std::vector<glm::vec2> uv0;       // glTF convention: (0, 0) top-left of the image
    std::vector<uint32_t> indices;    // three per triangle
    int material = 0;                 // index into Scene::materials

    // Provenance, for `plumb info` and for tests.
    bool generatedNormals = false;
    bool generatedTangents = false;
    bool hasUVs = true;
    int degenerateUVTriangles = 0;  // triangles whose UV area is zero (tangent fallback)

    size_t triangleCount() const { return indices.size() / 3; }
};

// A reference to a texture from a material slot.
struct TextureRef {
    int texture = -1;  // index into Scene::textures, -1 when the slot is empty
    bool valid() const { return texture >= 0; }
};

enum class AlphaMode { Opaque, Mask, Blend };

// glTF metallic-roughness material (glTF 2.0 section 3.9), plus plumb's `specularFactor`
// test knob (docs/CONVENTIONS.md "Shading models": it multiplies every Fresnel term; 0
// makes a pure Lambertian). Parameters are the glTF factors; textures multiply them.
struct Material {
    std::string name;
    glm::vec4 baseColorFactor{1.f};
    float metallicFactor = 1.f;
    float roughnessFactor = 1.f;  // perceptual roughness; alpha = roughness^2
    float normalScale = 1.f;
    float occlusionStrength = 1.f;
    glm::vec3 emissiveFactor{0.f};
    float emissiveStrength = 1.f;         // KHR_materials_emissive_strength
    float specularFactor = 1.f;           // plumb's knob (not KHR_materials_specular)
    TextureRef baseColorTexture;          // sRGB
    TextureRef metallicRoughnessTexture;  // linear; G = roughness, B = metallic
    TextureRef normalTexture;             // linear, OpenGL (+Y) tangent space
    TextureRef occlusionTexture;          // linear; R
    TextureRef emissiveTexture;           // sRGB
    bool doubleSided = false;
    AlphaMode alphaMode = AlphaMode::Opaque;
    float alphaCutoff = 0.5f;

    // KHR_materials_specular, as loaded (glTF extension spec). The shading models do not
    // use it (a warning says so when it differs from the defaults).
    bool hasKhrSpecular = false;
    float khrSpecularFactor = 1.f;
    glm::vec3 khrSpecularColorFactor{1.f};

    // The emissive factor as both renderers use it: emissiveFactor x emissiveStrength, once
    // (the emissiveFactor uniform; the C++ shading point multiplies the texel by it).
    glm::vec3 emissive() const { return emissiveFactor * emissiveStrength; }
};

// A mesh placed in the world. The model matrix is the node's world matrix (or the
// procedural object's transform); normalMatrix = transpose(inverse(mat3(model))).
struct Instance {
    int mesh = 0;
    glm::mat4 model{1.f};
    glm::mat3 normalMatrix{1.f};
    std::string node;  // the glTF node name, or "objects[i]"
    int objectId = 0;  // unique per instance, written to the objectId layer
};

// KHR_lights_punctual light in world space. Units as the extension defines them and
// docs/CONVENTIONS.md "Lights" uses them: point and spot give E = intensity / d^2 (candela as is),
// directional gives E = intensity (lux).
struct Light {
    enum class Type { Point = 0, Directional = 1, Spot = 2 };
    Type type = Type::Point;
    std::string name;
    glm::vec3 color{1.f};
    float intensity = 1.f;
    glm::vec3 position{0.f};              // point, spot
    glm::vec3 direction{0.f, 0.f, -1.f};  // unit; the direction the light travels
    float innerConeAngle = 0.f;           // spot, radians
    float outerConeAngle = 0.785398163f;  // spot, radians (pi / 4 default)
    std::optional<float> range;           // recorded; ignored by both renderers (warning)
};

// The camera as the scene describes it: a pose and a vertical field of view. Pixel-level
// projection (rays and GL matrices) is in camera.h.
struct CameraDesc {
    glm::mat4 cameraToWorld{1.f};   // looks down its local -Z, +Y up
    float yfov = 0.6981317f;        // radians (40 degrees)
    float znear = 0.f, zfar = 0.f;  // 0 when not given: derived from the scene bounds
    float aspectRatio = 0.f;        // glTF's, when given; the image aspect wins (warning)
    std::string source;             // "scene file", "glTF camera N", "framed on bounds"
};

struct Bounds {
    glm::vec3 lo{1e30f}, hi{-1e30f};
    bool empty() const { return lo.x > hi.x; }
    void extend(glm::vec3 p) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    glm::vec3 center() const { return 0.5f * (lo + hi); }
    float radius() const { return 0.5f * glm::length(hi - lo); }
};

struct Scene {
    std::string file;  // the scene file (or glTF) it was loaded from
    // Every file read while loading (scene file, glTF and its buffers and images, textures,
    // environment sources): what no output may overwrite (cli/command.h).
    std::vector<std::string> inputFiles;
    std::vector<Mesh> meshes;
    std::vector<Material> materials;
    std::vector<Texture> textures;
    std::vector<Instance> instances;
    std::vector<Light> lights;
    Environment environment;
    CameraDesc camera;
    int width = 512, height = 512;
    Profile profile = Profile::LearnOpenGL;
    Warnings warnings;

    // glTF cameras found (world pose and yfov), for `plumb info` and `gltfCamera`.
    std::vector<CameraDesc> gltfCameras;
    int gltfNodeCount = 0;

    // World-space bounds of all instances.
    Bounds worldBounds() const;
    size_t triangleCount() const;  // over instances
};

}  // namespace plumb
