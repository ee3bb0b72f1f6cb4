#include "core/error.h"

#include <cstdio>
#include <cstdlib>

namespace plumb {

std::string oneLine(const std::string &s) {
    std::string out;
    for (char c : s) {
        if (c != '\n' && c != '\r') {
            out += c;
        } else if (!out.empty() && out.back() != ' ') {
            out += "; ";
        }
    }
    while (!out.empty() && (out.back() == ' ' || out.back() == ';')) out.pop_back();
    return out;
}

void checkFailed(const char *expr, const char *file, int line, const std::string &what) {
    std::fprintf(stderr, "plumb: internal error at %s:%d: %s (%s)\n", file, line, what.c_str(),
                 expr);
    std::abort();
}

}  // namespace plumb
