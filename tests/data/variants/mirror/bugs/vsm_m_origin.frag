#version 330 core
// Perfect mirror: look the cube map up along the reflected view ray.
// Output is sRGB-encoded by hand (the float framebuffer does not do it).
in vec3 worldNormal;
in vec3 worldPos;

layout(location = 0) out vec4 fragOut;

uniform vec3 eyeWorld;
uniform samplerCube envMap;

float encodeSRGB(float x)
{
    if (x <= 0.0031308)
        return 12.92 * x;
    return 1.055 * pow(x, 1.0 / 2.4) - 0.055;
}

void main()
{
    vec3 incident = normalize(worldPos);   // eye -> surface
    vec3 n = normalize(worldNormal);
    vec3 r = reflect(incident, n);                   // incident - 2 (n.i) n
    vec3 env = texture(envMap, r).rgb;
    fragOut = vec4(encodeSRGB(env.r), encodeSRGB(env.g), encodeSRGB(env.b), 1.0);
}
