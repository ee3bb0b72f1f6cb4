// The surface as a fragment sees it: GLSL twin of shading_point.h (the struct) and of
// integrators/shading_point.cpp (makeShadingPoint: the material reads after GL's
// interpolation), and of the alpha-MASK test of src/accel/embree_scene.cpp (filter). Reads
// surface.vert's outputs and the contract's material uniforms (docs/CONTRACT.md "Shader
// contract"). The texture and tangent-space switches of the catalogue (materials/mistakes.h)
// sit at the lines they change, as in makeShadingPoint.
#ifndef PLUMB_SHADING_POINT_GLSL
#define PLUMB_SHADING_POINT_GLSL

#include "ggx.glsl"
#include "fresnel.glsl"
#include "lambert.glsl"
#include "brdf.glsl"
#include "normal_map.glsl"

in vec3 vWorldPos;
in vec3 vNormal;   // M^-T N, interpolated, unnormalised
in vec4 vTangent;  // M T.xyz, w
in vec2 vUv;

// glTF 2.0 section 3.9.2: factors x textures. Missing textures are bound to 1x1 defaults
// (white; (0.5, 0.5, 1) for normalTexture), so no program needs a "has texture" switch.
uniform vec4 baseColorFactor;
uniform float metallicFactor;
uniform float roughnessFactor;
uniform float normalScale;
uniform float occlusionStrength;
uniform float specularFactor;
uniform vec3 emissiveFactor;  // x KHR_materials_emissive_strength (Material::emissive())
uniform float alphaCutoff;    // MASK: the cutoff; OPAQUE and BLEND: 0 (never discards)
uniform sampler2D colorTexture;              // sRGB decoded by the harness: linear floats
uniform sampler2D normalTexture;             // linear, OpenGL (+Y) tangent space
uniform sampler2D metallicRoughnessTexture;  // G = roughness, B = metallic
uniform sampler2D occlusionTexture;          // R
uniform sampler2D emissiveTexture;           // sRGB decoded by the harness

// The sampler each role reads: its own, unless texture-units-swapped names another
// (PLUMB_MISTAKE_TEXTURE_UNITS_SWAPPED_<ROLE> = the sampler read in that role's place; C++
// twin: Mistakes::textureFor, read by makeShadingPoint).
#ifdef PLUMB_MISTAKE_TEXTURE_UNITS_SWAPPED_BASE_COLOR
#define PLUMB_SAMPLER_BASE_COLOR PLUMB_MISTAKE_TEXTURE_UNITS_SWAPPED_BASE_COLOR
#else
#define PLUMB_SAMPLER_BASE_COLOR colorTexture
#endif
#ifdef PLUMB_MISTAKE_TEXTURE_UNITS_SWAPPED_METALLIC_ROUGHNESS
#define PLUMB_SAMPLER_METALLIC_ROUGHNESS PLUMB_MISTAKE_TEXTURE_UNITS_SWAPPED_METALLIC_ROUGHNESS
#else
#define PLUMB_SAMPLER_METALLIC_ROUGHNESS metallicRoughnessTexture
#endif
#ifdef PLUMB_MISTAKE_TEXTURE_UNITS_SWAPPED_NORMAL
#define PLUMB_SAMPLER_NORMAL PLUMB_MISTAKE_TEXTURE_UNITS_SWAPPED_NORMAL
#else
#define PLUMB_SAMPLER_NORMAL normalTexture
#endif
#ifdef PLUMB_MISTAKE_TEXTURE_UNITS_SWAPPED_OCCLUSION
#define PLUMB_SAMPLER_OCCLUSION PLUMB_MISTAKE_TEXTURE_UNITS_SWAPPED_OCCLUSION
#else
#define PLUMB_SAMPLER_OCCLUSION occlusionTexture
#endif
#ifdef PLUMB_MISTAKE_TEXTURE_UNITS_SWAPPED_EMISSIVE
#define PLUMB_SAMPLER_EMISSIVE PLUMB_MISTAKE_TEXTURE_UNITS_SWAPPED_EMISSIVE
#else
#define PLUMB_SAMPLER_EMISSIVE emissiveTexture
#endif

// The channel each packed value reads: glTF's (occlusion R, roughness G, metallic B), unless
// orm-channels-swapped names another (PLUMB_MISTAKE_ORM_CHANNELS_SWAPPED_<VALUE> = the
// swizzle read; C++ twin: Mistakes::channelFor, read by makeShadingPoint).
#ifdef PLUMB_MISTAKE_ORM_CHANNELS_SWAPPED_OCCLUSION
#define PLUMB_CHANNEL_OCCLUSION PLUMB_MISTAKE_ORM_CHANNELS_SWAPPED_OCCLUSION
#else
#define PLUMB_CHANNEL_OCCLUSION r
#endif
#ifdef PLUMB_MISTAKE_ORM_CHANNELS_SWAPPED_ROUGHNESS
#define PLUMB_CHANNEL_ROUGHNESS PLUMB_MISTAKE_ORM_CHANNELS_SWAPPED_ROUGHNESS
#else
#define PLUMB_CHANNEL_ROUGHNESS g
#endif
#ifdef PLUMB_MISTAKE_ORM_CHANNELS_SWAPPED_METALLIC
#define PLUMB_CHANNEL_METALLIC PLUMB_MISTAKE_ORM_CHANNELS_SWAPPED_METALLIC
#else
#define PLUMB_CHANNEL_METALLIC b
#endif

