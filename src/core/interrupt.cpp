#include "core/interrupt.h"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <mutex>
#include <set>
#include <thread>

namespace plumb {

namespace fs = std::filesystem;

namespace {

std::mutex &registryMutex() {
    static std::mutex m;
    return m;
}
std::mutex &deferMutex() {
    static std::mutex m;
    return m;
}
std::set<std::string> &registry() {
    static std::set<std::string> r;
    return r;
}

std::set<int> &children() {
    static std::set<int> c;
    return c;
}

std::string normalised(const std::string &path) {
    std::error_code ec;
    return fs::absolute(path, ec).lexically_normal().string();
}

void waitForSignals(sigset_t set) {
    int sig = 0;
    if (sigwait(&set, &sig) != 0) return;
    std::lock_guard<std::mutex> defer(deferMutex());
    {
        std::lock_guard<std::mutex> lock(registryMutex());
        for (const int pgid : children()) kill(-pgid, SIGKILL);
        std::error_code ec;
        for (const std::string &p : registry()) fs::remove_all(p, ec);
        registry().clear();
    }
    const char *name = sig == SIGINT ? "SIGINT" : "SIGTERM";
    std::fprintf(stderr, "\nplumb: interrupted (%s); partial output removed\n", name);
    std::fflush(stderr);
    _exit(128 + sig);
}

}  // namespace

void installInterruptCleanup() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    std::thread(waitForSignals, set).detach();
}

void registerPartial(const std::string &path) {
    std::lock_guard<std::mutex> lock(registryMutex());
    registry().insert(normalised(path));
}

void unregisterPartial(const std::string &path) {
    std::lock_guard<std::mutex> lock(registryMutex());
    registry().erase(normalised(path));
}

void registerChildGroup(int pgid) {
    std::lock_guard<std::mutex> lock(registryMutex());
    children().insert(pgid);
}

void unregisterChildGroup(int pgid) {
    std::lock_guard<std::mutex> lock(registryMutex());
    children().erase(pgid);
}

std::unique_lock<std::mutex> deferInterrupts() {
    return std::unique_lock<std::mutex>(deferMutex());
}

bool insideRegisteredFolder(const std::string &path) {
    const std::string p = normalised(path);
    std::lock_guard<std::mutex> lock(registryMutex());
    for (const std::string &r : registry())
        if (p == r || (p.size() > r.size() && p.compare(0, r.size(), r) == 0 && p[r.size()] == '/'))
            return true;
    return false;
}

}  // namespace plumb
