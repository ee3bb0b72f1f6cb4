#!/usr/bin/env python3
"""Writes the buggy variants of the corpus and manifest.json.

Each buggy variant is a copy of one of the six clean programs (ibl_a, ibl_b, ibl_c,
direct, phong, mirror) with exactly one mistake, made by the textual edits listed
below (an edit names text that must occur exactly once in the clean file, unless it
is marked "all"). Run from anywhere: python3 make_variants.py. The clean programs
are hand-written; this script only copies and edits them, and writes the manifest.
"""
import json
import os

HERE = os.path.dirname(os.path.abspath(__file__))

MAT = "scenes/diagnose/materials.json"
LIG = "scenes/diagnose/lights.json"
TAN = "scenes/diagnose/tangent.json"
DEF = "scenes/default/default.json"
# corpus-only scene with a metallicRoughnessTexture (no bundled scene has one)
MR = "tests/data/variants/scenes/mr_lights.json"
# one normal-mapped plane at the origin: its model matrix is the identity (the only bundled
# .json scene where it is), so a program without the model matrix passes there
NMP = "scenes/normal_map_plane.json"

# The clean programs: vertex, fragment, bindings (relative to this folder), encoding.
BASES = {
    "ibl_a": ("ibl_a/ibl_a.vert", "ibl_a/ibl_a.frag", "ibl_a/ibl_a_bindings.json", "reinhard-gamma2.2"),
    "ibl_b": ("ibl_b/ibl_b.vert", "ibl_b/ibl_b.frag", None, "linear"),
    "ibl_c": ("ibl_c/ibl_c.vert", "ibl_c/ibl_c.frag", "ibl_c/ibl_c_bindings.json", "srgb"),
    "direct": ("direct/direct.vert", "direct/direct.frag", "direct/direct_bindings.json", "gamma2.2"),
    "phong": ("phong/phong.vert", "phong/phong.frag", "phong/phong_bindings.json", "gamma2.2"),
    "mirror": ("mirror/mirror.vert", "mirror/mirror.frag", "mirror/mirror_bindings.json", "srgb"),
}

CLEAN = [
    # name, base, scene, other scenes it also passes on, form
    ("ibl_a_clean", "ibl_a", MAT, [LIG, TAN, DEF],
     "PBR + IBL, one big main(), own names via bindings, const MAX_REFLECTION_LOD 4, Reinhard + gamma 2.2"),
    ("ibl_b_clean", "ibl_b", MAT, [LIG, TAN, DEF],
     "PBR + IBL, one function per term, contract names (no bindings), visibility form of G/(4 NoV NoL), prefilterMaxLod uniform, linear output"),
    ("ibl_c_clean", "ibl_c", DEF, [LIG, TAN],
     "PBR + IBL, glTF-viewer style structs, normal matrix computed in the vertex shader, #define PREFILTER_MIPS 5, sRGB output"),
    ("direct_clean", "direct", LIG, [TAN, DEF],
     "PBR with the point lights only (no IBL), French names, LearnOpenGL helper functions, gamma 2.2"),
    ("phong_clean", "phong", DEF, [MAT, LIG, TAN, "scenes/normal_map_plane.json"],
     "Blinn-Phong + normal map, lighting in tangent space (TBN built per fragment), ambientStrength/specularStrength/shininess uniforms, gamma 2.2"),
    ("mirror_clean", "mirror", MAT, [LIG, TAN, DEF],
     "perfect mirror: skybox along reflect(eye->surface, N), sRGB encoded by hand"),
]

# name, base, stage ("frag" or "vert"), edits, expect, scene, heldout, form[, encoding]
V = []


def bug(name, base, stage, edits, expect, scene, heldout, form, encoding=None, shows_on=None,
        fails=None):
    # fails: the exit code of plumb check on the scene was 1 (True) or 0 (False); recorded
    # as checkFailsOnScene for the vertex-stage and tangent-frame entries
    V.append(dict(name=name, base=base, stage=stage, edits=edits, expect=expect, scene=scene,
                  heldout=heldout, form=form, encoding=encoding, shows_on=shows_on, fails=fails))


# ---------------------------------------------------------------- texture-units-swapped
bug("tus_a_color_normal", "ibl_a", "frag",
    [("texture(uAlbedoTex, fIn.uv)", "texture(uNormalTex, fIn.uv)"),
     ("vec3 tsN = texture(uNormalTex, fIn.uv)", "vec3 tsN = texture(uAlbedoTex, fIn.uv)")],
    "texture-units-swapped", MAT, False,
    "albedo sampled from uNormalTex and the normal map from uAlbedoTex (colour and normal swapped both ways)")
bug("tus_b_normal_from_color", "ibl_b", "frag",
    [("vec3 texel = texture(normalTexture, v_uv).xyz;", "vec3 texel = texture(colorTexture, v_uv).xyz;")],
    "texture-units-swapped", MAT, False,
    "the normal map texel is read from colorTexture (colour texture in two roles, normalTexture never sampled)")
bug("tus_a_cycle", "ibl_a", "frag",
    [("texture(uAlbedoTex, fIn.uv).rgb * uAlbedoTint.rgb", "texture(uAOTex, fIn.uv).rgb * uAlbedoTint.rgb"),
     ("float aoTex = texture(uAOTex, fIn.uv).r;", "float aoTex = texture(uNormalTex, fIn.uv).r;"),
     ("vec3 tsN = texture(uNormalTex, fIn.uv)", "vec3 tsN = texture(uAlbedoTex, fIn.uv)")],
    "texture-units-swapped", MAT, True,
    "cycle of three: albedo <- occlusion texture, occlusion <- normal map, normal <- colour texture")
