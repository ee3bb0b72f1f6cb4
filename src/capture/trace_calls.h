// The calls of an apitrace trace, as `apitrace dump --multiline=no` prints them, one per line:
//   12062 glDrawElements(mode = GL_TRIANGLES, count = 6912, type = GL_UNSIGNED_INT, indices = NULL)
//   11984 glGetUniformLocation(program = 1, name = "colorTexture") = 4
// and the frames and draw calls they make up.
#pragma once

#include <cstdint>
#include <istream>
#include <string>
#include <utility>
#include <vector>

namespace plumb {

struct TraceCall {
    uint64_t number = 0;
    std::string name;                                       // "glUniform1i"
    std::vector<std::pair<std::string, std::string>> args;  // ("location", "4"), as printed
    std::string result;                                     // after " = ", "" for void

    // The argument `key` as printed, or nullptr.
    const std::string *arg(const std::string &key) const;
    // The argument as an integer (GL names, locations, counts); `fallback` when absent or
    // not a number.
    long long integer(const std::string &key, long long fallback = -1) const;
    // The argument with its quotes removed ("colorTexture"), "" when absent.
    std::string text(const std::string &key) const;
};

// Parses the dump's text. Lines that are not calls (apitrace's own messages) are skipped.
std::vector<TraceCall> parseTraceDump(std::istream &in);
// One line; false when it is not a call.
bool parseTraceCall(const std::string &line, TraceCall &call);

// The numbers in a printed array ("{1.2, 0, 0}"), or in a single number.
std::vector<double> printedNumbers(const std::string &value);

// A call that ends a frame (glXSwapBuffers, eglSwapBuffers, wglSwapBuffers, ...).
bool endsFrame(const std::string &name);
// A call that draws (glDrawArrays, glDrawElements*, glMultiDraw*, ...).
bool isDrawCall(const std::string &name);
// A call that writes the framebuffer without drawing (clears, blits, copies).
bool writesFramebuffer(const std::string &name);

// The trace's frames: the calls up to and including each frame-ending call, the calls after
// the last one forming a last frame when they draw.
struct TraceFrame {
    size_t first = 0, end = 0;  // [first, end) indices into the call list
    std::vector<size_t> draws;  // indices of its draw calls
};
std::vector<TraceFrame> splitFrames(const std::vector<TraceCall> &calls);

}  // namespace plumb
