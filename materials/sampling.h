// Sampling the BRDFs of brdf.h in the path tracer (docs/CONVENTIONS.md "Sampling in the
// path tracer"). C++ only: the rasterizer does not sample (no GLSL twin).
//
// Conventions. A local frame has z = n (Frame, below); "Local" vectors are in it. Directions
// point away from the surface. A pdf is a density over solid angle on the whole sphere of l.
// Samples below the shading normal's horizon (NoL <= 0: f NoL = 0 there,
// docs/CONVENTIONS.md "Below the horizon") are returned invalid (pdf = 0): the probability
// of such a sample is simply missing from the mixture's pdf, which then integrates to less
// than 1 over the upper hemisphere (the VNDF lobe reflects some half vectors below it).
// This is the usual convention (pbrt-v4, Mitsuba 3) and keeps pdfBrdf() the exact density
// of valid samples.
//
// The pieces:
//  - Frame::fromNormal        Duff et al. 2017, "Building an Orthonormal Basis, Revisited"
//  - squareToConcentricDisk   Shirley and Chiu 1997, "A Low Distortion Map Between Disk and
//                             Square"
//  - sampleCosineHemisphere   Malley's method (project the disk up): pdf = NoL / pi
//  - sampleGgxVndf            Heitz 2018, "Sampling the GGX Distribution of Visible Normals",
//                             JCGT 7(4): h with density D_v(h) = G1(v) max(0, v.h) D(h) / NoV
//                             (Heitz and d'Eon 2014, with the exact Smith G1, whatever the
//                             profile's G: docs/CONVENTIONS.md "Sampling in the path
//                             tracer")
//  - pdfGgxReflection         the density of l = reflect(-v, h): D_v(h) / (4 VoH) (Walter et
//                             al. 2007 eq. 14), = G1(v) D(h) / (4 NoV)
//  - sampleBrdf / pdfBrdf     the one-sample mixture of the two lobes (Veach 1997, ch. 9),
//                             the specular lobe chosen with specularSamplingProbability()
#pragma once

#include <cmath>
#include <glm/glm.hpp>
#include <glm/gtc/constants.hpp>

#include "core/luminance.h"
#include "materials/brdf.h"
#include "materials/environment_lookup.h"
#include "materials/ggx.h"
#include "materials/profile.h"

namespace plumb {

// ---- Local frame --------------------------------------------------------------------------

// An orthonormal, right-handed frame (t, b, n), t x b = n.
struct Frame {
    glm::vec3 t{1.f, 0.f, 0.f};
    glm::vec3 b{0.f, 1.f, 0.f};
    glm::vec3 n{0.f, 0.f, 1.f};

