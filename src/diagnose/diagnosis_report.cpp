#include "diagnose/diagnosis_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "compare/colormap.h"
#include "core/error.h"
#include "core/html.h"
#include "image/image_io.h"
#include "image/preview.h"
#include "materials/mistakes.h"

namespace plumb {

namespace fs = std::filesystem;

namespace {

std::string pct(double e) {
    std::ostringstream s;
    s.precision(e < 0.01 ? 2 : 3);
    s << e * 100 << "%";
    return s.str();
}

std::string html(const std::string &s) {
    return escapeHtml(s);
}

// Nearest-neighbour enlargement by an integer factor, so that a 64-pixel probe shows its
// pixels and its error map is not narrower than the colour bar drawn under it.
Image enlarge(const Image &img, int f) {
    if (f <= 1) return img;
    Image out(img.width * f, img.height * f, img.channels);
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x)
            for (int c = 0; c < img.channels; ++c) out.at(x, y)[c] = img.at(x / f, y / f)[c];
    return out;
}

int enlargement(const Image &img) {
    return std::max(1, 256 / std::max(1, img.width));
}

nlohmann::json findingJson(const Finding &f) {
    nlohmann::json location = nullptr, fix = nullptr;
    if (f.location)
        location = {{"file", f.location->file},
                    {"line", f.location->line},
                    {"column", f.location->column},
                    {"text", f.location->text}};
    if (f.fix)
        fix = {{"replacement", f.fix->replacement},
               {"verified", f.fix->verified},
               {"errorAfter", f.fix->errorAfter},
               {"matches", f.fix->matches},
               {"note", f.fix->note},
               {"together", f.fix->together}};
    return {{"id", f.id},
            {"location", location},
            {"fix", fix},
            {"detail", f.detail},
            {"stage", f.stage},
            {"errorBefore", f.errorBefore},
            {"errorAfter", f.errorAfter},
            {"worsens", f.worsens},
            {"step", f.step},
            {"measuredOn", f.vertexStage ? "vertex stage" : "images"},
            {"evidence", f.evidence}};
}

void writeText(const std::string &path, const std::string &text) {
    writeAtomically(path, [&](const std::string &tmp) {
        std::ofstream out(tmp, std::ios::binary);
        out << text;
        if (!out) throw InputError(path, "cannot write");
    });
}

bool isBug(const Finding &f) {
    return f.id != "unused-input";
}

// |test - ref| summed over RGB, relative to the reference's mean over the measured
// pixels.
Image errorMap(const Image &test, const Image &ref, double &scale) {
    Image err(test.width, test.height, 1);
    std::vector<uint8_t> mask(size_t(test.width) * test.height, 0);
    double mean = 0;
    size_t n = 0;
    for (size_t i = 0; i < mask.size(); ++i) {
        double e = 0, r = 0;
        for (int c = 0; c < 3; ++c) {
            e += std::abs(test.pixels[i * 3 + c] - ref.pixels[i * 3 + c]);
            r += std::abs(ref.pixels[i * 3 + c]);
        }
        err.pixels[i] = float(e);
        if (r > 0 || e > 0) mask[i] = 1, mean += r, ++n;
    }
    mean = n ? mean / double(n) : 1.0;
    scale = std::max(1e-6, 0.25 * mean);  // a quarter of the mean reference value is white
    return magnitudeMap(err, mask, scale, HeatColours::Magma);
}

}  // namespace

