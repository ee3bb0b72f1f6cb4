// The diagnosis in words, JSON and one HTML folder (issue 6, step 4): the ranking with the
// error before and after each finding, the probe images (program, reference, reference with
// the finding) with their error maps and the decoded normals, and the evidence.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "diagnose/diagnosis.h"

namespace plumb {

// What the headline says (docs/VERDICTS.md): the program matches; it does not and no
// entry explains it; an entry explains part of it (most of the error is left, or a probe
// gets worse); an entry explains it.
enum class Headline { Match, Mismatch, Partial, Explained };
Headline headline(const Diagnosis &d);
const char *headlineName(Headline h);  // "match", "mismatch", "partial", "explained"

// {"match": bool, "verdict": headlineName, "failsOutright": bool, "failures": [{"probe",
//  "referencePixels", "nonFinite", "coverage"}], "coverageShare",
//  "errorBefore": e (mean over probes), "errorWorst": e (worst probe),
//  "budget": b, "program": ..., "model": ..., "reads": ...,
//  "findings": [{"id", "detail", "stage", "errorBefore", "errorAfter", "worsens",
//  "evidence"}, ...],
//  "inputs": [...stage-1 findings...], "ranking": [{"id", "detail", "error",
//  "perProbe": {probe: e}}], "probes": [{"name", "description", "resolution": [w, h] (of the
//  pixel grid measured), "errorBefore",
//  "errorAfter"}], "hypotheses", "renders": {"cached", "computed", "unchanged"}, "seconds"}
nlohmann::json diagnosisToJson(const Diagnosis &d);

// The terminal summary: the most likely finding in one sentence, then the others.
std::string diagnosisSummary(const Diagnosis &d);
// The findings as a SARIF 2.1.0 log (OASIS, "Static Analysis Results Interchange Format
// Version 2.1.0", 2020), for code-scanning tools that show them on the lines of a pull
// request: one rule per catalogue entry found (its wrong code and its fix), one result per
// bug finding, at its location where plumb located it, else on the program file
// `programFile` (the fragment shader) without a region.
nlohmann::json diagnosisToSarif(const Diagnosis &d, const std::string &programFile);

// Writes dir/index.html, dir/diagnosis.json and the probe images (PNG). Throws InputError
// naming the folder when it cannot be written.
// `reloadSeconds` > 0 (plumb diagnose --watch): the page reloads itself that often, so that
// it shows the latest run.
void writeDiagnosisReport(const std::string &dir, const Diagnosis &d, const std::string &scenePath,
                          int reloadSeconds = 0);
// --watch: the report of a run whose program could not be judged (it does not compile, a
// bindings file is wrong): the one-line error, reloading like the others.
void writeDiagnosisErrorReport(const std::string &dir, const std::string &error,
                               const std::string &scenePath, int reloadSeconds);

}  // namespace plumb
