#version 410 core
// skybox: the unit cube about the camera (the view's translation dropped), at depth = far
// (gl_Position = clip.xyww), so it shows only where nothing else was drawn (LEQUAL). The
// interpolated cube position is the direction of the pixel's ray (perspective-correct
// interpolation of a position on the cube's plane), the skybox lookup direction.
layout(location = 0) in vec3 position;

uniform mat4 view;
uniform mat4 projection;

out vec3 vDirection;

void main() {
    vDirection = position;
    vec4 clip = projection * mat4(mat3(view)) * vec4(position, 1.0);
    gl_Position = clip.xyww;
}