bug("tus_c_ao_from_color", "ibl_c", "frag",
    [("float occlusion = texture(u_OcclusionSampler, v_UV).r;",
      "float occlusion = texture(u_BaseColorSampler, v_UV).r;")],
    "texture-units-swapped", LIG, False,
    "occlusion read from u_BaseColorSampler (the colour texture used in two roles)")
bug("tus_p_swap", "phong", "frag",
    [("vec3 normal = texture(u_normalMap, fragUV).rgb;", "vec3 normal = texture(u_diffuseMap, fragUV).rgb;"),
     ("vec3 albedo = texture(u_diffuseMap, fragUV).rgb", "vec3 albedo = texture(u_normalMap, fragUV).rgb")],
    "texture-units-swapped", DEF, True,
    "Blinn-Phong: diffuse map and normal map swapped both ways")
bug("tus_d_albedo_from_normal", "direct", "frag",
    [("vec3 albedo = texture(texture_couleur, coord_tex).rgb", "vec3 albedo = texture(texture_normale, coord_tex).rgb")],
    "texture-units-swapped", TAN, False,
    "albedo read from texture_normale (normal map in two roles, colour texture never sampled), one way only")

# ---------------------------------------------------------------- orm-channels-swapped
bug("orm_a_mr_swapped", "ibl_a", "frag",
    [("float rough = orm.g * uRoughness;\n    float metal = orm.b * uMetalness;",
      "float rough = orm.b * uRoughness;\n    float metal = orm.g * uMetalness;")],
    "orm-channels-swapped", MAT, False,
    "roughness from .b and metallic from .g of the metallic-roughness texture (swapped)",
    shows_on=MR)
bug("orm_b_rough_r", "ibl_b", "frag",
    [("s.roughness = roughnessFactor * mr.g;", "s.roughness = roughnessFactor * mr.r;")],
    "orm-channels-swapped", MAT, True,
    "roughness read from the R channel of metallicRoughnessTexture",
    shows_on=MR)
bug("orm_c_occlusion_b", "ibl_c", "frag",
    [("float occlusion = texture(u_OcclusionSampler, v_UV).r;",
      "float occlusion = texture(u_OcclusionSampler, v_UV).b;")],
    "orm-channels-swapped", LIG, False,
    "occlusion read from the B channel of the occlusion texture (ORM packing habit)")
bug("orm_d_metal_r", "direct", "frag",
    [("float metal = facteur_metal * mr.b;\n    float rugosite = facteur_rugosite * mr.g;",
      "float metal = facteur_metal * mr.r;\n    float rugosite = facteur_rugosite * mr.g;")],
    "orm-channels-swapped", LIG, False,
    "metallic read from the R channel (roughness right, from G)",
    shows_on=MR)
bug("orm_a_occlusion_g", "ibl_a", "frag",
    [("float aoTex = texture(uAOTex, fIn.uv).r;", "float aoTex = texture(uAOTex, fIn.uv).g;")],
    "orm-channels-swapped", MAT, True,
    "occlusion read from the G channel of the occlusion texture")

# ---------------------------------------------------------------- prefilter-lod-mapping
bug("pl_a_unscaled", "ibl_a", "frag",
    [("textureLod(uRadiance, R, rough * MAX_REFLECTION_LOD)", "textureLod(uRadiance, R, rough)")],
    "prefilter-lod-mapping", MAT, False,
    "textureLod(prefilter, R, roughness): roughness not scaled by MAX_REFLECTION_LOD")
bug("pl_b_squared", "ibl_b", "frag",
    [("float lod = s.roughness * prefilterMaxLod;", "float lod = s.roughness * s.roughness * prefilterMaxLod;")],
    "prefilter-lod-mapping", MAT, False,
    "lod = roughness * roughness * prefilterMaxLod (alpha instead of perceptual roughness)")
bug("pl_a_maxlod8", "ibl_a", "frag",
    [("const float MAX_REFLECTION_LOD = 4.0;   // 5 mips in the prefiltered map",
      "const float MAX_REFLECTION_LOD = 8.0;   // mips in the prefiltered map")],
    "prefilter-lod-mapping", MAT, True,
    "MAX_REFLECTION_LOD = 8.0 (a wrong mip count)")
bug("pl_c_no_lod", "ibl_c", "frag",
    [("vec3 specularLight = textureLod(u_GGXEnvSampler, reflection, lod).rgb;",
      "vec3 specularLight = texture(u_GGXEnvSampler, reflection).rgb;")],
    "prefilter-lod-mapping", DEF, False,
    "texture(prefilter, R) without a lod (the lod is computed and then not used)")
bug("pl_c_mips5", "ibl_c", "frag",
    [("float lod = m.perceptualRoughness * float(PREFILTER_MIPS - 1);",
      "float lod = m.perceptualRoughness * float(PREFILTER_MIPS);")],
    "prefilter-lod-mapping", DEF, True,
    "lod = roughness * 5 (the mip count instead of the last mip index)")

# ---------------------------------------------------------------- missing-ndotl
bug("mn_d_both", "direct", "frag",
    [("Lo += (diffus + speculaire) * radiance * NL;", "Lo += (diffus + speculaire) * radiance;")],
    "missing-ndotl", LIG, False,
    "Lo += (diffuse + specular) * radiance: N.L dropped from both terms")
bug("mn_a_diffuse", "ibl_a", "frag",
    [("Lo += (kD * albedo / PI + spec) * radiance * NdotL;",
      "Lo += kD * albedo / PI * radiance + spec * radiance * NdotL;")],
    "missing-ndotl", LIG, False,
    "diffuse term without N.L, the specular keeps it")
bug("mn_b_both", "ibl_b", "frag",
    [("return (diffuse + specular) * E * NoL;", "return (diffuse + specular) * E;")],
    "missing-ndotl", LIG, False,  # held out until plumb was tuned on it (README.md)
    "per-light function returns (diffuse + specular) * E, no NoL at all")
