// TP9 as a course application writes it: LearnOpenGL's PBR sphere grid ("PBR/Lighting"), a
// grid of spheres whose metalness grows row by row and roughness column by column, under
// four point lights, drawn one glDrawElements per sphere with the material in uniforms. The
// sphere is LearnOpenGL's: an indexed triangle strip with the attributes interleaved at
// LearnOpenGL's locations (0 position, 1 normal, 2 uv). `plumb capture` is tested on it
// (tests/capture_test.cpp); compiled with PLANT set to one of the names below, it carries
// one application-side mistake:
//
//   PLANT_NONE              the clean program
//   PLANT_UNIFORM_NEVER_SET camPos never uploaded (the viewer sits at the origin, inside
//                           the grid: every highlight moves)
//   PLANT_LIGHTS_COUNT_ONE  lightColors uploaded with count 1: lights 1 to 3 stay black
//
// Usage: tp9 [--vert FILE] [--frag FILE] [--frames N] [--size WxH] [--grid N]
// The shaders default to examples/course/pbr_lighting.{vert,frag}; the grid is LearnOpenGL's
// 7 x 7 unless --grid says otherwise.
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "course_window.h"

#define PLANT_NONE 0
#define PLANT_UNIFORM_NEVER_SET 1
#define PLANT_LIGHTS_COUNT_ONE 2
#ifndef PLANT
#define PLANT PLANT_NONE
#endif
#ifndef TP9_SHADER_DIR
#define TP9_SHADER_DIR "examples/course"
#endif

namespace {

constexpr float kPi = 3.14159265358979f;

// LearnOpenGL's renderSphere(): (segments + 1)^2 vertices, one strip zig-zagging down the
// rows (even rows left to right, odd rows right to left), so that consecutive rows join
// without degenerate triangles.
void makeSphereStrip(int segments, std::vector<float> &data, std::vector<unsigned> &indices) {
    for (int y = 0; y <= segments; ++y)
        for (int x = 0; x <= segments; ++x) {
            float u = float(x) / segments, v = float(y) / segments;
            float px = std::cos(u * 2.0f * kPi) * std::sin(v * kPi), py = std::cos(v * kPi),
                  pz = std::sin(u * 2.0f * kPi) * std::sin(v * kPi);
            data.insert(data.end(), {px, py, pz, px, py, pz, u, v});
        }
    for (int y = 0; y < segments; ++y) {
        if (y % 2 == 0) {
            for (int x = 0; x <= segments; ++x)
                indices.insert(indices.end(), {unsigned(y * (segments + 1) + x),
                                               unsigned((y + 1) * (segments + 1) + x)});
        } else {
            for (int x = segments; x >= 0; --x)
                indices.insert(indices.end(), {unsigned((y + 1) * (segments + 1) + x),
                                               unsigned(y * (segments + 1) + x)});
        }
    }
}

}  // namespace

