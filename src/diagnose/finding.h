// One finding of `plumb diagnose` (issue 6, docs/DIAGNOSIS.md "Diagnosis"): a catalogue entry
// (materials/mistakes.h) with how much of the error it explains.
#pragma once

#include <string>
#include <vector>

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
};

}  // namespace plumb
