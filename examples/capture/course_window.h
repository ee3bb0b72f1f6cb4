// What every course application of examples/capture needs before it draws: its files read,
// its shaders compiled and linked (a failure is one line on stderr and exit 1, as a course
// program would print it), and an OpenGL 3.3 core window from GLFW.
#pragma once

#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace course {

inline std::string readFile(const char *app, const std::string &path) {
    std::ifstream in(path);
    if (!in) {
        std::fprintf(stderr, "%s: cannot read %s\n", app, path.c_str());
        std::exit(1);
    }
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

inline GLuint compile(const char *app, GLenum stage, const std::string &source,
                      const std::string &name) {
    GLuint shader = glCreateShader(stage);
    const char *text = source.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[2048];
        glGetShaderInfoLog(shader, sizeof log, nullptr, log);
        std::fprintf(stderr, "%s: %s: %s\n", app, name.c_str(), log);
        std::exit(1);
    }
    return shader;
}

inline GLuint link(const char *app, const std::string &vert, const std::string &frag,
                   const std::string &name) {
    GLuint program = glCreateProgram();
    glAttachShader(program, compile(app, GL_VERTEX_SHADER, vert, name + " (vertex)"));
    glAttachShader(program, compile(app, GL_FRAGMENT_SHADER, frag, name + " (fragment)"));
    glLinkProgram(program);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
        std::fprintf(stderr, "%s: %s does not link\n", app, name.c_str());
        std::exit(1);
    }
    return program;
}

// The options both applications take: --vert FILE --frag FILE --frames N --size WxH, and
// `--grid N` where `grid` is given. Exits with the usage line on anything else.
struct Options {
    std::string vertPath, fragPath;
    int frames = 2, width = 320, height = 240;
};

inline Options parseOptions(const char *app, int argc, char **argv, std::string vert,
                            std::string frag, int *grid = nullptr) {
    Options o{std::move(vert), std::move(frag)};
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool more = i + 1 < argc;
        if (a == "--vert" && more)
            o.vertPath = argv[++i];
        else if (a == "--frag" && more)
            o.fragPath = argv[++i];
        else if (a == "--frames" && more)
            o.frames = std::atoi(argv[++i]);
        else if (grid && a == "--grid" && more && std::atoi(argv[i + 1]) > 0)
            *grid = std::atoi(argv[++i]);
        else if (a == "--size" && more &&
                 std::sscanf(argv[i + 1], "%dx%d", &o.width, &o.height) == 2)
            ++i;
        else {
            std::fprintf(stderr,
                         "usage: %s [--vert FILE] [--frag FILE] [--frames N] [--size WxH]%s\n", app,
                         grid ? " [--grid N]" : "");
            std::exit(1);
        }
    }
    return o;
}

// An sRGB-capable 3.3 core window (GL_FRAMEBUFFER_SRGB takes effect where enabled), current.
inline GLFWwindow *openWindow(const char *app, const char *title, int width, int height) {
    if (!glfwInit()) {
        std::fprintf(stderr, "%s: cannot initialise GLFW (no display?)\n", app);
        std::exit(1);
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_SRGB_CAPABLE, GLFW_TRUE);
    GLFWwindow *window = glfwCreateWindow(width, height, title, nullptr, nullptr);
    if (!window) {
        std::fprintf(stderr, "%s: cannot open an OpenGL 3.3 window\n", app);
        std::exit(1);
    }
    glfwMakeContextCurrent(window);
    return window;
}

}  // namespace course
