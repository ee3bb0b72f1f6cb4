// Punctual lights seen from a shading point: GLSL twin of lights.h (illuminate), reading the
// contract's light uniforms (docs/CONTRACT.md "Shader contract"; docs/CONVENTIONS.md 5 adds
// lightInnerCone / lightOuterCone for spot lights). Formulas: punctual_light.glsl.
#ifndef PLUMB_LIGHTS_GLSL
#define PLUMB_LIGHTS_GLSL

#include "punctual_light.glsl"

const int kMaxLights = 8;
// C++ twin: enum class LightType { Point = 0, Directional = 1, Spot = 2 } (lights.h).
const int LIGHT_POINT = 0;
const int LIGHT_DIRECTIONAL = 1;
const int LIGHT_SPOT = 2;

uniform int lightCount;
uniform int lightTypes[kMaxLights];
uniform vec3 lightPositions[kMaxLights];   // directional: the (unit) direction towards the light
uniform vec3 lightDirections[kMaxLights];  // spot axis: the direction the light travels
uniform vec3 lightColors[kMaxLights];      // colour x intensity: E = lightColor / d^2
uniform float lightInnerCone[kMaxLights];  // spot cone angles, radians (plumb's extension)
uniform float lightOuterCone[kMaxLights];
uniform vec3 lightPosition;  // the course's single light: the first point light
uniform vec3 lightColor;     // its colour x intensity
#ifdef PLUMB_MISTAKE_VIEW_SPACE_MIXED_LIGHTS
uniform mat4 view;
#endif

struct LightSample {
    vec3 l;          // unit, from the point towards the light
    float distance;  // to the light (a large number for directional lights)
    vec3 E;          // irradiance normal to l: colour x intensity x falloff
};

// C++ twin: illuminate(light, p, m) (lights.h). The switches: light-color-ignored (a white
// light of fitted strength), light-attenuation-missing (E = lightColor for point and spot
// lights), light-attenuation-exponent (the falloff, a macro of the distance: C++ falloffAt)
// and light-direction-flipped (l negated after the spot cone, which still sees the right l).
LightSample illuminateLight(int type, vec3 position, vec3 direction, vec3 color,
                            float innerCone, float outerCone, vec3 p) {
    LightSample s;
#ifdef PLUMB_MISTAKE_LIGHT_COLOR_IGNORED
    color = vec3(PLUMB_MISTAKE_LIGHT_COLOR_IGNORED);
#endif
    if (type == LIGHT_DIRECTIONAL) {
        s.l = position;
        s.distance = 3.4e38;
        s.E = color;
    } else {
#ifdef PLUMB_MISTAKE_VIEW_SPACE_MIXED_LIGHTS
        position = (view * vec4(position, 1.0)).xyz;  // to view space; p stays in world space
#endif
        vec3 d = position - p;
        float d2 = dot(d, d);
        s.distance = sqrt(d2);
        s.l = d2 > 0.0 ? d / s.distance : vec3(0.0, 1.0, 0.0);
#if defined(PLUMB_MISTAKE_LIGHT_ATTENUATION_MISSING)
        float falloff = 1.0;
#elif defined(PLUMB_MISTAKE_LIGHT_ATTENUATION_EXPONENT)
        float falloff = PLUMB_MISTAKE_LIGHT_ATTENUATION_EXPONENT(s.distance);
#else
        float falloff = inverseSquare(d2);
#endif
        s.E = d2 > 0.0 ? color * falloff : vec3(0.0);
        if (type == LIGHT_SPOT)
            s.E *= spotAttenuation(direction, s.l, innerCone, outerCone);
    }
#ifdef PLUMB_MISTAKE_LIGHT_DIRECTION_FLIPPED
    s.l = -s.l;
#endif
    return s;
}

// Light i of the arrays.
LightSample illuminate(int i, vec3 p) {
    return illuminateLight(lightTypes[i], lightPositions[i], lightDirections[i], lightColors[i],
                           lightInnerCone[i], lightOuterCone[i], p);
}

// The course's single light (lightPosition, lightColor: the scene's first point light; a
// black one at the origin when it has none). C++ twin: illuminate(frame.lights[
// frame.singleLight], p, m).
LightSample illuminateSingleLight(vec3 p) {
    return illuminateLight(LIGHT_POINT, lightPosition, vec3(0.0), lightColor, 0.0, 0.0, p);
}

#endif  // PLUMB_LIGHTS_GLSL
