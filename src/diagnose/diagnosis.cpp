#include "diagnose/diagnosis.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "accel/embree_scene.h"
#include "compare/comparison.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/warnings.h"
#include "diagnose/continuous_fits.h"
#include "diagnose/diagnosis_images.h"
#include "diagnose/evidence.h"
#include "diagnose/glsl_edit.h"
#include "diagnose/hypotheses.h"
#include "diagnose/hypothesis_cache.h"
#include "diagnose/hypothesis_renders.h"
#include "diagnose/hypothesis_scoring.h"
#include "diagnose/inputs_check.h"
#include "diagnose/precompute_findings.h"
#include "diagnose/probe_state.h"
#include "diagnose/program_reading.h"
#include "diagnose/ranking.h"
#include "diagnose/stereo_fit.h"
#include "diagnose/unused_inputs.h"
#include "diagnose/vertex_stage.h"
#include "env/ibl_tables.h"
#include "raster/egl_context.h"
#include "raster/shader_contract.h"

namespace plumb {

namespace {

using namespace diagnose_detail;

// The second finding of a hypothesis that includes two entries (Hypothesis::with), with the
// first's figures: the two are one fit.
Finding withFinding(const Finding &first, const Hypothesis &h) {
    Finding f = first;
    f.id = h.with;
    const MistakeInfo *info = findMistake(h.with);
    f.stage = info ? mistakeStageName(info->stage) : "";
    f.detail = "together with " + h.id + " (fitted as one)";
    return f;
}

// The vertex stage's findings first. One the images found too keeps the images' figures and
// gains the vertex stage's evidence (the two are one bug, seen twice).
void addVertexFindings(Diagnosis &d, const std::vector<Finding> &vertex) {
    std::vector<Finding> first;
    for (Finding f : vertex) {
        auto same = std::find_if(d.findings.begin(), d.findings.end(),
                                 [&](const Finding &x) { return x.id == f.id; });
        if (same != d.findings.end()) {
            same->evidence += " " + f.evidence;
            if (same->detail.empty()) same->detail = f.detail;
            continue;
        }
        f.errorBefore = f.errorAfter = d.errorBefore;
        first.push_back(f);
    }
    d.findings.insert(d.findings.begin(), first.begin(), first.end());
}

// The diagnosis of one program on one scene; run() once.
class Engine {
  public:
    Engine(const GlContext &gl, const Scene &scene, const DiagnoseOptions &o, Warnings &warnings)
        : gl_(gl), scene_(scene), o_(o), warnings_(warnings), cache_(o.useCache, o.cacheDir) {}

    Diagnosis run();

  private:
    // run()'s steps, in order.
    void prepare();
    void prepareProbes(Progress &progress);
    void measureReference(Diagnosis &d);
    void worstObject(Diagnosis &d);
    std::vector<std::string> indistinguishable(const std::vector<Hypothesis> &singles,
                                               Progress &progress);
    std::vector<Finding> missingEmission();
    void explain(Diagnosis &d, const std::vector<Hypothesis> &singles, Progress &progress);
    void addPrecomputeFindings(Diagnosis &d);
    void proposeFixes(Diagnosis &d, const VertexStage &vertex);
    std::vector<AppliedEdit> fragmentEdits(const Finding &f, const std::string &source,
                                           std::string &why) const;
    std::optional<AppliedEdit> bindingsEdit(const Finding &f, bool &first) const;
    // explain()'s steps, in order.
    std::vector<ScoredHypothesis> scoreSingles(const std::vector<Hypothesis> &singles,
                                               Progress &progress);
    std::vector<ScoredHypothesis> fitLinearTerms(const ScoreFunction &s,
                                                 const Mistakes &base = Mistakes());
    std::vector<ScoredPair> scorePairs(const std::vector<ScoredHypothesis> &candidates,
                                       double errorBefore);
    Mistakes report(Diagnosis &d, const std::vector<ScoredHypothesis> &candidates,
                    const std::vector<ScoredPair> &pairs,
                    const std::vector<ScoredHypothesis> &scored);
    Mistakes extendChain(Diagnosis &d, Mistakes base, HypothesisScore baseScore,
                         const std::vector<ScoredHypothesis> &scored,
                         std::vector<std::string> &reported);
    void polishChain(Diagnosis &d, Mistakes &base, HypothesisScore &baseScore);
    std::vector<LinearTerm> linearTerms(const Mistakes &base) const;
    RenderFunction cachedRenders();
    Mistakes reportPair(Diagnosis &d, const ScoredPair &p, std::vector<std::string> &reported);
    Finding reportSingle(const ScoredHypothesis &c, double errorBefore, bool first);
    void addImages(Diagnosis &d, const Mistakes &best);

    void prepareProbe(ProbeState &ps);
    HypothesisScore score(const Hypothesis &h);
    HypothesisScore scoreExact(const Hypothesis &h);
    const Image &exactRender(ProbeState &ps, const Mistakes &m);
    std::string whereErrorLivesOnScene();
    StereoNormals stereoNormals(const std::function<Image(ProbeState &)> &image);
    const StereoNormals &stereoOfProgram();
    const StereoNormals &stereoOfReference();
    std::string stereoEvidenceFor(const Mistakes &best, const std::string &name);

    const GlContext &gl_;
    const Scene &scene_;
    DiagnoseOptions o_;
    Warnings &warnings_;
    HypothesisCache cache_;