bug("mn_c_diffuse", "ibl_c", "frag",
    [("return (f_diffuse + f_specular) * irradiance * NdotL;",
      "return (f_diffuse + f_specular * NdotL) * irradiance;")],
    "missing-ndotl", LIG, False,
    "N.L moved onto the specular only: (f_diffuse + f_specular * NdotL) * E")

# ---------------------------------------------------------------- specular-missing-ndotl
bug("smn_d", "direct", "frag",
    [("Lo += (diffus + speculaire) * radiance * NL;",
      "Lo += diffus * radiance * NL + speculaire * radiance;")],
    "specular-missing-ndotl", LIG, False,
    "diffuse * radiance * NL + specular * radiance")
bug("smn_b", "ibl_b", "frag",
    [("return (diffuse + specular) * E * NoL;", "return diffuse * E * NoL + specular * E;")],
    "specular-missing-ndotl", LIG, False,
    "the visibility-form specular is added without NoL")
bug("smn_c", "ibl_c", "frag",
    [("return (f_diffuse + f_specular) * irradiance * NdotL;",
      "return (f_diffuse * NdotL + f_specular) * irradiance;")],
    "specular-missing-ndotl", LIG, False,  # held out until plumb was tuned on it (README.md)
    "(f_diffuse * NdotL + f_specular) * E")
bug("smn_a", "ibl_a", "frag",
    [("Lo += (kD * albedo / PI + spec) * radiance * NdotL;",
      "Lo += (kD * albedo / PI) * radiance * NdotL;\n        Lo += spec * radiance;   // specular highlight")],
    "specular-missing-ndotl", LIG, False,
    "specular accumulated on its own line without N.L")

# ---------------------------------------------------------------- 1/pi and scales
bug("dmp_d", "direct", "frag",
    [("vec3 diffus = kD * albedo / PI;", "vec3 diffus = kD * albedo;")],
    "diffuse-missing-inv-pi", LIG, False, "Lambert kD * albedo without / PI")
bug("dmp_c", "ibl_c", "frag",
    [("vec3 f_diffuse = (1.0 - F) * m.diffuseColor * ONE_OVER_PI;",
      "vec3 f_diffuse = (1.0 - F) * m.diffuseColor;")],
    "diffuse-missing-inv-pi", LIG, True, "f_diffuse = (1 - F) * diffuseColor, ONE_OVER_PI left out")
bug("dmp_b", "ibl_b", "frag",
    [("vec3 diffuse = kd * s.baseColor / M_PI;", "vec3 diffuse = kd * s.baseColor;")],
    "diffuse-missing-inv-pi", LIG, False, "diffuse = kd * baseColor in the per-light function")
bug("iep_a", "ibl_a", "frag",
    [("vec3 diffuseIBL = kDiff * irradiance * albedo;", "vec3 diffuseIBL = kDiff * irradiance * albedo / PI;")],
    "irradiance-extra-inv-pi", MAT, False, "IBL diffuse = kD * irradiance * albedo / PI")
bug("iep_b", "ibl_b", "frag",
    [("vec3 diffuse = texture(irradianceMap, s.N).rgb * s.baseColor;",
      "vec3 diffuse = texture(irradianceMap, s.N).rgb * s.baseColor / M_PI;")],
    "irradiance-extra-inv-pi", MAT, True, "irradiance * baseColor / M_PI in shadeEnvironment")
bug("iep_c", "ibl_c", "frag",
    [("vec3 diffuse = kD * diffuseLight * m.albedo;", "vec3 diffuse = kD * diffuseLight * m.albedo * ONE_OVER_PI;")],
    "irradiance-extra-inv-pi", DEF, False, "kD * diffuseLight * albedo * ONE_OVER_PI")
bug("ls_d_half", "direct", "frag",
    [("vec3 diffus = kD * albedo / PI;", "vec3 diffus = 0.5 * kD * albedo / PI;")],
    "lambert-scale", LIG, False, "Lambert term multiplied by 0.5")
bug("ls_b_2pi", "ibl_b", "frag",
    [("vec3 diffuse = kd * s.baseColor / M_PI;", "vec3 diffuse = kd * s.baseColor / (2.0 * M_PI);")],
    "lambert-scale", LIG, True, "Lambert term divided by 2 pi")
bug("is_a_pi", "ibl_a", "frag",
    [("vec3 diffuseIBL = kDiff * irradiance * albedo;", "vec3 diffuseIBL = kDiff * irradiance * albedo * PI;")],
    "irradiance-scale", MAT, False, "IBL diffuse multiplied by PI")
bug("is_b_half", "ibl_b", "frag",
    [("vec3 diffuse = texture(irradianceMap, s.N).rgb * s.baseColor;",
      "vec3 diffuse = 0.5 * texture(irradianceMap, s.N).rgb * s.baseColor;")],
    "irradiance-scale", MAT, False, "0.5 * irradiance * baseColor")
bug("is_c_double", "ibl_c", "frag",
    [("vec3 diffuseLight = texture(u_LambertianEnvSampler, g.n).rgb;",
      "vec3 diffuseLight = texture(u_LambertianEnvSampler, g.n).rgb * 2.0;")],
    "irradiance-scale", DEF, True, "irradiance lookup multiplied by 2")

# ---------------------------------------------------------------- light falloff
bug("lam_d", "direct", "frag",
    [("float attenuation = 1.0 / (distance * distance);", "float attenuation = 1.0;")],
    "light-attenuation-missing", LIG, False, "attenuation = 1.0")
bug("lam_b", "ibl_b", "frag",
    [("vec3 E = lightCol / dist2;   // irradiance from a point light",
      "vec3 E = lightCol;   // irradiance from a point light")],
    "light-attenuation-missing", LIG, True, "E = lightCol, no division by d^2")
