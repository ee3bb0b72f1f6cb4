#version 410 core
// The vertex stage of the GPU precomputation of the split-sum tables (docs/CONVENTIONS.md
// "Image-based lighting"), shared by plumb's reference precompute shaders and the user's
// --irradiance, --prefilter and --brdf-lut fragment shaders. No attributes: one triangle
// that covers the viewport (gl_VertexID 0..2), drawn once per cube face and level (or once
// for the LUT) into a render target of the table's size, so that fragment (x, y) is texel
// (x, y) and its centre is at s = (x + 0.5) / size, t = (y + 0.5) / size (GL row 0 = texel
// row 0 = t = 0, the face image's top row, docs/CONVENTIONS.md "Cubemaps").
//
// Outputs (the precompute contract, README "plumb raster"; LearnOpenGL's names):
//   localPos, WorldPos  the unnormalised direction through (s, t) of cube face `face`, from
//                       GL 4.6 Table 8.19 inverted (the C++ twin: cubeDirection in
//                       src/env/cubemap.cpp); linear in (s, t), so interpolation is exact
//   TexCoords           (s, t): for the LUT, (NoV, roughness) at the texel centre
uniform int face;  // 0..5: +X -X +Y -Y +Z -Z

out vec3 localPos;
out vec3 WorldPos;
out vec2 TexCoords;

void main() {
    const vec2 corners[3] = vec2[3](vec2(-1.0, -1.0), vec2(3.0, -1.0), vec2(-1.0, 3.0));
    vec2 ndc = corners[gl_VertexID];
    TexCoords = 0.5 * ndc + 0.5;
    // (sc, tc) = 2 (s, t) - 1 = ndc; r from GL 4.6 Table 8.19 with |ma| = 1.
    float sc = ndc.x, tc = ndc.y;
    vec3 r;
    if (face == 0) r = vec3(1.0, -tc, -sc);        // +X: sc = -rz, tc = -ry
    else if (face == 1) r = vec3(-1.0, -tc, sc);   // -X: sc = +rz, tc = -ry
    else if (face == 2) r = vec3(sc, 1.0, tc);     // +Y: sc = +rx, tc = +rz
    else if (face == 3) r = vec3(sc, -1.0, -tc);   // -Y: sc = +rx, tc = -rz
    else if (face == 4) r = vec3(sc, -tc, 1.0);    // +Z: sc = +rx, tc = -ry
    else r = vec3(-sc, -tc, -1.0);                 // -Z: sc = -rx, tc = -ry
    localPos = r;
    WorldPos = r;
    gl_Position = vec4(ndc, 0.0, 1.0);
}
