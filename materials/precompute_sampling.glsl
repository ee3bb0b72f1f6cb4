// Quasi-random sampling for the GPU precomputation of the split-sum tables (the reference
// precompute shaders; C++ has no twin: the CPU tables use a deterministic quadrature,
// src/env/ibl_tables.cpp). GLSL 410: function definitions only, #included.
#ifndef PLUMB_PRECOMPUTE_SAMPLING_GLSL
#define PLUMB_PRECOMPUTE_SAMPLING_GLSL

#ifndef PLUMB_PI
#define PLUMB_PI 3.14159265358979323846
#endif

// Hammersley 1964; Dammertz 2012, "Hammersley Points on the Hemisphere": point i of n,
// (i / n, radical inverse of i in base 2).
vec2 hammersley(int i, int n) {
    return vec2(float(i) / float(n), float(bitfieldReverse(uint(i))) * 2.3283064365386963e-10);
}

// Duff et al. 2017, "Building an Orthonormal Basis, Revisited": (t, b, n), t x b = n.
mat3 frameFromNormal(vec3 n) {
    float sign = n.z >= 0.0 ? 1.0 : -1.0;
    float a = -1.0 / (sign + n.z);
    float b = n.x * n.y * a;
    vec3 t = vec3(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
    vec3 bt = vec3(b, sign + n.y * n.y * a, -n.y);
    return mat3(t, bt, n);
}

// Malley's method: a cosine-distributed direction about +z, pdf = cos(theta) / pi.
vec3 sampleCosineLocal(vec2 xi) {
    float r = sqrt(xi.x), phi = 2.0 * PLUMB_PI * xi.y;
    return vec3(r * cos(phi), r * sin(phi), sqrt(max(1.0 - xi.x, 0.0)));
}

// Karis 2013, "Real Shading in Unreal Engine 4" (ImportanceSampleGGX): a half vector about +z
// distributed as D_GGX(h) NoH, cos^2 theta = (1 - xi.x) / (1 + (alpha^2 - 1) xi.x).
vec3 sampleGgxLocal(vec2 xi, float alpha) {
    float alpha2 = alpha * alpha;
    float phi = 2.0 * PLUMB_PI * xi.y;
    float cosTheta = sqrt((1.0 - xi.x) / (1.0 + (alpha2 - 1.0) * xi.x));
    float sinTheta = sqrt(max(1.0 - cosTheta * cosTheta, 0.0));
    return vec3(sinTheta * cos(phi), sinTheta * sin(phi), cosTheta);
}

// Heitz 2018, "Sampling the GGX Distribution of Visible Normals", JCGT 7(4), listing 1: a
// half vector about +z distributed as the visible normals of v (local, v.z > 0),
// D_v(h) = G1(v) max(v.h, 0) D(h) / v.z with the exact Smith G1; l = reflect(-v, h) then
// has pdf G1(v) D(h) / (4 v.z). (C++ twin of the idea: sampleGgxVndf in materials/sampling.h.)
vec3 sampleGgxVndfLocal(vec3 v, float alpha, vec2 xi) {
    vec3 vh = normalize(vec3(alpha * v.x, alpha * v.y, v.z));
    float lensq = vh.x * vh.x + vh.y * vh.y;
    vec3 t1 = lensq > 0.0 ? vec3(-vh.y, vh.x, 0.0) * inversesqrt(lensq) : vec3(1.0, 0.0, 0.0);
    vec3 t2 = cross(vh, t1);
    float r = sqrt(xi.x), phi = 2.0 * PLUMB_PI * xi.y;
    float p1 = r * cos(phi), p2 = r * sin(phi);
    float s = 0.5 * (1.0 + vh.z);
    p2 = (1.0 - s) * sqrt(max(1.0 - p1 * p1, 0.0)) + s * p2;
    vec3 nh = p1 * t1 + p2 * t2 + sqrt(max(1.0 - p1 * p1 - p2 * p2, 0.0)) * vh;
    return normalize(vec3(alpha * nh.x, alpha * nh.y, max(nh.z, 0.0)));
}

// Colbert and Krivanek 2007, "GPU-Based Importance Sampling" (GPU Gems 3, ch. 20): the source
// mip level whose texel solid angle matches a sample's, lod = 0.5 log2(omega_s / omega_p),
// omega_s = 1 / (n pdf), omega_p = 4 pi / (6 size^2) (a level-0 texel, on average), plus
// their bias of one level (measured here: it halves the worst prefilter texel's error).
float filteredLod(float pdf, int n, float size) {
    float omegaS = 1.0 / (float(n) * pdf);
    float omegaP = 4.0 * PLUMB_PI / (6.0 * size * size);
    return max(0.5 * log2(omegaS / omegaP) + 1.0, 0.0);
}

#endif  // PLUMB_PRECOMPUTE_SAMPLING_GLSL