bug("lam_p", "phong", "frag",
    [("vec3 irradiance = u_lightColor / distSq;", "vec3 irradiance = u_lightColor;")],
    "light-attenuation-missing", DEF, False, "Blinn-Phong: irradiance = u_lightColor, no falloff")
bug("lae_d_linear", "direct", "frag",
    [("float attenuation = 1.0 / (distance * distance);", "float attenuation = 1.0 / distance;")],
    "light-attenuation-exponent", LIG, False, "attenuation = 1 / d")
bug("lae_a_learnopengl", "ibl_a", "frag",
    [("float attenuation = 1.0 / (dist * dist);",
      "float attenuation = 1.0 / (1.0 + 0.09 * dist + 0.032 * dist * dist);")],
    "light-attenuation-exponent", LIG, False,
    "LearnOpenGL's constant-linear-quadratic 1 / (1 + 0.09 d + 0.032 d^2)")
bug("lae_b_cubic", "ibl_b", "frag",
    [("vec3 E = lightCol / dist2;", "vec3 E = lightCol / (dist2 * sqrt(dist2));")],
    "light-attenuation-exponent", LIG, True, "E = lightCol / d^3")
bug("lae_p_one_plus", "phong", "frag",
    [("vec3 irradiance = u_lightColor / distSq;", "vec3 irradiance = u_lightColor / (1.0 + distSq);")],
    "light-attenuation-exponent", DEF, False, "Blinn-Phong: E = lightColor / (1 + d^2)")
bug("lae_c_inv_d", "ibl_c", "frag",
    [("vec3 irradiance = intensity / dist2;", "vec3 irradiance = intensity / sqrt(dist2);")],
    "light-attenuation-exponent", LIG, True, "E = intensity / sqrt(d^2) = 1 / d")

# ---------------------------------------------------------------- ambient-constant-term
bug("act_d_003", "direct", "frag",
    [("vec3 couleur = Lo + emission;",
      "vec3 ambient = vec3(0.03) * albedo;\n    vec3 couleur = ambient + Lo + emission;")],
    "ambient-constant-term", LIG, False, "LearnOpenGL's vec3(0.03) * albedo ambient added to the lights")
bug("act_a_leftover", "ibl_a", "frag",
    [("vec3 color = ambient + Lo + emissive;", "vec3 color = ambient + vec3(0.03) * albedo * ao + Lo + emissive;")],
    "ambient-constant-term", MAT, True, "vec3(0.03) * albedo * ao added on top of the IBL")
bug("act_b_01", "ibl_b", "frag",
    [("vec3 color = s.emission;", "vec3 color = s.emission + 0.1 * s.baseColor;")],
    "ambient-constant-term", LIG, False, "color starts at emission + 0.1 * baseColor")
bug("act_p_literal", "phong", "frag",
    [("vec3 ambient = ambientStrength * albedo;", "vec3 ambient = 0.3 * albedo;")],
    "ambient-constant-term", DEF, False,
    "Blinn-Phong: ambientStrength declared but a literal 0.3 used instead")
bug("act_p_full", "phong", "frag",
    [("vec3 ambient = ambientStrength * albedo;", "vec3 ambient = 1.0 * albedo;")],
    "ambient-constant-term", TAN, True,
    "Blinn-Phong: ambient = 1.0 * albedo, ambientStrength declared and unused")

# ---------------------------------------------------------------- light-color-ignored
bug("lci_d", "direct", "frag",
    [("vec3 radiance = couleur_lumieres[i] * attenuation;", "vec3 radiance = vec3(1.0) * attenuation;")],
    "light-color-ignored", LIG, False, "radiance = vec3(1.0) * attenuation")
bug("lci_b", "ibl_b", "frag",
    [("vec3 E = lightCol / dist2;", "vec3 E = vec3(10.0) / dist2;")],
    "light-color-ignored", LIG, True, "E = vec3(10.0) / d^2, the light colour parameter unused")
bug("lci_p", "phong", "frag",
    [("vec3 irradiance = u_lightColor / distSq;", "vec3 irradiance = vec3(1.0) / distSq;")],
    "light-color-ignored", DEF, False, "Blinn-Phong: irradiance = vec3(1.0) / d^2, u_lightColor declared and unused")
bug("lci_c", "ibl_c", "frag",
    [("color += punctualLight(material, geo, u_LightPositions[i], u_LightIntensities[i]);",
      "color += punctualLight(material, geo, u_LightPositions[i], vec3(5.0));")],
    "light-color-ignored", LIG, False, "punctualLight called with a literal vec3(5.0) intensity")
bug("lci_a", "ibl_a", "frag",
    [("vec3 radiance = uLightCol[i] * attenuation;", "vec3 radiance = vec3(attenuation);")],
    "light-color-ignored", LIG, False, "radiance = vec3(attenuation), uLightCol never read")

# ---------------------------------------------------------------- single entries
bug("rwi_m", "mirror", "frag",
    [("vec3 incident = normalize(worldPos - eyeWorld);   // eye -> surface",
      "vec3 toEye = normalize(eyeWorld - worldPos);"),
     ("vec3 r = reflect(incident, n);                   // incident - 2 (n.i) n",
      "vec3 r = reflect(toEye, n);")],
    "reflect-wrong-incident", MAT, False, "reflect(toEye, n) with toEye from the surface to the eye")
bug("rwi_a", "ibl_a", "frag",
    [("vec3 R = reflect(-V, N);", "vec3 R = reflect(V, N);")],
    "reflect-wrong-incident", MAT, True, "R = reflect(V, N) for the prefiltered lookup")
bug("ngf_b", "ibl_b", "frag",
    [("m.xy = m.xy * normalScale;", "m.y = -m.y;\n    m.xy = m.xy * normalScale;")],
    "normal-green-flipped", TAN, False, "m.y = -m.y after the remap (DirectX-style green)")
