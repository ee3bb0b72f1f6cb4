// Warnings collected while loading or running: each distinct message is kept once, in the
// order first seen, so that `plumb info` and every command can list them, and nothing
// unsupported is ever dropped silently.
#pragma once

#include <string>
#include <unordered_set>
#include <vector>

namespace plumb {

class Warnings {
  public:
    // Adds `message` unless the same message was already added.
    void add(const std::string &message) {
        if (seen_.insert(message).second) list_.push_back(message);
    }
    const std::vector<std::string> &list() const { return list_; }
    bool empty() const { return list_.empty(); }

  private:
    std::vector<std::string> list_;
    std::unordered_set<std::string> seen_;
};

}  // namespace plumb
