// KHR_lights_punctual as both renderers evaluate it (docs/CONVENTIONS.md "Lights"). C++ twin:
// punctual_light.h. Units are used as the extension gives them: a point or spot light
// of intensity I (candela) gives the irradiance E = I / d^2 normal to the light (no 4 pi,
// no 683 lm/W), a directional light of intensity I (lux) gives E = I. `range` is ignored.

// KHR_lights_punctual, "Inner and Outer Cone Angles": a smooth falloff between the cone
// angles, squared, with the extension's reference formula:
//   scale = 1 / max(0.001, cos(inner) - cos(outer)), offset = -cos(outer) scale,
//   a = clamp(dot(spotAxis, -l) scale + offset, 0, 1), attenuation = a^2,
// where spotAxis is the direction the light travels and l points from the surface to it.
float spotAttenuation(vec3 spotAxis, vec3 l, float innerConeAngle, float outerConeAngle) {
    float cosOuter = cos(outerConeAngle);
    float scale = 1.0 / max(0.001, cos(innerConeAngle) - cosOuter);
    float offset = -cosOuter * scale;
    float a = clamp(dot(spotAxis, -l) * scale + offset, 0.0, 1.0);
    return a * a;
}

// Inverse-square falloff of a point or spot light at distance^2 d2: E = I / d^2.
float inverseSquare(float d2) { return 1.0 / d2; }