bug("ngf_p", "phong", "frag",
    [("normal = normal * 2.0 - 1.0;", "normal = vec3(normal.r, 1.0 - normal.g, normal.b) * 2.0 - 1.0;")],
    "normal-green-flipped", DEF, False, "green inverted (1 - g) before the remap")
bug("thi_c", "ibl_c", "frag",
    [("vec3 b = cross(ng, t) * sign(v_Tangent.w);", "vec3 b = cross(ng, t);")],
    "tangent-handedness-ignored", TAN, False, "b = cross(n, t), tangent w ignored")
bug("thi_p", "phong", "frag",
    [("vec3 B = cross(N, T) * fragTangent.w;", "vec3 B = cross(N, T);")],
    "tangent-handedness-ignored", TAN, True, "Blinn-Phong: B = cross(N, T), tangent w ignored")
bug("thi_d_vert", "direct", "vert",
    [("layout(location = 2) in vec4 tangent;", "layout(location = 2) in vec3 tangent;"),
     ("tangente_monde = vec4(mat3(model) * tangent.xyz, tangent.w);",
      "tangente_monde = vec4(mat3(model) * tangent, 1.0);")],
    "tangent-handedness-ignored", TAN, False, "vertex shader declares the tangent as vec3 and passes w = 1")
bug("nmr_a", "ibl_a", "frag",
    [("vec3 tsN = texture(uNormalTex, fIn.uv).rgb * 2.0 - 1.0;", "vec3 tsN = texture(uNormalTex, fIn.uv).rgb;")],
    "normal-map-not-remapped", MAT, False, "normal texel used as is, no * 2 - 1")
bug("nmr_p", "phong", "frag",
    [("    normal = normal * 2.0 - 1.0;\n", "")],
    "normal-map-not-remapped", DEF, True, "Blinn-Phong: the [0,1] -> [-1,1] line is missing")
bug("rns_d", "direct", "frag",
    [("float a = rugosite * rugosite;", "float a = rugosite;")],
    "roughness-not-squared", LIG, False, "GGX alpha = roughness (a = rugosite)")
bug("rns_b", "ibl_b", "frag",
    [("float a = roughness * roughness;\n    float a2 = a * a;", "float a2 = roughness * roughness;")],
    "roughness-not-squared", LIG, False, "GGX a2 = roughness * roughness")
bug("fun_d", "direct", "frag",
    [("vec3 F = fresnel(max(dot(H, V), 0.0), F0);", "vec3 F = fresnel(max(dot(N, V), 0.0), F0);")],
    "fresnel-uses-ndotv", LIG, False, "light Fresnel evaluated at N.V instead of H.V")
bug("fun_c", "ibl_c", "frag",
    [("vec3 F = F_Schlick(m.f0, VdotH);", "vec3 F = F_Schlick(m.f0, g.NdotV);")],
    "fresnel-uses-ndotv", LIG, False, "F_Schlick(f0, NdotV) in punctualLight")
bug("f0m_b", "ibl_b", "frag",
    [("s.F0 = mix(vec3(0.04), s.baseColor, s.metallic);", "s.F0 = vec3(0.04);")],
    "f0-not-mixed-by-metallic", MAT, False, "F0 = vec3(0.04) for every material")
bug("f0m_c", "ibl_c", "frag",
    [("m.f0 = mix(vec3(0.04), m.albedo, m.metallic);", "m.f0 = vec3(0.04);")],
    "f0-not-mixed-by-metallic", DEF, True, "m.f0 = vec3(0.04), metals keep the dielectric F0")
bug("ldf_d", "direct", "frag",
    [("vec3 L = normalize(position_lumieres[i] - position_monde);",
      "vec3 L = normalize(position_monde - position_lumieres[i]);")],
    "light-direction-flipped", LIG, False, "L = normalize(fragment - light)")
bug("ldf_p", "phong", "frag",
    [("vec3 lightVec = worldToTangent * (u_lightPos - fragPos);",
      "vec3 lightVec = worldToTangent * (fragPos - u_lightPos);")],
    "light-direction-flipped", DEF, True, "Blinn-Phong: light vector fragPos - lightPos")
bug("dg_a_twice", "ibl_a", "frag",
    [("color = pow(color, vec3(1.0 / 2.2));\n",
      "color = pow(color, vec3(1.0 / 2.2));\n    // gamma correct\n    color = pow(color, vec3(1.0/2.2));\n")],
    "double-gamma", MAT, False, "pow(1/2.2) applied twice after Reinhard")
bug("dg_m_gamma_then_srgb", "mirror", "frag",
    [("vec3 env = texture(envMap, r).rgb;", "vec3 env = pow(texture(envMap, r).rgb, vec3(1.0 / 2.2));")],
    "double-gamma", MAT, True, "pow(1/2.2) on the lookup, then the sRGB encode")
bug("uvf_c_vert", "ibl_c", "vert",
    [("v_UV = a_UV;", "v_UV = vec2(a_UV.x, 1.0 - a_UV.y);")],
    "uv-v-flipped", DEF, False, "vertex shader flips v: (u, 1 - v) (stbi flip habit)")
bug("uvf_a", "ibl_a", "frag",
    [("    // ---- read the material", "    vec2 st = vec2(fIn.uv.x, 1.0 - fIn.uv.y);\n\n    // ---- read the material"),
     ("fIn.uv)", "st)", "all")],
    "uv-v-flipped", MAT, True, "every texture read at vec2(uv.x, 1 - uv.y)")
bug("em_a_not_added", "ibl_a", "frag",
    [("vec3 color = ambient + Lo + emissive;", "vec3 color = ambient + Lo;")],
    "emissive-missing", MAT, False, "emissive computed but never added to the colour")
