#include "capture/process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <thread>

#include "core/error.h"
#include "core/interrupt.h"

extern char **environ;

namespace plumb {

std::string findOnPath(const std::string &program) {
    if (program.find('/') != std::string::npos)
        return access(program.c_str(), X_OK) == 0 ? program : "";
    const char *path = std::getenv("PATH");
    std::string dirs = path ? path : "/usr/bin:/bin";
    size_t start = 0;
    while (start <= dirs.size()) {
        size_t end = dirs.find(':', start);
        if (end == std::string::npos) end = dirs.size();
        std::string candidate = dirs.substr(start, end - start);
        if (candidate.empty()) candidate = ".";
        candidate += "/" + program;
        struct stat st;
        if (stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
            access(candidate.c_str(), X_OK) == 0)
            return candidate;
        start = end + 1;
    }
    return "";
}

namespace {

// This process's environment with `extra` (NAME=VALUE) replacing or adding entries.
std::vector<std::string> mergedEnvironment(const std::vector<std::string> &extra) {
    std::vector<std::string> merged;
    for (char **e = environ; *e; ++e) {
        const std::string entry = *e;
        const std::string name = entry.substr(0, entry.find('='));
        bool replaced = false;
        for (const std::string &x : extra) replaced = replaced || x.substr(0, x.find('=')) == name;
        if (!replaced) merged.push_back(entry);
    }
    merged.insert(merged.end(), extra.begin(), extra.end());
    return merged;
}

// A child in a process group of its own (so that a timeout or an interrupt kills what it
// started too), with SIGINT and SIGTERM unblocked and at their default action: plumb blocks
// them in every thread (core/interrupt.h), and a child would inherit the mask.
struct SpawnAttributes {
    posix_spawnattr_t a;
    SpawnAttributes() {
        posix_spawnattr_init(&a);
        posix_spawnattr_setflags(
            &a, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
        posix_spawnattr_setpgroup(&a, 0);
        sigset_t none, defaults;
        sigemptyset(&none);
        posix_spawnattr_setsigmask(&a, &none);
        sigemptyset(&defaults);
        sigaddset(&defaults, SIGINT);
        sigaddset(&defaults, SIGTERM);
        posix_spawnattr_setsigdefault(&a, &defaults);
    }
    ~SpawnAttributes() { posix_spawnattr_destroy(&a); }
};

std::vector<char *> pointers(std::vector<std::string> &strings) {
    std::vector<char *> p;
    for (std::string &s : strings) p.push_back(s.data());
    p.push_back(nullptr);
    return p;
}

}  // namespace

ProcessResult runProcess(const std::vector<std::string> &argv, const std::vector<std::string> &env,
                         const std::string &stdoutPath, const std::string &stderrPath,
                         double timeoutSeconds, const std::string &cwd) {
    ProcessResult r;
    if (argv.empty()) return r.error = "no program", r;
    const std::string program = findOnPath(argv[0]);
    if (program.empty()) return r.error = argv[0] + ": not found or not executable", r;
    std::vector<std::string> args = argv, environment = mergedEnvironment(env);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1,
                                     stdoutPath.empty() ? "/dev/null" : stdoutPath.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2,
                                     stderrPath.empty() ? "/dev/null" : stderrPath.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (!cwd.empty()) posix_spawn_file_actions_addchdir_np(&actions, cwd.c_str());  // glibc 2.29
    SpawnAttributes attributes;
    pid_t pid = -1;
    const int failed = posix_spawn(&pid, program.c_str(), &actions, &attributes.a,
                                   pointers(args).data(), pointers(environment).data());
    posix_spawn_file_actions_destroy(&actions);
    if (failed != 0) return r.error = argv[0] + ": " + std::strerror(failed), r;
    r.started = true;
    registerChildGroup(pid);
    const auto start = std::chrono::steady_clock::now();
    int status = 0;
    while (true) {
        const pid_t done = waitpid(pid, &status, WNOHANG);
        if (done == pid) break;
        if (done < 0 && errno != EINTR) {
            unregisterChildGroup(pid);
            return r.error = std::strerror(errno), r;
        }
        const double elapsed =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (timeoutSeconds > 0 && elapsed > timeoutSeconds) {
            kill(-pid, SIGKILL);
            waitpid(pid, &status, 0);
            r.timedOut = true;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    unregisterChildGroup(pid);
    r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return r;
}

VirtualDisplay::VirtualDisplay() {
    if (const char *d = std::getenv("DISPLAY"); d && *d) {
        display_ = d;
        return;
    }
    const std::string xvfb = findOnPath("Xvfb");
    if (xvfb.empty())
        throw InputError("Xvfb",
                         "not installed, and there is no DISPLAY to run the application "
                         "on (Debian: apt-get install xvfb)");
    int fds[2];
    if (pipe(fds) != 0) throw InputError("Xvfb", std::string("pipe: ") + std::strerror(errno));
    std::vector<std::string> args = {xvfb,           "-displayfd", "3",   "-screen", "0",
                                     "1920x1080x24", "-nolisten",  "tcp", "-noreset"};
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, fds[1], 3);
    pid_t pid = -1;
    std::vector<std::string> environment = mergedEnvironment({});
    SpawnAttributes attributes;
    const int failed = posix_spawn(&pid, xvfb.c_str(), &actions, &attributes.a,
                                   pointers(args).data(), pointers(environment).data());
    posix_spawn_file_actions_destroy(&actions);
    close(fds[1]);
    if (failed != 0) {
        close(fds[0]);
        throw InputError("Xvfb", "cannot start: " + std::string(std::strerror(failed)));
    }
    pid_ = pid;
    registerChildGroup(pid_);
    // Xvfb writes the display number and a newline once it accepts connections.
    std::string number;
    pollfd p{fds[0], POLLIN, 0};
    const auto start = std::chrono::steady_clock::now();
    while (number.find('\n') == std::string::npos &&
           std::chrono::steady_clock::now() - start < std::chrono::seconds(20)) {
        if (poll(&p, 1, 200) > 0) {
            char buffer[32];
            const ssize_t n = read(fds[0], buffer, sizeof buffer);
            if (n <= 0) break;
            number.append(buffer, size_t(n));
        }
    }
    close(fds[0]);
    while (!number.empty() && (number.back() == '\n' || number.back() == '\r')) number.pop_back();
    if (number.empty() || number.find_first_not_of("0123456789") != std::string::npos) {
        kill(pid_, SIGKILL);
        waitpid(pid_, nullptr, 0);
        unregisterChildGroup(pid_);
        pid_ = -1;
        throw InputError("Xvfb", "started but reported no display within 20 s");
    }
    display_ = ":" + number;
}

VirtualDisplay::~VirtualDisplay() {
    if (pid_ <= 0) return;
    unregisterChildGroup(pid_);
    kill(pid_, SIGTERM);
    int status = 0;
    for (int i = 0; i < 200 && waitpid(pid_, &status, WNOHANG) == 0; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (waitpid(pid_, &status, WNOHANG) == 0) {
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
    }
}

}  // namespace plumb
