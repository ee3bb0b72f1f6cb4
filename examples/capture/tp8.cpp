// TP8 as a course application writes it: a textured, normal-mapped sphere under one point
// light, with a skybox, in a GLFW window. It is the program `plumb capture` is tested on
// (tests/capture_test.cpp): compiled with PLANT set to one of the names below, it carries one
// application-side mistake of the course, the kind plumb's own harness can never show because
// it binds everything itself.
//
//   PLANT_NONE                        the clean program
//   PLANT_SAMPLER_UNITS_COLLIDE       no glUniform1i for the samplers: both read unit 0
//   PLANT_TEXTURE_ROLE_MISMATCH       the normal map bound to the colour unit and back
//   PLANT_UNIFORM_NEVER_SET           lightPos never uploaded (the light sits at the origin)
//   PLANT_MATRIX_NOT_INVERTIBLE       a model matrix that flattens the sphere (scale z = 0)
//   PLANT_NORMAL_MATRIX_INCONSISTENT  mat3(model) uploaded as the normal matrix under a
//                                     non-uniform scale
//   PLANT_TEXTURE_COLOUR_SPACE        the colour texture uploaded as linear GL_RGB8
//   PLANT_TEXTURE_INCOMPLETE          a mipmapping filter on a texture without its mipmaps
//   PLANT_CUBEMAP_FACES_MISPLACED     the skybox's +X and -X faces swapped at upload
//   PLANT_GL_ERROR                    glUniform1f on a vec3 uniform (GL_INVALID_OPERATION)
//   PLANT_NOTHING_DRAWN               the sphere drawn with glDepthFunc(GL_GREATER)
//   PLANT_CUBEMAP_FACE_SIZES          the skybox's -Z face uploaded at half the size of the others
//   PLANT_FRAMEBUFFER_SRGB            GL_FRAMEBUFFER_SRGB enabled under a shader that already
//                                     encodes its output (gamma applied twice)
//   PLANT_COLOUR_MASK                 the sphere drawn with its green channel masked: no state
//                                     finding names it; the frame against the reference does
//   PLANT_CUBEMAP_FACES_FLIPPED       every skybox face uploaded upside down, as an image
//                                     loader does with stbi_set_flip_vertically_on_load(true)
//   PLANT_HIDDEN_DRAW                 no mistake: a second, small sphere drawn behind the first,
//                                     which changes no pixel (hidden, not "nothing drawn")
//
// Usage: tp8 [--vert FILE] [--frag FILE] [--frames N] [--size WxH]
// The shaders default to examples/course/normal_mapping.{vert,frag}; the textures and the
// sky are made here, so the program needs no file of its own.
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "course_window.h"

#define PLANT_NONE 0
#define PLANT_SAMPLER_UNITS_COLLIDE 1
#define PLANT_TEXTURE_ROLE_MISMATCH 2
#define PLANT_UNIFORM_NEVER_SET 3
#define PLANT_MATRIX_NOT_INVERTIBLE 4
#define PLANT_NORMAL_MATRIX_INCONSISTENT 5
#define PLANT_TEXTURE_COLOUR_SPACE 6
#define PLANT_TEXTURE_INCOMPLETE 7
#define PLANT_CUBEMAP_FACES_MISPLACED 8
#define PLANT_GL_ERROR 9
#define PLANT_NOTHING_DRAWN 10
#define PLANT_FRAMEBUFFER_SRGB 11
#define PLANT_CUBEMAP_FACE_SIZES 12
#define PLANT_COLOUR_MASK 13
#define PLANT_CUBEMAP_FACES_FLIPPED 14
#define PLANT_HIDDEN_DRAW 15
#ifndef PLANT
#define PLANT PLANT_NONE
#endif
#ifndef TP8_SHADER_DIR
#define TP8_SHADER_DIR "examples/course"
#endif

namespace {

constexpr float kPi = 3.14159265358979f;

// A UV sphere with the attribute layout of the course shaders: position (location 0),
// normal (1), tangent with handedness (2), uv (3).
struct Vertex {
    float position[3], normal[3], tangent[4], uv[2];
};

void makeSphere(int slices, int stacks, std::vector<Vertex> &vertices,
                std::vector<unsigned> &indices) {
    for (int j = 0; j <= stacks; ++j) {
        float v = float(j) / stacks, theta = v * kPi;
        for (int i = 0; i <= slices; ++i) {
            float u = float(i) / slices, phi = u * 2.0f * kPi;
            glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta),
                        -std::sin(theta) * std::sin(phi));
            glm::vec3 t(-std::sin(phi), 0.0f, -std::cos(phi));  // d position / d u
            vertices.push_back(
                {{n.x, n.y, n.z}, {n.x, n.y, n.z}, {t.x, t.y, t.z, 1.0f}, {u * 2.0f, 1.0f - v}});
        }
    }
    for (int j = 0; j < stacks; ++j)
        for (int i = 0; i < slices; ++i) {
            unsigned a = j * (slices + 1) + i, b = a + slices + 1;
            indices.insert(indices.end(), {a, b, a + 1, a + 1, b, b + 1});
        }
}

