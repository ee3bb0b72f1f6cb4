// The loop guard: plumb notices when a user's GLSL program did not finish, and never
// judges a frame that was cut short (docs/VERDICTS.md "Verdicts fail closed").
//
// Why: no GL call reports a shader that loops too long. llvmpipe (Mesa 22.3, gallivm
// lp_bld_ir_common.c) gives each shader invocation one loop budget of
// LP_MAX_TGSI_LOOP_ITERATIONS = 65535 iterations, shared by all its loops (measured: an
// endless loop stops at 65535; two loops of 40000 stop at 40000 + 25534; loops nested 300 x
// 300 stop at 65101 inner iterations), and then leaves every loop silently; a real GPU
// hangs (and the driver resets it). Either way the image is then judged like any other.
//
// How: the program's text (after the #include flattening of gl_program.h) is rewritten
// before it is compiled. Loop k's condition `C` (of `for (init; C; step)`, `while (C)`,
// `do ... while (C);`; an empty `for` condition is `true`) becomes
// `plumb_loopGuard(k, (C))`, which counts the consecutive iterations of loop k, resets the
// count when C is false, and at kLoopIterationLimit records that the invocation ran past
// the limit and returns false (so that a real GPU does not hang either). Every other way
// out of a loop resets its count too, so that a loop left early and entered again starts
// from 0: each `break` of loop k becomes `{ plumb_loopN[k] = 0; break; }` and each
// `return` inside loops `{ plumb_loopN[...] = 0; ...; return ...; }`. The user's `main`
// is renamed plumb_userMain and called from a new `main` (appended after the last line)
// that zeroes the counts, calls it, and then runs a probe loop of 2 iterations (its bound
// is 2 + kLoopProbeUniform, which GL leaves at 0 and the compiler cannot see): when
// llvmpipe's budget is spent, the probe stops after one, so the driver has cut a loop
// short (or was within two iterations of it). It records two flags per invocation: (x) a
// loop ran past the limit, (y) the driver cut a loop. The fragment shader writes them to
// an extra output (kFragmentLoopFlag, vec2) that the renderer binds to an unused location
// and reads with MAX blending (so a flagged fragment that a nearer one overdraws still
// counts); the vertex shader writes them to kVertexLoopFlag, which the renderer captures
// with transform feedback (every vertex, even of triangles that are culled or clipped).
// The declarations go on the line of the first function definition (or, inside a
// conditional block, on lines of their own before it with a #line that restores the
// numbering), so compile errors keep pointing at the user's lines. A program without
// loops is left exactly as it is.
//
// The guard is neutral: it adds integer bookkeeping and leaves every value the program
// computes as it was (tests/raster_test.cpp checks the images bit for bit).
//
// What it follows: comments, #define bodies with strings, nested loops, loops in
// functions, `for(;;)`, do-while, `switch` inside loops (its `break` is the switch's), and
// macros that hold statements (loops, break, return, braces, semicolons: these are
// expanded in place, on the line where they are used; other macros are left to the
// compiler). What it refuses (LoopGuardError; gl_program.cpp reports it as an InputError
// when the program compiles without the guard): a structural macro defined inside #if, a
// preprocessor conditional that splits a statement, a declaration as a loop condition
// (`while (bool b = f())`), and text it cannot parse as GLSL statements.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace plumb {

// Consecutive iterations of one loop that plumb allows: below llvmpipe's 65535 (so that
// on llvmpipe an endless loop is named as such rather than as cut by the driver), and
// far above any per-fragment loop of a real-time program (LearnOpenGL's prefilter and
// BRDF LUT loops run 1024 to 4096 times).
constexpr int kLoopIterationLimit = 65000;

// The outputs the guard adds (vec2: x = ran past the limit, y = cut by the driver).
constexpr const char *kFragmentLoopFlag = "plumb_loopFlag";
constexpr const char *kVertexLoopFlag = "plumb_vertexLoopFlag";
// The probe's uniform (never set: 0). GlProgram leaves names starting "plumb_" out of
// the program's uniforms.
constexpr const char *kLoopProbeUniform = "plumb_loopProbe";

enum class ShaderStage { Vertex, Fragment };

struct GuardedGlsl {
    std::string text;  // the program to compile (the input itself when it has no loops)
    int loops = 0;     // loops guarded; 0: no flag output was added
};

// The guard could not follow the program's structure; `file` and `line` say where.
class LoopGuardError : public std::runtime_error {
  public:
    LoopGuardError(const std::string &file, int line, const std::string &why)
        : std::runtime_error(why), file_(file), line_(line) {}
    const std::string &file() const { return file_; }
    int line() const { return line_; }

  private:
    std::string file_;
    int line_;
};

// Rewrites preprocessed GLSL (`files`: the file behind each #line source-string number,
// GlslSource::files) as above. Throws LoopGuardError.
GuardedGlsl guardLoops(const std::string &text, ShaderStage stage,
                       const std::vector<std::string> &files);

// What a stage's flags said (read back by loop_flags.h).
struct LoopFlags {
    bool ranPastLimit = false;  // a loop ran past kLoopIterationLimit
    bool cutByDriver = false;   // the driver's loop budget was spent: a loop was cut
    bool any() const { return ranPastLimit || cutByDriver; }
};

// Throws ProgramDidNotFinish (core/error.h) naming `file` when `flags` has any flag:
// "the program did not finish: a loop ran past 65000 iterations (FILE)".
void throwIfDidNotFinish(const LoopFlags &flags, const std::string &file);

}  // namespace plumb
