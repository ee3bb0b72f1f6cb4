#include "core/progress.h"

#include <unistd.h>

#include <cstdio>

namespace plumb {

Progress::Progress(std::string label, uint64_t total, bool quiet)
    : label_(std::move(label)),
      total_(total ? total : 1),
      enabled_(!quiet && isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()),
      lastDraw_(start_) {}

Progress::~Progress() {
    done();
}

double Progress::elapsedSeconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::advance(uint64_t units) {
    doneUnits_.fetch_add(units, std::memory_order_relaxed);
    if (!enabled_) return;
    auto now = std::chrono::steady_clock::now();
    if (now - lastDraw_ < std::chrono::milliseconds(100)) return;
    std::unique_lock<std::mutex> lock(drawMutex_, std::try_to_lock);
    if (!lock.owns_lock() || finished_) return;
    lastDraw_ = now;
    draw(false);
}

void Progress::done() {
    if (!enabled_) return;
    std::lock_guard<std::mutex> lock(drawMutex_);
    if (finished_) return;
    finished_ = true;
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
}

void Progress::draw(bool) {
    const double frac = double(doneUnits_.load()) / double(total_);
    const double elapsed = elapsedSeconds();
    const double eta = frac > 0 ? elapsed * (1 - frac) / frac : 0;
    const int width = 30, filled = int(frac * width + 0.5);
    std::string bar(size_t(filled), '#');
    bar.resize(width, '.');
    std::fprintf(stderr, "\r%s [%s] %5.1f%%  %.0fs elapsed, ETA %.0fs\033[K", label_.c_str(),
                 bar.c_str(), 100.0 * frac, elapsed, eta);
    std::fflush(stderr);
}

}  // namespace plumb