// Colour: a two-tone checker; normal map: round bumps, encoded as n * 0.5 + 0.5.
void makeTextures(int size, std::vector<unsigned char> &colour,
                  std::vector<unsigned char> &normal) {
    colour.resize(size * size * 3);
    normal.resize(size * size * 3);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            unsigned char *c = &colour[(y * size + x) * 3];
            bool odd = ((x / 32) + (y / 32)) % 2;
            c[0] = odd ? 200 : 60, c[1] = odd ? 120 : 90, c[2] = odd ? 40 : 150;
            float fx = (x % 32 + 0.5f) / 16.0f - 1.0f, fy = (y % 32 + 0.5f) / 16.0f - 1.0f;
            float r2 = fx * fx + fy * fy;
            glm::vec3 n(0.0f, 0.0f, 1.0f);
            if (r2 < 0.64f) n = glm::normalize(glm::vec3(fx * 0.6f, fy * 0.6f, 1.0f));
            unsigned char *m = &normal[(y * size + x) * 3];
            for (int k = 0; k < 3; ++k)
                m[k] = (unsigned char)std::lround((n[k] * 0.5f + 0.5f) * 255.0f);
        }
}

// The sky: a gradient from the horizon up, a sun towards +X and a warm band towards -Z, as a
// function of direction, so that the faces meet without a seam. Face directions follow the
// OpenGL specification's cube map table (4.6 core, section 8.13, table 8.19).
glm::vec3 sky(glm::vec3 d) {
    d = glm::normalize(d);
    glm::vec3 c = glm::mix(glm::vec3(0.9f, 0.85f, 0.8f), glm::vec3(0.2f, 0.4f, 0.9f),
                           glm::clamp(d.y, 0.0f, 1.0f));
    if (d.y < 0.0f) c = glm::vec3(0.35f, 0.3f, 0.25f) * (1.0f + d.y * 0.5f);
    c += glm::vec3(1.0f, 0.9f, 0.6f) *
         std::pow(glm::max(glm::dot(d, glm::normalize(glm::vec3(1, 0.4f, 0.2f))), 0.0f), 32.0f);
    c += glm::vec3(0.5f, 0.2f, 0.0f) * glm::max(-d.z, 0.0f) * (1.0f - std::fabs(d.y));
    return glm::clamp(c, 0.0f, 1.0f);
}

glm::vec3 faceDirection(int face, float s, float t) {
    switch (face) {
        case 0:
            return {1.0f, -t, -s};
        case 1:
            return {-1.0f, -t, s};
        case 2:
            return {s, 1.0f, t};
        case 3:
            return {s, -1.0f, -t};
        case 4:
            return {s, -t, 1.0f};
        default:
            return {-s, -t, -1.0f};
    }
}

GLuint makeSkybox(int size) {
    GLuint cube;
    glGenTextures(1, &cube);
    glBindTexture(GL_TEXTURE_CUBE_MAP, cube);
    std::vector<unsigned char> texels(size * size * 3);
    for (int face = 0; face < 6; ++face) {
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                glm::vec3 c = sky(faceDirection(face, 2.0f * (x + 0.5f) / size - 1.0f,
                                                2.0f * (y + 0.5f) / size - 1.0f));
                int row = y;
#if PLANT == PLANT_CUBEMAP_FACES_FLIPPED
                row = size - 1 - y;
#endif
                for (int k = 0; k < 3; ++k)
                    texels[(row * size + x) * 3 + k] =
                        (unsigned char)std::lround(std::pow(c[k], 1.0f / 2.2f) * 255.0f);
            }
        int target = face;
#if PLANT == PLANT_CUBEMAP_FACES_MISPLACED
        if (face < 2) target = 1 - face;
#endif
        int uploaded = size;
#if PLANT == PLANT_CUBEMAP_FACE_SIZES
        if (face == 5) uploaded = size / 2;  // the first size / 2 rows' texels, as a smaller face
#endif
        glTexImage2D(GL_TEXTURE_CUBE_MAP_POSITIVE_X + target, 0, GL_SRGB8, uploaded, uploaded, 0,
                     GL_RGB, GL_UNSIGNED_BYTE, texels.data());
    }
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_CUBE_MAP, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R})
        glTexParameteri(GL_TEXTURE_CUBE_MAP, wrap, GL_CLAMP_TO_EDGE);
    return cube;
}

