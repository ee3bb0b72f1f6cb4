#version 410 core
// skybox: the environment's radiance along the pixel's ray, level 0 of the source cubemap
// (times intensity). C++ twin: Environment::radiance(dir), the background of every
// integrator. The direction is used unnormalised: GL's cube lookup divides by the major
// axis (GL 4.6 section 8.13), as cubeFaceSelect does.
in vec3 vDirection;

uniform samplerCube skybox;

layout(location = 0) out vec4 fragColor;

void main() {
    fragColor = vec4(textureLod(skybox, vDirection, 0.0).rgb, 1.0);
}