    ProgramReading reading_;
    std::unique_ptr<Camera> camera_;
    std::unique_ptr<EmbreeScene> accel_;
    std::unique_ptr<HypothesisRenderer> renders_;
    int w_ = 0, h_ = 0, k_ = 1;
    float cap_ = 0;
    std::vector<ProbeState> probes_;
    HypothesisScore baseline_;
    std::optional<StereoNormals> stereoProgram_, stereoReference_;  // fitted once
};

Diagnosis Engine::run() {
    const auto t0 = std::chrono::steady_clock::now();
    Diagnosis d;
    d.budget = o_.budget;
    prepare();
    d.program = reading_.programName;
    d.model = shadingModelName(reading_.options.model);
    d.reads = readsLine(reading_);
    const std::vector<Hypothesis> singles =
        singleHypotheses(reading_, o_.raster.outputEncoding, scene_.profile);
    // Progress: one step per probe prepared, per single scored, and the fits and pairs.
    Progress progress("diagnose", probes_.size() + singles.size() + 40, o_.quiet);
    prepareProbes(progress);
    const VertexStage vertex = judgeVertexStage(gl_, o_.raster);
    d.vertexJudged = vertex.judged;
    d.vertexPosition = vertex.position;
    d.vertexNote = vertex.note;
    d.vertexVaryings = vertex.varyings;
    d.inputFindings =
        checkInputs(gl_, scene_, *camera_, *accel_, probes_[0].tables.get(), o_.raster, warnings_);
    measureReference(d);
    const std::vector<Finding> missing = missingEmission();
    // Hypotheses explain a measured error; pixels that fail outright (NaN, coverage) are
    // reported as such and no switch of the reference can produce them.
    if (vertex.positionWrong) {
        // The images show other surfaces than the reference's: no switch of the
        // reference's shading can stand for that.
        d.shadingJudged = false;
        d.hypotheses = 1;
        addImages(d, Mistakes{});
    } else if (d.errorWorst > d.budget || d.errorWorstObject > d.budget) {
        explain(d, singles, progress);
    } else {
        d.hypotheses = 1;
        if (!o_.verifyingEdit) d.indistinguishable = indistinguishable(singles, progress);
        // What the vertex stage measured right on its own transforms is seen, scene or not.
        for (const std::string &id : vertex.measuredRight)
            d.indistinguishable.erase(
                std::remove(d.indistinguishable.begin(), d.indistinguishable.end(), id),
                d.indistinguishable.end());
        addImages(d, Mistakes{});
    }
    addPrecomputeFindings(d);
    d.findings.insert(d.findings.begin(), missing.begin(), missing.end());
    for (Finding &f : unusedInputs(scene_, reading_)) d.findings.push_back(f);
    addVertexFindings(d, vertex.findings);
    if (o_.proposeFixes && !o_.verifyingEdit && !o_.raster.vertPath.empty())
        proposeFixes(d, vertex);
    progress.done();
    d.cachedRenders = renders_->cachedRenders();
    d.computedRenders = renders_->computedRenders();
    d.unchangedRenders = renders_->unchangedRenders();
    d.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return d;
}

void Engine::prepare() {
    reading_ = readProgram(gl_, o_.raster, o_.modelGiven, o_.model);
    w_ = o_.width ? o_.width : scene_.width;
    h_ = o_.height ? o_.height : scene_.height;
    k_ = std::max(1, o_.raster.ssaa);
    cap_ = outputCap(o_.raster.outputEncoding);
    camera_ = std::make_unique<Camera>(scene_.camera, w_, h_, scene_.worldBounds());
    accel_ = std::make_unique<EmbreeScene>(scene_);
    renders_ = std::make_unique<HypothesisRenderer>(scene_, *camera_, *accel_, reading_.options, k_,
                                                    cache_);
    for (Probe &p : makeProbes(scene_, reading_.needs)) {
        ProbeState ps;
        ps.probe = std::move(p);
        probes_.push_back(std::move(ps));
    }
}

void Engine::prepareProbes(Progress &progress) {
    for (ProbeState &ps : probes_) {
        prepareProbe(ps);
        progress.advance(1);
    }
}

// The program's image of the probe, what of it is measured, and the reference's.
void Engine::prepareProbe(ProbeState &ps) {
    const Scene &s = ps.probe.scene;
    if (reading_.needs.ibl && reading_.options.model == ShadingModel::Pbr) {
        // One environment, one set of tables: the probes that keep the scene's (scene,
        // half-rough-metal, orm) or share a probe environment (black, linear) read them once.
        const Environment &e = s.environment;
        for (const ProbeState &q : probes_) {
            const Environment &f = q.probe.scene.environment;
            if (&q == &ps || !q.tables || q.probe.scene.profile != s.profile) continue;
            const bool same = e.kind == f.kind && e.intensity == f.intensity &&
                              e.sourceIsSrgb == f.sourceIsSrgb &&
                              (e.kind == Environment::Kind::Constant ? e.constant == f.constant
                                                                     : e.cubemap == f.cubemap);
            if (same) {
                ps.tables = q.tables;
                break;
            }
        }
        if (!ps.tables) {
            IblOptions io;  // the tables' own cache (~/.cache/plumb), whatever --no-cache says
            io.quiet = true;
            io.warnings = &warnings_;
            ps.tables = std::make_shared<const IblTables>(buildIblTables(e, s.profile, io));
        }
    }
    RasterOptions ro = o_.raster;
    ro.layers = false;
    const RasterResult rr = renderRaster(gl_, s, *camera_, ps.tables.get(), ro, warnings_);
    const Image *clipped = nullptr;
    for (const ExrLayer &l : rr.layers)
        if (l.name == "clipped") clipped = &l.image;
    readProgramImage(ps, rr.layers[0].image, clipped, renders_->subsamples(), k_,
                     ps.probe.coarse ? probeStride(w_, h_) : 1);
    // A grid that falls between the surfaces (small objects, a thin view) measures next to
    // nothing: the probe is then measured on every pixel, not judged on what it missed.
    if (ps.stride > 1 && ps.mask.count < kObjectMinPixels) {
        ps.failure = ProbeFailure{};
        readProgramImage(ps, rr.layers[0].image, clipped, renders_->subsamples(), k_, 1);
    }
    ps.reference = renders_->render(ps, Mistakes{}, true);
}

namespace {

std::string readSource(const std::string &path) {
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The signed axis permutation that undoes `p` (cubePermutation: out[i] = sign_i d[axis_i]).
int inversePermutation(int p) {
    const AxisPermutation a = cubePermutation(p);
    for (int q = 0; q < kCubePermutations; ++q) {
        const AxisPermutation b = cubePermutation(q);
        bool identity = true;
        for (int i = 0; i < 3; ++i)  // b(a(d))[i] = sign_b[i] a(d)[axis_b[i]]
            identity = identity && a.axis[b.axis[i]] == i && b.sign[i] * a.sign[b.axis[i]] > 0.f;
        if (identity) return q;
    }
    return 0;
}

}  // namespace

// The edits that would undo an image finding in the fragment shader, found by the calls the
// family names (docs/DIAGNOSIS.md decision 13), most likely first; `why` says why there are
// none.
std::vector<AppliedEdit> Engine::fragmentEdits(const Finding &f, const std::string &source,
                                               std::string &why) const {
    using M = MistakeId;
    const Mistakes &m = f.mistakes;
    auto name = [&](const std::string &contract) {
        auto b = o_.raster.bindings.find(contract);
        return b != o_.raster.bindings.end() ? b->second : contract;
    };
    std::vector<AppliedEdit> out;
    if (f.id == "reflect-wrong-incident") {
        const std::vector<CallSite> sites = findCalls(source, "reflect");
        for (const CallSite &c : sites) out.push_back(editCalls(source, {c}, 0, "-($)"));
        if (sites.size() > 1) out.push_back(editCalls(source, sites, 0, "-($)"));
        why = "no call of reflect() in the fragment shader";
    } else if (f.id == "cubemap-lookup-remapped" && m.cubePermutation) {
        std::vector<std::string> cubes;
        for (const char *c : {"skybox", "irradianceMap", "prefilterMap"}) cubes.push_back(name(c));
        std::vector<CallSite> sites = findCalls(source, "texture", cubes);
        for (const CallSite &c : findCalls(source, "textureLod", cubes)) sites.push_back(c);
        std::sort(sites.begin(), sites.end(),
                  [](const CallSite &a, const CallSite &b) { return a.begin < b.begin; });
        const std::string undo = cubePermutationGlsl(inversePermutation(m.cubePermutation), "($)");
        if (!sites.empty()) out.push_back(editCalls(source, sites, 1, undo));
        why = "no cube map lookup of a contract sampler in the fragment shader";
    } else if (f.id == "prefilter-lod-mapping" && m[M::PrefilterLodMapping] &&
               m.prefilterLodMax > 0.f) {
        // lod = MAX x r^p undone: r = (lod / MAX)^(1/p), then the reference's r x maxLod.
        std::ostringstream rewrite;
        rewrite.precision(6);
        const std::string maxLod = name("prefilterMaxLod");
        // Written as simply as the fitted form allows: p = 1 needs no pow, MAX = 1 no division.
        std::ostringstream r;
        r.precision(6);
        r << "($)";
        if (m.prefilterLodMax != 1.f) r << " / " << std::showpoint << m.prefilterLodMax;
        if (m.prefilterLodPower == 1.f)
            rewrite << maxLod << " * " << r.str();
        else
            rewrite << maxLod << " * pow(max(" << r.str() << ", 0.0), " << std::showpoint
                    << 1.0 / m.prefilterLodPower << ")";
        const std::vector<CallSite> sites = findCalls(source, "textureLod", {name("prefilterMap")});
        for (const CallSite &c : sites)
            out.push_back(
                editCalls(source, {c}, 2, rewrite.str(), {"uniform float " + maxLod + ";"}));
        why = "no textureLod(" + name("prefilterMap") + ", ...) in the fragment shader";
    } else if (f.id == "texture-units-swapped" && m.texturesRebound()) {
        // Each role that reads another's texture: one call of that texture given the role's
        // sampler, or every call of the wrong ones renamed at once (a swap both ways).
        // Every rename found on the original text and applied at once, from the end (one
        // after the other, a swap both ways would rename its own renames back).
        std::vector<std::pair<CallSite, std::string>> renames;
        for (int r = 0; r < kTextureRoles; ++r) {
            const TextureRole t = m.textureRead[r];
            if (int(t) == r) continue;
            const std::string wrong = name(textureSamplerName(t)),
                              right = name(textureSamplerName(TextureRole(r)));
            for (const CallSite &c : findCalls(source, "texture", {wrong})) {
                out.push_back(editCalls(source, {c}, 0, right));
                renames.push_back({c, right});
            }
        }
        std::sort(renames.begin(), renames.end(), [](const auto &a, const auto &b) {
            return a.first.args[0].first > b.first.args[0].first;
        });
        std::string all = source;
        for (const auto &[c, right] : renames)
            all.replace(c.args[0].first, c.args[0].second - c.args[0].first, right);
        const bool any = !renames.empty();
        if (any && !out.empty()) {
            AppliedEdit a = out.front();
            a.editedSource = all;
            a.together = "every other call of the swapped samplers renamed";
            // Several roles rebound (a swap both ways, a cycle): the renaming of them all is
            // the likely edit; one role: a single call is.
            int rebound = 0;
            for (int r = 0; r < kTextureRoles; ++r) rebound += int(m.textureRead[r]) != r;
            if (rebound > 1)
                out.insert(out.begin(), a);
            else
                out.push_back(a);
        }
        why = "no texture() call of the swapped samplers in the fragment shader";
    } else if (f.id == "normal-map-not-remapped" || f.id == "normal-green-flipped") {
        // At the normal map's read: the remap there (the right code), or the green channel
        // flipped back (the flip itself may be anywhere after the read; this undoes it).
        const std::vector<CallSite> sites =
            findCalls(source, "texture", {name(textureSamplerName(TextureRole::Normal))});
        const std::string rewrite =
            f.id == "normal-map-not-remapped"
                ? "($ * 2.0 - 1.0)"
                : "($ * vec4(1.0, -1.0, 1.0, 1.0) + vec4(0.0, 1.0, 0.0, 0.0))";
        for (const CallSite &c : sites) out.push_back(replaceCalls(source, {c}, rewrite));
        if (sites.size() > 1) out.push_back(replaceCalls(source, sites, rewrite));
        why = "no texture() call of the normal map's sampler in the fragment shader";
    } else if (f.id == "uv-v-flipped") {
        // Every 2D texture read's coordinate flipped back (the flip is in the fragment
        // shader: the vertex stage's uv is measured right).
        std::vector<std::string> samplers;
        for (int r = 0; r < kTextureRoles; ++r)
            samplers.push_back(name(textureSamplerName(TextureRole(r))));
        const std::vector<CallSite> sites = findCalls(source, "texture", samplers);
        if (!sites.empty()) out.push_back(editCalls(source, sites, 1, "vec2(($).x, 1.0 - ($).y)"));
        why = "no texture() call of the material's samplers in the fragment shader";
    } else if (f.id == "basecolor-decoded-twice" || f.id == "double-gamma") {
        // A pow() that decodes (exponent near 2.2) or encodes (near 1 / 2.2) once too often,
        // found by its constant exponent: the call replaced by its base. For the base colour,
        // the pow of a colour-texture read first.
        const bool decode = f.id == "basecolor-decoded-twice";
        const std::string colour = name(textureSamplerName(TextureRole::BaseColor));
        const double target = decode ? 2.2 : 1.0 / 2.2;
        std::vector<std::pair<double, CallSite>> found;  // by |exponent - target|
        for (const CallSite &c : findCalls(source, "pow")) {
            const std::optional<double> e = constantValue(argumentText(source, c, 1));
            if (e && std::abs(*e / target - 1.0) < 0.2) found.push_back({std::abs(*e - target), c});
        }
        std::stable_sort(found.begin(), found.end(),
                         [](const auto &a, const auto &b) { return a.first < b.first; });
        std::vector<CallSite> reads, others;
        for (const auto &[distance, c] : found) {
            const bool ofColour =
                !findCalls(argumentText(source, c, 0), "texture", {colour}).empty();
            (decode && ofColour ? reads : others).push_back(c);
        }
        for (const std::vector<CallSite> *set : {&reads, &others})
            for (const CallSite &c : *set) out.push_back(replaceCalls(source, {c}, "$0"));
        if (!decode && others.size() > 1) out.push_back(replaceCalls(source, others, "$0"));
        why = decode ? "no pow(..., 2.2) in the fragment shader"
                     : "no pow(..., 1.0 / 2.2) in the fragment shader";
    } else {
        why =
            "plumb locates the line to change for the vertex stage's findings and for "
            "reflect-wrong-incident, cubemap-lookup-remapped, prefilter-lod-mapping, "
            "texture-units-swapped, normal-map-not-remapped, normal-green-flipped, "
            "uv-v-flipped, basecolor-decoded-twice and double-gamma";
    }
    if (out.size() > 4) out.resize(4);
    return out;
}

// texture-units-swapped with a bindings file, when the roles read one another's textures as
// a permutation (a swap, a cycle; not one texture in two roles, which no binding gives): the
// file with each rebound role's contract name given the sampler the program reads for that
// role. `first`: the file itself looks wrong (a contract sampler given to a name that says
// it holds another role, "colorTexture": "uNormalMap"), so it is the likely place.
std::optional<AppliedEdit> Engine::bindingsEdit(const Finding &f, bool &first) const {
    first = false;
    const Mistakes &m = f.mistakes;
    if (f.id != "texture-units-swapped" || o_.bindingsPath.empty() || !m.texturesRebound())
        return std::nullopt;
    bool read[kTextureRoles] = {};
    for (int r = 0; r < kTextureRoles; ++r) {
        if (read[int(m.textureRead[r])]) return std::nullopt;  // one texture in two roles
        read[int(m.textureRead[r])] = true;
    }
    std::map<std::string, std::string> values;
    for (int r = 0; r < kTextureRoles; ++r) {
        const TextureRole t = m.textureRead[r];
        if (int(t) == r) continue;
        const auto wrong = o_.raster.bindings.find(textureSamplerName(t));
        const auto own = o_.raster.bindings.find(textureSamplerName(TextureRole(r)));
        if (wrong == o_.raster.bindings.end() || own == o_.raster.bindings.end())
            return std::nullopt;  // a name the file does not give: the program's default
        values[textureSamplerName(TextureRole(r))] = wrong->second;
        const std::optional<TextureRole> named = roleNamedBy(own->second);
        first = first || (named && *named != TextureRole(r));
    }
    AppliedEdit e = editBindings(readSource(o_.bindingsPath), values);
    if (e.line == 0) return std::nullopt;
    return e;
}

// For each finding plumb can locate: the statement or call to change in the user's shader and
// the edit, verified by diagnosing the edited copy (a temporary file; the user's own is never
// written). The candidates are tried in order until one is verified.
void Engine::proposeFixes(Diagnosis &d, const VertexStage &vertex) {
    namespace fs = std::filesystem;
    const std::string vertSource = readSource(o_.raster.vertPath),
                      fragSource = readSource(o_.raster.fragPath);
    static int copies = 0;
    const fs::path dir = fs::temp_directory_path() / ("plumb-edit-" + std::to_string(getpid()) +
                                                      "-" + std::to_string(++copies));
    // The bugs, not their alternatives ("Also possible"): the vertex stage's findings, and the
    // chain's steps or, with one bug, the first image finding.
    const bool chain = std::any_of(d.findings.begin(), d.findings.end(),
                                   [](const Finding &f) { return f.step > 0; });
    const auto firstImage =
        std::find_if(d.findings.begin(), d.findings.end(),
                     [](const Finding &f) { return !f.vertexStage && f.id != "unused-input"; });
    for (Finding &f : d.findings) {
        if (f.fix || f.id == "unused-input") continue;
        if (!f.vertexStage && (chain ? f.step == 0 : &f != &*firstImage)) continue;
        std::vector<AppliedEdit> edits;
        std::string why;
        bool inVertex = false;
        const auto v = std::find_if(vertex.findings.begin(), vertex.findings.end(),
                                    [&](const Finding &x) { return x.id == f.id; });
        if (v != vertex.findings.end() &&
            size_t(v - vertex.findings.begin()) < vertex.edits.size()) {
            const VertexStage::Edit &e = vertex.edits[size_t(v - vertex.findings.begin())];
            inVertex = true;
            edits = applyVertexEdit(vertSource, e);
            if (edits.size() > 3) edits.resize(3);
            why = e.target.empty() ? "plumb cannot write this edit in your program's names"
                                   : "plumb did not find the assignment of `" + e.target + "` in " +
                                         o_.raster.vertPath;
        } else {
            edits = fragmentEdits(f, fragSource, why);
        }
        // The bindings file's edit (texture-units-swapped), first where the file gives a
        // contract sampler to a name that says it holds another role's texture.
        size_t bindingsAt = edits.size() + 1;  // the bindings file's edit's index, if any
        bool bindingsFirst = false;
        if (!inVertex)
            if (std::optional<AppliedEdit> b = bindingsEdit(f, bindingsFirst)) {
                bindingsAt = bindingsFirst ? 0 : edits.size();
                edits.insert(edits.begin() + long(bindingsAt), *b);
            }
        Finding::Fix fix;
        fix.note = why;
        for (size_t k = 0; k < edits.size(); ++k) {
            const AppliedEdit &e = edits[k];
            const bool inBindings = k == bindingsAt;
            const std::string &file = inVertex     ? o_.raster.vertPath
                                      : inBindings ? o_.bindingsPath
                                                   : o_.raster.fragPath;
            std::error_code ec;
            fs::create_directories(dir, ec);
            const fs::path copy = dir / fs::path(file).filename();
            DiagnoseOptions o = o_;
            if (inBindings)
                o.bindingsPath = copy.string();
            else
                (inVertex ? o.raster.vertPath : o.raster.fragPath) = copy.string();
            o.verifyingEdit = true;
            o.quiet = true;
            Finding::Fix tried;
            tried.replacement = e.replacement;
            tried.together = e.together;
            std::string text = e.editedSource;
            std::ofstream(copy, std::ios::binary) << text;
            // An edit of the vertex shader may leave another assignment that the same bug
            // wrote (the model matrix missing from gl_Position and from the world position),
            // or show one that depended on it (gl_Position built from a view-space position
            // that the edit moved to world space): the copy's own vertex-stage edits are
            // applied too, up to twice, and the statements named.
            for (int round = 0; inVertex && round < 2; ++round) {
                const VertexStage again = judgeVertexStage(gl_, o.raster);
                std::string more;
                for (size_t j = 0; j < again.findings.size() && j < again.edits.size(); ++j) {
                    const std::vector<AppliedEdit> next = applyVertexEdit(text, again.edits[j]);
                    if (next.empty()) continue;
                    text = next[0].editedSource;
                    more += std::string(more.empty() ? "" : ", ") + "`" + next[0].replacement + "`";
                }
                if (more.empty()) break;
                tried.together += (tried.together.empty() ? "" : ", ") + more;
                std::ofstream(copy, std::ios::binary) << text;
            }
            bool noNewFinding = false;  // what the copy still has, the original had too
            try {
                Warnings ignored;
                if (inBindings) o.raster.bindings = readBindings(o.bindingsPath);
                const Diagnosis again = plumb::diagnose(gl_, scene_, o, ignored);
                std::vector<std::string> left;
                noNewFinding = true;
                for (const Finding &g : again.findings) {
                    if (g.id == "unused-input") continue;
                    left.push_back(g.id);
                    noNewFinding =
                        noNewFinding && std::any_of(d.findings.begin(), d.findings.end(),
                                                    [&](const Finding &x) { return x.id == g.id; });
                }
                tried.verified = again.shadingJudged &&
                                 std::find(left.begin(), left.end(), f.id) == left.end() &&
                                 again.errorBefore < d.errorBefore + o_.budget;
                tried.errorAfter = again.errorBefore;
                tried.matches = again.match() && left.empty();
                if (!left.empty()) {
                    tried.note = "the edited copy still has";
                    for (const std::string &id : left) tried.note += " " + id;
                }
            } catch (const std::exception &x) {
                tried.note = std::string("the edited copy does not run: ") + x.what();
            }
            fs::remove_all(dir, ec);
            // The first candidate that removes the finding and shows no new one (the copy
            // matches, or has only the program's other findings); else the verified one that
            // leaves the least error; else the first tried, with why it failed.
            const bool better =
                k == 0 || (tried.verified && (!fix.verified || tried.errorAfter < fix.errorAfter));
            if (better) {
                fix = tried;
                f.location =
                    Finding::Location{file, e.line, e.column, e.endLine, e.endColumn, e.text};
            }
            if (tried.verified && noNewFinding) break;
        }
        f.fix = fix;
    }
}

// The reference's score, and the probes' outright failures.
void Engine::measureReference(Diagnosis &d) {
    baseline_ = score(Hypothesis{"reference", "", {}, false});
    d.errorBefore = baseline_.error;
    d.errorWorst = baseline_.worst;
    worstObject(d);
    d.coverageShare = defaultCoverageShare();
    // Nothing measured on any probe (every pixel clipped by the display encoding, or not
    // covered): no error can be taken, so no match either. One probe may be all clipped
    // for a correct program (a mirror in the white furnace).
    size_t measured = 0, failing = 0;
    for (const ProbeState &ps : probes_) {
        measured += ps.mask.count;
        failing += ps.failure.nonFinite + ps.failure.coverage;
    }
    if (measured == 0 && failing == 0)
        throw InputError(probes_.front().probe.name,
                         "cannot judge: no pixel of any probe can be measured (every pixel the "
                         "reference sees is clipped by the display encoding: the program writes "
                         "1 or more everywhere)");
    for (const ProbeState &ps : probes_) {
        if (ps.failure.referencePixels == 0)
            throw InputError(ps.probe.name,
                             "cannot judge: the reference sees no surface "
                             "on this probe (is the camera on the scene?)");
        if (ps.failure.nonFinite || ps.failure.coverage) {
            ProbeFailure f = ps.failure;
            f.probe = ps.probe.name;
            d.failures.push_back(f);
        }
    }
}

// The object (instance) with the largest error against the reference on some probe, over
// the pixels whose every sub-sample hits it (silhouettes left out), among the objects with
// at least kObjectMinPixels of them: a bug on one small object is not averaged away.
void Engine::worstObject(Diagnosis &d) {
    const std::vector<SubSample> &subs = renders_->subsamples();
    const size_t pixels = size_t(w_) * size_t(h_), kk = size_t(k_) * size_t(k_);
    std::vector<int> object(pixels, -1);
    for (size_t i = 0; i < pixels; ++i) {
        const SubSample &s0 = subs[i * kk];
        if (!s0.surface) continue;
        bool one = true;
        for (size_t j = 1; j < kk; ++j)
            one =
                one && subs[i * kk + j].surface && subs[i * kk + j].hit.instance == s0.hit.instance;
        if (one) object[i] = s0.hit.instance;
    }
    for (const ProbeState &ps : probes_) {
        std::map<int, std::pair<double, double>> sums;  // instance -> (|test - ref|, |ref|)
        std::map<int, size_t> counts;
        for (size_t i = 0; i < ps.mask.on.size(); ++i) {
            const int o = object[ps.fullPixel[i]];
            if (!ps.mask.on[i] || o < 0) continue;
            const glm::vec3 r =
                outputView(glm::vec3(ps.reference.pixels[i * 3], ps.reference.pixels[i * 3 + 1],
                                     ps.reference.pixels[i * 3 + 2]),
                           Mistakes{}, cap_);
            auto &[num, den] = sums[o];
            for (int c = 0; c < 3; ++c) {
                num += std::abs(double(ps.test.pixels[i * 3 + c]) - r[c]);
                den += std::abs(double(r[c]));
            }
            ++counts[o];
        }
        for (const auto &[instance, sum] : sums) {
            if (counts[instance] < kObjectMinPixels) continue;
            const double e = sum.second > 0 ? sum.first / sum.second : (sum.first > 0 ? 1.0 : 0.0);
            if (e > d.errorWorstObject) {
                d.errorWorstObject = e;
                d.worstObject = scene_.instances[size_t(instance)].node;
                d.worstObjectProbe = ps.probe.name;
            }
        }
    }
}

// For a program that matches: the catalogue entries this run cannot tell from the
// reference (docs/DIAGNOSIS.md decision 11), every variant of which changes no probe by more
// than the budget (the reference's own image taken as the program's): the program may still
// have them, and another scene would be needed to see them.
std::vector<std::string> Engine::indistinguishable(const std::vector<Hypothesis> &singles,
                                                   Progress &progress) {
    std::vector<std::string> seen, visible;
    std::vector<Image> asProgram;
    for (const ProbeState &ps : probes_) asProgram.push_back(withOutput(ps.reference, {}, cap_));
    for (const Hypothesis &h : singles) {
        progress.advance(1);
        if (std::find(seen.begin(), seen.end(), h.id) == seen.end()) seen.push_back(h.id);
        if (std::find(visible.begin(), visible.end(), h.id) != visible.end()) continue;
        for (size_t i = 0; i < probes_.size(); ++i) {
            ProbeState &ps = probes_[i];
            const Image &hyp = h.rerender && mayChange(h.m, ps.probe.scene)
                                   ? renders_->render(ps, h.m)
                                   : ps.reference;
            if (relativeError(asProgram[i], hyp, ps.mask, h.m, cap_) > o_.budget) {
                visible.push_back(h.id);
                break;
            }
        }
    }
    std::vector<std::string> blind;
    for (const std::string &id : seen)
        if (std::find(visible.begin(), visible.end(), id) == visible.end()) blind.push_back(id);
    return blind;
}

// emissive-missing, when the scene has emission the program reads no input for.
std::vector<Finding> Engine::missingEmission() {
    const ShadeInputs &in = reading_.options.inputs;
    if (reading_.options.model != ShadingModel::Pbr || in.emission) return {};
    bool emissive = false;
    for (const Material &m : scene_.materials)
        emissive |= m.emissiveFactor != glm::vec3(0.f) && m.emissiveStrength > 0.f;
    if (!emissive) return {};
    renders_->setWithEmission(true);
    const HypothesisScore full = score(Hypothesis{"with-emission", "", {}, true});
    renders_->setWithEmission(false);
    if (full.error <= std::max(o_.budget, baseline_.error / (1.0 - kExplainedShare))) return {};
    return {emissionFinding(full, baseline_)};
}

// Scores every hypothesis, ranks them, and reports those that explain the error.
void Engine::explain(Diagnosis &d, const std::vector<Hypothesis> &singles, Progress &progress) {
    const std::vector<ScoredHypothesis> scored = scoreSingles(singles, progress);
    std::vector<ScoredHypothesis> candidates = candidatesOf(scored, d.errorBefore, 0.1 * o_.budget);
    rescoreExactly(
        candidates, kRankingShown, [](const auto &c) { return c.first; },
        [&](const Hypothesis &h) { return scoreExact(h); }, d.errorBefore);
    const std::vector<ScoredPair> pairs = scorePairs(candidates, d.errorBefore);
    progress.advance(10);
    d.ranking = rankingOf(candidates, pairs);
    const Mistakes best = report(d, candidates, pairs, scored);
    if (!d.findings.empty()) {
        const std::string stereo = stereoEvidenceFor(best, d.findings[0].id);
        if (!stereo.empty()) d.findings[0].evidence += " " + stereo;
    }
    d.hypotheses = int(scored.size() + pairs.size()) + 1;
    addImages(d, best);
}

void Engine::addPrecomputeFindings(Diagnosis &d) {
    PrecomputeShaders shaders{o_.irradianceShader, o_.prefilterShader, o_.brdfLutShader};
    if (shaders.any()) {
        IblOptions io;
        io.quiet = true;
        io.warnings = &warnings_;
        const IblTables reference = probes_[0].tables
                                        ? *probes_[0].tables
                                        : buildIblTables(scene_.environment, scene_.profile, io);
        for (Finding &f : diagnosePrecompute(gl_, scene_.environment, scene_.profile, shaders,
                                             reference, warnings_)
                              .findings)
            d.findings.push_back(f);
    }
}

// The singles and the continuous forms, best first.
std::vector<ScoredHypothesis> Engine::scoreSingles(const std::vector<Hypothesis> &singles,
                                                   Progress &progress) {
    std::vector<ScoredHypothesis> scored;
    for (const Hypothesis &h : singles) {
        scored.push_back({h, score(h)});
        progress.advance(1);
    }
    const ScoreFunction s = [&](const Hypothesis &h) { return score(h); };
    if (auto bindings = fitTextureBindings(scored, baseline_.error, s)) scored.push_back(*bindings);
    if (auto channels = fitOrmChannels(scored, baseline_.error, s)) scored.push_back(*channels);
    for (ScoredHypothesis &fit : fitLinearTerms(s)) scored.push_back(fit);
    if (applicable(MistakeId::LightAttenuationMissing, reading_))
        scored.push_back(fitAttenuation(s));
    scored.push_back(fitExposure(probes_, cap_, s));
    scored.push_back(fitOutputPower(s));
    progress.advance(20);
    if (applicable(MistakeId::RoughnessNotSquared, reading_)) scored.push_back(fitAlphaPower(s));
    progress.advance(10);
    std::stable_sort(scored.begin(), scored.end(),
                     [](const auto &a, const auto &b) { return a.second.error < b.second.error; });
    return scored;
}

// The families linear in one constant (continuous_fits.h LinearTerm), where the program can
// have them, each with its constant at 0 and 1 and its hypothesis for a value.
std::vector<LinearTerm> Engine::linearTerms(const Mistakes &base) const {
    using M = MistakeId;
    const bool pbr = reading_.options.model == ShadingModel::Pbr;
    const Mistakes none;
    std::vector<LinearTerm> terms;
    auto number = [](double v) {
        std::ostringstream o;
        o.precision(3);
        o << v;
        return o.str();
    };
    // A scale of one term (a Mistakes field, 1 in the reference).
    auto scale = [&](MistakeId where, const char *id, const char *term, float Mistakes::*field) {
        if (!applicable(where, reading_)) return;
        LinearTerm t{id, "", {}, none, {}};
        t.at0.*field = 0.f;
        t.make = [=](double v) {
            Hypothesis h{id, std::string(term) + " x " + number(v), {}, true};
            h.m.*field = float(v);
            return h;
        };
        terms.push_back(t);
    };
    scale(M::DiffuseMissingInvPi, "lambert-scale", "the lights' diffuse lobe",
          &Mistakes::lambertScale);
    scale(M::IrradianceExtraInvPi, "irradiance-scale", "the diffuse IBL",
          &Mistakes::irradianceScale);
    if (applicable(M::AmbientConstantTerm, reading_)) {
        LinearTerm t{"ambient-constant-term", "", {}, {}, {}};
        t.at1.set(M::AmbientConstantTerm).ambient = 1.f;
        if (!pbr) t.at0.set(M::AmbientConstantTerm).ambient = 0.f;
        t.make = [this](double v) {
            Hypothesis h{"ambient-constant-term", ambientDetail(reading_, float(v)), {}, true};
            h.m.set(M::AmbientConstantTerm).ambient = float(v);
            return h;
        };
        terms.push_back(t);
    }
    // The colour unread, with the falloff or without it (LearnOpenGL's first lighting
    // chapters have neither): E = s or s / d^2.
    for (const bool noFalloff : {false, true}) {
        if (!applicable(M::LightColorIgnored, reading_) ||
            (noFalloff && base[M::LightAttenuationMissing]))
            continue;
        LinearTerm t{"light-color-ignored",
                     noFalloff ? mistakeInfo(M::LightAttenuationMissing).name : "",
                     {},
                     {},
                     {}};
        t.at0.set(M::LightColorIgnored).lightColorScale = 0.f;
        t.at1.set(M::LightColorIgnored).lightColorScale = 1.f;
        if (noFalloff) t.at0.set(M::LightAttenuationMissing), t.at1.set(M::LightAttenuationMissing);
        const bool falloff = !noFalloff && !base[M::LightAttenuationMissing];
        t.make = [this, noFalloff, falloff](double v) {
            Hypothesis h{
                "light-color-ignored", lightColorDetail(reading_, float(v), falloff), {}, true};
            h.m.set(M::LightColorIgnored).lightColorScale = float(v);
            if (noFalloff) {
                h.m.set(M::LightAttenuationMissing);
                h.with = mistakeInfo(M::LightAttenuationMissing).name;
            }
            return h;
        };
        terms.push_back(t);
    }
    return terms;
}

RenderFunction Engine::cachedRenders() {
    return [this](ProbeState &ps, const Mistakes &m) -> const Image & {
        return mayChange(m, ps.probe.scene) ? renders_->render(ps, m) : ps.reference;
    };
}

// Each linear family fitted alone on top of the switches `base` (the bugs found before, in a
// chain).
std::vector<ScoredHypothesis> Engine::fitLinearTerms(const ScoreFunction &s, const Mistakes &base) {
    std::vector<ScoredHypothesis> fits;
    for (const LinearTerm &t : linearTerms(base))
        if (auto f = fitLinearTerm(onBase(t, base), probes_, cachedRenders(), s))
            fits.push_back(*f);
    return fits;
}

// Pairs among the five best singles, when the best single leaves a real error.
std::vector<ScoredPair> Engine::scorePairs(const std::vector<ScoredHypothesis> &candidates,
                                           double errorBefore) {
    std::vector<ScoredPair> pairs;
    if (!candidates.empty() && candidates[0].second.error > o_.budget) {
        const size_t n = std::min<size_t>(5, candidates.size());
        for (size_t i = 0; i < n; ++i)
            for (size_t j = i + 1; j < n; ++j) {
                const Hypothesis &a = candidates[i].first, &b = candidates[j].first;
                pairs.push_back({{a, b}, score(combined(a, b))});
            }
        std::stable_sort(pairs.begin(), pairs.end(), [](const auto &x, const auto &y) {
            return x.second.error < y.second.error;
        });
        rescoreExactly(
            pairs, kPairsShown,
            [](const auto &p) { return combined(p.first.first, p.first.second); },
            [&](const Hypothesis &h) { return scoreExact(h); }, errorBefore);
    }
    return pairs;
}

// The findings: the best pair where it explains far more than any single, then the
// singles that remove at least kExplainedShare of the error, five at most. Returns the
// switches of the best.
Mistakes Engine::report(Diagnosis &d, const std::vector<ScoredHypothesis> &candidates,
                        const std::vector<ScoredPair> &pairs,
                        const std::vector<ScoredHypothesis> &scored) {
    const double explained = d.errorBefore * (1.0 - kExplainedShare);
    Mistakes best;
    const bool pairWins = !pairs.empty() &&
                          pairs[0].second.error < 0.5 * candidates[0].second.error &&
                          pairs[0].second.error < explained;
    std::vector<std::string> reported;
    if (pairWins) best = reportPair(d, pairs[0], reported);
    size_t alternatives = d.findings.size();
    for (const auto &c : candidates) {
        if (d.findings.size() >= 5) break;
        if (c.second.error > explained) break;
        if (std::find(reported.begin(), reported.end(), c.first.id) != reported.end()) continue;
        const bool first = d.findings.empty();
        if (first) {
            best = c.first.m;
            alternatives = 1;
        }
        d.findings.push_back(reportSingle(c, d.errorBefore, first));
        reported.push_back(c.first.id);
        if (first && !c.first.with.empty()) {
            d.findings.push_back(withFinding(d.findings.back(), c.first));
            reported.push_back(c.first.with);
            d.findings.front().step = 1;
            d.findings.back().step = 2;
            alternatives = 2;
        }
    }
    if (d.findings.empty()) return best;
    // Several bugs: what the first leaves, explained step by step.
    const Finding &last = d.findings[alternatives - 1];
    if (last.errorAfter <= o_.budget) return best;
    if (!pairWins && d.findings[0].step == 0) d.findings[0].step = 1;
    std::vector<Finding> alts(d.findings.begin() + long(alternatives), d.findings.end());
    d.findings.resize(alternatives);
    std::vector<std::string> inChain;
    for (const Finding &f : d.findings) inChain.push_back(f.id);
    best = extendChain(d, best, scoreExact(Hypothesis{"chain", "", best, true}), scored, inChain);
    for (Finding &f : alts)
        if (std::find(inChain.begin(), inChain.end(), f.id) == inChain.end())
            d.findings.push_back(f);
    return best;
}

// The chain's next steps (docs/DIAGNOSIS.md decision 9): with `base` (the bugs found so far)
// on, the hypothesis that explains the most of what is left, among each family's two best
// members of the first round and the linear terms fitted again on top of `base`; where
// none removes enough, the best pair among the eight best of them that change the image (a linear
// term fitted on top of the other). A step is kept while it removes enough (kChainStepShare,
// kChainResidualShare) and the error is over the budget. Returns the switches of the whole
// chain; `inChain` gains the ids found.
Mistakes Engine::extendChain(Diagnosis &d, Mistakes base, HypothesisScore baseScore,
                             const std::vector<ScoredHypothesis> &scored,
                             std::vector<std::string> &inChain) {
    const ScoreFunction s = [&](const Hypothesis &h) { return score(h); };
    auto chained = [&](const std::string &id) {
        return std::find(inChain.begin(), inChain.end(), id) != inChain.end();
    };
    auto enough = [&](double error) {
        const double removed = baseScore.error - error;
        return removed >= kChainStepShare * d.errorBefore &&
               removed >= kChainResidualShare * baseScore.error;
    };
    auto byError = [](const ScoredHypothesis &a, const ScoredHypothesis &b) {
        return a.second.error < b.second.error;
    };
    int step = int(d.findings.size());
    while (step < kChainSteps && baseScore.error > o_.budget) {
        // Singles on top of the chain.
        std::map<std::string, int> members;
        std::vector<ScoredHypothesis> singles;
        for (const ScoredHypothesis &c : scored) {
            const std::string &id = c.first.id;
            if (chained(id) || id == "exposure-scale" || id == "output-gamma" ||
                id == "lambert-scale" || id == "irradiance-scale")
                continue;
            if (members[id]++ >= 2) continue;
            Hypothesis h = c.first;
            h.m = merged(base, c.first.m);
            h.rerender = true;
            singles.push_back({h, s(h)});
        }
        for (const ScoredHypothesis &f : fitLinearTerms(s, base))
            if (!chained(f.first.id)) singles.push_back(f);
        std::stable_sort(singles.begin(), singles.end(), byError);
        if (singles.empty()) break;
        const HypothesisScore single = scoreExact(singles[0].first);
        if (enough(single.error)) {
            Finding f = makeFinding(singles[0].first, single, baseScore.error,
                                    evidence(singles[0].first, single, baseScore, probes_),
                                    baseScore, probes_);
            f.step = ++step;
            d.findings.push_back(f);
            inChain.push_back(f.id);
            if (!singles[0].first.with.empty()) {
                d.findings.push_back(withFinding(f, singles[0].first));
                d.findings.back().step = ++step;
                inChain.push_back(singles[0].first.with);
            }
            base = singles[0].first.m;
            baseScore = single;
            continue;
        }
        // Pairs: two bugs that only together explain what is left, among the eight best
        // singles that change the image at all (alone, one may make it worse).
        const double unchanged = s(Hypothesis{"chain", "", base, true}).error;
        singles.erase(std::remove_if(singles.begin(), singles.end(),
                                     [&](const ScoredHypothesis &c) {
                                         return std::abs(c.second.error - unchanged) <=
                                                1e-3 * unchanged;  // the cache's rounding
                                     }),
                      singles.end());
        std::vector<std::string> ids;
        singles.erase(
            std::remove_if(singles.begin(), singles.end(),
                           [&](const ScoredHypothesis &c) {
                               if (std::find(ids.begin(), ids.end(), c.first.id) != ids.end())
                                   return true;
                               ids.push_back(c.first.id);
                               return false;
                           }),
            singles.end());
        const size_t n = std::min<size_t>(8, singles.size());
        std::optional<std::pair<ScoredPair, Mistakes>> bestPair;
        auto considerPair = [&](const Hypothesis &a, const Hypothesis &b, const Mistakes &both) {
            if (a.id == b.id) return;
            const HypothesisScore sc = s(Hypothesis{"pair", "", both, true});
            if (!bestPair || sc.error < bestPair->first.second.error)
                bestPair = {{{a, b}, sc}, both};
        };
        for (size_t i = 0; i < n; ++i) {
            const Hypothesis &a = singles[i].first;
            for (size_t j = i + 1; j < n; ++j)
                considerPair(a, singles[j].first, merged(a.m, singles[j].first.m));
            for (const ScoredHypothesis &f : fitLinearTerms(s, a.m))
                if (!chained(f.first.id)) considerPair(a, f.first, f.first.m);
        }
        if (!bestPair) break;
        const HypothesisScore exact = scoreExact(Hypothesis{"pair", "", bestPair->second, true});
        if (!enough(exact.error)) break;
        const Hypothesis &a = bestPair->first.first.first, &b = bestPair->first.first.second;
        for (const Hypothesis *h : {&a, &b}) {
            const Hypothesis &other = h == &a ? b : a;
            Finding f = makeFinding(*h, exact, baseScore.error,
                                    evidence(*h, exact, baseScore, probes_), baseScore, probes_);
            f.detail += std::string(f.detail.empty() ? "" : "; ") + "together with " + other.id +
                        " (neither alone explains what is left)";
            f.step = ++step;
            d.findings.push_back(f);
            inChain.push_back(f.id);
        }
        base = bestPair->second;
        baseScore = exact;
    }
    polishChain(d, base, baseScore);
    return base;
}

namespace {

// `m` without the fitted constant of chain finding `id` (and the falloff fitted with the
// light's colour), so that it can be fitted again on the rest of the chain.
Mistakes withoutConstant(Mistakes m, const std::string &id, bool withFalloff) {
    using M = MistakeId;
    const Mistakes none;  // each constant back to the reference's value
    if (id == "lambert-scale") m.lambertScale = none.lambertScale;
    if (id == "irradiance-scale") m.irradianceScale = none.irradianceScale;
    if (id == "ambient-constant-term") m.set(M::AmbientConstantTerm, false).ambient = none.ambient;
    if (id == "light-color-ignored") {
        m.set(M::LightColorIgnored, false).lightColorScale = none.lightColorScale;
        if (withFalloff) m.set(M::LightAttenuationMissing, false);
    }
    return m;
}

}  // namespace

// The chain's fitted constants fitted again, all together, with every other step applied:
// a constant fitted at an early step also absorbed what a later step explains (a light's
// strength fitted while the tangent frame was still wrong on one probe), and two constants
// that scale the same albedo (the ambient and the light's strength) trade against each other,
// which one at a time never undoes. The refitted constants replace their steps' details; the
// last step's error is the chain's after the fit.
void Engine::polishChain(Diagnosis &d, Mistakes &base, HypothesisScore &baseScore) {
    Finding *last = nullptr;
    for (Finding &f : d.findings)
        if (f.step > 0 && (!last || f.step > last->step)) last = &f;
    if (!last || last->step < 2) return;
    std::vector<Finding *> fitted;
    bool lightWithFalloff = false;  // light-color-ignored fitted with the falloff away
    Mistakes rest = base;
    for (Finding &f : d.findings) {
        if (f.step <= 0) continue;
        const bool withFalloff =
            f.id == "light-color-ignored" &&
            std::any_of(d.findings.begin(), d.findings.end(), [&](const Finding &g) {
                return g.id == "light-attenuation-missing" && g.step > 0 &&
                       g.detail.find("together with light-color-ignored") != std::string::npos;
            });
        const Mistakes without = withoutConstant(rest, f.id, withFalloff);
        if (renderKey(without) == renderKey(rest)) continue;  // not a fitted constant
        rest = without;
        fitted.push_back(&f);
        lightWithFalloff = lightWithFalloff || withFalloff;
    }
    if (fitted.size() < 1) return;
    std::vector<LinearTerm> terms;
    for (const LinearTerm &t : linearTerms(rest))
        for (const Finding *f : fitted)
            if (t.id == f->id && (t.id != "light-color-ignored" ||
                                  (t.with == "light-attenuation-missing") == lightWithFalloff))
                terms.push_back(t);
    const std::optional<JointFit> joint =
        fitLinearTermsJointly(terms, rest, probes_, cachedRenders());
    if (!joint) return;
    const HypothesisScore exact = scoreExact(joint->hypothesis);
    if (exact.error >= baseScore.error) return;
    base = joint->hypothesis.m;
    baseScore = exact;
    last->errorAfter = exact.error;
    for (size_t k = 0; k < terms.size(); ++k)
        for (Finding *f : fitted)
            if (f->id == terms[k].id) f->detail = terms[k].make(joint->values[k]).detail;
}

// Both entries of a pair, each a finding (neither alone explains the image).
Mistakes Engine::reportPair(Diagnosis &d, const ScoredPair &p, std::vector<std::string> &reported) {
    const Hypothesis &a = p.first.first, &b = p.first.second;
    const Mistakes both = merged(a.m, b.m);
    const HypothesisScore exact =
        scoreExact(Hypothesis{"pair", "", both, a.rerender || b.rerender});
    const std::string where = whereErrorLivesOnScene();
    for (const Hypothesis *h : {&a, &b}) {
        const Hypothesis &other = h == &a ? b : a;
        Finding f =
            makeFinding(*h, exact, d.errorBefore,
                        evidence(*h, exact, baseline_, probes_) + " " + where, baseline_, probes_);
        f.detail += std::string(f.detail.empty() ? "" : "; ") + "together with " + other.id +
                    " (neither alone explains the image)";
        f.step = int(d.findings.size()) + 1;
        d.findings.push_back(f);
        reported.push_back(h->id);
    }
    return both;
}

// One single's finding, scored exactly; the first also says where the error lives.
Finding Engine::reportSingle(const ScoredHypothesis &c, double errorBefore, bool first) {
    const HypothesisScore exact = scoreExact(c.first);
    std::string ev = evidence(c.first, exact, baseline_, probes_);
    if (first) {
        const std::string where = whereErrorLivesOnScene();
        if (!where.empty()) ev += " " + where;
    }
    return makeFinding(c.first, exact, errorBefore, ev, baseline_, probes_);
}

void Engine::addImages(Diagnosis &d, const Mistakes &best) {
    for (ProbeState &ps : probes_)
        d.probes.push_back(probeImages(ps, exactRender(ps, best), best, cap_));
    const StereoNormals &test = stereoOfProgram();
    if (test.valid > 0) d.probes.push_back(stereoImages(test, stereoOfReference()));
}

HypothesisScore Engine::score(const Hypothesis &h) {
    return scoreHypothesis(h, probes_, *renders_, cap_, false);
}

HypothesisScore Engine::scoreExact(const Hypothesis &h) {
    return scoreHypothesis(h, probes_, *renders_, cap_, true);
}

// The shaded render of `ps` with `m`, or the reference where `m` cannot change it.
const Image &Engine::exactRender(ProbeState &ps, const Mistakes &m) {
    return mayChange(m, ps.probe.scene) ? renders_->render(ps, m, true) : ps.reference;
}

// Where the reference's error (no switch) lives on the scene probe.
std::string Engine::whereErrorLivesOnScene() {
    ProbeState &ps = probes_.front();
    const Image &hyp = renders_->render(ps, Mistakes{});
    renders_->buildReferencePoints(ps);
    return whereErrorLives(ps, hyp, renders_->subsamples(), k_, o_.budget);
}

StereoNormals Engine::stereoNormals(const std::function<Image(ProbeState &)> &image) {
    return fitStereoNormals(probes_, renders_->subsamples(), k_, image);
}

const StereoNormals &Engine::stereoOfProgram() {
    if (!stereoProgram_) stereoProgram_ = stereoNormals([](ProbeState &ps) { return ps.test; });
    return *stereoProgram_;
}

const StereoNormals &Engine::stereoOfReference() {
    if (!stereoReference_)
        stereoReference_ = stereoNormals(
            [&](ProbeState &ps) { return withOutput(ps.reference, Mistakes{}, cap_); });
    return *stereoReference_;
}

// The stereo normals' agreement before and with `best` (empty without stereo probes).
std::string Engine::stereoEvidenceFor(const Mistakes &best, const std::string &name) {
    const StereoNormals &test = stereoOfProgram();
    if (test.valid == 0) return "";
    const StereoNormals &ref = stereoOfReference();
    const StereoNormals hyp = stereoNormals(
        [&](ProbeState &ps) { return withOutput(exactRender(ps, best), best, cap_); });
    return stereoEvidence(test, ref, hyp, name);
}

}  // namespace

bool Diagnosis::failsOutright() const {
    for (const ProbeFailure &f : failures)
        if (f.nonFinite > 0 || double(f.coverage) > coverageShare * double(f.referencePixels))
            return true;
    return false;
}

double defaultBudget(TextureFormat format) {
    return format == TextureFormat::Native ? 1e-2 : 5e-3;
}

Diagnosis diagnose(const GlContext &gl, const Scene &scene, const DiagnoseOptions &options,
                   Warnings &warnings) {
    DiagnoseOptions o = options;
    if (!(o.budget > 0)) o.budget = defaultBudget(o.raster.textureFormat);
    Engine engine(gl, scene, o, warnings);
    return engine.run();
}

}  // namespace plumb
