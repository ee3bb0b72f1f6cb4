#include "core/memory_budget.h"

#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.h"

namespace plumb {

namespace {

std::atomic<uint64_t> g_budget{0};  // 0: the default

uint64_t physicalMemory() {
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    // Unknown (a sysconf failure): assume 8 GiB rather than refusing everything.
    if (pages <= 0 || page <= 0) return uint64_t(8) << 30;
    return saturatingProduct({uint64_t(pages), uint64_t(page)});
}

}  // namespace

uint64_t saturatingProduct(std::initializer_list<uint64_t> factors) {
    uint64_t p = 1;
    for (uint64_t f : factors) {
        if (f == 0) return 0;
        if (p > std::numeric_limits<uint64_t>::max() / f)
            p = std::numeric_limits<uint64_t>::max();
        else
            p *= f;
    }
    return p;
}

uint64_t memoryBudget() {
    const uint64_t set = g_budget.load();
    return set ? set : physicalMemory() / 2;
}

void setMemoryBudget(uint64_t bytes) {
    g_budget.store(bytes);
}

std::optional<uint64_t> parseByteSize(const std::string &text) {
    size_t i = 0;
    while (i < text.size() && (std::isdigit(uint8_t(text[i])) || text[i] == '.')) ++i;
    const std::string number = text.substr(0, i);
    if (number.empty() || number == "." || number.find('.') != number.rfind('.'))
        return std::nullopt;
    std::string unit = text.substr(i);
    for (char &c : unit) c = char(std::toupper(uint8_t(c)));
    // "G", "GB", "GIB" all mean 2^30: plumb's sizes are memory sizes.
    int shift = -1;
    const std::string units[] = {"", "K", "M", "G", "T"};
    for (int u = 0; u < 5; ++u)
        for (const char *suffix : {"", "B", "IB"}) {
            if (u == 0 && std::string(suffix) == "IB") continue;
            if (unit == units[u] + suffix) shift = 10 * u;
        }
    if (shift < 0) return std::nullopt;
    const double value = std::strtod(number.c_str(), nullptr) * std::ldexp(1.0, shift);
    // 2^64 is exactly representable: anything at or above it does not fit.
    if (!(value >= 1.0) || value >= std::ldexp(1.0, 64)) return std::nullopt;
    return uint64_t(value);
}

std::string formatBytes(uint64_t bytes) {
    const char *units[] = {"KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    if (bytes < 1024) return std::to_string(bytes) + " bytes";
    double v = double(bytes);
    int u = -1;
    while (v >= 1024.0 && u < 5) v /= 1024.0, ++u;
    char buf[32];
    std::snprintf(buf, sizeof buf, v < 10 ? "%.1f %s" : "%.0f %s", v, units[u]);
    return buf;
}

std::string overMemoryBudget(uint64_t bytes) {
    const uint64_t budget = memoryBudget();
    if (bytes <= budget) return "";
    return "needs " + formatBytes(bytes) + ", over the memory budget of " + formatBytes(budget) +
           (g_budget.load() ? " (--memory-limit)"
                            : " (half the physical memory; --memory-limit SIZE changes it)");
}

void checkMemoryBudget(const std::string &file, const std::string &what, uint64_t bytes) {
    const std::string over = overMemoryBudget(bytes);
    if (!over.empty()) throw InputError(file, what + " " + over);
}

}  // namespace plumb
