// The directions a program looks its environment up in. GLSL twin of environment_lookup.h
// (same names, arguments and doc lines; keep the two side by side when editing either).
#ifndef PLUMB_ENVIRONMENT_LOOKUP_GLSL
#define PLUMB_ENVIRONMENT_LOOKUP_GLSL

// The mirror direction of the view: reflect(-v, n) = 2 (n.v) n - v, v unit and pointing away
// from the surface (GLSL's reflect takes the incident direction, towards the surface).
// reflect-wrong-incident: reflect(v, n) = -reflect(-v, n).
vec3 reflectView(vec3 v, vec3 n) {
#ifdef PLUMB_MISTAKE_REFLECT_WRONG_INCIDENT
    return reflect(v, n);
#else
    return 2.0 * dot(n, v) * n - v;
#endif
}

// The direction passed to texture(cube, d): d as it is (world space, GL's face table).
// cubemap-lookup-remapped: PLUMB_MISTAKE_CUBEMAP_LOOKUP_REMAPPED(d) is the permuted direction
// (cubePermutationGlsl, materials/mistakes.h).
vec3 cubeLookup(vec3 d) {
#ifdef PLUMB_MISTAKE_CUBEMAP_LOOKUP_REMAPPED
    return PLUMB_MISTAKE_CUBEMAP_LOOKUP_REMAPPED(d);
#else
    return d;
#endif
}

#endif  // PLUMB_ENVIRONMENT_LOOKUP_GLSL