nlohmann::json diagnosisToJson(const Diagnosis &d) {
    nlohmann::json j;
    j["match"] = d.match();
    j["verdict"] = headlineName(headline(d));
    j["failsOutright"] = d.failsOutright();
    j["failures"] = nlohmann::json::array();
    for (const ProbeFailure &f : d.failures)
        j["failures"].push_back({{"probe", f.probe},
                                 {"referencePixels", f.referencePixels},
                                 {"nonFinite", f.nonFinite},
                                 {"coverage", f.coverage}});
    j["coverageShare"] = d.coverageShare;
    j["errorBefore"] = d.errorBefore;
    j["errorWorst"] = d.errorWorst;
    j["errorWorstObject"] = d.errorWorstObject;
    j["indistinguishable"] = d.indistinguishable;
    j["worstObject"] = {{"object", d.worstObject}, {"probe", d.worstObjectProbe}};
    j["budget"] = d.budget;
    j["program"] = d.program;
    j["model"] = d.model;
    j["reads"] = d.reads;
    j["findings"] = nlohmann::json::array();
    for (const Finding &f : d.findings) j["findings"].push_back(findingJson(f));
    j["vertexStage"] = {{"judged", d.vertexJudged},
                        {"note", d.vertexNote},
                        {"position", d.vertexPosition},
                        {"varyings", d.vertexVaryings},
                        {"shadingJudged", d.shadingJudged}};
    j["inputs"] = nlohmann::json::array();
    for (const Finding &f : d.inputFindings) j["inputs"].push_back(findingJson(f));
    j["ranking"] = nlohmann::json::array();
    for (const HypothesisScore &s : d.ranking) {
        nlohmann::json r = {{"id", s.id}, {"detail", s.detail}, {"error", s.error}};
        for (size_t i = 0; i < s.perProbe.size() && i < d.probes.size(); ++i)
            r["perProbe"][d.probes[i].name] = s.perProbe[i];
        j["ranking"].push_back(r);
    }
    j["probes"] = nlohmann::json::array();
    for (const ProbeImages &p : d.probes)
        if (!p.summaryOnly)
            j["probes"].push_back({{"name", p.name},
                                   {"description", p.description},
                                   {"resolution", {p.test.width, p.test.height}},
                                   {"errorBefore", p.errorBefore},
                                   {"errorAfter", p.errorAfter}});
    j["hypotheses"] = d.hypotheses;
    j["renders"] = {{"cached", d.cachedRenders},
                    {"computed", d.computedRenders},
                    {"unchanged", d.unchangedRenders}};
    j["seconds"] = d.seconds;
    return j;
}

namespace {

// Where to make the change and what it does to the program, for a finding plumb located
// (docs/DIAGNOSIS.md decision 13); "" for one it did not try.
std::string fixLine(const Finding &f) {
    if (!f.fix) return "";
    std::ostringstream s;
    if (f.location && f.fix->verified) {
        s << "Fix: line " << f.location->line << " of " << f.location->file << ", `"
          << f.location->text << "` -> `" << f.fix->replacement << "`";
        if (!f.fix->together.empty()) s << " (together with " << f.fix->together << ")";
        s << ": with this edit your program ";
        if (f.fix->matches)
            s << "matches the reference (error " << pct(f.fix->errorAfter) << ").\n";
        else
            s << "no longer has " << f.id << "; " << f.fix->note << " (error "
              << pct(f.fix->errorAfter) << ").\n";
    } else if (f.location) {
        s << "No verified edit: line " << f.location->line << " of " << f.location->file << ", `"
          << f.location->text << "` -> `" << f.fix->replacement << "` did not remove it ("
          << f.fix->note << ").\n";
    } else {
        s << "No verified edit: " << f.fix->note << ".\n";
    }
    return s.str();
}

// "Most likely" only for a finding that explains most of the error (it leaves at most
// kLeftByMostLikely of it, and at most kLeftAtMost in all) and makes no probe worse;
// otherwise it is a partial explanation and the share it leaves is the headline. (Half of
// the error was too lax: "Most likely: X. With this change the reference matches your image
// to 18%" read as a verdict while a fifth of the image was still unexplained.)
constexpr double kLeftByMostLikely = 0.25, kLeftAtMost = 0.05;

bool leavesTooMuch(double after, double before) {
    return after > kLeftByMostLikely * before || after > kLeftAtMost;
}

bool isPartial(const Finding &f) {
    return f.stage != "precomputation" &&
           (leavesTooMuch(f.errorAfter, f.errorBefore) || !f.worsens.empty());
}
// The chain of several bugs (Finding::step 1, 2, ...), when there are two or more.
std::vector<const Finding *> chainOf(const Diagnosis &d) {
    std::vector<const Finding *> chain;
    for (const Finding &f : d.findings)
        if (isBug(f) && f.step > 0) chain.push_back(&f);
    if (chain.size() < 2) chain.clear();
    return chain;
}

// A chain is partial when all its steps together leave too much (leavesTooMuch), or its last
// step makes a probe worse than the step before.
bool isPartial(const std::vector<const Finding *> &chain, double errorBefore) {
    return leavesTooMuch(chain.back()->errorAfter, errorBefore) || !chain.back()->worsens.empty();
}

const char *countWord(size_t n) {
    static const char *words[] = {"zero", "one", "two", "three", "four", "five"};
    return n < 6 ? words[n] : "several";
}

}  // namespace

