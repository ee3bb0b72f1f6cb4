#version 410 core
// The irradiance convolution of a LearnOpenGL-style renderer, done on the GPU (plumb raster
// --gpu-precompute): texel = (1/pi) int L(l) max(n.l, 0) dl over the cosine-weighted
// hemisphere of the texel's centre direction n (docs/CONVENTIONS.md "Image-based lighting";
// a white environment gives 1).
//
// Method: a deterministic quadrature over the texels of one box-filtered mip of the source
// (the 64^2 level, or level 0 when the environment is smaller): each texel's radiance
// (bilinear at its centre = the texel) times max(n.l, 0) times its exact solid angle
// d omega = (2 / m)^2 / |d|^3 (d the unnormalised direction with |major axis| = 1), divided
// by the same sum for L = 1 (the quadrature's own pi: a white environment then gives exactly
// 1, and the centre-point rule's error in the solid angles cancels to first order).
// Cosine-weighted Hammersley sampling was measured and rejected: a studio HDR's small bright
// lights leave 29% max error at 16384 samples, and filtered importance sampling (source
// mips per sample) 113% at 1024 (its blur leaks lights across the horizon); the texel sum is
// within the measured figures of README "plumb raster". `sampleCount` is unused here.
in vec3 localPos;
uniform samplerCube environmentMap;  // the radiance, level 0 + box-filtered mips
uniform float resolution;            // its level-0 face size, texels

layout(location = 0) out vec4 FragColor;

const float kSourceSize = 64.0;  // the mip the sum runs over (at most)

// The direction through face coordinates (s, t) of `face` (precompute.vert's table).
vec3 faceDirection(int face, float s, float t) {
    float sc = 2.0 * s - 1.0, tc = 2.0 * t - 1.0;
    if (face == 0) return vec3(1.0, -tc, -sc);
    if (face == 1) return vec3(-1.0, -tc, sc);
    if (face == 2) return vec3(sc, 1.0, tc);
    if (face == 3) return vec3(sc, -1.0, -tc);
    if (face == 4) return vec3(sc, -tc, 1.0);
    return vec3(-sc, -tc, -1.0);
}

void main() {
    vec3 n = normalize(localPos);
    float m = min(resolution, kSourceSize);
    float lod = log2(resolution / m);
    int size = int(m);
    float texelArea = 4.0 / (m * m);  // of a face texel on the |ma| = 1 plane
    vec3 sum = vec3(0.0);
    float weight = 0.0;  // the quadrature of int max(n.l, 0) dl = pi
    for (int f = 0; f < 6; ++f)
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                vec3 d = faceDirection(f, (float(x) + 0.5) / m, (float(y) + 0.5) / m);
                float len = length(d);
                float NoL = dot(n, d) / len;
                if (NoL <= 0.0) continue;
                float omega = texelArea / (len * len * len);
                sum += textureLod(environmentMap, d, lod).rgb * NoL * omega;
                weight += NoL * omega;
            }
#ifdef PLUMB_MISTAKE_IRRADIANCE_MISSING_INV_PI
    vec3 irradiance = sum;  // L cos summed, not divided by its own quadrature of pi
#else
    vec3 irradiance = sum / weight;
#endif
    FragColor = vec4(irradiance, 1.0);
}
