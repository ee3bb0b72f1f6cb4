// What a program writes to fragColor, from the colour its kernel computed: the colour as it
// is (plumb reads it back decoded as the declared --output-encoding). The switches are the
// catalogue's output mistakes (materials/mistakes.h). Their C++ side is
// applyOutputMistakes (src/diagnose/hypothesis_shading.h), which also applies the declared
// decoding plumb does when it reads the image back.
#ifndef PLUMB_OUTPUT_GLSL
#define PLUMB_OUTPUT_GLSL

vec3 programOutput(vec3 c) {
#ifdef PLUMB_MISTAKE_TONEMAP_NOT_DISABLED
    c = c / (c + vec3(1.0));  // Reinhard left in
#endif
#if defined(PLUMB_MISTAKE_DOUBLE_GAMMA) || defined(PLUMB_MISTAKE_GAMMA_2_2_VS_SRGB)
    c = pow(c, vec3(1.0 / 2.2));
#endif
#ifdef PLUMB_MISTAKE_EXPOSURE_SCALE
    c *= PLUMB_MISTAKE_EXPOSURE_SCALE;
#endif
#ifdef PLUMB_MISTAKE_OUTPUT_GAMMA
    c = pow(c, vec3(PLUMB_MISTAKE_OUTPUT_GAMMA));
#endif
    return c;
}

#endif  // PLUMB_OUTPUT_GLSL
