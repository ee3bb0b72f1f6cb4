#include "image/quiet_stderr.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <mutex>

namespace plumb {

namespace {

std::mutex g_mutex;
int g_depth = 0;
int g_saved = -1;  // the real stderr while redirected

}  // namespace

QuietStderr::QuietStderr() {
    std::lock_guard<std::mutex> lock(g_mutex);
    if (g_depth++ > 0) return;
    std::fflush(stderr);
    const int null = open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (null < 0) return;  // nothing to point at: leave stderr as it is
    g_saved = fcntl(2, F_DUPFD_CLOEXEC, 3);
    if (g_saved >= 0) dup2(null, 2);
    close(null);
}

QuietStderr::~QuietStderr() {
    std::lock_guard<std::mutex> lock(g_mutex);
    if (--g_depth > 0 || g_saved < 0) return;
    std::fflush(stderr);
    dup2(g_saved, 2);
    close(g_saved);
    g_saved = -1;
}

}  // namespace plumb
