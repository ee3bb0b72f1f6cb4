// One finding of `plumb diagnose` (issue 6, docs/DIAGNOSIS.md "Diagnosis"): a catalogue entry
// (materials/mistakes.h) with how much of the error it explains.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "materials/mistakes.h"

namespace plumb {

struct Finding {
    std::string id;          // the catalogue's stable id: "k-direct-under-ibl"
    std::string detail;      // the variant, e.g. "lookup vec3(-d.x, d.z, d.y)", "alpha = r^1.02"
    double errorBefore = 0;  // relative error of the program against the reference
    double errorAfter = 0;   // ... against the reference with this mistake switched on
    std::string evidence;    // plain words: where the error lives and what supports the finding
    std::string stage;       // mistakeStageName()
    // The probes this finding makes worse than the reference without it ("" when none):
    // such a finding is at best a partial explanation.
    std::vector<std::string> worsens;
    // 1, 2, ...: the finding's place in the chain of bugs that together explain the image,
    // each found on what the ones before it leave (errorBefore: the error with the earlier
    // steps applied); 0: an alternative to the first bug, or not a bug.
    int step = 0;
    // Measured on the vertex stage alone (diagnose/vertex_stage.h), not on the images:
    // errorBefore and errorAfter are the images' error, which the finding does not claim.
    bool vertexStage = false;
    // Where to make the change and the change (issue 13 item 5; docs/DIAGNOSIS.md decision 13):
    // the statement in the user's file, and the edit, applied to a copy and diagnosed again.
    struct Location {
        std::string file;
        int line = 0, column = 0;        // 1-based, where the statement starts
        int endLine = 0, endColumn = 0;  // just past its end
        std::string text;                // the statement as written (on one line)
    };
    struct Fix {
        std::string replacement;  // the statement as it should read
        bool verified = false;    // the copy with this edit no longer has the finding
        double errorAfter = 0;    // the copy's error against the reference (mean over probes)
        bool matches = false;     // the copy matches the reference on every probe
        std::string note;         // why there is no verified edit, or what the copy still has
        std::string together;     // the other statements the edit needed: "`a = b;`, `c = d;`"
    };
    std::optional<Location> location;
    std::optional<Fix> fix;
    // The switch that stands for an image finding (the hypothesis, with the chain's earlier
    // steps): what an edit of the program's call must undo.
    Mistakes mistakes;
};

}  // namespace plumb
