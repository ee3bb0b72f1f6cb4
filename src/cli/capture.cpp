// plumb capture -o DIR [--json FILE] [--frame N] [--bindings B] -- APP [ARGS...]
// plumb capture --trace FILE.trace -o DIR ...
// The application run under apitrace (on an Xvfb display when there is none), one frame's
// draw calls replayed and judged for application-side mistakes (src/capture/).
#include <filesystem>
#include <fstream>

#include "capture/capture_report.h"
#include "capture/capture_session.h"
#include "cli/command.h"
#include "core/error.h"
#include "core/staged_folder.h"
#include "image/image_io.h"
#include "raster/shader_contract.h"

namespace plumb::cli {

namespace {

namespace fs = std::filesystem;

struct CaptureArgs {
    std::string outDir, json, trace, bindings, api = "gl", outputEncoding, model;
    bool stateOnly = false;
    int frame = -1;
    double timeout = 120;
    std::vector<std::string> app;
};

int runCaptureCommand(const CaptureArgs &a) {
    checkReportFolder(a.outDir);
    if (!a.json.empty()) checkJsonPath(a.json, a.outDir);
    if (a.trace.empty() && a.app.empty())
        throw InputError("",
                         "plumb capture: give the application after -- (plumb capture -o DIR -- "
                         "./app), or --trace FILE");
    if (!a.trace.empty() && !a.app.empty())
        throw InputError(a.trace, "give either --trace or an application, not both");
    CaptureOptions o;
    o.app = a.app;
    o.trace = a.trace;
    o.api = a.api;
    o.frame = a.frame;
    o.timeoutSeconds = a.timeout;
    o.quiet = globalOptions().quiet;
    if (!a.bindings.empty()) o.bindings = readBindings(a.bindings);
    o.outputEncoding = a.outputEncoding;
    o.model = a.model;
    o.judgeShader = !a.stateOnly;
    o.plumb = fs::read_symlink("/proc/self/exe").string();
    StagedFolder out(a.outDir);
    CaptureResult r = runCapture(o, out.path());
    // Fail closed: a draw whose shader could be modelled but not judged, with nothing else
    // found, is "cannot judge", not a pass.
    if (r.findings.empty() && !r.cannotJudge.empty())
        throw InputError(a.trace.empty() ? a.app[0] : a.trace, r.cannotJudge.front());
    if (a.trace.empty()) r.trace = finalPath(r.trace);
    const nlohmann::json j = captureJson(r);
    writeAtomically(out.path() + "/capture.json",
                    [&](const std::string &tmp) { std::ofstream(tmp) << j.dump(2) << "\n"; });
    if (!a.json.empty())
        writeAtomically(stagedPath(a.json, a.outDir, out),
                        [&](const std::string &tmp) { std::ofstream(tmp) << j.dump(2) << "\n"; });
    writeAtomically(out.path() + "/index.html",
                    [&](const std::string &tmp) { std::ofstream(tmp) << captureHtml(r); });
    out.commit();
    {
        if (r.findings.empty()) {
            // The draws whose shader was not judged, named: a pass covers their state only.
            size_t stateOnly = 0;
            std::string first;
            for (const JudgedDraw &d : r.draws)
                if (d.runFirst == d.call && d.diagnosisExit < 0 && !a.stateOnly) {
                    ++stateOnly;
                    if (first.empty())
                        first = "call " + std::to_string(d.call) + ": " + d.sceneReason;
                }
            const std::string judged =
                stateOnly == 0 ? std::string()
                               : "; " + std::to_string(stateOnly) + " judged for " +
                                     (stateOnly == 1 ? "its" : "their") + " state only (" + first +
                                     (stateOnly > 1 ? ", ..." : "") + ")";
            std::printf(
                "plumb capture: no finding in frame %d (%zu draw call%s%s); report "
                "%s/index.html\n",
                r.frame, r.draws.size(), r.draws.size() == 1 ? "" : "s", judged.c_str(),
                a.outDir.c_str());
        } else {
            std::printf("plumb capture: %zu finding%s in frame %d; report %s/index.html\n",
                        r.findings.size(), r.findings.size() == 1 ? "" : "s", r.frame,
                        a.outDir.c_str());
            for (const AppFinding &f : r.findings)
                std::printf("  %s: %s\n    fix: %s\n", f.id.c_str(), f.title.c_str(),
                            f.fix.c_str());
        }
    }
    return r.findings.empty() ? 0 : 1;
}

}  // namespace

Command registerCapture(CLI::App &app) {
    auto a = std::make_shared<CaptureArgs>();
    CLI::App *sub = app.add_subcommand(
        "capture", "Run your OpenGL application under apitrace and judge what it gave the GPU");
    sub->add_option("-o,--output", a->outDir, "Report folder (created)")->required();
    sub->add_option("--json", a->json,
                    "Write the findings and the captured state as JSON to this file");
    sub->add_option("--trace", a->trace,
                    "Judge this apitrace trace instead of running an application");
    sub->add_option("--frame", a->frame,
                    "The frame to judge (0-based; default: the first that draws)")
        ->check(CLI::NonNegativeNumber);
    sub->add_option("--bindings", a->bindings,
                    "JSON mapping contract names to your uniforms (docs/CONTRACT.md)")
        ->check(CLI::ExistingFile);
    sub->add_option("--api", a->api, "The API to trace: gl (GLX, the default) or egl")
        ->check(CLI::IsMember({"gl", "egl"}));
    sub->add_option("--timeout", a->timeout,
                    "Seconds the application (and each replay) may run (default 120)")
        ->check(CLI::PositiveNumber);
    sub->add_option("--output-encoding", a->outputEncoding,
                    "What the program writes (as plumb diagnose --output-encoding), for the "
                    "shader's diagnosis");
    sub->add_option("--model", a->model,
                    "The model the program implements (as plumb diagnose --model)")
        ->check(CLI::IsMember({"pbr", "blinn-phong", "unlit", "mirror"}));
    sub->add_flag("--state-only", a->stateOnly,
                  "Judge the application's state only, not the shader on the captured inputs");
    sub->add_option("app", a->app, "The application and its arguments, after --");
    sub->prefix_command(false);
    return {sub, [a] { return runCaptureCommand(*a); }};
}

}  // namespace plumb::cli
