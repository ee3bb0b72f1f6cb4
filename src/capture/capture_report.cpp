#include "capture/capture_report.h"

#include "core/html.h"

namespace plumb {

namespace {

nlohmann::json findingJson(const AppFinding &f) {
    nlohmann::json j = {{"id", f.id},   {"title", f.title}, {"detail", f.detail},
                        {"fix", f.fix}, {"calls", f.calls}, {"draw", f.draw}};
    if (!f.uniform.empty()) j["uniform"] = f.uniform;
    if (f.unit >= 0) j["unit"] = f.unit;
    if (f.texture) j["texture"] = f.texture;
    if (f.measure) j["measure"] = *f.measure;
    return j;
}

std::string callList(const std::vector<uint64_t> &calls) {
    std::string s;
    for (const uint64_t c : calls) s += (s.empty() ? "" : ", ") + std::to_string(c);
    return s;
}

}  // namespace

nlohmann::json captureJson(const CaptureResult &r) {
    nlohmann::json j;
    j["trace"] = r.trace;
    j["frame"] = r.frame;
    j["frames"] = r.frames;
    j["verdict"] = r.findings.empty() ? "no finding" : "findings";
    j["findings"] = nlohmann::json::array();
    for (const AppFinding &f : r.findings) j["findings"].push_back(findingJson(f));
    j["draws"] = nlohmann::json::array();
    for (const JudgedDraw &d : r.draws) {
        nlohmann::json dj = {
            {"call", d.call},
            {"function", d.name},
            {"program", d.program},
            {"uniforms", d.uniforms},
            {"framebuffer", d.framebufferFile.empty() ? "" : "draws/" + d.framebufferFile}};
        dj["samplers"] = nlohmann::json::array();
        for (const auto &[name, unit] : d.samplers)
            dj["samplers"].push_back({{"name", name}, {"unit", unit}});
        dj["textures"] = nlohmann::json::object();
        for (const auto &[key, file] : d.textureFiles) dj["textures"][key] = "draws/" + file;
        dj["findings"] = nlohmann::json::array();
        for (const AppFinding &f : d.findings) dj["findings"].push_back(f.id);
        // The shader on the application's inputs.
        nlohmann::json sj = {{"judged", d.diagnosisExit >= 0}, {"run", {d.runFirst, d.runLast}}};
        if (d.runFirst != d.call)
            sj["judgedWith"] = d.runFirst;
        else if (!d.sceneDir.empty())
            sj["scene"] = d.sceneDir + "/scene.json", sj["uniforms"] = d.uniformsUsed,
            sj["unmodelled"] = d.unmodelled, sj["constants"] = d.constants;
        else
            sj["notRebuilt"] = d.sceneReason;
        if (d.diagnosisExit >= 0)
            sj["diagnosis"] = d.diagnosisDir + "/index.html", sj["verdict"] = d.diagnosisVerdict;
        if (d.framePixels)
            sj["frame"] = {{"pixels", d.framePixels},
                           {"meanDifference", d.frameMeanDifference},
                           {"farShare", d.frameFarShare},
                           {"reference", d.referenceFile}};
        dj["shader"] = sj;
        j["draws"].push_back(dj);
    }
    if (!r.frameFile.empty()) j["frame_image"] = r.frameFile;
    j["cannotJudge"] = r.cannotJudge;
    return j;
}

std::string captureHtml(const CaptureResult &r) {
    std::string h = reportPageStart(
        "plumb capture",
        ".finding{border-left:4px solid #c00;padding:4px 10px;margin:10px 0}"
        ".fix{background:#f4f4f4;padding:4px}code{font-size:13px}"
        "pre{background:#f8f8f8;padding:6px;font-size:12px;max-height:300px;overflow:auto}"
        ".tex{display:inline-block;margin:4px;text-align:center;font-size:12px}");
    h += "<p>Trace <code>" + escapeHtml(r.trace) + "</code>, frame " + std::to_string(r.frame) +
         " of " + std::to_string(r.frames) + ", " + std::to_string(r.draws.size()) + " draw call" +
         (r.draws.size() == 1 ? "" : "s") + ".</p>\n";
    h += "<p class=\"verdict " +
         std::string(r.findings.empty() ? "pass\">No finding"
                                        : "fail\">" + std::to_string(r.findings.size()) +
                                              " finding" + (r.findings.size() == 1 ? "" : "s")) +
         "</p>\n";
    if (!r.frameFile.empty())
        h += "<h2>The frame the application drew</h2>\n<img src=\"" + escapeHtml(r.frameFile) +
             "\" alt=\"frame\">\n";
    if (!r.findings.empty()) h += "<h2>Findings</h2>\n";
    for (const AppFinding &f : r.findings)
        h += "<div class=\"finding\"><b><code>" + escapeHtml(f.id) +
             "</code>: " + escapeHtml(f.title) + "</b><p>" + escapeHtml(f.detail) +
             "</p><p class=\"fix\">Fix: " + escapeHtml(f.fix) +
             "</p><p>Trace calls: " + escapeHtml(callList(f.calls)) + "</p></div>\n";
    h += "<h2>Draw calls</h2>\n";
    for (const JudgedDraw &d : r.draws) {
        h += "<h3>Call " + std::to_string(d.call) + ": " + escapeHtml(d.name) + ", program " +
             std::to_string(d.program) + " (" + std::to_string(d.findings.size()) + " finding" +
             (d.findings.size() == 1 ? "" : "s") + ")</h3>\n";
        if (!d.framebufferFile.empty())
            h += "<div class=\"tex\"><img src=\"draws/" + escapeHtml(d.framebufferFile) +
                 "\" width=\"240\"><br>after the call</div>";
        for (const auto &[key, file] : d.textureFiles)
            if (file.size() > 4 && file.compare(file.size() - 4, 4, ".png") == 0)
                h += "<div class=\"tex\"><img src=\"draws/" + escapeHtml(file) +
                     "\" width=\"96\"><br>" + escapeHtml(key) + "</div>";
        if (d.runFirst != d.call) {
            h += "<p>Judged with draw calls " + std::to_string(d.runFirst) + " to " +
                 std::to_string(d.runLast) + " as one scene (see call " +
                 std::to_string(d.runFirst) + ").</p>";
        } else if (d.diagnosisExit >= 0) {
            // The application's frame beside plumb's reference of the same inputs (the rebuilt
            // scene), and the program in plumb's harness on them.
            h +=
                "<div class=\"tex\"><img src=\"" +
                escapeHtml(d.referenceFile.empty() ? d.diagnosisDir + "/probe-scene-reference.png"
                                                   : d.referenceFile) +
                "\" width=\"240\"><br>plumb's reference of these inputs</div>"
                "<div class=\"tex\"><img src=\"" +
                escapeHtml(d.diagnosisDir) +
                "/probe-scene-program.png\" width=\"240\"><br>the program in plumb's harness</div>";
            h += "<p>The shader on the application's inputs (" + escapeHtml(d.uniformsUsed) +
                 "; <a href=\"" + escapeHtml(d.sceneDir) +
                 "/scene.json\">the rebuilt scene</a>): plumb diagnose says <b>" +
                 escapeHtml(d.diagnosisVerdict) + "</b> (<a href=\"" + escapeHtml(d.diagnosisDir) +
                 "/index.html\">its report</a>).</p>";
            if (d.framePixels)
                h += "<p>The application's pixels against the reference, over the " +
                     std::to_string(d.framePixels) + " pixels " +
                     (d.runLast != d.call ? "draw calls " + std::to_string(d.call) + " to " +
                                                std::to_string(d.runLast)
                                          : std::string("the call")) +
                     " changed: mean difference " + std::to_string(d.frameMeanDifference) +
                     " in the output encoding, " + std::to_string(100.0 * d.frameFarShare) +
                     "% beyond 8/255.</p>";
        } else if (!d.sceneReason.empty()) {
            h += "<p>Judged for the application's state only: its scene could not be rebuilt (" +
                 escapeHtml(d.sceneReason) + ").</p>";
        }
        h += "\n<table><tr><th>uniform</th><th>value</th></tr>\n";
        for (const auto &[name, value] : d.uniforms.items())
            h += "<tr><td>" + escapeHtml(name) + "</td><td><code>" + escapeHtml(value.dump()) +
                 "</code></td></tr>\n";
        h += "</table>\n<details><summary>Shaders</summary><pre>" + escapeHtml(d.vertexSource) +
             "</pre><pre>" + escapeHtml(d.fragmentSource) + "</pre></details>\n";
    }
    h += "</body></html>\n";
    return h;
}

}  // namespace plumb
