// `plumb capture`: the user's application run under apitrace (or a trace they recorded),
// the draw calls of one frame replayed with glretrace, and each judged for the
// application-side findings (app_findings.h). docs/CAPTURE.md describes the pipeline.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "capture/app_findings.h"

namespace plumb {

struct CaptureOptions {
    std::vector<std::string> app;  // the program and its arguments; empty with `trace`
    std::string trace;             // a trace the user recorded; "" to record one
    std::string api = "gl";        // apitrace trace --api: gl (GLX) or egl
    int frame = -1;                // -1: the first frame that draws
    std::map<std::string, std::string> bindings;
    double timeoutSeconds = 120;  // for the application, and for each retrace
    bool quiet = false;
    // The shader judged on the application's own inputs (scene_export.h): each draw whose
    // scene can be rebuilt is diagnosed by `plumb diagnose` with the program's sources from
    // the trace. Off with --state-only.
    bool judgeShader = true;
    std::string plumb;           // the plumb executable that runs the diagnosis
    std::string outputEncoding;  // what the program writes (plumb diagnose --output-encoding)
    std::string model;           // plumb diagnose --model, "" to infer
};

// One judged draw call, as the report shows it.
struct JudgedDraw {
    uint64_t call = 0;
    std::string name;  // "glDrawElements"
    unsigned program = 0;
    std::string vertexSource, fragmentSource;
    nlohmann::json uniforms;                                        // the dump's values
    std::vector<std::pair<std::string, int>> samplers;              // name, unit
    std::vector<std::pair<std::string, std::string>> textureFiles;  // "GL_TEXTURE0, ...", PNG path
    std::string framebufferFile;  // the colour buffer after it (PNG)
    std::vector<AppFinding> findings;
    // The shader on the application's inputs: the rebuilt scene (its folder, relative to the
    // report) or why it could not be rebuilt; plumb diagnose's verdict and report.
    // Consecutive draws that share the program, camera and lights are one scene, judged once:
    // the run's first draw holds the judgement, the others name the run.
    uint64_t runFirst = 0, runLast = 0;
    std::string sceneDir, sceneReason, uniformsUsed;
    std::vector<std::string> constants, unmodelled;  // scene_export.h DrawScene
    std::string diagnosisDir, diagnosisVerdict;
    int diagnosisExit = -1;  // -1: not run
    // The application's own pixels against plumb's reference of the rebuilt scene (plumb
    // check's reference.exr), over the pixels the run changed, in the program's output
    // encoding (0..1): how many, their mean |difference|, the share beyond kFrameFar.
    size_t framePixels = 0;
    double frameMeanDifference = 0, frameFarShare = 0;
    std::string referenceFile;  // the reference's preview (PNG), relative to the report
};

// The application's frame against the reference of its own inputs: a pixel is far past
// kFrameFar in the output encoding (8 steps of 255); a draw whose pixels differ by more than
// kFrameMeanLimit on average, or have more than kFrameFarShare of them far, with no finding
// that explains it, is an unexplained difference. Texture filtering differs between the
// application's mip chain and plumb's, at the texture's edges and the silhouette: the clean
// example measures a mean of 0.004 and 4.8% far (docs/CAPTURE.md).
inline constexpr double kFrameFar = 8.0 / 255.0, kFrameMeanLimit = 0.02, kFrameFarShare = 0.25;

struct CaptureResult {
    std::string trace;
    int frame = 0, frames = 0;
    std::vector<JudgedDraw> draws;
    std::vector<AppFinding> findings;        // all of them, ranked
    std::vector<AppFinding> shaderFindings;  // plumb diagnose's, on the captured inputs
    std::vector<std::string> cannotJudge;    // draws whose shader could not be judged, why
    std::string frameFile;                   // the frame as the application drew it (PNG)
};

// Runs the capture into `dir` (which exists and is written by the caller's staging); the
// trace, the application's log and the images go there. InputError (exit 2, "cannot judge")
// when the application does not start or fails, the trace is unreadable, or the frame has no
// draw call.
CaptureResult runCapture(const CaptureOptions &options, const std::string &dir);

}  // namespace plumb
