#include "diagnose/probes.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "env/cubemap.h"
#include "image/texture.h"

namespace plumb {

namespace {

Environment cubeEnvironment(int size, const std::function<glm::vec3(int, float, float)> &f,
                            const std::string &name) {
    std::array<Image, 6> faces;
    for (int face = 0; face < 6; ++face) {
        faces[face] = Image(size, size, 3);
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                const glm::vec3 c = f(face, (x + 0.5f) / size, (y + 0.5f) / size);
                float *p = faces[face].at(x, y);
                p[0] = c.x;
                p[1] = c.y;
                p[2] = c.z;
            }
    }
    Cubemap cube(std::move(faces));
    cube.buildMipChain();
    Environment env;
    env.kind = Environment::Kind::Cubemap;
    env.cubemap = std::make_shared<const Cubemap>(std::move(cube));
    env.sources = {name};
    env.sourceWidth = env.sourceHeight = size;
    return env;
}

Environment constantEnvironment(glm::vec3 c) {
    Environment env;
    env.kind = Environment::Kind::Constant;
    env.constant = c;
    return env;
}

// A 1x1 linear texture holding one normal-map texel.
Texture constantNormalTexture(glm::vec3 texel, const std::string &name) {
    Image img(1, 1, 4);
    img.pixels = {texel.x, texel.y, texel.z, 1.f};
    return makeTexture(name, img, 8, TextureEncoding::Linear);
}

void makeWhiteRough(Scene &s, bool specularOff) {
    for (Material &m : s.materials) {
        m.baseColorFactor = glm::vec4(1.f, 1.f, 1.f, m.baseColorFactor.a);
        m.baseColorTexture = {};
        m.metallicFactor = 0.f;
        m.roughnessFactor = 1.f;
        m.metallicRoughnessTexture = {};
        m.occlusionTexture = {};
        m.emissiveFactor = glm::vec3(0.f);
        m.emissiveTexture = {};
        if (specularOff) m.specularFactor = 0.f;
    }
}

// A 64 x 64 linear packed texture whose channels are independent functions of uv: R (the
// occlusion) a cosine along u, G (the roughness) a cosine of another period along v, B (the
// metallic) diagonal stripes, each over most of [0, 1], so that no channel can stand in for
// another anywhere for long.
Texture packedProbeTexture() {
    const int n = 64;
    Image img(n, n, 4);
    const float pi = 3.14159265f;
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const float u = (x + 0.5f) / n, v = (y + 0.5f) / n;
            float *p = img.at(x, y);
            p[0] = 0.3f + 0.35f * (1.f + std::cos(2.f * pi * 2.f * u));
            p[1] = 0.15f + 0.4f * (1.f + std::cos(2.f * pi * 3.f * v));
            p[2] = std::fmod((u + v) * 4.f, 1.f) < 0.5f ? 1.f : 0.f;
            p[3] = 1.f;
        }
    return makeTexture("probe:packed", img, 8, TextureEncoding::Linear);
}

// One light above and behind the camera, at the scene's scale.
Light defaultLight(const Scene &scene) {
    const Bounds b = scene.worldBounds();
    const glm::vec3 eye(scene.camera.cameraToWorld[3]);
    const glm::vec3 up(scene.camera.cameraToWorld[1]);
    Light l;
    l.name = "probe light";
    l.type = Light::Type::Point;
    const float r = b.empty() ? 1.f : b.radius();
    l.position = eye + up * r;
    const float d = glm::length(l.position - (b.empty() ? glm::vec3(0.f) : b.center()));
    l.intensity = d * d;  // E ~ 1 at the centre
    return l;
}

// Every normal map replaced by one texel tilted 30 degrees along +U (axis 0), +V (1) or
// the diagonal (2): tangent space (sin 30, 0, cos 30), (0, sin 30, cos 30) and
// (sin 30 cos 45, sin 30 sin 45, cos 30), stored as 0.5 + 0.5 n.
void useTiltedNormalTexel(Scene &scene, int axis) {
    const float s = 0.5f, c = std::sqrt(0.75f), d = s * std::sqrt(0.5f);
    const glm::vec3 n = axis == 0   ? glm::vec3(s, 0.f, c)
                        : axis == 1 ? glm::vec3(0.f, s, c)
                                    : glm::vec3(d, d, c);
    const glm::vec3 texel = 0.5f + 0.5f * n;
    scene.textures.push_back(constantNormalTexture(texel, axis == 0   ? "probe:tilt-u"
                                                          : axis == 1 ? "probe:tilt-v"
                                                                      : "probe:tilt-uv"));
    const int t = int(scene.textures.size()) - 1;
    for (Material &m : scene.materials) {
        m.normalTexture.texture = t;
        m.normalScale = 1.f;
    }
}

