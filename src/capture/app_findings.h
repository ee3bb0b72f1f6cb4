// The application-side findings of `plumb capture` (README "plumb capture"): mistakes in what
// the application gave the GPU, read from its captured state at each draw call, each naming
// the uniform, unit and texture involved and the trace calls that set them. plumb's own
// harness binds everything itself, so none of these can show there.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "capture/program_uniforms.h"
#include "capture/state_dump.h"
#include "capture/trace_state.h"

namespace plumb {

struct AppFinding {
    std::string id;                 // stable: "sampler-units-collide", ...
    std::string title;              // one line
    std::string detail;             // what the captured state shows
    std::string fix;                // what to change in the application
    std::vector<uint64_t> calls;    // the trace calls involved, the one to change first
    uint64_t draw = 0;              // the draw call judged (0: the frame's, not one draw's)
    std::string uniform;            // the uniform (sampler) named, "" when none
    int unit = -1;                  // the texture unit, -1 when none
    unsigned texture = 0;           // the texture object, 0 when none
    std::optional<double> measure;  // the fraction of texels, the seam cost, ... where given
};

// The ids, in the order findings are ranked: a cause before what it causes.
const std::vector<std::string> &appFindingIds();

// One draw call as captured: the state replayed from the trace up to it, glretrace's dump at
// it, and the colour buffer just before it (none when not known).
struct CapturedDraw {
    TraceCall call;
    TraceState state;
    StateDump dump;
    std::optional<Image> before;
    std::vector<UniformDeclaration> declarations;  // both stages'
    std::string vertexSource, fragmentSource;
};

// The findings of one draw call; `bindings` maps contract names onto the program's.
std::vector<AppFinding> judgeDraw(const CapturedDraw &draw,
                                  const std::map<std::string, std::string> &bindings);

// The GL errors glretrace reported (its "N: warning: glGetError(F) = E" lines, with the
// driver's message where it printed one), as findings `gl-error`, for calls up to `lastCall`.
std::vector<AppFinding> glErrorFindings(const std::string &retraceLog, uint64_t lastCall);

// One finding for each mistake repeated at several draws (the same id, title, uniform, unit
// and texture: a uniform never set before each sphere of a grid), keeping the first draw's
// words, every call involved, and how many more draws it holds at.
void mergeRepeatedFindings(std::vector<AppFinding> &findings);

// Ranks `findings` by appFindingIds() order (stable within an id).
void rankAppFindings(std::vector<AppFinding> &findings);

}  // namespace plumb