Headline headline(const Diagnosis &d) {
    const Finding *top = nullptr;
    bool vertex = false;
    for (const Finding &f : d.findings) {
        vertex = vertex || f.vertexStage;
        if (isBug(f) && !f.vertexStage) {
            top = &f;
            break;
        }
    }
    // A vertex-stage finding is measured exactly; whether it accounts for the images' whole
    // error is not, unless the images match or could not be judged.
    if (vertex && !top)
        return d.match() || !d.shadingJudged ? Headline::Explained : Headline::Partial;
    if (!d.shadingJudged) return Headline::Mismatch;
    if (d.match() && !top) return Headline::Match;
    if (!top) return Headline::Mismatch;
    const std::vector<const Finding *> chain = chainOf(d);
    if (!chain.empty())
        return isPartial(chain, d.errorBefore) ? Headline::Partial : Headline::Explained;
    return isPartial(*top) ? Headline::Partial : Headline::Explained;
}

const char *headlineName(Headline h) {
    switch (h) {
        case Headline::Match:
            return "match";
        case Headline::Mismatch:
            return "mismatch";
        case Headline::Partial:
            return "partial";
        case Headline::Explained:
            return "explained";
    }
    return "?";
}

std::string diagnosisSummary(const Diagnosis &d) {
    std::ostringstream s;
    for (const Finding &f : d.inputFindings) s << "Input: " << f.id << ": " << f.evidence << "\n";
    std::vector<const Finding *> bugs, vertex;
    for (const Finding &f : d.findings)
        if (isBug(f)) (f.vertexStage ? vertex : bugs).push_back(&f);
    // The vertex stage first: found exactly, on the program itself.
    for (const Finding *f : vertex) {
        const MistakeInfo *info = findMistake(f->id);
        s << "Vertex stage: " << f->id;
        if (info) s << " (" << info->wrong << ")";
        if (!f->detail.empty()) s << " [" << f->detail << "]";
        s << ". " << f->evidence << "\n";
        s << fixLine(*f);
    }
    if (!d.vertexJudged && !d.vertexNote.empty())
        s << "Warning: the vertex stage was not judged on its own (" << d.vertexNote
          << "): only the images speak for it.\n";
    if (!d.shadingJudged)
        s << "The shading was not judged: gl_Position = " << d.vertexPosition
          << ", so the images show other surfaces than the reference's. Fix gl_Position and "
             "run again.\n";
    if (d.failsOutright()) {
        // Fail closed (docs/VERDICTS.md): pixels no measure can judge come first.
        s << "Does not match:";
        // One clause per kind of failure: the worst probe, and how many others share it.
        auto clause = [&](auto count, const char *what) {
            const ProbeFailure *worst = nullptr;
            int probes = 0;
            for (const ProbeFailure &f : d.failures)
                if (count(f) > 0) {
                    ++probes;
                    if (!worst || count(f) > count(*worst)) worst = &f;
                }
            if (!worst) return;
            s << " " << what << " on " << count(*worst) << " pixels of probe `" << worst->probe
              << "` (where the reference sees a surface on " << worst->referencePixels << ")";
            if (probes > 1) s << " (and on " << probes - 1 << " other probes)";
            s << ";";
        };
        clause([](const ProbeFailure &f) { return f.nonFinite; },
               "the program writes NaN, Inf or negative values");
        clause(
            [&](const ProbeFailure &f) {
                return double(f.coverage) > d.coverageShare * double(f.referencePixels) ? f.coverage
                                                                                        : size_t(0);
            },
            "its coverage differs from the reference's (it draws nothing, too little, or "
            "in the wrong place)");
        s.seekp(-1, std::ios_base::cur);
        s << ".\n";
    }
    if (!d.shadingJudged) {
        // Nothing more: the images cannot be read until the position is right.
    } else if (d.match() && bugs.empty() && !vertex.empty()) {
        s << "The images match the reference (" << d.model << ") on this scene to "
          << pct(std::max(d.errorWorst, d.errorWorstObject)) << " (budget " << pct(d.budget)
          << "), but the vertex stage's bug above is in the program: a scene that exercises it "
             "shows it.\n";
    } else if (d.match() && bugs.empty()) {
        s << "No bug found: the program matches the reference (" << d.model << ") to "
          << pct(std::max(d.errorWorst, d.errorWorstObject))
          << " on every probe and object (budget " << pct(d.budget) << ").\n";
        if (!d.indistinguishable.empty()) {
            s << "Warning: this scene cannot show";
            for (size_t i = 0; i < d.indistinguishable.size(); ++i)
                s << (i ? ", " : " ") << d.indistinguishable[i];
            s << " (no probe changes by more than the budget with them): the program may "
                 "still have them; judge it on a scene that shows them.\n";
        }
    } else if (bugs.empty()) {
        if (!d.failsOutright() || d.errorWorst > d.budget || d.errorWorstObject > d.budget) {
            s << "Does not match: the program differs from the reference by " << pct(d.errorBefore)
              << " (worst probe " << pct(d.errorWorst);
            if (d.errorWorstObject > d.budget)
                s << ", object `" << d.worstObject << "` " << pct(d.errorWorstObject)
                  << " on probe `" << d.worstObjectProbe << "`";
            s << ", budget " << pct(d.budget) << ")";
            if (vertex.empty())
                s << " and no entry of the catalogue explains it (see the ranking in the "
                     "report).\n";
            else
                s << "; no shading entry explains it beyond the vertex stage's bug above: fix "
                     "that and run again.\n";
        }
    } else if (const std::vector<const Finding *> chain = chainOf(d); !chain.empty()) {
        // Several bugs: the chain on the first line, one line per step after it.
        const bool partial = isPartial(chain, d.errorBefore);
        s << (partial ? "Partial explanation, " : "Most likely ") << countWord(chain.size())
          << " bugs: ";
        for (size_t i = 0; i < chain.size(); ++i) s << (i ? ", then " : "") << chain[i]->id;
        s << ". With all " << countWord(chain.size())
          << " changes the reference matches your image to " << pct(chain.back()->errorAfter)
          << " (error " << pct(d.errorBefore) << " before).\n";
        for (const Finding *f : chain) {
            const MistakeInfo *info = findMistake(f->id, f->stage == "precomputation");
            s << "  " << f->step << ". " << f->id;
            if (info) s << " (" << info->wrong << ")";
            if (!f->detail.empty()) s << " [" << f->detail << "]";
            s << ": " << pct(f->errorBefore) << " -> " << pct(f->errorAfter) << ", "
              << pct((f->errorBefore - f->errorAfter) / std::max(d.errorBefore, 1e-30))
              << " of the error\n";
        }
        for (const Finding *f : bugs)
            if (f->step == 0)
                s << "Also possible instead of " << chain[0]->id << ": " << f->id
                  << (f->detail.empty() ? "" : " [" + f->detail + "]") << ", "
                  << pct(f->errorBefore) << " -> " << pct(f->errorAfter) << "\n";
    } else {
        const Finding &f = *bugs[0];
        const MistakeInfo *info = findMistake(f.id, f.stage == "precomputation");
        const bool partial = isPartial(f);
        s << (partial ? "Partial explanation: " : "Most likely: ") << f.id;
        if (info) s << " (" << info->wrong << ")";
        if (!f.detail.empty()) s << " [" << f.detail << "]";
        if (partial) {
            s << " explains " << pct(1.0 - f.errorAfter / std::max(f.errorBefore, 1e-30))
              << " of the error; " << pct(f.errorAfter) << " is left (error " << pct(f.errorBefore)
              << " before)";
            if (!f.worsens.empty()) {
                s << "; it makes probe";
                for (size_t i = 0; i < f.worsens.size(); ++i)
                    s << (i ? ", " : " ") << "`" << f.worsens[i] << "`";
                s << " worse";
            }
            s << ".\n";
        } else {
            s << ". With this change the reference matches your image to " << pct(f.errorAfter)
              << " (error " << pct(f.errorBefore) << " before).\n";
        }
        s << fixLine(f);
        for (size_t i = 1; i < bugs.size(); ++i)
            s << "Also possible: " << bugs[i]->id
              << (bugs[i]->detail.empty() ? "" : " [" + bugs[i]->detail + "]") << ", "
              << pct(bugs[i]->errorBefore) << " -> " << pct(bugs[i]->errorAfter) << "\n";
    }
    for (const Finding &f : d.findings)
        if (!isBug(f)) s << "Unused input: " << f.detail << ": " << f.evidence << "\n";
    return s.str();
}

