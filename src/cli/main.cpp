// plumb: holds a physically based reference up against a rasterizer.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include <new>

#include "cli/command.h"
#include "core/error.h"
#include "core/interrupt.h"

namespace plumb::cli {
GlobalOptions &globalOptions() {
    static GlobalOptions options;
    return options;
}
}  // namespace plumb::cli

namespace plumb::cli {
namespace {

// The whole command line: the top-level app and every subcommand registered on it.
struct Cli {
    CLI::App app{
        "plumb: a reference path tracer that validates rasterized PBR.\n"
        "Renders one scene with an Embree path tracer and with OpenGL, compares,\n"
        "and names the likely bug.",
        "plumb"};
    std::vector<Command> commands;
    Cli() {
        app.require_subcommand(1);
        app.add_flag("-q,--quiet", globalOptions().quiet, "No progress output");
        app.add_option("--memory-limit", globalOptions().memoryLimit,
                       "Memory budget of one input (image, environment cube map, mesh), "
                       "e.g. 512M, 8G; default half the physical memory")
            ->each(applyMemoryLimit);
        app.set_version_flag("--version", "plumb 0.1");
        commands = {registerInfo(app),    registerRender(app), registerRaster(app),
                    registerCompare(app), registerCheck(app),  registerDiagnose(app),
                    registerFurnace(app), registerCapture(app)};
    }
    // Runs the parsed subcommand; InputError and other exceptions propagate.
    int runParsed() const {
        for (const Command &c : commands)
            if (c.sub->parsed()) return c.run();
        return 2;
    }
};

}  // namespace

int runSubcommand(const std::vector<std::string> &args) {
    Cli cli;
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11's order
    try {
        cli.app.parse(reversed);
    } catch (const CLI::ParseError &e) {
        return cli.app.exit(e) == 0 ? 0 : 2;
    }
    return cli.runParsed();
}

}  // namespace plumb::cli

int main(int argc, char **argv) {
    using namespace plumb::cli;
    // Before any thread exists: SIGINT / SIGTERM remove partial output (core/interrupt.h).
    plumb::installInterruptCleanup();
    Cli cli;
    for (int i = 0; i < argc; ++i) invocation() += (i ? " " : "") + std::string(argv[i]);
    try {
        cli.app.parse(argc, argv);
    } catch (const CLI::ParseError &e) {
        // --help and --version are "errors" with exit code 0; usage errors exit 2.
        int code = cli.app.exit(e);
        return code == 0 ? 0 : 2;
    }
    try {
        return cli.runParsed();
    } catch (const plumb::InputError &e) {
        std::fprintf(stderr, "plumb: error: %s\n", e.what());
        return 2;
    } catch (const plumb::ProgramDidNotFinish &e) {  // judged: it does not hold
        std::fprintf(stderr, "plumb: error: %s\n", e.what());
        return 1;
    } catch (const plumb::DeviceError &e) {  // could not judge
        std::fprintf(stderr, "plumb: error: %s\n", e.what());
        return 2;
    } catch (const std::bad_alloc &) {
        // The loaders say what they were loading (InputError); this is the last net.
        std::fprintf(stderr,
                     "plumb: error: out of memory (try a smaller image, "
                     "environment resolution or --memory-limit)\n");
        return 2;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "plumb: error: %s\n", e.what());
        return 2;
    }
}
