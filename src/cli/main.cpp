// plumb: holds a physically based reference up against a rasterizer.
#include <cstdio>
#include <string>
#include <exception>
#include <vector>

#include "cli/command.h"
#include "core/error.h"

namespace plumb::cli {
GlobalOptions &globalOptions() {
    static GlobalOptions options;
    return options;
}
}  // namespace plumb::cli

int main(int argc, char **argv) {
    using namespace plumb::cli;
    CLI::App app{"plumb: a reference path tracer that validates rasterized PBR.\n"
                 "Renders one scene with an Embree path tracer and with OpenGL, compares,\n"
                 "and names the likely bug.",
                 "plumb"};
    app.require_subcommand(1);
    app.add_flag("-q,--quiet", globalOptions().quiet, "No progress output");
    app.set_version_flag("--version", "plumb 0.1");
    std::vector<Command> commands = {registerInfo(app), registerRender(app),
                                     registerRaster(app), registerCompare(app)};
    for (int i = 0; i < argc; ++i) invocation() += (i ? " " : "") + std::string(argv[i]);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError &e) {
        // --help and --version are "errors" with exit code 0; usage errors exit 2.
        int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }
    try {
        for (const Command &c : commands)
            if (c.sub->parsed()) return c.run();
    } catch (const plumb::InputError &e) {
        std::fprintf(stderr, "plumb: error: %s\n", e.what());
        return 2;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "plumb: error: %s\n", e.what());
        return 2;
    }
    return 2;
}
