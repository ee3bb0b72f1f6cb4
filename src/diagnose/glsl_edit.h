// Edits of the user's GLSL, found by its tokens (issue 13 item 5; docs/DIAGNOSIS.md decision
// 13): the line to change for a finding, and the text that replaces it. Two kinds: an
// assignment's right-hand side (a vertex-stage finding: the varying or gl_Position, written
// again in its right form, VertexStage::Edit), and the arguments of calls to a built-in
// (reflect's incident, a cube map lookup's direction, textureLod's level, a texture call's
// sampler). The edit is applied to a copy; the diagnosis compiles it and diagnoses it again,
// and an edit is "verified" only when the finding is gone from the copy's diagnosis.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "diagnose/vertex_stage.h"
#include "materials/mistakes.h"

namespace plumb {

struct AppliedEdit {
    int line = 0, column = 0;        // 1-based, where the assignment starts in the original file
    int endLine = 0, endColumn = 0;  // 1-based, just past its `;`
    std::string text;                // the statement as written: "vs_out.Normal = aNormal;"
    std::string replacement;   // the statement as edited: "vs_out.Normal = normalMatrix * aNormal;"
    std::string editedSource;  // the whole file with the edit (and the declarations) applied
    std::string together;      // the edit's other changes, when it makes several: "`a` -> `b`"
};

// Every plain assignment to `edit.target` in `source` (`target = ...;` or `block.target =
// ...;`, not `+=` and not a swizzle), the last first (a later assignment is the one that
// counts), each with the edit applied. Empty when the target is never assigned.
std::vector<AppliedEdit> applyVertexEdit(const std::string &source, const VertexStage::Edit &edit);

// One call `function(arg0, arg1, ...)` in the text.
struct CallSite {
    size_t begin = 0, end = 0;                    // the call, from its name to past its `)`
    std::vector<std::pair<size_t, size_t>> args;  // each argument's [begin, end), trimmed
    int line = 0, column = 0, endLine = 0, endColumn = 0;  // 1-based
};

// Every call of `function` in `source` whose first argument is one of `firstArgs` (any call
// when it is empty): a sampler named by the program's name.
std::vector<CallSite> findCalls(const std::string &source, const std::string &function,
                                const std::vector<std::string> &firstArgs = {});

// The calls `sites` (of one text) with argument `arg` replaced by `rewrite` ("$": the argument
// as written), all at once; the location is the first site's, `text` and `replacement` the
// first call before and after. `declare` as for applyVertexEdit.
AppliedEdit editCalls(const std::string &source, const std::vector<CallSite> &sites, size_t arg,
                      const std::string &rewrite, const std::vector<std::string> &declare = {});

// The calls `sites` (of one text, none inside another) each replaced by `rewrite`, all at once
// ("$": the call as written; "$0", "$1", ...: its arguments); location, text and replacement
// as for editCalls.
AppliedEdit replaceCalls(const std::string &source, const std::vector<CallSite> &sites,
                         const std::string &rewrite);

// The value of a constant scalar expression as GLSL writes one: numbers (a `f` suffix too),
// unary minus, + - * / and parentheses, and float(x) or vecN(x, ...) whose components are
// all equal (vec3(1.0 / 2.2)). None for anything else (a name, a call, unequal components).
std::optional<double> constantValue(const std::string &expression);

// The bindings file `text` (JSON, docs/CONTRACT.md) with each contract name of `values`
// mapped to its new program name: the location is the first changed entry's, `text` and
// `replacement` that entry before and after. Empty (line 0) when an entry is not found as
// `"name": "value"`.
AppliedEdit editBindings(const std::string &text, const std::map<std::string, std::string> &values);

// The texture role a program's sampler name says it holds, by the words in it ("uAlbedoTex",
// "texture_normale", "u_MetalRoughSampler"); none when it names none or several.
std::optional<TextureRole> roleNamedBy(const std::string &samplerName);

// The text of call `c`'s argument `k` in `source`.
std::string argumentText(const std::string &source, const CallSite &c, size_t k);

}  // namespace plumb