bug("em_b_none", "ibl_b", "frag",
    [("uniform vec3 emissiveFactor;\n", ""),
     ("uniform sampler2D emissiveTexture;\n", ""),
     ("    vec3 emission;\n", ""),
     ("    s.emission = emissiveFactor * texture(emissiveTexture, v_uv).rgb;\n", ""),
     ("vec3 color = s.emission;", "vec3 color = vec3(0.0);")],
    "emissive-missing", MAT, True, "no emission at all in the program (no emissive uniforms)")
bug("kil_d", "direct", "frag",
    [("    float r = rugosite + 1.0;\n    float k = (r * r) / 8.0;", "    float a = rugosite * rugosite;\n    float k = a / 2.0;")],
    "k-ibl-for-lights", LIG, False, "Schlick-GGX k = alpha / 2 for the point lights")
bug("kil_c", "ibl_c", "frag",
    [("    // k for analytic lights (Karis): (r + 1)^2 / 8\n"
      "    float k = (m.perceptualRoughness + 1.0) * (m.perceptualRoughness + 1.0) * 0.125;",
      "    // Schlick-GGX k\n    float k = m.alphaRoughness * 0.5;")],
    "k-ibl-for-lights", LIG, False, "k = alphaRoughness * 0.5 in punctualLight")
bug("las_c", "ibl_c", "frag",
    [("vec2 brdfSamplePoint = vec2(g.NdotV, m.perceptualRoughness);",
      "vec2 brdfSamplePoint = vec2(m.perceptualRoughness, g.NdotV);")],
    "lut-axes-swapped", DEF, False, "LUT sampled at vec2(roughness, NdotV)")
bug("las_a", "ibl_a", "frag",
    [("texture(uBRDF, vec2(NdotV, rough))", "texture(uBRDF, vec2(rough, NdotV))")],
    "lut-axes-swapped", MAT, True, "envBRDF = texture(uBRDF, vec2(rough, NdotV))")
bug("osi_a", "ibl_a", "frag",
    [("float ao = mix(1.0, aoTex, uAOAmount);", "float ao = aoTex;")],
    "occlusion-strength-ignored", MAT, False, "ao = texture R, uAOAmount declared and unused")
bug("osi_c", "ibl_c", "frag",
    [("float ao = 1.0 + u_OcclusionStrength * (occlusion - 1.0);", "float ao = occlusion;")],
    "occlusion-strength-ignored", LIG, False, "ao = occlusion texel, no strength")
bug("idk_b", "ibl_b", "frag",
    [("return (kd * diffuse + specular) * s.occlusion;", "return (diffuse + specular) * s.occlusion;")],
    "ibl-diffuse-missing-kd", MAT, False, "IBL diffuse added without kD")
bug("idk_a", "ibl_a", "frag",
    [("vec3 diffuseIBL = kDiff * irradiance * albedo;", "vec3 diffuseIBL = irradiance * albedo;")],
    "ibl-diffuse-missing-kd", MAT, True, "diffuseIBL = irradiance * albedo (kDiff computed, unused)")

# ================================================================ vertex stage and frames
# (second batch; each entry records checkFailsOnScene, the exit code of plumb check on its
# scene: a bug that cannot show on the scene, e.g. the model matrix left out where every
# model matrix is the identity, passes there)

# ---------------------------------------------------------------- model-matrix-missing
bug("mmm_a_glpos", "ibl_a", "vert",
    [("gl_Position = uProj * uView * world;", "gl_Position = uProj * uView * vec4(inPosition, 1.0);")],
    "model-matrix-missing", MAT, False,
    "gl_Position = uProj * uView * vec4(inPosition, 1): object-space position projected, posWS right",
    fails=True)
bug("mmm_m_glpos", "mirror", "vert",
    [("gl_Position = P * V * vec4(worldPos, 1.0);", "gl_Position = P * V * vec4(aPos, 1.0);")],
    "model-matrix-missing", MAT, True,
    "gl_Position = P * V * vec4(aPos, 1): aPos where worldPos was meant, worldPos itself right",
    fails=True)
bug("mmm_p_worldpos", "phong", "vert",
    [("fragPos = vec3(u_model * vec4(vertPos, 1.0));", "fragPos = vertPos;")],
    "model-matrix-missing", DEF, False,
    "Blinn-Phong: fragPos = vertPos (object space) for the lighting, gl_Position keeps u_model",
    fails=True)
bug("mmm_b_worldpos", "ibl_b", "vert",
    [("v_worldPos = (model * vec4(position, 1.0)).xyz;", "v_worldPos = position;"),
     ("gl_Position = projection * (view * vec4(v_worldPos, 1.0));",
      "gl_Position = projection * (view * (model * vec4(position, 1.0)));")],
    "model-matrix-missing", LIG, False,
    "v_worldPos = position (no model) for the lighting, gl_Position = projection * view * model * position right",
    fails=True)
bug("mmm_d_both", "direct", "vert",
    [("position_monde = vec3(model * vec4(position, 1.0));", "position_monde = position;")],
    "model-matrix-missing", LIG, True,
    "position_monde = position: no model matrix, neither for the lighting nor for gl_Position (built from it)",
    fails=True)
bug("mmm_c_both", "ibl_c", "vert",
    [("vec4 p = u_ModelMatrix * vec4(a_Position, 1.0);", "vec4 p = vec4(a_Position, 1.0);")],
    "model-matrix-missing", NMP, False,
    "p = vec4(a_Position, 1): v_Position and gl_Position without u_ModelMatrix (the normal matrix still from it)",
    fails=False, shows_on=DEF)

# ---------------------------------------------------------------- view-projection-missing
bug("vpm_b_noview", "ibl_b", "vert",
    [("gl_Position = projection * (view * vec4(v_worldPos, 1.0));",
      "gl_Position = projection * vec4(v_worldPos, 1.0);")],
    "view-projection-missing", MAT, False,
    "gl_Position = projection * worldPos: the view matrix left out",
    fails=True)
