// The data-driven bad-input test (docs/VERDICTS.md "Verdicts fail closed"): every malformed input
// that tests/bad_inputs/make_bad_inputs.py writes goes through the real plumb binary, which
// must exit with the expected code, say so in one line on stderr naming the file and the
// problem, and leave nothing behind: no output file, no report folder, no temporary.
//
// One test per category (scene, gltf, image, env, glsl, bindings, compare, output); each
// writes its own cases first, so that ctest's parallel processes never share a folder.
// PLUMB_BAD_INPUT_SKIP_PENDING=1 leaves out the cases the manifest marks as pending (known
// to fail until another part of plumb is fixed).
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "test_util.h"

namespace plumb {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// What the child writes when plumb itself could not be started.
constexpr const char *kExecFailed = "bad_input_test: cannot run plumb: ";

struct Run {
    int code = -1;    // exit code, 128 + signal, or -1 when it hung
    std::string err;  // stderr
};

std::string slurp(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// Runs plumb with `args` in `cwd`, stderr into `errFile`, killed after `timeout` seconds.
Run runPlumb(const std::vector<std::string> &args, const std::string &cwd,
             const std::string &errFile, double timeout) {
    const pid_t pid = fork();
    if (pid == 0) {
        if (chdir(cwd.c_str()) != 0) _exit(126);
        const int null = open("/dev/null", O_RDWR);
        const int err = open(errFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (null < 0 || err < 0) _exit(126);
        dup2(null, 0);
        dup2(null, 1);
        dup2(err, 2);
        std::vector<char *> argv;
        std::string exe = PLUMB_EXE;
        argv.push_back(exe.data());
        std::vector<std::string> copy = args;
        for (std::string &a : copy) argv.push_back(a.data());
        argv.push_back(nullptr);
        execv(exe.c_str(), argv.data());
        const std::string why = std::string(kExecFailed) + std::strerror(errno) + "\n";
        if (write(2, why.data(), why.size()) < 0) _exit(127);
        _exit(127);
    }
    Run r;
    const auto start = std::chrono::steady_clock::now();
    int status = 0;
    while (true) {
        const pid_t done = waitpid(pid, &status, WNOHANG);
        if (done == pid) break;
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
            timeout) {
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
            r.err = slurp(errFile);
            return r;  // code -1: hung
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.err = slurp(errFile);
    return r;
}

// Every entry under `dir` (relative paths), links and FIFOs included, never followed.
std::set<std::string> entries(const std::string &dir) {
    std::set<std::string> out;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dir, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
        out.insert(fs::relative(it->path(), dir, ec).string());
    return out;
}

std::vector<std::string> lines(const std::string &text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
}

std::string joined(const std::vector<std::string> &args) {
    std::string s = "plumb";
    for (const std::string &a : args) s += " " + a;
    return s;
}

// Writes the category's cases (make_bad_inputs.py) and returns its manifest.
json makeCases(const std::string &category) {
    const std::string root = test::outputDir("bad_inputs");
    const std::string cmd = std::string(PLUMB_PYTHON) + " " + PLUMB_BAD_INPUTS_SCRIPT + " " + root +
                            " --category " + category + " >/dev/null";
    const int status = std::system(cmd.c_str());
    if (status != 0) {
        ADD_FAILURE() << "make_bad_inputs.py failed (" << status << "): " << cmd;
        return json();
    }
    return json::parse(slurp(root + "/" + category + "/manifest.json"));
}

// Runs every case of `category` and prints how many bad inputs were checked.
void runCategory(const std::string &category) {
    const json manifest = makeCases(category);
    if (manifest.is_null()) return;
    const std::string root = test::outputDir("bad_inputs") + "/" + category;
    const bool skipPending = std::getenv("PLUMB_BAD_INPUT_SKIP_PENDING") != nullptr;
    const std::string errFile = test::outputDir("bad_inputs") + "/stderr-" + category + "-" +
                                std::to_string(getpid()) + ".txt";
    int checked = 0;
    for (const json &c : manifest["cases"]) {
        const std::string id = c["id"], fragment = c["fragment"], names = c["names"];
        const std::vector<std::string> args = c["args"];
        const int expected = c["exit"];
        const bool control = c.value("control", false);
        const std::string pending = c.value("pending", std::string());
        if (skipPending && !pending.empty()) continue;
        const std::string dir = root + "/" + id;
        const std::string what = category + "/" + id + " (" + joined(args) + ")" +
                                 (pending.empty() ? "" : " [pending: " + pending + "]");

        const std::set<std::string> before = entries(dir);
        Run r = runPlumb(args, dir, errFile, c["timeout"].get<double>());
        // The binary missing for a moment (another build relinking it) is no verdict on
        // plumb: wait and run the case again.
        for (int retry = 0; retry < 10 && r.err.rfind(kExecFailed, 0) == 0; ++retry) {
            std::this_thread::sleep_for(std::chrono::seconds(3));
            r = runPlumb(args, dir, errFile, c["timeout"].get<double>());
        }
        // GL cases need a context; without one (a machine with no EGL) they cannot run.
        if (control && r.code == 2 && r.err.find("EGL") != std::string::npos)
            GTEST_SKIP() << category << ": no GL context here: " << r.err;
        if (r.code == -1) {
            ADD_FAILURE() << what << ": expected exit " << expected << ", seen: it hung (killed "
                          << "after " << c["timeout"] << " s); stderr: " << r.err;
            continue;
        }
        if (control) {
            EXPECT_EQ(r.code, expected)
                << what << ": a control case (valid input) must work; "
                << "expected exit " << expected << ", seen " << r.code << "; stderr: " << r.err;
            continue;
        }
        ++checked;
        // Every problem of one case in one failure: expected against seen.
        std::vector<std::string> problems;
        if (r.code != expected)
            problems.push_back("expected exit " + std::to_string(expected) + ", seen " +
                               std::to_string(r.code));
        // Warnings may precede the error; the error itself is one line.
        std::vector<std::string> errors;
        for (const std::string &l : lines(r.err))
            if (l.rfind("plumb: warning: ", 0) != 0) errors.push_back(l);
        if (errors.size() != 1) {
            problems.push_back("expected one error line on stderr, seen " +
                               std::to_string(errors.size()));
        } else {
            const std::string &e = errors[0];
            if (e.rfind("plumb: error: ", 0) != 0)
                problems.push_back("expected the line to start \"plumb: error: \"");
            if (e.find(fragment) == std::string::npos)
                problems.push_back("expected the error to say \"" + fragment + "\"");
            if (e.find(names) == std::string::npos)
                problems.push_back("expected the error to name \"" + names + "\"");
        }
        const std::set<std::string> after = entries(dir);
        for (const std::string &p : after)
            if (!before.count(p)) problems.push_back("expected nothing left behind, seen " + p);
        for (const std::string o : c["outputs"]) {
            std::error_code ec;
            if (fs::exists(fs::symlink_status(fs::path(dir) / o, ec)))
                problems.push_back("expected no " + o + " after a failed run, seen one");
        }
        if (!problems.empty()) {
            std::string list;
            for (const std::string &p : problems) list += (list.empty() ? "" : "; ") + p;
            ADD_FAILURE() << what << ": " << list << "\n  in " << dir << "\n  stderr: " << r.err;
        }
    }
    std::printf("bad_input_test: %s: %d bad inputs checked\n", category.c_str(), checked);
    fs::remove(errFile);
}

TEST(BadInput, Scene) {
    runCategory("scene");
}
TEST(BadInput, Gltf) {
    runCategory("gltf");
}
TEST(BadInput, Image) {
    runCategory("image");
}
TEST(BadInput, Environment) {
    runCategory("env");
}
TEST(BadInput, Glsl) {
    runCategory("glsl");
}
TEST(BadInput, Bindings) {
    runCategory("bindings");
}
TEST(BadInput, Compare) {
    runCategory("compare");
}
TEST(BadInput, Output) {
    runCategory("output");
}

}  // namespace
}  // namespace plumb