struct ShadingPoint {
    vec3 p;            // world position
    vec3 nInterp;      // unit interpolated vertex normal (flipped on back faces)
    vec3 n;            // unit shading normal (normal-mapped, flipped on back faces)
    vec4 tangent;      // unit interpolated tangent (flipped on back faces), w
    vec2 uv;
    bool frontFacing;
    vec3 baseColor;
    float alpha;
    float metallic;
    float perceptualRoughness;
    float occlusion;   // 1 + strength (texel.r - 1)
    vec3 emission;     // factor x texture x emissive strength
    float specularFactor;
};

// The unit direction from the surface to the camera. view-space-mixed's form 1 takes the
// camera at the origin (a view-space habit on a world-space position); C++ twin: the view
// direction HypothesisRenderer::shadeAll passes (src/diagnose/hypothesis_renders.cpp).
vec3 viewDirection(vec3 cameraPosition, vec3 p) {
#ifdef PLUMB_MISTAKE_VIEW_SPACE_MIXED_CAMERA_AT_ORIGIN
    return normalize(-p);
#else
    return normalize(cameraPosition - p);
#endif
}

// C++ twin: makeShadingPoint(scene, hit, dir, inputs). Discards an alpha-MASK fragment below
// the cutoff (glTF 2.0 section 3.9.4), as the path tracer's intersection filter rejects it.
ShadingPoint makeShadingPoint() {
    ShadingPoint sp;
    sp.p = vWorldPos;
#ifdef PLUMB_MISTAKE_UV_V_FLIPPED
    sp.uv = vec2(vUv.x, 1.0 - vUv.y);
#else
    sp.uv = vUv;
#endif
    // GL's front face follows sign(det M) (glFrontFace, set by the harness), which is the
    // side of the object-space counter-clockwise normal carried by the normal matrix.
    sp.frontFacing = gl_FrontFacing;

    // Material inputs. texture-units-swapped reads one role's texture in another's place.
    vec4 bc = texture(PLUMB_SAMPLER_BASE_COLOR, sp.uv);
#ifdef PLUMB_MISTAKE_BASECOLOR_DECODED_TWICE
    bc.rgb = pow(bc.rgb, vec3(2.2));
#endif
    sp.baseColor = baseColorFactor.rgb * bc.rgb;
    sp.alpha = baseColorFactor.a * bc.a;
    if (sp.alpha < alphaCutoff) discard;
    // orm-channels-swapped: a packed value read from another channel.
    vec4 mr = texture(PLUMB_SAMPLER_METALLIC_ROUGHNESS, sp.uv);
    sp.metallic = metallicFactor * mr.PLUMB_CHANNEL_METALLIC;
    sp.perceptualRoughness = roughnessFactor * mr.PLUMB_CHANNEL_ROUGHNESS;
    float ao = texture(PLUMB_SAMPLER_OCCLUSION, sp.uv).PLUMB_CHANNEL_OCCLUSION;
#ifdef PLUMB_MISTAKE_OCCLUSION_STRENGTH_IGNORED
    sp.occlusion = ao;
#else
    sp.occlusion = 1.0 + occlusionStrength * (ao - 1.0);
#endif
    vec4 em = texture(PLUMB_SAMPLER_EMISSIVE, sp.uv);
    sp.emission = emissiveFactor * em.rgb;
    sp.specularFactor = specularFactor;

    // Shading normal: "no normal map" is the default texel (0.5, 0.5, 1), which
    // perturbNormal turns into normalize(N) exactly.
    vec3 nmap = texture(PLUMB_SAMPLER_NORMAL, sp.uv).rgb;
    sp.n = perturbNormal(nmap, normalScale, vNormal, vTangent.xyz, vTangent.w);
    sp.nInterp = normalize(vNormal);
    vec3 Tn = normalize(vTangent.xyz);
    // Double-sided back faces: N, T and B all negate (B computed before the flip), so the
    // mapped normal negates too (docs/CONVENTIONS.md "Faces"). Single-sided back faces are culled.
    if (!sp.frontFacing) {
        sp.n = -sp.n;
        sp.nInterp = -sp.nInterp;
        Tn = -Tn;
    }
    sp.tangent = vec4(Tn, vTangent.w);
    return sp;
}

// C++ twin: surfaceParams(sp) (shading_point.h).
SurfaceParams surfaceParams(ShadingPoint sp) {
    return SurfaceParams(sp.baseColor, sp.metallic, sp.perceptualRoughness, sp.specularFactor);
}

#endif  // PLUMB_SHADING_POINT_GLSL
