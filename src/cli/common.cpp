// What several subcommands share (command.h).
#include <cstdio>
#include <ctime>

#include "cli/command.h"
#include "scene/scene_file.h"

namespace plumb::cli {

Scene loadSceneWithOverrides(const std::string &path, const std::string &profile, int width,
                             int height) {
    Scene scene = loadScene(path);
    if (!profile.empty()) scene.profile = *parseProfile(profile);
    if (width) scene.width = width;
    if (height) scene.height = height;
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

}  // namespace plumb::cli
