#include "core/error.h"

#include <cstdio>
#include <cstdlib>

namespace plumb {

void checkFailed(const char *expr, const char *file, int line, const std::string &what) {
    std::fprintf(stderr, "plumb: internal error at %s:%d: %s (%s)\n", file, line,
                 what.c_str(), expr);
    std::abort();
}

}  // namespace plumb