// The tangent-frame probe's tangents: skewed towards the normal by atan(0.6) = 31 degrees
// and mirrored. Gram-Schmidt gives back -T, and (-w) cross(N, -T) = w cross(N, T): the
// reference's frame is the scene's with T negated, B kept.
void skewAndMirrorTangents(Scene &scene) {
    for (Mesh &mesh : scene.meshes)
        for (size_t i = 0; i < mesh.tangents.size() && i < mesh.normals.size(); ++i) {
            const glm::vec3 t =
                glm::normalize(glm::vec3(mesh.tangents[i]) + 0.6f * mesh.normals[i]);
            mesh.tangents[i] = glm::vec4(-t, -mesh.tangents[i].w);
        }
}

}  // namespace

glm::vec3 decodeLinearEnvNormal(glm::vec3 c) {
    const glm::vec3 n = 3.f * (c - 0.5f);
    const float len = glm::length(n);
    return len > 1e-3f && std::isfinite(len) ? n / len : glm::vec3(0.f);
}

std::vector<Probe> makeProbes(const Scene &scene, const ProbeNeeds &needs) {
    std::vector<Probe> probes;
    probes.push_back({"scene", "the scene as given", scene, false});

    if (needs.lights) {
        Probe p{"lights", "environment black, the scene's punctual lights only", scene, false};
        p.scene.environment = constantEnvironment(glm::vec3(0.f));
        if (p.scene.lights.empty()) {
            p.scene.lights.push_back(defaultLight(scene));
            p.description = "environment black, one point light above the camera";
        }
        if (needs.normalTexture && !needs.irradiance) {
            // The tangent-frame probe of a program without IBL: on its lights, white rough,
            // one tilted texel (the linear-env family's is below).
            Probe q = p;
            q.name = "tangent-frame";
            q.description =
                "one light at the eye on white rough materials, every normal map one texel "
                "tilted along +U+V, every tangent skewed 31 degrees towards the normal and "
                "mirrored";
            makeWhiteRough(q.scene, needs.specularFactor);
            useTiltedNormalTexel(q.scene, 2);
            skewAndMirrorTangents(q.scene);
            // One light at the eye: a tilted shading normal that faces away from the camera
            // then faces away from the light too, so that how a program treats N.V <= 0 (an
            // epsilon, a clamp) never shows, only the frame does.
            q.scene.lights = {defaultLight(scene)};
            q.scene.lights[0].position = glm::vec3(scene.camera.cameraToWorld[3]);
            q.scene.lights[0].name = "probe light at the eye";
            probes.push_back(std::move(p));
            probes.push_back(std::move(q));
        } else {
            probes.push_back(std::move(p));
        }
    }

    if (needs.lights) {
        const Bounds b = scene.worldBounds();
        const glm::vec3 centre = b.empty() ? glm::vec3(0.f) : b.center();
        const float radius = b.empty() ? 1.f : std::max(b.radius(), 1e-3f);
        const glm::mat4 &c2w = scene.camera.cameraToWorld;
        const glm::vec3 eye(c2w[3]), up = glm::normalize(glm::vec3(c2w[1])),
                                     right = glm::normalize(glm::vec3(c2w[0]));
        const glm::vec3 toEye = glm::normalize(eye - centre);
        const float tilt = glm::radians(35.f), distance = 6.f * radius;
        for (int k = 0; k < 6; ++k) {
            const float phi = glm::radians(60.f * float(k));
            const glm::vec3 d =
                glm::normalize(toEye * std::cos(tilt) +
                               (up * std::cos(phi) + right * std::sin(phi)) * std::sin(tilt));
            Probe q{"stereo-" + std::to_string(k + 1),
                    "photometric stereo: one point light 35 degrees off the view axis "
                    "(azimuth " +
                        std::to_string(60 * k) + "), white rough materials",
                    scene, false};
            q.stereo = true;
            q.scene.environment = constantEnvironment(glm::vec3(0.f));
            makeWhiteRough(q.scene, needs.specularFactor);
            Light l;
            l.name = q.name;
            l.type = Light::Type::Point;
            l.position = centre + d * distance;
            l.intensity = distance * distance;  // E = 1 at the centre
            q.scene.lights = {l};
            probes.push_back(std::move(q));
        }
    }

    if (needs.irradiance) {
        const Environment linear = cubeEnvironment(
            32,
            [](int f, float s, float t) {
                return 0.5f + 0.5f * glm::normalize(cubeDirection(f, s, t));
            },
            "probe:linear-env");
        Probe p{"linear-env",
                "radiance 0.5 + 0.5 d (RGB = XYZ) on white rough materials: colour shows the "
                "shading normal",
                scene, needs.specularFactor};
        p.scene.environment = linear;
        p.scene.lights.clear();
        makeWhiteRough(p.scene, needs.specularFactor);
        if (needs.normalTexture) {
            for (int i = 0; i < 2; ++i) {
                Probe q{i == 0 ? "tilt-u" : "tilt-v",
                        std::string("linear-env with every normal map one texel tilted 30 "
                                    "degrees along +") +
                            (i == 0 ? "U" : "V"),
                        p.scene, p.decodesNormals};
                useTiltedNormalTexel(q.scene, i);
                probes.push_back(std::move(q));
            }
            Probe q{"tangent-frame",
                    "linear-env with every normal map one texel tilted 30 degrees along +U+V, "
                    "every tangent skewed 31 degrees towards the normal and mirrored (T -> -T, "
                    "w -> -w): a frame not re-orthogonalised or a handedness ignored shows",
                    p.scene, p.decodesNormals};
            useTiltedNormalTexel(q.scene, 2);
            skewAndMirrorTangents(q.scene);
            probes.push_back(std::move(q));
        }
        probes.push_back(std::move(p));
    }

    if (needs.reflections) {
        // Face colours: +X red, -X cyan, +Y green, -Y magenta, +Z blue, -Z yellow, graded
        // along s and t so that a lookup that stays on its face but turns or flips shows.
        static const glm::vec3 faceColor[6] = {{1, .1f, .1f}, {.1f, 1, 1},   {.1f, 1, .1f},
                                               {1, .1f, 1},   {.1f, .1f, 1}, {1, 1, .1f}};
        Probe p{"face-cube",
                "an environment with one colour per cube face, graded along s and t, on "
                "mirror-like metals",
                scene, false};
        p.scene.environment = cubeEnvironment(
            32,
            [](int f, float s, float t) { return faceColor[f] * (0.25f + 0.6f * s + 0.15f * t); },
            "probe:face-cube");
        p.scene.lights.clear();
        for (Material &m : p.scene.materials) {
            m.baseColorFactor = glm::vec4(1.f, 1.f, 1.f, m.baseColorFactor.a);
            m.baseColorTexture = {};
            m.metallicFactor = 1.f;
            m.roughnessFactor = 0.05f;
            m.metallicRoughnessTexture = {};
            m.emissiveFactor = glm::vec3(0.f);
        }
        probes.push_back(std::move(p));
    }

    if (needs.prefilter) {
        Probe p{"half-rough-metal",
                "the scene's environment, every material a white metal of roughness 0.5", scene,
                false};
        p.scene.lights.clear();
        for (Material &m : p.scene.materials) {
            m.baseColorFactor = glm::vec4(1.f, 1.f, 1.f, m.baseColorFactor.a);
            m.baseColorTexture = m.metallicRoughnessTexture = {};
            m.metallicFactor = 1.f;
            m.roughnessFactor = 0.5f;
            m.emissiveFactor = glm::vec3(0.f);
        }
        probes.push_back(std::move(p));
    }

    if (needs.packedTextures && (needs.ibl || needs.lights)) {
        Probe p{"orm",
                "the scene's lighting, every material with one packed texture whose R "
                "(occlusion), G (roughness) and B (metallic) vary independently",
                scene, false};
        p.scene.textures.push_back(packedProbeTexture());
        const int t = int(p.scene.textures.size()) - 1;
        for (Material &m : p.scene.materials) {
            m.metallicRoughnessTexture.texture = t;
            m.occlusionTexture.texture = t;
            m.metallicFactor = m.roughnessFactor = m.occlusionStrength = 1.f;
        }
        probes.push_back(std::move(p));
    }

    if (needs.ibl) {
        Probe p{"white", "constant white environment (the furnace), the scene's materials", scene,
                false};
        p.scene.environment = constantEnvironment(glm::vec3(1.f));
        p.scene.lights.clear();
        probes.push_back(std::move(p));
    }
    // The scene and its own lights keep the user's resolution (a bug on one small object
    // shows there); the other probes' evidence (a normal per pixel, a tilt, a channel) needs
    // far fewer pixels.
    for (Probe &p : probes) p.coarse = p.name != "scene" && p.name != "lights";
    return probes;
}

}  // namespace plumb
