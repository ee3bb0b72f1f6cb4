#include "core/input_file.h"

#include <filesystem>
#include <system_error>

#include "core/error.h"

namespace plumb {

namespace fs = std::filesystem;

std::string regularFileProblem(const std::string &path, const std::string &what) {
    std::error_code ec;
    // status() follows symbolic links and never opens the file (stat(2)).
    const fs::file_status s = fs::status(path, ec);
    switch (s.type()) {
        case fs::file_type::regular:
            return "";
        case fs::file_type::not_found:
            return "file not found";
        case fs::file_type::none:  // stat(2) failed for another reason than ENOENT
            return "cannot read: " + (ec ? ec.message() : std::string("unknown error"));
        case fs::file_type::directory:
            return "is a folder, not " + what;
        default:
            break;
    }
    const char *kind = s.type() == fs::file_type::fifo        ? "a FIFO"
                       : s.type() == fs::file_type::character ? "a character device"
                       : s.type() == fs::file_type::block     ? "a block device"
                       : s.type() == fs::file_type::socket    ? "a socket"
                                                              : "a special file";
    return std::string("is not a regular file (") + kind + "); only regular files are read";
}

void checkRegularFile(const std::string &path, const std::string &what) {
    const std::string problem = regularFileProblem(path, what);
    if (!problem.empty()) throw InputError(path, problem);
}

}  // namespace plumb