int main(int argc, char **argv) {
    int grid = 7;
    const course::Options o =
        course::parseOptions("tp9", argc, argv, TP9_SHADER_DIR "/pbr_lighting.vert",
                             TP9_SHADER_DIR "/pbr_lighting.frag", &grid);
    const std::string &vertPath = o.vertPath, &fragPath = o.fragPath;
    const int frames = o.frames, width = o.width, height = o.height;
    GLFWwindow *window = course::openWindow("tp9", "TP9", width, height);
    GLuint program = course::link("tp9", course::readFile("tp9", vertPath),
                                  course::readFile("tp9", fragPath), "pbr");

    std::vector<float> data;
    std::vector<unsigned> indices;
    makeSphereStrip(64, data, indices);
    GLuint vao, vbo, ebo;
    glGenVertexArrays(1, &vao);
    glBindVertexArray(vao);
    glGenBuffers(1, &vbo);
    glBindBuffer(GL_ARRAY_BUFFER, vbo);
    glBufferData(GL_ARRAY_BUFFER, data.size() * sizeof(float), data.data(), GL_STATIC_DRAW);
    glGenBuffers(1, &ebo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, indices.size() * sizeof(unsigned), indices.data(),
                 GL_STATIC_DRAW);
    const GLsizei stride = 8 * sizeof(float);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, (void *)0);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, (void *)(3 * sizeof(float)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride, (void *)(6 * sizeof(float)));

    // LearnOpenGL's four lights, in front of the grid.
    const float spacing = 2.5f, half = spacing * (grid - 1) * 0.5f;
    glm::vec3 lightPositions[4] = {{-half - 2.0f, half + 2.0f, 10.0f},
                                   {half + 2.0f, half + 2.0f, 10.0f},
                                   {-half - 2.0f, -half - 2.0f, 10.0f},
                                   {half + 2.0f, -half - 2.0f, 10.0f}};
    glm::vec3 lightColors[4] = {{300.0f, 300.0f, 300.0f},
                                {300.0f, 300.0f, 300.0f},
                                {300.0f, 300.0f, 300.0f},
                                {300.0f, 300.0f, 300.0f}};
    // The camera backs off until the whole grid fits in a 45 degree field of view.
    const float fovy = glm::radians(45.0f);
    glm::vec3 eye(0.0f, 0.0f, (half + 1.5f) / std::tan(fovy * 0.5f) + 1.0f);
    glm::mat4 view = glm::lookAt(eye, glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f));
    glm::mat4 projection = glm::perspective(fovy, float(width) / height, 0.1f, 100.0f);

    glUseProgram(program);
    glUniform3f(glGetUniformLocation(program, "albedo"), 0.5f, 0.0f, 0.0f);
    // LearnOpenGL's ambient occlusion factor; the clean shader has no ambient term and does
    // not declare it (the location is then -1 and the call does nothing).
    glUniform1f(glGetUniformLocation(program, "ao"), 1.0f);
    glUniformMatrix4fv(glGetUniformLocation(program, "projection"), 1, GL_FALSE,
                       glm::value_ptr(projection));
    glEnable(GL_DEPTH_TEST);
    for (int frame = 0; frame < frames && !glfwWindowShouldClose(window); ++frame) {
        glClearColor(0.1f, 0.1f, 0.1f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        glUseProgram(program);
        glUniformMatrix4fv(glGetUniformLocation(program, "view"), 1, GL_FALSE,
                           glm::value_ptr(view));
#if PLANT != PLANT_UNIFORM_NEVER_SET
        glUniform3fv(glGetUniformLocation(program, "camPos"), 1, glm::value_ptr(eye));
#endif
        for (int i = 0; i < 4; ++i) {
            const std::string n = std::to_string(i);
            glUniform3fv(glGetUniformLocation(program, ("lightPositions[" + n + "]").c_str()), 1,
                         glm::value_ptr(lightPositions[i]));
        }
#if PLANT == PLANT_LIGHTS_COUNT_ONE
        glUniform3fv(glGetUniformLocation(program, "lightColors"), 1, &lightColors[0].x);
#else
        glUniform3fv(glGetUniformLocation(program, "lightColors"), 4, &lightColors[0].x);
#endif
        glBindVertexArray(vao);
        for (int row = 0; row < grid; ++row) {
            glUniform1f(glGetUniformLocation(program, "metallic"), float(row) / grid);
            for (int col = 0; col < grid; ++col) {
                // Roughness 0 makes a point light's highlight a single texel: clamped, as in
                // LearnOpenGL.
                glUniform1f(glGetUniformLocation(program, "roughness"),
                            std::clamp(float(col) / grid, 0.05f, 1.0f));
                glm::mat4 model = glm::translate(
                    glm::mat4(1.0f), glm::vec3(col * spacing - half, row * spacing - half, 0.0f));
                glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(model)));
                glUniformMatrix4fv(glGetUniformLocation(program, "model"), 1, GL_FALSE,
                                   glm::value_ptr(model));
                glUniformMatrix3fv(glGetUniformLocation(program, "normalMatrix"), 1, GL_FALSE,
                                   glm::value_ptr(normalMatrix));
                glDrawElements(GL_TRIANGLE_STRIP, (GLsizei)indices.size(), GL_UNSIGNED_INT,
                               nullptr);
            }
        }
        glfwSwapBuffers(window);
        glfwPollEvents();
    }
    glfwTerminate();
    return 0;
}
