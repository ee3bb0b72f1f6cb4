// The half vector of a light and a view direction. GLSL twin of half_vector.h (same name,
// arguments and doc line; keep the two side by side when editing either).
// GLSL 330/410: function definitions only, no #version, no main; #included textually.
#ifndef PLUMB_HALF_VECTOR_GLSL
#define PLUMB_HALF_VECTOR_GLSL

// h = (v + l) / |v + l| (Walter et al. 2007, eq. 13, for reflection), v and l unit and
// pointing away from the surface; `fallback` (the shading normal) where v + l vanishes
// (l = -v: then NoL or NoV is 0 after clamping, so the term it enters is 0 anyway, and no
// NaN leaves here). Written as a division by the square root, not normalize(), so that
// both languages round alike.
vec3 halfVector(vec3 v, vec3 l, vec3 fallback) {
    vec3 vl = v + l;
    float len2 = dot(vl, vl);
    return len2 > 1e-12 ? vl / sqrt(len2) : fallback;
}

#endif
