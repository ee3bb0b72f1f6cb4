// Running the programs `plumb capture` drives (the user's application under apitrace,
// glretrace, apitrace dump) and the virtual X display they draw on when there is none.
#pragma once

#include <string>
#include <vector>

namespace plumb {

struct ProcessResult {
    bool started = false;   // false: the program could not be run (`error` says why)
    bool timedOut = false;  // killed (with its process group) after the time limit
    int exitCode = -1;      // the exit status, or 128 + the signal that ended it
    std::string error;
};

// Runs `argv` (argv[0] looked up on PATH) with `env` (NAME=VALUE) added to this process's
// environment, its standard output and error written to the files given ("" discards them),
// and waits for it at most `timeoutSeconds` (0: no limit); in folder `cwd` ("" this one).
ProcessResult runProcess(const std::vector<std::string> &argv, const std::vector<std::string> &env,
                         const std::string &stdoutPath, const std::string &stderrPath,
                         double timeoutSeconds, const std::string &cwd = "");

// The full path of `program` on PATH, or "" when it is not there.
std::string findOnPath(const std::string &program);

// An X display for the application and glretrace: this process's DISPLAY when it has one,
// otherwise an Xvfb this object starts (with -displayfd, so that it picks a free display
// number itself) and stops when destroyed. Throws InputError when Xvfb is needed and cannot
// be started.
class VirtualDisplay {
  public:
    VirtualDisplay();
    ~VirtualDisplay();
    VirtualDisplay(const VirtualDisplay &) = delete;
    VirtualDisplay &operator=(const VirtualDisplay &) = delete;

    const std::string &display() const { return display_; }  // ":99"
    bool ownsServer() const { return pid_ > 0; }
    // "DISPLAY=:99", for runProcess's `env`.
    std::vector<std::string> environment() const { return {"DISPLAY=" + display_}; }

  private:
    std::string display_;
    int pid_ = -1;
};

}  // namespace plumb
