#include "core/staged_folder.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <vector>

#include "core/error.h"
#include "core/interrupt.h"

namespace plumb {

namespace fs = std::filesystem;

namespace {

const char kStagingTag[] = ".plumb-staging-";

fs::path target(const std::string &dir) {
    std::error_code ec;
    fs::path p = fs::absolute(dir, ec).lexically_normal();
    if (!p.has_filename()) p = p.parent_path();  // "out/" names the folder "out"
    return p;
}

// The sibling ".NAME<tag>PID" of `t`.
fs::path sibling(const fs::path &t, const char *tag, long pid) {
    return t.parent_path() / ("." + t.filename().string() + tag + std::to_string(pid));
}

// Staging folder -> final folder, for finalPath().
std::mutex &stagedMutex() {
    static std::mutex m;
    return m;
}
std::map<std::string, std::string> &staged() {
    static std::map<std::string, std::string> m;
    return m;
}

bool processAlive(long pid) {
    return pid > 0 && (kill(pid_t(pid), 0) == 0 || errno == EPERM);
}

}  // namespace

void removeStaleStaging(const std::string &dir) {
    const fs::path t = target(dir);
    std::error_code ec;
    const std::string prefix = "." + t.filename().string();
    {
        const std::string start = prefix + kStagingTag;
        for (fs::directory_iterator it(t.parent_path(), ec), end; !ec && it != end;
             it.increment(ec)) {
            const std::string name = it->path().filename().string();
            if (name.compare(0, start.size(), start) != 0) continue;
            char *endp = nullptr;
            const long pid = std::strtol(name.c_str() + start.size(), &endp, 10);
            if (!endp || *endp != '\0' || pid == long(getpid()) || processAlive(pid)) continue;
            std::error_code rm;
            fs::remove_all(it->path(), rm);
        }
    }
}

StagedFolder::StagedFolder(const std::string &dir) : dir_(dir) {
    const fs::path t = target(dir);
    std::error_code ec;
    if (fs::exists(t, ec) && !fs::is_directory(t, ec))
        throw InputError(dir, "cannot write the report: it exists and is not a folder");
    if (insideRegisteredFolder(t.string())) {
        inPlace_ = true;
        fs::create_directories(t, ec);
        if (ec) throw InputError(dir, "cannot create the report folder: " + ec.message());
        path_ = t.string();
        return;
    }
    fs::create_directories(t.parent_path(), ec);
    if (ec) throw InputError(dir, "cannot create the report folder: " + ec.message());
    removeStaleStaging(dir);
    const fs::path staging = sibling(t, kStagingTag, long(getpid()));
    fs::remove_all(staging, ec);
    registerPartial(staging.string());
    if (!fs::create_directory(staging, ec) || ec) {
        unregisterPartial(staging.string());
        throw InputError(
            dir, "cannot create the report folder: " +
                     (ec ? ec.message() : std::string("cannot create ") + staging.string()));
    }
    path_ = staging.string();
    std::lock_guard<std::mutex> lock(stagedMutex());
    staged()[path_] = t.string();
}

std::string finalPath(const std::string &path) {
    std::error_code ec;
    const std::string p = fs::absolute(path, ec).lexically_normal().string();
    std::lock_guard<std::mutex> lock(stagedMutex());
    for (const auto &[from, to] : staged())
        if (p.size() > from.size() && p.compare(0, from.size(), from) == 0 && p[from.size()] == '/')
            return to + p.substr(from.size());
    return path;
}

StagedFolder::~StagedFolder() {
    if (!inPlace_) {
        std::lock_guard<std::mutex> lock(stagedMutex());
        staged().erase(path_);
    }
    if (inPlace_ || committed_) return;
    std::error_code ec;
    fs::remove_all(path_, ec);
    unregisterPartial(path_);
}

void StagedFolder::commit() {
    if (inPlace_ || committed_) return;
    const fs::path t = target(dir_);
    const auto defer = deferInterrupts();  // SIGINT / SIGTERM wait until this is done
    std::error_code ec;
    if (!fs::exists(t, ec)) {
        // The usual case: one atomic rename, the folder appears whole.
        fs::rename(path_, t, ec);
        if (ec) throw InputError(dir_, "cannot write the report folder: " + ec.message());
    } else {
        // An existing folder may hold other files (the inputs, earlier runs): the report's
        // files replace their namesakes one by one (each rename atomic), index.html last,
        // and nothing else there is touched.
        std::vector<fs::path> entries;
        for (fs::directory_iterator it(path_, ec), end; !ec && it != end; it.increment(ec))
            entries.push_back(it->path());
        if (ec) throw InputError(dir_, "cannot write the report folder: " + ec.message());
        std::stable_partition(entries.begin(), entries.end(),
                              [](const fs::path &e) { return e.filename() != "index.html"; });
        for (const fs::path &e : entries) {
            const fs::path to = t / e.filename();
            if (fs::is_directory(e, ec) && fs::exists(to, ec)) fs::remove_all(to, ec);
            fs::rename(e, to, ec);
            if (ec) throw InputError(dir_, "cannot write " + to.string() + ": " + ec.message());
        }
        fs::remove_all(path_, ec);
    }
    unregisterPartial(path_);
    committed_ = true;
}

}  // namespace plumb