GLuint makeTexture(int size, const std::vector<unsigned char> &texels, GLenum internalFormat,
                   bool mipmaps) {
    GLuint texture;
    glGenTextures(1, &texture);
    glBindTexture(GL_TEXTURE_2D, texture);
    glTexImage2D(GL_TEXTURE_2D, 0, internalFormat, size, size, 0, GL_RGB, GL_UNSIGNED_BYTE,
                 texels.data());
    if (mipmaps) glGenerateMipmap(GL_TEXTURE_2D);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    return texture;
}

const char *kSkyboxVert = R"(#version 330 core
layout (location = 0) in vec3 aPos;
out vec3 TexCoords;
uniform mat4 projection;
uniform mat4 view;
void main() {
    TexCoords = aPos;
    vec4 pos = projection * mat4(mat3(view)) * vec4(aPos, 1.0);
    gl_Position = pos.xyww;
}
)";

const char *kSkyboxFrag = R"(#version 330 core
out vec4 FragColor;
in vec3 TexCoords;
uniform samplerCube skybox;
void main() {
    vec3 c = texture(skybox, TexCoords).rgb;
    FragColor = vec4(pow(c, vec3(1.0 / 2.2)), 1.0);
}
)";

}  // namespace

int main(int argc, char **argv) {
    const course::Options o =
        course::parseOptions("tp8", argc, argv, TP8_SHADER_DIR "/normal_mapping.vert",
                             TP8_SHADER_DIR "/normal_mapping.frag");
    const std::string &vertPath = o.vertPath, &fragPath = o.fragPath;
    const int frames = o.frames, width = o.width, height = o.height;
    GLFWwindow *window = course::openWindow("tp8", "TP8", width, height);

    GLuint program = course::link("tp8", course::readFile("tp8", vertPath),
                                  course::readFile("tp8", fragPath), "normal mapping");
    GLuint skyProgram = course::link("tp8", kSkyboxVert, kSkyboxFrag, "skybox");

    std::vector<Vertex> vertices;
    std::vector<unsigned> indices;
    makeSphere(48, 24, vertices, indices);
    GLuint vao, vbo, ebo;
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(1, &vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, vertices.size() * sizeof(Vertex), vertices.data(),
                 GL_STATIC_DRAW);
    glGenBuffers(1, &ebo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, indices.size() * sizeof(unsigned), indices.data(),
                 GL_STATIC_DRAW);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          (void *)offsetof(Vertex, position));
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          (void *)offsetof(Vertex, normal));
    glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          (void *)offsetof(Vertex, tangent));
    glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), (void *)offsetof(Vertex, uv));
    for (int k = 0; k < 4; ++k) glEnableVertexAttribArray(k);

    // The skybox's cube, 36 vertices.
    std::vector<float> cube;
    for (int face = 0; face < 6; ++face) {
        int axis = face / 2;
        float sign = face % 2 ? -1.0f : 1.0f;
        const float corners[6][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, -1}, {1, 1}, {-1, 1}};
        for (auto &c : corners) {
            float p[3];
            p[axis] = sign, p[(axis + 1) % 3] = c[0], p[(axis + 2) % 3] = c[1];
            cube.insert(cube.end(), p, p + 3);
        }
    }
    GLuint skyVao, skyVbo;
    glGenVertexArrays(1, &skyVao);
    glBindVertexArray(skyVao);
    glGenBuffers(1, &skyVbo);
    glBindBuffer(GL_ARRAY_BUFFER, skyVbo);
    glBufferData(GL_ARRAY_BUFFER, cube.size() * sizeof(float), cube.data(), GL_STATIC_DRAW);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    glEnableVertexAttribArray(0);

    std::vector<unsigned char> colourTexels, normalTexels;
    makeTextures(256, colourTexels, normalTexels);
#if PLANT == PLANT_TEXTURE_COLOUR_SPACE
    GLenum colourFormat = GL_RGB8;
#else
    GLenum colourFormat = GL_SRGB8;
#endif
    GLuint colourTexture =
        makeTexture(256, colourTexels, colourFormat, PLANT != PLANT_TEXTURE_INCOMPLETE);
    GLuint normalTexture = makeTexture(256, normalTexels, GL_RGB8, true);
    GLuint skybox = makeSkybox(64);

    glUseProgram(program);
#if PLANT != PLANT_SAMPLER_UNITS_COLLIDE
    glUniform1i(glGetUniformLocation(program, "colorTexture"), 0);
    glUniform1i(glGetUniformLocation(program, "normalTexture"), 1);
#endif
    glUseProgram(skyProgram);
    glUniform1i(glGetUniformLocation(skyProgram, "skybox"), 0);

    glm::vec3 eye(0.0f, 0.6f, 3.2f), lightPos(2.0f, 2.0f, 2.5f);
    glm::mat4 view = glm::lookAt(eye, glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f));
    glm::mat4 projection =
        glm::perspective(glm::radians(45.0f), float(width) / height, 0.1f, 100.0f);