nlohmann::json diagnosisToSarif(const Diagnosis &d, const std::string &programFile) {
    nlohmann::json rules = nlohmann::json::array(), results = nlohmann::json::array();
    std::vector<std::string> ruleIds;
    for (const Finding &f : d.findings) {
        if (!isBug(f)) continue;
        const MistakeInfo *info = findMistake(f.id, f.stage == "precomputation");
        auto rule = std::find(ruleIds.begin(), ruleIds.end(), f.id);
        if (rule == ruleIds.end()) {
            ruleIds.push_back(f.id);
            rule = ruleIds.end() - 1;
            nlohmann::json r = {{"id", f.id}, {"name", f.id}};
            if (info)
                r["shortDescription"] = {{"text", info->wrong}},
                r["help"] = {{"text", std::string("Instead: ") + info->right}};
            rules.push_back(r);
        }
        std::string message = f.id + (f.detail.empty() ? "" : " [" + f.detail + "]") + ". ";
        if (f.fix && f.fix->verified)
            message += "Fix: `" + f.fix->replacement + "`" +
                       (f.fix->together.empty() ? "" : " (together with " + f.fix->together + ")") +
                       ". ";
        message += f.evidence;
        nlohmann::json physical = {{"artifactLocation", {{"uri", programFile}}}};
        if (f.location) {
            physical["artifactLocation"]["uri"] = f.location->file;
            physical["region"] = {{"startLine", f.location->line},
                                  {"startColumn", f.location->column},
                                  {"snippet", {{"text", f.location->text}}}};
        }
        nlohmann::json result = {{"ruleId", f.id},
                                 {"ruleIndex", rule - ruleIds.begin()},
                                 {"level", "error"},
                                 {"message", {{"text", message}}},
                                 {"locations", {{{"physicalLocation", physical}}}}};
        if (f.location && f.fix && f.fix->verified && f.fix->together.empty()) {
            // A fix SARIF viewers can offer (section 3.55): the statement replaced.
            result["fixes"] = {
                {{"description", {{"text", "verified by diagnosing the edited copy"}}},
                 {"artifactChanges",
                  {{{"artifactLocation", {{"uri", f.location->file}}},
                    {"replacements",
                     {{{"deletedRegion",
                        {{"startLine", f.location->line},
                         {"startColumn", f.location->column},
                         {"endLine", f.location->endLine},
                         {"endColumn", f.location->endColumn}}},
                       {"insertedContent", {{"text", f.fix->replacement}}}}}}}}}}};
        }
        results.push_back(result);
    }
    return {
        {"$schema", "https://json.schemastore.org/sarif-2.1.0.json"},
        {"version", "2.1.0"},
        {"runs",
         {{{"tool", {{"driver", {{"name", "plumb"}, {"rules", rules}}}}}, {"results", results}}}}};
}

