// A progress bar with ETA for long work, on stderr, only when stderr is a terminal and
// the user did not ask for --quiet. Thread-safe: workers call advance() as they finish
// units of work; only one thread redraws at a time, at most ten times a second.
#pragma once

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace plumb {

class Progress {
  public:
    Progress(std::string label, uint64_t total, bool quiet);
    ~Progress();
    void advance(uint64_t units = 1);
    // Ends the bar (clears the line); further advance() calls do nothing visible.
    void done();
    double elapsedSeconds() const;

  private:
    void draw(bool final);
    std::string label_;
    uint64_t total_;
    bool enabled_;
    std::atomic<uint64_t> doneUnits_{0};
    std::chrono::steady_clock::time_point start_, lastDraw_;
    std::mutex drawMutex_;
    bool finished_ = false;
};

}  // namespace plumb
