// Tangent-space normal mapping, identical on both sides (docs/CONVENTIONS.md "Normal mapping").
// C++ twin: normal_map.h. Tangent space is OpenGL's (+Y up in the image), as glTF 2.0
// specifies for normalTexture (section 3.9.3).

// The shading normal from a normal-map texel (rgb in [0, 1], linear), the interpolated
// (unnormalised) vertex normal N and tangent T with handedness w, and normalScale.
// glTF 2.0 section 3.9.3: n_ts = normalize((texel * 2 - 1) * vec3(scale, scale, 1)).
// The frame: N normalised, T Gram-Schmidt orthogonalised against N, B = w cross(N, T),
// n = normalize(T n_ts.x + B n_ts.y + N n_ts.z).
// The tangent-space switches (materials/mistakes.h) sit at the lines they change, as the
// Mistakes policy of normal_map.h reads them.
vec3 perturbNormal(vec3 texel, float normalScale, vec3 N, vec3 T, float w) {
#ifdef PLUMB_MISTAKE_NORMAL_GREEN_FLIPPED
    texel.y = 1.0 - texel.y;
#endif
#ifdef PLUMB_MISTAKE_NORMAL_MAP_NOT_REMAPPED
    vec3 t = texel;
#else
    vec3 t = texel * 2.0 - 1.0;
#endif
    t.x *= normalScale;
    t.y *= normalScale;
    vec3 nts = normalize(t);
    N = normalize(N);
#ifdef PLUMB_MISTAKE_TBN_NOT_ORTHOGONALIZED
    T = normalize(T);
#else
    T = normalize(T - N * dot(N, T));
#endif
#ifdef PLUMB_MISTAKE_TANGENT_HANDEDNESS_IGNORED
    vec3 B = cross(N, T);
#else
    vec3 B = w * cross(N, T);
#endif
#ifdef PLUMB_MISTAKE_TBN_TRANSPOSED
    return normalize(transpose(mat3(T, B, N)) * nts);
#else
    return normalize(T * nts.x + B * nts.y + N * nts.z);
#endif
}