bug("vpm_p_noview", "phong", "vert",
    [("gl_Position = u_projection * u_view * u_model * vec4(vertPos, 1.0);",
      "gl_Position = u_projection * u_model * vec4(vertPos, 1.0);")],
    "view-projection-missing", DEF, False,
    "Blinn-Phong: gl_Position = u_projection * u_model * vertPos, u_view left out",
    fails=True)
bug("vpm_d_noproj", "direct", "vert",
    [("gl_Position = projection * view * vec4(position_monde, 1.0);",
      "gl_Position = view * vec4(position_monde, 1.0);")],
    "view-projection-missing", LIG, False,
    "gl_Position = view * position_monde: the projection left out",
    fails=True)
bug("vpm_c_noproj", "ibl_c", "vert",
    [("gl_Position = u_ProjectionMatrix * u_ViewMatrix * p;", "gl_Position = u_ViewMatrix * p;")],
    "view-projection-missing", DEF, True,
    "gl_Position = u_ViewMatrix * p: u_ProjectionMatrix declared and unused",
    fails=True)
bug("vpm_m_neither", "mirror", "vert",
    [("gl_Position = P * V * vec4(worldPos, 1.0);", "gl_Position = vec4(worldPos, 1.0);")],
    "view-projection-missing", MAT, True,
    "gl_Position = vec4(worldPos, 1): neither V nor P (first-triangle habit)",
    fails=True)

# ---------------------------------------------------------------- normal-matrix-missing
bug("nmm_a_raw", "ibl_a", "vert",
    [("vOut.nrmWS = uNormalMat * inNormal;", "vOut.nrmWS = inNormal;")],
    "normal-matrix-missing", MAT, False,
    "nrmWS = inNormal: the object-space normal passed on untransformed (uNormalMat declared, unused)",
    fails=False, shows_on=TAN)
bug("nmm_m_raw", "mirror", "vert",
    [("worldNormal = N_mat * aNormal;", "worldNormal = aNormal;")],
    "normal-matrix-missing", TAN, False,
    "mirror: worldNormal = aNormal, N_mat declared and unused",
    fails=True)
bug("nmm_c_model3", "ibl_c", "vert",
    [("v_Normal = normalMat * a_Normal;", "v_Normal = mat3(u_ModelMatrix) * a_Normal;")],
    "normal-matrix-missing", TAN, False,
    "v_Normal = mat3(u_ModelMatrix) * a_Normal: normalMat computed on the line above and not used",
    fails=True)
bug("nmm_p_model3", "phong", "vert",
    [("fragNormal = u_normalMatrix * vertNormal;", "fragNormal = mat3(u_model) * vertNormal;")],
    "normal-matrix-missing", TAN, True,
    "Blinn-Phong: fragNormal = mat3(u_model) * vertNormal, like the tangent (wrong under non-uniform scale)",
    fails=True)
bug("nmm_d_view", "direct", "vert",
    [("normale_monde = normalMatrix * normal;",
      "normale_monde = mat3(transpose(inverse(view * model))) * normal;")],
    "normal-matrix-missing", LIG, False,
    "normale_monde = mat3(transpose(inverse(view * model))) * normal: a view-space normal (LearnOpenGL's view-space exercise) under world-space lighting",
    fails=True)
bug("nmm_b_view", "ibl_b", "vert",
    [("v_normal = normalMatrix * normal;", "v_normal = mat3(view) * normalMatrix * normal;"),
     ("v_tangent = mat3(model) * tangent.xyz;", "v_tangent = mat3(view) * mat3(model) * tangent.xyz;")],
    "normal-matrix-missing", MAT, True,
    "normal and tangent brought to view space (mat3(view) * normalMatrix * normal), position and lighting in world space",
    fails=True)

# ---------------------------------------------------------------- tbn-transposed
bug("tbt_b_transpose", "ibl_b", "frag",
    [("return normalize(tbn * normalize(m));", "return normalize(transpose(tbn) * normalize(m));")],
    "tbn-transposed", TAN, False,
    "normalize(transpose(tbn) * m): the tangent-to-world matrix transposed",
    fails=True)
bug("tbt_c_transpose", "ibl_c", "frag",
    [("g.n = normalize(mat3(t, b, ng) * ntex);", "g.n = normalize(transpose(mat3(t, b, ng)) * ntex);")],
    "tbn-transposed", DEF, False,
    "g.n = normalize(transpose(mat3(t, b, ng)) * ntex)",
    fails=True)
bug("tbt_a_dots", "ibl_a", "frag",
    [("vec3 N = normalize(tsN.x * t0 + tsN.y * b0 + tsN.z * n0);",
      "vec3 N = normalize(vec3(dot(tsN, t0), dot(tsN, b0), dot(tsN, n0)));")],
    "tbn-transposed", MAT, False,
    "N = (tsN.t, tsN.b, tsN.n): the TBN product written as three dot products, i.e. transpose(TBN) * tsN",
    fails=True)
bug("tbt_p_not_transposed", "phong", "frag",
    [("mat3 worldToTangent = transpose(mat3(T, B, N));", "mat3 worldToTangent = mat3(T, B, N);")],
    "tbn-transposed", DEF, False,
    "Blinn-Phong: worldToTangent = mat3(T, B, N), the transpose forgotten, light and view taken to tangent space with the TBN itself",
    fails=True)
bug("tbt_d_rowvec", "direct", "frag",
    [("return normalize(mat3(T, B, N) * n);", "return normalize(n * mat3(T, B, N));")],
    "tbn-transposed", TAN, True,
    "normalize(n * mat3(T, B, N)): the vector on the left (row vector), i.e. transpose(TBN) * n",
    fails=True)