void writeDiagnosisErrorReport(const std::string &dir, const std::string &error,
                               const std::string &scenePath, int reloadSeconds) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) throw InputError(dir, "cannot create the report folder");
    std::ostringstream h;
    h << "<!doctype html><html><head><meta charset=\"utf-8\">";
    if (reloadSeconds > 0) h << "<meta http-equiv=\"refresh\" content=\"" << reloadSeconds << "\">";
    h << "<title>plumb diagnose: " << html(scenePath)
      << "</title></head><body style=\"font-family:system-ui,sans-serif;margin:2em\">"
      << "<h1>plumb diagnose</h1><p style=\"background:#fde8e8;padding:1em;border-left:4px solid "
         "#c22\">Cannot judge the program: <code>"
      << html(error) << "</code></p><p>Waiting for the next save.</p></body></html>\n";
    writeText((fs::path(dir) / "index.html").string(), h.str());
}

void writeDiagnosisReport(const std::string &dir, const Diagnosis &d, const std::string &scenePath,
                          int reloadSeconds) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir)) throw InputError(dir, "cannot create the report folder");
    const fs::path root(dir);

    std::ostringstream h;
    h << "<!doctype html><html><head><meta charset=\"utf-8\">";
    if (reloadSeconds > 0) h << "<meta http-equiv=\"refresh\" content=\"" << reloadSeconds << "\">";
    h << "<title>plumb diagnose: " << html(scenePath) << "</title><style>"
      << "body{font-family:system-ui,sans-serif;margin:2em;max-width:80em;color:#222}"
      << "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px 8px;"
      << "text-align:left;vertical-align:top}th{background:#f4f4f4}"
      << ".row{display:flex;flex-wrap:wrap;gap:6px;align-items:flex-start}"
      << "figure{margin:0}figcaption{font-size:85%;color:#555;max-width:256px}"
      << ".probe img{max-width:330px;image-rendering:pixelated}"
      << ".top{background:#fff6e0;padding:1em;border-left:4px solid #e8a000}"
      << ".ok{background:#e8f6e8;padding:1em;border-left:4px solid #2a2}"
      << "code{background:#f4f4f4;padding:0 3px}</style></head><body>";
    h << "<h1>plumb diagnose</h1><p>Scene <code>" << html(scenePath) << "</code>, program <code>"
      << html(d.program) << "</code>; reference: " << html(d.reads) << ".</p>";

    std::vector<const Finding *> bugs;
    for (const Finding &f : d.findings)
        if (isBug(f)) bugs.push_back(&f);
    const std::string summary = diagnosisSummary(d);
    h << "<div class=\"" << (bugs.empty() ? "ok" : "top") << "\"><p>"
      << html(summary.substr(0, summary.find('\n'))) << "</p>";
    if (!bugs.empty() && !bugs[0]->vertexStage) h << "<p>" << html(bugs[0]->evidence) << "</p>";
    h << "</div>";

    // What the vertex stage computes, measured on its own (vertex_stage.h).
    h << "<h2>Vertex stage</h2>";
    if (!d.vertexJudged) {
        h << "<p>Not judged" << (d.vertexNote.empty() ? "" : ": " + html(d.vertexNote)) << ".</p>";
    } else {
        h << "<p>Your vertex shader, run on its own under a general model matrix and camera: "
             "<code>gl_Position</code> = "
          << html(d.vertexPosition) << ".</p><ul>";
        for (const std::string &v : d.vertexVaryings) h << "<li>" << html(v) << "</li>";
        h << "</ul>";
    }

    if (!d.inputFindings.empty()) {
        h << "<h2>Inputs</h2><ul>";
        for (const Finding &f : d.inputFindings)
            h << "<li><b>" << html(f.id) << "</b>: " << html(f.evidence) << "</li>";
        h << "</ul>";
    }
    h << "<h2>Findings</h2>";
    if (d.findings.empty())
        h << "<p>None.</p>";
    else {
        h << "<table><tr><th>#</th><th>id</th><th>stage</th><th>error before</th>"
          << "<th>after</th><th>evidence</th></tr>";
        int i = 0;
        for (const Finding &f : d.findings) {
            h << "<tr><td>" << ++i << "</td><td><code>" << html(f.id) << "</code>";
            if (!f.detail.empty()) h << "<br>" << html(f.detail);
            h << "</td><td>" << html(f.stage) << "</td><td>" << (isBug(f) ? pct(f.errorBefore) : "")
              << "</td><td>" << (isBug(f) ? pct(f.errorAfter) : "") << "</td><td>"
              << html(f.evidence) << "</td></tr>";
        }
        h << "</table>";
    }
    if (!d.ranking.empty()) {
        // Columns: the probes, the six stereo probes as one (their mean).
        std::vector<std::vector<size_t>> columns;
        std::vector<std::string> names;
        for (size_t i = 0; i < d.probes.size(); ++i) {
            const ProbeImages &p = d.probes[i];
            if (p.summaryOnly) continue;
            const bool stereo = p.name.rfind("stereo-", 0) == 0;
            if (stereo && !names.empty() && names.back() == "stereo") {
                columns.back().push_back(i);
                continue;
            }
            columns.push_back({i});
            names.push_back(stereo ? "stereo" : p.name);
        }
        h << "<h2>Ranking</h2><p>Error left with each hypothesis switched on in the "
             "reference (mean over probes; "
          << pct(d.errorBefore)
          << " with none). Hypotheses that change nothing are not listed.</p>"
             "<table><tr><th>hypothesis</th><th>error</th>";
        for (const std::string &n : names) h << "<th>" << html(n) << "</th>";
        h << "</tr>";
        for (const HypothesisScore &s : d.ranking) {
            if (s.error >= d.errorBefore * (1 - 1e-6)) continue;
            h << "<tr><td><code>" << html(s.id) << "</code>"
              << (s.detail.empty() ? "" : "<br>" + html(s.detail)) << "</td><td>" << pct(s.error)
              << "</td>";
            for (const std::vector<size_t> &c : columns) {
                double e = 0;
                for (size_t i : c) e += i < s.perProbe.size() ? s.perProbe[i] : 0.0;
                h << "<td>" << pct(e / double(c.size())) << "</td>";
            }
            h << "</tr>";
        }
        h << "</table>";
    }
    h << "<h2>Probes</h2><p>Per probe: your program, the reference, the reference with the "
         "top finding, and the error maps |program - reference| before and after (magma; "
         "white = a quarter of the mean reference value). Black: pixels not measured "
         "(background, clipped, NaN).</p>";
    auto figure = [&](const std::string &file, const std::string &caption) {
        h << "<figure><img src=\"" << file << "\" alt=\"" << html(caption) << "\"><figcaption>"
          << html(caption) << "</figcaption></figure>";
    };
    for (const ProbeImages &p : d.probes) {
        const std::string stem = "probe-" + p.name;
        if (!p.showImages) {
            h << "<p><b>" << html(p.name) << "</b>: " << html(p.description) << ": error "
              << pct(p.errorBefore) << " before, " << pct(p.errorAfter) << " after.</p>";
            continue;
        }
        const int f = enlargement(p.normalTest.empty() ? p.test : p.normalTest);
        h << "<div class=\"probe\"><h3>" << html(p.name) << "</h3><p>" << html(p.description);
        if (!p.summaryOnly)
            h << ": error " << pct(p.errorBefore) << " before, " << pct(p.errorAfter) << " after";
        h << ".</p><div class=\"row\">";
        if (!p.summaryOnly) {
            writePreview((root / (stem + "-program.png")).string(), enlarge(p.test, f));
            writePreview((root / (stem + "-reference.png")).string(), enlarge(p.reference, f));
            writePreview((root / (stem + "-best.png")).string(), enlarge(p.best, f));
            double scale = 0;
            writeImage8((root / (stem + "-error-before.png")).string(),
                        errorMap(enlarge(p.test, f), enlarge(p.reference, f), scale));
            writeImage8((root / (stem + "-error-after.png")).string(),
                        errorMap(enlarge(p.test, f), enlarge(p.best, f), scale));
            figure(stem + "-program.png", "your program");
            figure(stem + "-reference.png", "reference");
            figure(stem + "-best.png", "reference with the top finding");
            figure(stem + "-error-before.png", "error before");
            figure(stem + "-error-after.png", "error after");
        }
        if (!p.normalTest.empty()) {
            writeImage8((root / (stem + "-normals-program.png")).string(),
                        enlarge(p.normalTest, f));
            writeImage8((root / (stem + "-normals-reference.png")).string(),
                        enlarge(p.normalReference, f));
            figure(stem + "-normals-program.png", "your program's normals (0.5 + 0.5 n)");
            figure(stem + "-normals-reference.png", "the reference's normals");
        }
        h << "</div></div>";
    }
    h << "<p>" << d.hypotheses << " hypotheses scored; hypothesis renders: " << d.cachedRenders
      << " from the cache, " << d.computedRenders << " computed, " << d.unchangedRenders
      << " the reference's (same shading points); " << d.seconds << " s.</p></body></html>";
    writeText((root / "index.html").string(), h.str());
    writeText((root / "diagnosis.json").string(), diagnosisToJson(d).dump(2) + "\n");
}

}  // namespace plumb