#if PLANT == PLANT_MATRIX_NOT_INVERTIBLE
    glm::mat4 model = glm::scale(glm::mat4(1.0f), glm::vec3(1.2f, 0.9f, 0.0f));
#else
    glm::mat4 model = glm::scale(glm::mat4(1.0f), glm::vec3(1.2f, 0.9f, 1.0f));
#endif
#if PLANT == PLANT_NORMAL_MATRIX_INCONSISTENT
    glm::mat3 normalMatrix = glm::mat3(model);
#else
    glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(model)));
#endif

    glEnable(GL_DEPTH_TEST);
#if PLANT == PLANT_FRAMEBUFFER_SRGB
    glEnable(GL_FRAMEBUFFER_SRGB);
#endif
    for (int frame = 0; frame < frames && !glfwWindowShouldClose(window); ++frame) {
        glClearColor(0.1f, 0.1f, 0.1f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

        glUseProgram(program);
        glUniformMatrix4fv(glGetUniformLocation(program, "projection"), 1, GL_FALSE,
                           glm::value_ptr(projection));
        glUniformMatrix4fv(glGetUniformLocation(program, "view"), 1, GL_FALSE,
                           glm::value_ptr(view));
        glUniformMatrix4fv(glGetUniformLocation(program, "model"), 1, GL_FALSE,
                           glm::value_ptr(model));
        glUniformMatrix3fv(glGetUniformLocation(program, "normalMatrix"), 1, GL_FALSE,
                           glm::value_ptr(normalMatrix));
#if PLANT != PLANT_UNIFORM_NEVER_SET
        glUniform3fv(glGetUniformLocation(program, "lightPos"), 1, glm::value_ptr(lightPos));
#endif
#if PLANT == PLANT_GL_ERROR
        glUniform1f(glGetUniformLocation(program, "lightColor"), 12.0f);
#else
        glUniform3f(glGetUniformLocation(program, "lightColor"), 12.0f, 12.0f, 12.0f);
#endif
        glUniform3fv(glGetUniformLocation(program, "viewPos"), 1, glm::value_ptr(eye));
#if PLANT == PLANT_TEXTURE_ROLE_MISMATCH
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D, normalTexture);
        glActiveTexture(GL_TEXTURE1);
        glBindTexture(GL_TEXTURE_2D, colourTexture);
#else
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_2D, colourTexture);
        glActiveTexture(GL_TEXTURE1);
        glBindTexture(GL_TEXTURE_2D, normalTexture);
#endif
#if PLANT == PLANT_NOTHING_DRAWN
        glDepthFunc(GL_GREATER);
#else
        glDepthFunc(GL_LESS);
#endif
#if PLANT == PLANT_COLOUR_MASK
        glColorMask(GL_TRUE, GL_FALSE, GL_TRUE, GL_TRUE);
#endif
        glBindVertexArray(vao);
        glDrawElements(GL_TRIANGLES, (GLsizei)indices.size(), GL_UNSIGNED_INT, nullptr);
        glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
#if PLANT == PLANT_HIDDEN_DRAW
        glm::mat4 behind = glm::scale(glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.0f, -1.5f)),
                                      glm::vec3(0.3f));
        glm::mat3 behindNormals = glm::transpose(glm::inverse(glm::mat3(behind)));
        glUniformMatrix4fv(glGetUniformLocation(program, "model"), 1, GL_FALSE,
                           glm::value_ptr(behind));
        glUniformMatrix3fv(glGetUniformLocation(program, "normalMatrix"), 1, GL_FALSE,
                           glm::value_ptr(behindNormals));
        glDrawElements(GL_TRIANGLES, (GLsizei)indices.size(), GL_UNSIGNED_INT, nullptr);
#endif

        // The skybox last, at depth 1, where nothing was drawn.
        glDepthFunc(GL_LEQUAL);
        glUseProgram(skyProgram);
        glUniformMatrix4fv(glGetUniformLocation(skyProgram, "projection"), 1, GL_FALSE,
                           glm::value_ptr(projection));
        glUniformMatrix4fv(glGetUniformLocation(skyProgram, "view"), 1, GL_FALSE,
                           glm::value_ptr(view));
        glActiveTexture(GL_TEXTURE0);
        glBindTexture(GL_TEXTURE_CUBE_MAP, skybox);
        glBindVertexArray(skyVao);
        glDrawArrays(GL_TRIANGLES, 0, 36);

        glfwSwapBuffers(window);
        glfwPollEvents();
    }
    glfwTerminate();
    return 0;
}
