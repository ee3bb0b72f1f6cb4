// A report folder that appears whole or not at all (docs/VERDICTS.md "Verdicts fail closed").
// The work is written into a hidden sibling, `.NAME.plumb-staging-PID`, on the same file
// system, and commit() renames it onto NAME (rename(2) is atomic; into an existing NAME
// file by file, see commit()); a folder that is not
// committed (an exception, a failed check that writes no report) is removed, and SIGINT /
// SIGTERM remove it too (core/interrupt.h). A staging sibling left by a process that no
// longer exists (SIGKILL, a power cut) is recognised by its PID and removed by the next
// run that writes NAME.
#pragma once

#include <string>

namespace plumb {

class StagedFolder {
  public:
    // Prepares the staging folder for `dir`, or, when `dir` is inside a folder another
    // StagedFolder of this process is staging (plumb check runs plumb compare into its
    // own), writes in place. Throws InputError naming `dir` when it cannot be created.
    explicit StagedFolder(const std::string &dir);
    ~StagedFolder();
    StagedFolder(const StagedFolder &) = delete;
    StagedFolder &operator=(const StagedFolder &) = delete;

    // Where to write now.
    const std::string &path() const { return path_; }
    // Moves the finished folder onto `dir`: one rename when `dir` does not exist; into
    // it, file by file (index.html last), when it does, leaving its other files alone.
    void commit();

  private:
    std::string dir_, path_;
    bool inPlace_ = false, committed_ = false;
};

// `path` as it will be named once its staged folder is committed: a path inside a folder
// being staged by this process gets the folder's final name (a report names its inputs by
// the paths a reader will find them at); any other path is returned as it is.
std::string finalPath(const std::string &path);

// Removes staging siblings of `dir` whose process is gone (see above).
void removeStaleStaging(const std::string &dir);

}  // namespace plumb
