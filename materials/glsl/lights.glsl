// Punctual lights seen from a shading point: GLSL twin of integrators/lights.h (illuminate),
// reading the contract's light uniforms (docs/CONTRACT.md "Shader contract"; docs/CONVENTIONS.md 5
// adds lightInnerCone / lightOuterCone for spot lights). Formulas: punctual_light.glsl.
#ifndef PLUMB_LIGHTS_GLSL
#define PLUMB_LIGHTS_GLSL

#include "punctual_light.glsl"

const int kMaxLights = 8;
// C++ twin: enum class Light::Type { Point = 0, Directional = 1, Spot = 2 }.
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

struct LightSample {
    vec3 l;          // unit, from the point towards the light
    float distance;  // to the light (a large number for directional lights)
    vec3 E;          // irradiance normal to l: colour x intensity x falloff
};

// C++ twin: illuminate(light, p).
LightSample illuminate(int i, vec3 p) {
    LightSample s;
    if (lightTypes[i] == LIGHT_DIRECTIONAL) {
        s.l = lightPositions[i];
        s.distance = 3.4e38;
        s.E = lightColors[i];
        return s;
    }
    vec3 d = lightPositions[i] - p;
    float d2 = dot(d, d);
    s.distance = sqrt(d2);
    s.l = d2 > 0.0 ? d / s.distance : vec3(0.0, 1.0, 0.0);
    s.E = d2 > 0.0 ? lightColors[i] * inverseSquare(d2) : vec3(0.0);
    if (lightTypes[i] == LIGHT_SPOT)
        s.E *= spotAttenuation(lightDirections[i], s.l, lightInnerCone[i], lightOuterCone[i]);
    return s;
}

#endif  // PLUMB_LIGHTS_GLSL