    // Duff, Burgess, Christensen, Hery, Kensler, Liani, Villemin 2017, "Building an
    // Orthonormal Basis, Revisited", JCGT 6(1), listing 3: branchless and continuous except
    // across n.z = 0's sign switch, exact to float precision for every unit n (Frisvad's 2012
    // construction, with its singularity at n.z = -1 removed by copysign).
    static Frame fromNormal(glm::vec3 n) {
        const float sign = std::copysign(1.f, n.z);
        const float a = -1.f / (sign + n.z);
        const float bxy = n.x * n.y * a;
        Frame f;
        f.t = glm::vec3(1.f + sign * n.x * n.x * a, sign * bxy, -sign * n.x);
        f.b = glm::vec3(bxy, sign + n.y * n.y * a, -n.y);
        f.n = n;
        return f;
    }
    glm::vec3 toLocal(glm::vec3 w) const {
        return glm::vec3(glm::dot(w, t), glm::dot(w, b), glm::dot(w, n));
    }
    glm::vec3 toWorld(glm::vec3 w) const { return w.x * t + w.y * b + w.z * n; }
};

// ---- Cosine-weighted hemisphere -------------------------------------------------------------

// Shirley and Chiu 1997, "A Low Distortion Map Between Disk and Square", JGT 2(3): the
// concentric map of [0,1)^2 onto the unit disk (area-preserving: uniform in, uniform out).
// Each of the four triangular sectors of [-1,1]^2 maps to a quarter of the disk, the square's
// "radius" max(|x|, |y|) becoming the disk's radius.
inline glm::vec2 squareToConcentricDisk(glm::vec2 u) {
    const glm::vec2 s = 2.f * u - glm::vec2(1.f);
    if (s.x == 0.f && s.y == 0.f) return glm::vec2(0.f);
    const float quarterPi = glm::quarter_pi<float>();
    float r, phi;
    if (std::abs(s.x) > std::abs(s.y)) {
        r = s.x;
        phi = quarterPi * (s.y / s.x);
    } else {
        r = s.y;
        phi = 2.f * quarterPi - quarterPi * (s.x / s.y);
    }
    return r * glm::vec2(std::cos(phi), std::sin(phi));
}

// Malley's method (Pharr, Jakob, Humphreys, pbrt-v4 section A.5.3): a uniform point of the disk
// lifted to the hemisphere, z = sqrt(1 - x^2 - y^2), has density cos(theta) / pi.
inline glm::vec3 sampleCosineHemisphere(glm::vec2 u) {
    const glm::vec2 d = squareToConcentricDisk(u);
    const float z = std::sqrt(glm::max(0.f, 1.f - d.x * d.x - d.y * d.y));
    return glm::vec3(d.x, d.y, z);
}

// The density of sampleCosineHemisphere: max(0, NoL) / pi.
inline float pdfCosineHemisphere(glm::vec3 lLocal) {
    return glm::max(lLocal.z, 0.f) * glm::one_over_pi<float>();
}

// ---- GGX visible normals ----------------------------------------------------------------------

// Heitz 2018, "Sampling the GGX Distribution of Visible Normals", JCGT 7(4), section 3 (our own
// implementation of its algorithm). Requires vLocal.z > 0, alpha > 0; returns h (local).
//  1. Stretch v by alpha in x and y: in that space the GGX surface is the hemisphere of
//     alpha = 1 (the distribution of normals of a unit hemisphere is uniform-projected).
//  2. Sample the projected area of the hemisphere seen from vh: a uniform disk point, whose
//     half disk hidden behind the hemisphere's silhouette is squashed onto the visible part:
//     along T2 the disk's lower half is scaled by (1 + vh.z) / 2 (s below).
//  3. Lift the point onto the hemisphere (along vh), and unstretch the normal
//     (normals transform with the inverse transpose: multiply x and y by alpha, renormalise).
inline glm::vec3 sampleGgxVndf(glm::vec3 vLocal, float alpha, glm::vec2 u) {
    // 1. The view direction in the hemisphere configuration.
    const glm::vec3 vh = glm::normalize(glm::vec3(alpha * vLocal.x, alpha * vLocal.y, vLocal.z));
    // An orthonormal basis (T1, T2, vh); T1 is horizontal. At vh = z any T1 will do.
    const float lensq = vh.x * vh.x + vh.y * vh.y;
    const glm::vec3 T1 =
        lensq > 0.f ? glm::vec3(-vh.y, vh.x, 0.f) / std::sqrt(lensq) : glm::vec3(1.f, 0.f, 0.f);
    const glm::vec3 T2 = glm::cross(vh, T1);
    // 2. A uniform point of the unit disk (polar map: the density must be uniform, the
    //    distortion does not matter), then the visible-half squash along T2.
    const float r = std::sqrt(u.x);
    const float phi = 2.f * glm::pi<float>() * u.y;
    const float t1 = r * std::cos(phi);
    float t2 = r * std::sin(phi);
    const float s = 0.5f * (1.f + vh.z);
    t2 = (1.f - s) * std::sqrt(glm::max(0.f, 1.f - t1 * t1)) + s * t2;
    // 3. Project onto the hemisphere, then back to the ellipsoid configuration.
    const float tz = std::sqrt(glm::max(0.f, 1.f - t1 * t1 - t2 * t2));
    const glm::vec3 nh = t1 * T1 + t2 * T2 + tz * vh;
    return glm::normalize(glm::vec3(alpha * nh.x, alpha * nh.y, glm::max(0.f, nh.z)));
}

// Heitz and d'Eon 2014, "Importance Sampling Microfacet-Based BSDFs using the Distribution of
// Visible Normals"; Heitz 2018, section 2: the density of sampleGgxVndf's h,
// D_v(h) = G1(v) max(0, v.h) D(h) / NoV, with the exact Smith G1_Smith. 0 for h.z <= 0
// (D_GGX, even in NoH, does not say so itself) and for vLocal.z <= 0.
inline float pdfGgxVndf(glm::vec3 vLocal, glm::vec3 hLocal, float alpha) {
    if (vLocal.z <= 0.f || hLocal.z <= 0.f) return 0.f;
    const float VoH = glm::dot(vLocal, hLocal);
    if (VoH <= 0.f) return 0.f;
    return G1_Smith(vLocal.z, alpha) * VoH * D_GGX(hLocal.z, alpha) / vLocal.z;
}

// Walter et al. 2007, "Microfacet Models for Refraction through Rough Surfaces", eq. 14 (the
// reflection Jacobian dh/dl = 1 / (4 VoH)); Heitz 2018, section 2: the density of
// l = reflect(-v, h) with h from sampleGgxVndf, D_v(h) / (4 VoH) = G1(v) D(h) / (4 NoV), over
// the whole sphere of l (h = normalize(v + l)); lLocal need not be above the horizon.
inline float pdfGgxReflection(glm::vec3 vLocal, glm::vec3 lLocal, float alpha) {
    const glm::vec3 vl = vLocal + lLocal;
    const float len2 = glm::dot(vl, vl);
    if (!(len2 > 0.f)) return 0.f;
    const glm::vec3 h = vl / std::sqrt(len2);
    const float VoH = glm::dot(vLocal, h);
    if (VoH <= 0.f) return 0.f;
    return pdfGgxVndf(vLocal, h, alpha) / (4.f * VoH);
}

// ---- The mixture of the two lobes -------------------------------------------------------------

// The probability of sampling the specular lobe (the diffuse lobe gets the rest), from an
// estimate of each lobe's albedo: the terms of brdf.h at VoH = NoV (the centre of the specular
// lobe, where l = reflect(-v, n)),
//     specular ~ luminance(F),  diffuse ~ luminance(kD baseColor),
// i.e. learnopengl: s F_Schlick(F0, NoV) and (1 - s F)(1 - metallic) baseColor; gltf:
// (1 - metallic) s Fd + metallic Fm and (1 - metallic)(1 - Fd) baseColor. The estimate only
// steers variance: any probability in (0, 1) is unbiased, so it is clamped to [0.1, 0.9]
// when both lobes are present, and it is 0 or 1 exactly when one lobe is identically 0:
//  - no diffuse lobe: metallic >= 1 or a black baseColor;
//  - no specular lobe: s = 0 (both profiles: s scales every Fresnel term, brdf.h);
//    and NoV <= 0 (the VNDF needs v above the horizon; f's specular part at NoV = 0 is left
//    to light and environment sampling, which have it in their support, through MIS).
inline float specularSamplingProbability(Profile profile, const SurfaceParams &p, float NoV) {
    const bool noSpecular = NoV <= 0.f || p.specularFactor <= 0.f;
    const bool noDiffuse = p.metallic >= 1.f || luminance(p.baseColor) <= 0.f;
    if (noSpecular) return 0.f;
    if (noDiffuse) return 1.f;
    const BrdfTerms t = evalBrdfTerms(profile, p, NoV, NoV, 1.f, NoV, LightKind::Environment);
    const float wSpec = luminance(t.F);
    const float wDiff = luminance(t.kD * p.baseColor);
    if (!(wSpec + wDiff > 0.f)) return 0.5f;
    return glm::clamp(wSpec / (wSpec + wDiff), 0.1f, 0.9f);
}

// A direction drawn by sampleBrdf. `pdf` is the mixture density pdfBrdf(l) of a regular
// sample; for a delta sample (isDelta, the mirror's l = reflect(-v, n)) it is the discrete
// probability of having chosen the delta lobe, and the sample's throughput weight is
// deltaLobeWeight(profile, p, NoV) / pdf (brdf.h). pdf = 0 marks an invalid sample (below the
// horizon): its contribution is 0.
struct BrdfSample {
    glm::vec3 l{0.f};
    float pdf = 0.f;
    bool isDelta = false;
    bool valid() const { return pdf > 0.f; }
};

// The mixture density of l (world space), over solid angle, as sampleBrdf draws it:
//     pdf(l) = P_spec pdfGgxReflection(v, l) + (1 - P_spec) NoL / pi    for NoL > 0, else 0,
// with P_spec = specularSamplingProbability(NoV). For a mirror the delta lobe has no density:
// only the diffuse part (1 - P_spec) NoL / pi is returned (a delta sample is never weighted
// by MIS). Used for the MIS weights of light and environment samples.
inline float pdfBrdf(Profile profile, const SurfaceParams &p, glm::vec3 n, glm::vec3 v,
                     glm::vec3 l) {
    const Frame frame = Frame::fromNormal(n);
    const glm::vec3 vLocal = frame.toLocal(v);
    const glm::vec3 lLocal = frame.toLocal(l);
    if (lLocal.z <= 0.f) return 0.f;
    const float pSpec = specularSamplingProbability(profile, p, vLocal.z);
    float pdf = (1.f - pSpec) * pdfCosineHemisphere(lLocal);
    if (pSpec > 0.f && !isDeltaLobe(p.perceptualRoughness)) {
        const float alpha = alphaFromRoughness(p.perceptualRoughness);
        pdf += pSpec * pdfGgxReflection(vLocal, lLocal, alpha);
    }
    return pdf;
}

// One-sample lobe mixture (Veach 1997, "Robust Monte Carlo Methods for Light Transport
// Simulation", section 9.2.4): uLobe in [0, 1) picks the lobe, u in [0, 1)^2 the direction.
// n, v unit, world space.
inline BrdfSample sampleBrdf(Profile profile, const SurfaceParams &p, glm::vec3 n, glm::vec3 v,
                             float uLobe, glm::vec2 u) {
    const Frame frame = Frame::fromNormal(n);
    const glm::vec3 vLocal = frame.toLocal(v);
    const float pSpec = specularSamplingProbability(profile, p, vLocal.z);
    BrdfSample s;
    glm::vec3 lLocal;
    if (uLobe < pSpec) {
        if (isDeltaLobe(p.perceptualRoughness)) {
            // The mirror: reflect(-v, n), chosen with probability pSpec.
            s.l = reflectView(v, n);
            s.pdf = pSpec;
            s.isDelta = true;
            return s;
        }
        const float alpha = alphaFromRoughness(p.perceptualRoughness);
        const glm::vec3 h = sampleGgxVndf(vLocal, alpha, u);
        lLocal = reflectView(vLocal, h);
    } else {
        lLocal = sampleCosineHemisphere(u);
    }
    if (lLocal.z <= 0.f) return s;  // below the horizon (or on it): invalid
    s.l = frame.toWorld(lLocal);
    s.pdf = pdfBrdf(profile, p, n, v, s.l);
    return s;
}

}  // namespace plumb
