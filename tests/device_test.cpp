// Device errors end a command with one line, exit 2 and no output (docs/VERDICTS.md "Verdicts fail
// closed"): Embree out of memory under a memory limit (it used to print a line and render
// the scene without its geometry, exit 0), Embree's error path itself, GL errors and
// incomplete framebuffers (src/raster/gl_errors.h), GL out of memory under a memory limit.
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <epoxy/gl.h>

#include "accel/embree_scene.h"
#include "core/error.h"
#include "gl_util.h"
#include "raster/gl_errors.h"
#include "test_util.h"

#if defined(__SANITIZE_ADDRESS__)
#define PLUMB_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PLUMB_SANITIZED 1
#endif
#endif

namespace plumb {
namespace {

namespace fs = std::filesystem;

std::string caseDir(const std::string &name) {
    return test::outputDir("device/" + name);
}

struct Run {
    int code;
    std::string err;
};

// `plumb ARGS` with its address space limited to `kilobytes` (ulimit -v).
Run runLimited(long kilobytes, const std::string &args, const std::string &dir) {
    const std::string errFile = dir + "/stderr.txt";
    const std::string cmd = "ulimit -v " + std::to_string(kilobytes) + " && exec " +
                            std::string(PLUMB_EXE) + " " + args + " >/dev/null 2>" + errFile;
    const int status = std::system(("sh -c '" + cmd + "'").c_str());
    std::ifstream in(errFile);
    std::stringstream s;
    s << in.rdbuf();
    return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), s.str()};
}

// Runs `args` under each limit in turn until one fails with a message containing
// `needle`; every run must either succeed with its output or fail with one line, exit 2
// and no output. The limits were measured on Debian 12 (x86-64, Embree 3.13.5, Mesa
// 22.3.6) around the middle of the window where the process starts and the device runs
// out; a run that could not start at all (the loader or a thread, before plumb's code)
// is reported and skipped.
void expectDeviceOutOfMemory(const std::string &args, const std::string &output,
                             const std::vector<long> &limits, const std::string &needle,
                             const std::string &dir) {
    std::string seen;
    for (long kb : limits) {
        fs::remove_all(output);
        const Run r = runLimited(kb, args, dir);
        seen += "  ulimit -v " + std::to_string(kb) + ": exit " + std::to_string(r.code) + " " +
                r.err + "\n";
        if (r.code == 0) {
            EXPECT_TRUE(fs::exists(output)) << "exit 0 without " << output;
            continue;
        }
        // Died before plumb could say anything (127: the loader; 134: a thread could not
        // start; 139: Mesa itself under the limit): not what this test is about.
        if (r.code != 2) continue;
        EXPECT_FALSE(fs::exists(output)) << "exit 2 left " << output << ": " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        if (r.err.find(needle) != std::string::npos) {
            std::printf("[ measured ] ulimit -v %ld: %s", kb, r.err.c_str());
            return;
        }
    }
    ADD_FAILURE() << "no limit made the device run out (" << needle << "):\n" << seen;
}

TEST(DeviceErrors, EmbreeOutOfMemoryEndsRender) {
#ifdef PLUMB_SANITIZED
    GTEST_SKIP() << "AddressSanitizer reserves more address space than any limit leaves";
#endif
    const std::string dir = caseDir("embree_oom");
    // 4.2M triangles: ~150 MB of mesh, several times that for Embree's BVH (measured: the
    // render needs ~1.4 GB of address space, the process ~0.6 GB to start and load it).
    std::ofstream(dir + "/scene.json") << R"({
  "objects": [{"shape": "sphere", "radius": 0.8, "rings": 1024}],
  "camera": {"position": [0, 0, 3], "target": [0, 0, 0], "yfovDeg": 40},
  "image": {"width": 8, "height": 8}
})";
    const std::string out = dir + "/out.exr";
    expectDeviceOutOfMemory("-q render " + dir + "/scene.json -o " + out + " --spp 1", out,
                            {1100000, 1000000, 1200000, 950000, 1300000}, "Embree error", dir);
}

TEST(DeviceErrors, EmbreeErrorsAreRecordedAndThrown) {
    const std::string message = embreeRefusedRequestMessage();
    EXPECT_NE(message.find("Embree error 2 (invalid argument)"), std::string::npos) << message;
    EXPECT_NE(message.find("while building a test mesh"), std::string::npos) << message;
}

TEST(DeviceErrors, GlErrorsThrowWithTheDriversWords) {
    test::gl();
    glEnable(GLenum(0xFFFF));  // GL_INVALID_ENUM (GL 4.6 section 2.3.1)
    try {
        checkGlErrors("testing");
        FAIL() << "a GL error passed";
    } catch (const DeviceError &e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("OpenGL error GL_INVALID_ENUM while testing"), std::string::npos)
            << message;
        if (epoxy_gl_version() >= 43) {
            EXPECT_NE(message.find("glEnable"), std::string::npos)
                << "KHR_debug's text of the error: " << message;
        }
    }
    EXPECT_NO_THROW(checkGlErrors("testing again")) << "checking clears the errors";

    GLuint fbo = 0;
    glGenFramebuffers(1, &fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    try {
        checkFramebufferComplete("testing an empty framebuffer");
        ADD_FAILURE() << "a framebuffer without attachments is complete";
    } catch (const DeviceError &e) {
        EXPECT_NE(std::string(e.what()).find("GL_FRAMEBUFFER_INCOMPLETE_MISSING_ATTACHMENT"),
                  std::string::npos)
            << e.what();
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glDeleteFramebuffers(1, &fbo);
}

TEST(DeviceErrors, GlOutOfMemoryEndsRaster) {
#ifdef PLUMB_SANITIZED
    GTEST_SKIP() << "AddressSanitizer reserves more address space than any limit leaves";
#endif
    const std::string dir = caseDir("gl_oom");
    std::ofstream(dir + "/scene.json") << R"({
  "objects": [{"shape": "sphere", "radius": 0.8, "rings": 16}],
  "camera": {"position": [0, 0, 3], "target": [0, 0, 0], "yfovDeg": 40},
  "image": {"width": 2048, "height": 2048}
})";
    const std::string out = dir + "/out.exr";
    // 8192^2 sub-samples: 1 GB of RGBA32F beauty target.
    expectDeviceOutOfMemory(
        "-q raster " + dir + "/scene.json -o " + out + " --shader unlit-texture --ssaa 4", out,
        {1500000, 1200000, 2000000}, "GL_OUT_OF_MEMORY", dir);
}

}  // namespace
}  // namespace plumb
