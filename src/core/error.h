// Errors in plumb come in three tiers (docs/CODE_STYLE.md 7):
//  - InputError: the user's input is wrong (scene file, glTF, image, shader, CLI path).
//    Thrown at load time, caught once in main, printed as one line, exit code 2.
//  - CHECK: an invariant of plumb itself; failing one is a bug in plumb.
//  - Rare numeric events (NaN samples, degenerate UVs) are counted and reported by the
//    code that meets them, never thrown.
#pragma once

#include <stdexcept>
#include <string>

namespace plumb {

class InputError : public std::runtime_error {
  public:
    // `file` is the file the problem is in ("" when it is not about a file);
    // `message` says what is wrong, and, where it helps, what was allowed.
    InputError(const std::string &file, const std::string &message)
        : std::runtime_error(file.empty() ? message : file + ": " + message),
          file_(file),
          message_(message) {}
    const std::string &file() const { return file_; }
    const std::string &message() const { return message_; }

  private:
    std::string file_, message_;
};

// A device failed (Embree, GL, EGL: out of memory, no context, an incomplete framebuffer):
// the command could not judge. Caught in main, one line, exit code 2.
class DeviceError : public std::runtime_error {
  public:
    explicit DeviceError(const std::string &message) : std::runtime_error(message) {}
};

// The user's GLSL program did not finish (a loop ran past plumb's limit, or the driver cut
// one short): judged, and it does not hold. Caught in main, one line, exit code 1
// (docs/VERDICTS.md "Verdicts fail closed": a frame cut short is never judged).
class ProgramDidNotFinish : public std::runtime_error {
  public:
    explicit ProgramDidNotFinish(const std::string &message) : std::runtime_error(message) {}
};

// `s` on one line: line breaks become "; " (library messages span lines; an InputError is
// printed as one line).
std::string oneLine(const std::string &s);

[[noreturn]] void checkFailed(const char *expr, const char *file, int line,
                              const std::string &what);

}  // namespace plumb

#define PLUMB_CHECK(expr, what)                                             \
    do {                                                                    \
        if (!(expr)) ::plumb::checkFailed(#expr, __FILE__, __LINE__, what); \
    } while (0)