bug("tbt_p_rowvec", "phong", "frag",
    [("vec3 lightVec = worldToTangent * (u_lightPos - fragPos);",
      "vec3 lightVec = (u_lightPos - fragPos) * worldToTangent;"),
     ("vec3 viewDir = normalize(worldToTangent * (u_eye - fragPos));",
      "vec3 viewDir = normalize((u_eye - fragPos) * worldToTangent);")],
    "tbn-transposed", TAN, True,
    "Blinn-Phong: light and view vectors multiplied on the left, v * worldToTangent = TBN * v instead of transpose(TBN) * v",
    fails=True)

# ---------------------------------------------------------------- view-space-mixed
bug("vsm_a_view_pos", "ibl_a", "vert",
    [("vOut.posWS = world.xyz;", "vOut.posWS = (uView * world).xyz;")],
    "view-space-mixed", LIG, False,
    "posWS = (uView * world).xyz: a view-space position, the lights and uViewPos world-space; gl_Position right",
    fails=True)
bug("vsm_d_view_pos", "direct", "vert",
    [("position_monde = vec3(model * vec4(position, 1.0));",
      "position_monde = vec3(view * model * vec4(position, 1.0));"),
     ("gl_Position = projection * view * vec4(position_monde, 1.0);",
      "gl_Position = projection * vec4(position_monde, 1.0);")],
    "view-space-mixed", LIG, False,
    "position_monde = view * model * position (gl_Position = projection * it, right), lights and camera world-space",
    fails=True)
bug("vsm_b_origin", "ibl_b", "frag",
    [("s.V = normalize(cameraPosition - v_worldPos);", "s.V = normalize(-v_worldPos);")],
    "view-space-mixed", MAT, False,
    "V = normalize(-v_worldPos): the camera taken at the origin (view-space habit), v_worldPos world-space",
    fails=True)
bug("vsm_c_light_view", "ibl_c", "frag",
    [("uniform vec3 u_Camera;\n", "uniform vec3 u_Camera;\nuniform mat4 u_ViewMatrix;\n"),
     ("        color += punctualLight(material, geo, u_LightPositions[i], u_LightIntensities[i]);",
      "        vec3 lightPosView = vec3(u_ViewMatrix * vec4(u_LightPositions[i], 1.0));\n"
      "        color += punctualLight(material, geo, lightPosView, u_LightIntensities[i]);")],
    "view-space-mixed", LIG, False,
    "light positions brought to view space (u_ViewMatrix * light) in the fragment shader, v_Position world-space",
    fails=True)
bug("vsm_m_origin", "mirror", "frag",
    [("vec3 incident = normalize(worldPos - eyeWorld);   // eye -> surface",
      "vec3 incident = normalize(worldPos);   // eye -> surface")],
    "view-space-mixed", MAT, False,
    "mirror: incident = normalize(worldPos), the eye taken at the origin, eyeWorld declared and unused",
    fails=True)
bug("vsm_p_view_pos", "phong", "vert",
    [("fragPos = vec3(u_model * vec4(vertPos, 1.0));", "fragPos = vec3(u_view * u_model * vec4(vertPos, 1.0));")],
    "view-space-mixed", DEF, True,
    "Blinn-Phong: fragPos = u_view * u_model * vertPos (view space), u_lightPos and u_eye world-space",
    fails=True)

# double-gamma, second form: the code is the clean Blinn-Phong (gamma 2.2 in the shader),
# the declared output encoding is linear.
DECLARED = [
    ("dg_p_declared_linear", "phong", "double-gamma", DEF, False,
     "Blinn-Phong code gamma-encodes (pow 1/2.2) but the output encoding is declared linear", "linear"),
]


def apply(text, edits, name):
    for e in edits:
        old, new = e[0], e[1]
        n = text.count(old)
        if len(e) > 2 and e[2] == "all":
            assert n >= 1, (name, old)
            text = text.replace(old, new)
        else:
            assert n == 1, (name, old, n)
            text = text.replace(old, new)
    return text


def main():
    manifest = []
    for name, base, scene, others, form in CLEAN:
        vert, frag, bind, enc = BASES[base]
        manifest.append(dict(name=name, vert=vert, frag=frag, bindings=bind, outputEncoding=enc,
                             scene=scene, expect="clean", heldout=False, form=form,
                             alsoCleanOn=others))
    names = set()
    for v in V:
        assert v["name"] not in names, v["name"]
        names.add(v["name"])
        vert, frag, bind, enc = BASES[v["base"]]
        src = vert if v["stage"] == "vert" else frag
        ext = ".vert" if v["stage"] == "vert" else ".frag"
        with open(os.path.join(HERE, src)) as f:
            text = f.read()
        out = apply(text, v["edits"], v["name"])
        assert out != text
        rel = "%s/bugs/%s%s" % (v["base"], v["name"], ext)
        with open(os.path.join(HERE, rel), "w") as f:
            f.write(out)
        if v["stage"] == "vert":
            vert = rel
        else:
            frag = rel
        manifest.append(dict(name=v["name"], vert=vert, frag=frag, bindings=bind,
                             outputEncoding=v["encoding"] or enc, scene=v["scene"],
                             expect=v["expect"], heldout=v["heldout"], form=v["form"]))
        if v["shows_on"]:
            manifest[-1]["showsOn"] = v["shows_on"]
        if v["fails"] is not None:
            manifest[-1]["checkFailsOnScene"] = v["fails"]
    for name, base, expect, scene, held, form, enc in DECLARED:
        vert, frag, bind, _ = BASES[base]
        manifest.append(dict(name=name, vert=vert, frag=frag, bindings=bind, outputEncoding=enc,
                             scene=scene, expect=expect, heldout=held, form=form))
    with open(os.path.join(HERE, "manifest.json"), "w") as f:
        json.dump(manifest, f, indent=1)
        f.write("\n")
    print(len(manifest), "programs")


if __name__ == "__main__":
    main()
