// Only regular files are read (docs/VERDICTS.md "Verdicts fail closed": inputs are checked before
// work). A FIFO would block the read forever, /dev/zero would never end, a folder has no
// bytes: each is refused by name before anything opens it. Symbolic links are followed, so
// a link to a regular file is a regular file.
#pragma once

#include <string>

namespace plumb {

// Throws InputError(path, ...) unless `path` names a regular file (after following links):
// "file not found", "is a folder, not <what>", "is not a regular file (a FIFO); only
// regular files are read". `what` names what was expected ("an image", "a scene file").
void checkRegularFile(const std::string &path, const std::string &what);

// The same test without throwing: "" when `path` is a regular file, else the message above.
std::string regularFileProblem(const std::string &path, const std::string &what);

}  // namespace plumb
