#include "capture/capture_session.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include "capture/process.h"
#include "capture/program_uniforms.h"
#include "capture/scene_export.h"
#include "capture/trace_calls.h"
#include "core/error.h"
#include "core/progress.h"
#include "image/image_io.h"
#include "raster/raster_renderer.h"

namespace plumb {

namespace fs = std::filesystem;

namespace {

std::string readText(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// The last non-empty lines of a log, for a one-line error.
std::string tail(const std::string &path, size_t lines = 2) {
    std::istringstream in(readText(path));
    std::vector<std::string> all;
    for (std::string l; std::getline(in, l);)
        if (!l.empty() && l.rfind("apitrace: ", 0) != 0) all.push_back(l);
    std::string out;
    for (size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i)
        out += (out.empty() ? "" : " | ") + all[i];
    return out;
}

std::string tool(const std::string &name) {
    const std::string path = findOnPath(name);
    if (path.empty())
        throw InputError(name, "not installed (Debian: apt-get install apitrace apitrace-tracers)");
    return path;
}

// Writes the dump's image into `dir`, rows as glretrace wrote them: an 8-bit one as the PNG
// it was, a float one as OpenEXR (glretrace's PFM files carry a header that other readers
// take for big-endian data, state_dump.cpp).
std::string saveImage(const DumpImage &image, const std::string &dir, const std::string &stem) {
    if (image.encoded.rfind("\x89PNG", 0) == 0) {
        std::ofstream(dir + "/" + stem + ".png", std::ios::binary) << image.encoded;
        return stem + ".png";
    }
    DumpImage asWritten = image;
    asWritten.bottomUp = false;
    writeImageFloat(dir + "/" + stem + ".exr", asWritten.decode(stem));
    return stem + ".exr";
}

std::string fileStem(const std::string &key) {  // "GL_TEXTURE0, GL_TEXTURE_2D, level = 0"
    std::string s;
    for (const char c : key)
        s += std::isalnum(static_cast<unsigned char>(c))
                 ? char(std::tolower(static_cast<unsigned char>(c)))
                 : '_';
    while (s.find("__") != std::string::npos) s.replace(s.find("__"), 2, "_");
    return s;
}

// The application's environment: the cube map its environment sampler (a skybox) reads,
// from the first draw that has one, as uploaded.
std::optional<std::array<Image, 6>> applicationSky(
    const std::vector<CapturedDraw> &draws, const std::map<std::string, std::string> &bindings) {
    for (const CapturedDraw &d : draws)
        for (const UniformDeclaration &u : d.declarations) {
            if (u.type != "samplerCube" || !d.dump.uniforms.contains(u.name) ||
                !d.dump.uniforms[u.name].is_number())
                continue;
            if (samplerRole(u.name, u.type, d.fragmentSource, bindings) != SamplerRole::Environment)
                continue;
            std::array<Image, 6> faces;
            bool whole = true;
            for (int f = 0; f < 6 && whole; ++f) {
                const DumpImage *img =
                    d.dump.texture(d.dump.uniforms[u.name].get<int>(), kCubeFaceTargets[f], 0);
                whole = img != nullptr;
                if (whole) faces[size_t(f)] = img->decode(kCubeFaceTargets[f]);
            }
            if (whole) return faces;
        }
    return std::nullopt;
}

// What plumb diagnose and plumb check are told of the program: the options given to capture,
// and the bindings of the rebuilt scene (the user's file's, and the names found there).
void passProgramOptions(const CaptureOptions &o, const DrawScene &scene,
                        std::vector<std::string> &argv) {
    argv.insert(argv.end(), {"--bindings", scene.bindings});
    if (!o.outputEncoding.empty()) argv.insert(argv.end(), {"--output-encoding", o.outputEncoding});
    if (!o.model.empty()) argv.insert(argv.end(), {"--model", o.model});
}

// The application's own pixels of a run of draws (`first` to `last`) against plumb's
// reference of its rebuilt scene (plumb check's reference.exr, run as a child like the
// diagnosis), over the pixels the run changed, in the program's output encoding. "" when
// compared, else why it could not be.
std::string compareFrame(const CaptureOptions &o, const CapturedDraw &first,
                         const CapturedDraw &last, const DrawScene &scene, const std::string &dir,
                         const std::string &work, JudgedDraw &j) {
    const DumpImage *after = last.dump.colourBuffer();
    if (!first.before || !after) return "the dump holds no colour buffer before or after the draw";
    const std::string checkDir = work + "/check-" + std::to_string(j.call);
    std::vector<std::string> argv = {o.plumb,
                                     "-q",
                                     "check",
                                     scene.scene,
                                     "--vert",
                                     scene.vert,
                                     "--frag",
                                     scene.frag,
                                     "--no-path",
                                     "--ssaa",
                                     "1",
                                     "-o",
                                     checkDir,
                                     "--width",
                                     std::to_string(scene.width),
                                     "--height",
                                     std::to_string(scene.height)};
    passProgramOptions(o, scene, argv);
    const ProcessResult r = runProcess(argv, {}, work + "/check.log", work + "/check.log", 0);
    if (!r.started || r.exitCode == 2 || !fs::exists(checkDir + "/reference.exr"))
        return "plumb check could not render the reference of the rebuilt scene: " +
               tail(work + "/check.log", 1);
    const Image reference = readImage(checkDir + "/reference.exr");
    const Image frame = after->decode("framebuffer");
    const Image &before = *first.before;
    if (reference.width != frame.width || reference.height != frame.height ||
        before.width != frame.width || before.height != frame.height)
        return "the reference is " + std::to_string(reference.width) + "x" +
               std::to_string(reference.height) + ", the frame " + std::to_string(frame.width) +
               "x" + std::to_string(frame.height);
    const OutputEncoding encoding =
        o.outputEncoding.empty() ? OutputEncoding::Linear : parseOutputEncoding(o.outputEncoding);
    size_t pixels = 0, far = 0, notFinite = 0;
    double sum = 0;
    for (int y = 0; y < frame.height; ++y)
        for (int x = 0; x < frame.width; ++x) {
            const float *a = frame.at(x, y), *b = before.at(x, y), *ref = reference.at(x, y);
            bool changed = false;
            for (int c = 0; c < 3; ++c) changed = changed || a[c] != b[c];
            if (!changed) continue;
            double worst = 0;
            for (int c = 0; c < 3; ++c) {
                const double e = std::fabs(
                    double(a[c]) - std::clamp(double(encodeOutput(encoding, ref[c])), 0.0, 1.0));
                if (!std::isfinite(e)) {
                    ++notFinite;
                    continue;
                }
                sum += e / 3.0;
                worst = std::max(worst, e);
            }
            ++pixels;
            far += worst > kFrameFar;
        }
    // Fail closed: a pixel that cannot be compared is not a pixel that matches.
    if (notFinite)
        return std::to_string(notFinite) +
               " channel values of the frame or of its reference are not finite (NaN or "
               "infinite): the frame cannot be held against its reference";
    j.framePixels = pixels;
    j.frameMeanDifference = pixels ? sum / double(pixels) : 0.0;
    j.frameFarShare = pixels ? double(far) / double(pixels) : 0.0;
    if (fs::exists(checkDir + "/reference.png")) {
        j.referenceFile = "draws/" + std::to_string(j.call) + "-reference.png";
        fs::copy_file(checkDir + "/reference.png", dir + "/" + j.referenceFile,
                      fs::copy_options::overwrite_existing);
    }
    return "";
}

// "draw call 12" or "draw calls 12 to 60".
std::string runName(const JudgedDraw &first, const JudgedDraw &last) {
    return first.call == last.call
               ? "draw call " + std::to_string(first.call)
               : "draw calls " + std::to_string(first.call) + " to " + std::to_string(last.call);
}

// What each draw reads beyond its dump (scene_export.h DrawGeometry): the indices of an
// indexed draw from its element buffer's contents, and the vertices from the array buffers'
// where the dump lists fewer than the draw reads. The contents are apitrace dump --blobs of
// the glBufferData calls, each read once.
class GeometryReader {
  public:
    GeometryReader(const CaptureOptions &o, const std::string &trace, const std::string &work)
        : o_(o), trace_(trace), work_(work) {}

    bool read(const CapturedDraw &d, DrawGeometry &out, std::string &why) {
        out = {};
        uint32_t base = 0, used = 0;
        if (d.call.name.rfind("glDrawElements", 0) == 0) {
            const unsigned eb = d.state.elementBuffer();
            const auto b = d.state.buffers.find(eb);
            if (eb == 0 || b == d.state.buffers.end())
                return why = "no element buffer is bound", false;
            const std::string *data = blob(b->second.dataCall);
            const std::string *at = d.call.arg("indices");
            const long long offset =
                at && *at != "NULL" ? std::strtoll(at->c_str(), nullptr, 0) : 0;
            out.indices = readIndices(data ? *data : std::string(), d.call.text("type"),
                                      d.call.integer("count", 0), offset, &why);
            if (!out.indices) return false;
            if (!out.indices->empty())
                used = *std::max_element(out.indices->begin(), out.indices->end()) + 1;
        } else {
            base = uint32_t(std::max(0LL, d.call.integer("first", 0)));
            used = uint32_t(std::max(0LL, d.call.integer("count", 0)));
        }
        const bool listed = d.dump.buffers.contains("vertices") &&
                            d.dump.buffers["vertices"].is_array() &&
                            d.dump.buffers["vertices"].size() >= used;
        if (listed || used == 0) return true;
        // The same arrays of the same buffer contents read over the same range decode alike.
        std::string key = std::to_string(base) + "/" + std::to_string(used);
        if (const auto a = d.state.vaoAttributes.find(d.state.currentVao);
            a != d.state.vaoAttributes.end())
            for (const auto &[index, attribute] : a->second) {
                const auto b = d.state.buffers.find(attribute.buffer);
                key += "/" + std::to_string(index) + ":" + std::to_string(attribute.call) + ":" +
                       std::to_string(b == d.state.buffers.end() ? 0 : b->second.dataCall) +
                       (attribute.enabled ? "e" : "d");
            }
        auto known = vertices_.find(key);
        if (known == vertices_.end()) {
            std::optional<nlohmann::json> v = verticesFromBuffers(
                d, base, used, [&](uint64_t call) { return blob(call); }, &why);
            if (!v) return false;
            known =
                vertices_.emplace(key, std::make_shared<const nlohmann::json>(std::move(*v))).first;
        }
        out.vertices = known->second;
        return true;
    }

  private:
    const std::string *blob(uint64_t call) {
        if (call == 0) return nullptr;
        const std::string n = std::to_string(call);
        auto b = blobs_.find(n);
        if (b == blobs_.end()) {
            runProcess({tool("apitrace"), "dump", "--blobs", "--calls=" + n, trace_}, {}, "", "",
                       o_.timeoutSeconds, work_);
            const std::string file = work_ + "/blob_call" + n + ".bin";
            b = blobs_.emplace(n, fs::exists(file) ? readText(file) : std::string()).first;
            fs::remove(file);
        }
        return b->second.empty() ? nullptr : &b->second;
    }
    const CaptureOptions &o_;
    const std::string &trace_, &work_;
    std::map<std::string, std::string> blobs_;
    std::map<std::string, std::shared_ptr<const nlohmann::json>> vertices_;
};

// The shader of one run of draws (consecutive, sharing program, camera and lights: one
// scene) diagnosed by plumb diagnose (run as a child, so that its output and memory stay its
// own) with the program's sources from the trace, and the run's pixels held against plumb's
// reference. The judgement is the run's first draw's; the others point to it.
void judgeRun(const CaptureOptions &o, const std::string &dir, const std::string &work,
              const std::vector<CapturedDraw> &draws, size_t begin, size_t end,
              const std::optional<std::array<Image, 6>> &sky, GeometryReader &geometryReader,
              CaptureResult &result) {
    JudgedDraw &j = result.draws[begin];
    for (size_t k = begin; k < end; ++k)
        result.draws[k].runFirst = j.call, result.draws[k].runLast = result.draws[end - 1].call;
    const std::string run = runName(j, result.draws[end - 1]);
    std::vector<const CapturedDraw *> members;
    std::vector<DrawGeometry> geometry;
    for (size_t k = begin; k < end; ++k) {
        std::string why;
        geometry.emplace_back();
        if (!geometryReader.read(draws[k], geometry.back(), why)) {
            j.sceneReason = "draw call " + std::to_string(draws[k].call.number) + ": " + why;
            return;
        }
        members.push_back(&draws[k]);
    }
    const std::string sceneDir = "draws/" + std::to_string(j.call) + "-scene";
    const DrawScene scene =
        exportDrawScene(members, geometry, o.bindings, sky, dir + "/" + sceneDir);
    if (!scene.ok) {
        j.sceneReason = scene.reason;
        return;
    }
    j.sceneDir = sceneDir;
    j.uniformsUsed = scene.uniformsUsed;
    j.unmodelled = scene.unmodelled;
    j.constants = scene.constants;
    j.diagnosisDir = "draws/" + std::to_string(j.call) + "-diagnosis";
    const std::string json = work + "/diagnosis-" + std::to_string(j.call) + ".json";
    std::vector<std::string> argv = {o.plumb,    "-q",
                                     "diagnose", scene.scene,
                                     "--vert",   scene.vert,
                                     "--frag",   scene.frag,
                                     "-o",       dir + "/" + j.diagnosisDir,
                                     "--json",   json,
                                     "--width",  std::to_string(scene.width),
                                     "--height", std::to_string(scene.height)};
    passProgramOptions(o, scene, argv);
    const std::string log = work + "/diagnosis-" + std::to_string(j.call) + ".log";
    const ProcessResult r = runProcess(argv, {}, log, log, 0);
    j.diagnosisExit = r.exitCode;
    if (!r.started || r.exitCode == 2 || !fs::exists(json)) {
        j.diagnosisVerdict = "could not judge: " + tail(log, 1);
        result.cannotJudge.push_back(run + ": plumb diagnose " + j.diagnosisVerdict);
        return;
    }
    const nlohmann::json dj = nlohmann::json::parse(readText(json), nullptr, false);
    j.diagnosisVerdict = dj.is_object() ? dj.value("verdict", "") : "";
    std::vector<uint64_t> calls;
    for (size_t k = begin; k < end; ++k) calls.push_back(result.draws[k].call);
    const size_t first = result.shaderFindings.size();
    const nlohmann::json none = nlohmann::json::array();
    for (const nlohmann::json &f :
         dj.is_object() && dj.contains("findings") ? dj["findings"] : none) {
        if (f.value("id", "") == "unused-input") continue;
        AppFinding a;
        a.id = f.value("id", "");
        a.draw = j.call;
        a.calls = calls;
        a.detail = f.value("detail", "");
        a.title = "the shader of " + run + ": " + a.id + " (plumb diagnose on the captured inputs)";
        if (f.contains("location") && f["location"].is_object() && f.contains("fix") &&
            f["fix"].is_object()) {
            const nlohmann::json &l = f["location"];
            a.fix = "line " + std::to_string(l.value("line", 0)) + " of the program's " +
                    (fs::path(l.value("file", std::string())).extension() == ".vert" ? "vertex"
                                                                                     : "fragment") +
                    std::string(" shader: `") + l.value("text", "") + "` -> `" +
                    f["fix"].value("replacement", "") + "`" +
                    (f["fix"].value("verified", false) ? " (verified)" : "");
        }
        if (a.fix.empty()) a.fix = "see the diagnosis report, " + j.diagnosisDir + "/index.html";
        result.shaderFindings.push_back(a);
    }
    // Fail closed: a frame that cannot be held against its reference is not judged.
    if (const std::string why = compareFrame(o, draws[begin], draws[end - 1], scene, dir, work, j);
        !why.empty())
        result.cannotJudge.push_back(run + ": " + why);
    bool explained = result.shaderFindings.size() > first;
    for (size_t k = begin; k < end; ++k) explained = explained || !result.draws[k].findings.empty();
    const bool differs = j.framePixels > 0 && (j.frameMeanDifference > kFrameMeanLimit ||
                                               j.frameFarShare > kFrameFarShare);
    if (differs && !explained) {
        AppFinding a;
        a.id = "unexplained-difference";
        a.draw = j.call;
        a.calls = calls;
        a.measure = j.frameMeanDifference;
        a.title =
            "the application's frame differs from plumb's reference of its own inputs at " + run;
        a.detail = "Over the " + std::to_string(j.framePixels) + " pixels " + run +
                   " changed, the application's colour differs from plumb's reference of the "
                   "rebuilt scene by " +
                   std::to_string(j.frameMeanDifference) +
                   " on average in the output encoding, and " +
                   std::to_string(100.0 * j.frameFarShare) +
                   "% of them by more than 8/255; neither the state nor the shader's diagnosis "
                   "explains it.";
        std::string unmodelled;
        for (const std::string &u : j.unmodelled)
            unmodelled += (unmodelled.empty() ? "" : ", ") + u;
        a.fix =
            "compare the frame with the reference in the report; look for state plumb's "
            "harness does not reproduce "
            "(blending, a colour mask, an sRGB framebuffer, a texture's format or filtering" +
            (unmodelled.empty() ? std::string(")")
                                : "; what the harness cannot give the application's "
                                  "values: " +
                                      unmodelled + ")");
        result.shaderFindings.push_back(a);
    }
    if (r.exitCode == 1 && result.shaderFindings.size() == first)
        result.shaderFindings.push_back(
            {"unexplained-difference", "the shader of " + run + " differs from the reference",
             "plumb diagnose: " + j.diagnosisVerdict, "see " + j.diagnosisDir + "/index.html",
             calls, j.call, "", -1, 0, std::nullopt});
}

// The frame's draws in runs of consecutive draws that share their frame setup
// (frameSetupKey: one scene each), each run judged once.
void judgeShaders(const CaptureOptions &o, const std::string &trace, const std::string &dir,
                  const std::string &work, const std::vector<CapturedDraw> &draws,
                  CaptureResult &result) {
    const std::optional<std::array<Image, 6>> sky = applicationSky(draws, o.bindings);
    std::vector<std::string> keys;
    for (const CapturedDraw &d : draws) keys.push_back(frameSetupKey(d, o.bindings));
    GeometryReader geometry(o, trace, work);
    Progress progress("capture: judging shaders", draws.size(), o.quiet);
    for (size_t begin = 0; begin < draws.size();) {
        size_t end = begin + 1;
        while (end < draws.size() && keys[end] == keys[begin]) ++end;
        judgeRun(o, dir, work, draws, begin, end, sky, geometry, result);
        progress.advance(end - begin);
        begin = end;
    }
    progress.done();
}

}  // namespace

CaptureResult runCapture(const CaptureOptions &o, const std::string &dir) {
    CaptureResult result;
    std::unique_ptr<VirtualDisplay> display;
    const auto ensureDisplay = [&] {
        if (!display) display = std::make_unique<VirtualDisplay>();
        return display->environment();
    };
    const std::string work = dir + "/.work";
    fs::create_directories(work);
    // 1. The trace.
    std::string trace = o.trace;
    if (trace.empty()) {
        if (o.app.empty())
            throw InputError("", "plumb capture: give the application after --, or --trace FILE");
        trace = dir + "/app.trace";
        std::vector<std::string> argv = {tool("apitrace"), "trace", "--api=" + o.api,
                                         "--output=" + trace};
        argv.insert(argv.end(), o.app.begin(), o.app.end());
        const std::string log = dir + "/app.log";
        const ProcessResult r = runProcess(argv, ensureDisplay(), log, log, o.timeoutSeconds);
        if (!r.started) throw InputError(o.app[0], "cannot run apitrace: " + r.error);
        if (r.timedOut)
            throw InputError(o.app[0], "did not exit within " +
                                           std::to_string(int(o.timeoutSeconds)) +
                                           " s (draw a fixed number of frames, or use --timeout)");
        if (r.exitCode != 0) {
            const std::string last = tail(log);
            throw InputError(o.app[0], "exited with code " + std::to_string(r.exitCode) +
                                           (last.empty() ? "" : ": " + last));
        }
    } else if (!fs::is_regular_file(trace)) {
        throw InputError(trace, "no such trace file");
    }
    if (!fs::exists(trace) || fs::file_size(trace) == 0)
        throw InputError(o.app.empty() ? trace : o.app[0],
                         "apitrace recorded no GL call (does the program draw with OpenGL?)");
    result.trace = trace;
    // 2. Its calls, its frames.
    const std::string callsFile = work + "/calls.txt";
    const ProcessResult dumped =
        runProcess({tool("apitrace"), "dump", "--color=never", "--multiline=no", trace}, {},
                   callsFile, work + "/dump.log", o.timeoutSeconds);
    if (!dumped.started || dumped.exitCode != 0)
        throw InputError(trace, "apitrace cannot read it: " + tail(work + "/dump.log", 1));
    std::vector<TraceCall> calls;
    {
        std::ifstream in(callsFile);
        calls = parseTraceDump(in);
    }
    if (calls.empty()) throw InputError(trace, "the trace holds no call (unreadable, or empty)");
    const std::vector<TraceFrame> frames = splitFrames(calls);
    result.frames = int(frames.size());
    int frame = o.frame;
    if (frame < 0) {
        for (size_t i = 0; i < frames.size() && frame < 0; ++i)
            if (!frames[i].draws.empty()) frame = int(i);
        if (frame < 0)
            throw InputError(
                trace, "no draw call in any of its " + std::to_string(frames.size()) + " frames");
    } else if (frame >= int(frames.size())) {
        throw InputError(trace, "has " + std::to_string(frames.size()) + " frames; --frame " +
                                    std::to_string(frame) + " is not one");
    } else if (frames[size_t(frame)].draws.empty()) {
        throw InputError(trace, "frame " + std::to_string(frame) + " has no draw call");
    }
    result.frame = frame;
    const TraceFrame &f = frames[size_t(frame)];
    bool egl = false;
    for (const TraceCall &c : calls) egl = egl || c.name.rfind("egl", 0) == 0;
    const std::string retrace = tool(egl ? "eglretrace" : "glretrace");
    // 3. Each draw: the state replayed, the dump at it, the colour buffer before it.
    const auto dumpAt = [&](uint64_t call, std::string *log) {
        const std::string json = work + "/state-" + std::to_string(call) + ".json";
        const std::string err = work + "/retrace-" + std::to_string(call) + ".log";
        const ProcessResult r =
            runProcess({retrace, "-D", std::to_string(call), "--dump-format=json", trace},
                       ensureDisplay(), json, err, o.timeoutSeconds);
        if (!r.started || r.exitCode != 0 || !fs::exists(json) || fs::file_size(json) == 0)
            throw InputError(trace, "glretrace cannot replay it to call " + std::to_string(call) +
                                        (r.timedOut ? " (timed out)" : "") + ": " + tail(err, 1));
        if (log) *log = readText(err);
        StateDump d = readStateDump(json);
        fs::remove(json);
        return d;
    };
    TraceState state;
    size_t next = 0;
    Progress progress("capture: replaying draws", f.draws.size(), o.quiet);
    std::string lastLog;
    fs::create_directories(dir + "/draws");
    std::vector<CapturedDraw> captured;
    for (size_t k = 0; k < f.draws.size(); ++k) {
        const size_t index = f.draws[k];
        for (; next < index; ++next) state.apply(calls[next]);
        CapturedDraw draw;
        draw.call = calls[index];
        draw.state = state;
        bool writtenSince = k == 0;
        for (size_t i = k == 0 ? 0 : f.draws[k - 1] + 1; i < index && !writtenSince; ++i)
            writtenSince = writesFramebuffer(calls[i].name);
        draw.dump = dumpAt(draw.call.number, k + 1 == f.draws.size() ? &lastLog : nullptr);
        if (writtenSince) {
            // A clear (or another write) came first: the buffer just before the draw.
            if (draw.call.number > 0) {
                const StateDump before = dumpAt(draw.call.number - 1, nullptr);
                if (const DumpImage *b = before.colourBuffer())
                    draw.before = b->decode("framebuffer");
            }
        } else if (!result.draws.back().framebufferFile.empty()) {
            // Nothing wrote it since the previous draw: that draw's colour buffer.
            draw.before = readImage(dir + "/draws/" + result.draws.back().framebufferFile);
        }
        for (const auto &[stage, source] : draw.dump.shaders) {
            if (stage == "GL_VERTEX_SHADER") draw.vertexSource = source;
            if (stage == "GL_FRAGMENT_SHADER") draw.fragmentSource = source;
        }
        for (const std::string *src : {&draw.vertexSource, &draw.fragmentSource})
            for (const UniformDeclaration &u : uniformDeclarations(*src)) {
                bool seen = false;
                for (const UniformDeclaration &e : draw.declarations)
                    seen = seen || e.name == u.name;
                if (!seen) draw.declarations.push_back(u);
            }
        JudgedDraw j;
        j.call = draw.call.number;
        j.name = draw.call.name;
        j.program = state.currentProgram;
        j.vertexSource = draw.vertexSource;
        j.fragmentSource = draw.fragmentSource;
        j.uniforms = draw.dump.uniforms;
        for (const UniformDeclaration &u : draw.declarations)
            if (u.type.rfind("sampler", 0) == 0 && draw.dump.uniforms.contains(u.name) &&
                draw.dump.uniforms[u.name].is_number())
                j.samplers.emplace_back(u.name, draw.dump.uniforms[u.name].get<int>());
        const std::string drawDir = dir + "/draws";
        const std::string stem = std::to_string(j.call);
        for (const auto &[key, image] : draw.dump.textures)
            if (key.find("level = 0") != std::string::npos)
                j.textureFiles.emplace_back(key,
                                            saveImage(image, drawDir, stem + "-" + fileStem(key)));
        if (const DumpImage *fb = draw.dump.colourBuffer())
            j.framebufferFile = saveImage(*fb, drawDir, stem + "-framebuffer");
        j.findings = judgeDraw(draw, o.bindings);
        result.draws.push_back(std::move(j));
        captured.push_back(std::move(draw));
        progress.advance();
    }
    progress.done();
    for (; next < calls.size(); ++next) state.apply(calls[next]);
    // 4. The shader on the application's own inputs.
    if (o.judgeShader) {
        judgeShaders(o, fs::absolute(trace).string(), dir, work, captured, result);
        // Fail closed: a frame none of whose draws could be rebuilt has had no shader judged;
        // its state alone cannot clear it (--state-only asks for exactly that).
        const bool anyJudged =
            std::any_of(result.draws.begin(), result.draws.end(),
                        [](const JudgedDraw &j) { return j.diagnosisExit >= 0; });
        if (!anyJudged && !result.draws.empty())
            result.cannotJudge.push_back(
                "no draw call of frame " + std::to_string(frame) +
                " could be rebuilt as a scene, so no shader was judged (draw call " +
                std::to_string(result.draws[0].call) + ": " + result.draws[0].sceneReason +
                "); --state-only judges the state alone");
    }
    // 5. The GL errors up to the frame's last draw; the findings ranked.
    result.findings = glErrorFindings(lastLog, calls[f.draws.back()].number);
    for (const JudgedDraw &j : result.draws)
        result.findings.insert(result.findings.end(), j.findings.begin(), j.findings.end());
    mergeRepeatedFindings(result.findings);
    rankAppFindings(result.findings);
    // The shader's findings after the application's: what it was given comes first.
    result.findings.insert(result.findings.end(), result.shaderFindings.begin(),
                           result.shaderFindings.end());
    if (!result.draws.empty() && !result.draws.back().framebufferFile.empty())
        result.frameFile = "draws/" + result.draws.back().framebufferFile;
    fs::remove_all(work);
    return result;
}

}  // namespace plumb
