// What several subcommands share (command.h).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "cli/command.h"
#include "core/error.h"
#include "core/memory_budget.h"
#include "image/image_io.h"
#include "scene/scene_file.h"

namespace plumb::cli {

namespace fs = std::filesystem;

Scene loadSceneWithOverrides(const std::string &path, const std::string &profile, int width,
                             int height) {
    Scene scene = loadScene(path);
    if (!profile.empty()) scene.profile = *parseProfile(profile);
    // --width alone keeps the scene's aspect (as plumb diagnose does); --height alone too.
    const int w = scene.width, h = scene.height;
    if (width) scene.width = width;
    if (height) scene.height = height;
    if (width && !height && w > 0)
        scene.height = std::max(1, int(std::lround(double(width) * h / w)));
    if (height && !width && h > 0)
        scene.width = std::max(1, int(std::lround(double(height) * w / h)));
    for (const std::string &w : scene.warnings.list())
        std::fprintf(stderr, "plumb: warning: %s\n", w.c_str());
    return scene;
}

std::map<std::string, std::string> commonMetadata(const Scene &scene) {
    std::time_t now = std::time(nullptr);
    char when[64];
    std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    return {{"scene", scene.file},
            {"command", invocation()},
            {"profile", profileName(scene.profile)},
            {"time", when}};
}

// The report folder must be creatable: it exists as a writable folder, or its nearest
// existing ancestor is one. Nothing is created before the work is done (no half output).
void checkReportFolder(const std::string &dir) {
    std::error_code ec;
    fs::path p = fs::absolute(dir, ec);
    if (fs::exists(p, ec) && !fs::is_directory(p, ec))
        throw InputError(dir, "cannot write the report: it exists and is not a folder");
    while (!p.empty() && !fs::exists(p, ec)) p = p.parent_path();
    if (p.empty() || !fs::is_directory(p, ec) || access(p.c_str(), W_OK) != 0)
        throw InputError(
            dir, "cannot create the report folder: " + p.string() + " is not a writable folder");
}

// --json FILE: its folder exists and is writable, or is (inside) the report folder.
void checkJsonPath(const std::string &json, const std::string &dir) {
    std::error_code ec;
    const fs::path parent = fs::absolute(json, ec).parent_path();
    const fs::path report = fs::absolute(dir, ec);
    const std::string ps = parent.lexically_normal().string(),
                      rs = report.lexically_normal().string();
    if (ps.compare(0, rs.size(), rs) == 0 && !fs::exists(parent, ec)) return;
    checkWritable(json);
}

}  // namespace plumb::cli

namespace plumb::cli {

std::string stagedPath(const std::string &file, const std::string &dir,
                       const StagedFolder &staged) {
    std::error_code ec;
    const fs::path f = fs::absolute(file, ec).lexically_normal(),
                   d = fs::absolute(dir, ec).lexically_normal();
    const fs::path rel = f.lexically_relative(d);
    if (rel.empty() || *rel.begin() == "..") return file;
    return (fs::path(staged.path()) / rel).string();
}

void checkNotSameFile(const std::string &output, const std::string &input) {
    std::error_code ec;
    const fs::path o = fs::absolute(output, ec).lexically_normal(),
                   i = fs::absolute(input, ec).lexically_normal();
    if (o == i || (fs::exists(o, ec) && fs::exists(i, ec) && fs::equivalent(o, i, ec)))
        throw InputError(output,
                         "is also an input (" + input + "); writing it would destroy that input");
}

}  // namespace plumb::cli

namespace plumb::cli {

void applyMemoryLimit(const std::string &size) {
    const std::optional<uint64_t> bytes = parseByteSize(size);
    if (!bytes) throw CLI::ValidationError("\"" + size + "\" is not a memory size (e.g. 512M, 8G)");
    setMemoryBudget(*bytes);
}

namespace {

// The files writeIblTables (env/ibl_tables.h) writes into its folder: irradiance.exr,
// prefilter_<level>.exr, brdf_lut_<profile>.exr.
bool isTableFileName(const std::string &name) {
    const auto startsWith = [&](const char *p) { return name.rfind(p, 0) == 0; };
    const bool exr = name.size() > 4 && name.compare(name.size() - 4, 4, ".exr") == 0;
    return exr && (name == "irradiance.exr" || startsWith("prefilter_") || startsWith("brdf_lut_"));
}

}  // namespace

void checkOutputs(const std::vector<std::string> &outputs,
                  const std::vector<std::string> &tableFolders,
                  const std::vector<std::string> &inputs) {
    for (size_t o = 0; o < outputs.size(); ++o) {
        for (size_t p = 0; p < o; ++p)
            if (!outputs[p].empty()) {
                std::error_code ec;
                const fs::path a = fs::absolute(outputs[o], ec).lexically_normal(),
                               b = fs::absolute(outputs[p], ec).lexically_normal();
                if (a == b || (fs::exists(a, ec) && fs::equivalent(a, b, ec)))
                    throw InputError(outputs[o],
                                     "is written twice (two outputs name it): "
                                     "give each output its own file");
            }
        for (const std::string &in : inputs)
            if (!outputs[o].empty()) checkNotSameFile(outputs[o], in);
    }
    for (const std::string &dir : tableFolders) {
        if (dir.empty()) continue;
        std::error_code ec;
        if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
            throw InputError(dir, "cannot write the tables: it exists and is not a folder");
        for (const std::string &in : inputs) {
            const fs::path p(in);
            if (isTableFileName(p.filename().string()) &&
                fs::equivalent(fs::absolute(p, ec).parent_path(), dir, ec))
                throw InputError(dir, "would overwrite the input " + in +
                                          " (a table file of the same name); choose another "
                                          "folder");
        }
    }
}

}  // namespace plumb::cli
