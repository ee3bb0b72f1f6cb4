// The furnace's HTML report (the style of src/compare/report.cpp), its plots and its JSON.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"
#include "core/html.h"
#include "furnace/furnace.h"
#include "furnace/svg_plot.h"
#include "image/image_io.h"
#include "image/preview.h"
#include "materials/mistakes.h"

namespace plumb::furnace {

namespace {

std::string html(const std::string &s) {
    return escapeHtml(s);
}

std::string fmt(double v, const char *f = "%.4g") {
    if (std::isnan(v)) return "&ndash;";
    char buf[48];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

std::string pct(double v) {
    return fmt(100 * v, "%+.2f") + "%";
}

const char *kFaces[6] = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};

std::string rendererLabel(const std::string &r) {
    if (r == "path") return "path tracer (path, max depth 1)";
    if (r == "reference") return "reference GL (pbr-ibl, CPU tables)";
    return "your program";
}

const char *rendererColor(const std::string &r) {
    if (r == "path") return "#e67e22";
    if (r == "reference") return "#2ca02c";
    return "#d62728";
}

std::string verdictSpan(bool judged, bool pass) {
    if (!judged) return "<span class=\"na\">n/a</span>";
    return pass ? "<span class=\"pass\">PASS</span>" : "<span class=\"fail\">FAIL</span>";
}

std::string userSideLabel(const FurnaceResult &r) {
    std::string s;
    if (r.options.hasUserProgram())
        s = "your program";
    else
        s = "pbr-ibl";
    if (r.options.hasUserPrecompute())
        s += " on your precomputed tables";
    else
        s += " on the CPU tables";
    return s;
}

// The plot of one material: both curves, 1 - E shaded, every renderer's radial profile.
Plot materialPlot(const FurnaceResult &r, const MaterialRun &run) {
    Plot p;
    p.title = run.material.label + " (" + profileName(r.options.profile) + ")";
    p.xLabel = "mu = n.v";
    p.yLabel = "reflected radiance (environment L = 1)";
    p.greyX = {{0.0, kMinMu}};
    p.greyLabel = "not judged";
    double lo = 1, hi = 1;
    std::vector<double> xs, exact, split, one;
    for (int i = 0; i <= 200; ++i) {
        const double mu = std::max(1e-3, i / 200.0);
        xs.push_back(mu);
        exact.push_back(run.curves.exact(mu));
        split.push_back(run.curves.splitSum(mu));
        one.push_back(1.0);
        if (mu >= kMinMu) {
            lo = std::min({lo, exact.back(), split.back()});
            hi = std::max({hi, exact.back(), split.back()});
        }
    }
    PlotSeries band;
    band.kind = PlotSeries::Kind::Band;
    band.color = "#f5b041";
    band.label = "1 - E: energy the single-scatter model loses (below 1) or gains";
    band.x = xs;
    band.yLow = exact;
    band.yHigh = one;
    p.series.push_back(band);
    p.series.push_back({PlotSeries::Kind::Line,
                        "exact E(mu) (quadrature; for path)",
                        "#000000",
                        xs,
                        exact,
                        {},
                        {}});
    p.series.push_back(
        {PlotSeries::Kind::Dashed, "split-sum (quadrature; for GL)", "#1f77b4", xs, split, {}, {}});
    for (const CurveCheck &c : run.checks) {
        PlotSeries s;
        s.kind = PlotSeries::Kind::Markers;
        s.color = rendererColor(c.renderer);
        s.label = (c.renderer == "user" ? userSideLabel(r) : rendererLabel(c.renderer)) + ": " +
                  (!c.judged ? "n/a"
                   : c.pass  ? "PASS"
                             : "FAIL");
        for (const ProfileBin &b : c.bins) {
            s.x.push_back(b.mu);
            s.y.push_back(b.value);
            s.yLow.push_back(b.value - 2 * b.sigma);
            s.yHigh.push_back(b.value + 2 * b.sigma);
            lo = std::min(lo, b.value);
            hi = std::max(hi, b.value);
        }
        p.series.push_back(s);
    }
    const double pad = 0.05 * std::max(hi - lo, 0.1);
    p.xMin = 0;
    p.xMax = 1;
    p.yMin = std::max(0.0, lo - pad) < 0.1 ? 0.0 : lo - pad;
    p.yMax = hi + pad;
    return p;
}

void writeText(const std::string &path, const std::string &text) {
    writeAtomically(path, [&](const std::string &tmp) {
        std::ofstream out(tmp, std::ios::binary);
        out << text;
        if (!out.flush()) throw InputError(path, "cannot write");
    });
}

}  // namespace

void writeFurnaceReport(const std::string &dir, const FurnaceResult &r) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir))
        throw InputError(dir, "cannot create the report folder");

    // Step 1: plots and previews.
    for (const MaterialRun &run : r.materials) {
        writeText(dir + "/plot_" + run.material.name + ".svg", materialPlot(r, run).svg());
        // One stop down, so that the white background (radiance 1) is grey and a sphere
        // that reflects 1 shows against it.
        PreviewOptions po;
        po.exposure = -1.f;
        for (const auto &b : run.beauty)
            writePreview(dir + "/" + b.first + "_" + run.material.name + ".png", b.second, po);
    }

    // Step 2: the page.
    std::ostringstream o;
    o << reportPageStart("plumb furnace",
                         ".renders img{margin:4px}\n"
                         "figure{display:inline-block;margin:4px}code{font-size:12px}");
    o << "<p class=\"verdict\">"
      << (r.pass ? "<span class=\"pass\">PASS</span>" : "<span class=\"fail\">FAIL</span>")
      << "</p>\n";
    o << "<p>Spheres of chosen materials alone in a constant white environment (radiance 1), "
         "profile <b>"
      << profileName(r.options.profile)
      << "</b>: the path tracer is held to the exact "
         "directional albedo E(&mu;) = &int; f NoL dl (a convex object never sees itself), the GL "
         "programs to the split-sum value a correct program computes on correct tables "
         "(irradiance 1, prefiltered 1, the DFG integrals A, B). Both curves come from "
         "quadrature independent of the renderers (src/furnace/quadrature.cpp). Pixels "
         "with &mu; &lt; "
      << kMinMu << " or partial coverage are not judged; the rest are binned by &mu; (bins of "
      << kBinWidth << "), and a curve passes when every bin's mean is within its tolerance.</p>\n";
    o << "<p>" << r.options.size << " x " << r.options.size << " pixels; GL " << r.options.ssaa
      << " x " << r.options.ssaa << " sub-samples; path " << r.options.spp
      << " spp, max depth 1, seed " << r.options.seed << "; LUT " << r.options.lutSize
      << "<sup>2</sup>; " << html(r.gl) << "<br>";
    if (!r.userProgram.empty()) o << "your program: <code>" << html(r.userProgram) << "</code><br>";
    if (!r.userPrecompute.empty())
        o << "your precompute: <code>" << html(r.userPrecompute) << "</code><br>";
    o << "time " << fmt(r.seconds, "%.1f") << " s (quadrature " << fmt(r.quadratureSeconds, "%.2f")
      << ", precompute " << fmt(r.precomputeSeconds, "%.1f") << ", path "
      << fmt(r.pathSeconds, "%.1f") << ", GL " << fmt(r.rasterSeconds, "%.1f") << ")</p>\n";

    if (!r.failures.empty()) {
        o << "<h2>Failures</h2><ul>\n";
        for (const std::string &f : r.failures) o << "<li><code>" << html(f) << "</code></li>\n";
        o << "</ul>\n";
    }
    if (!r.findings.empty()) {
        o << "<h2>Named mistakes</h2>\n<table><tr><th>mistake</th><th>table</th><th>error "
             "before</th><th>error after</th><th>evidence</th></tr>\n";
        for (const Finding &f : r.findings)
            o << "<tr><td><b>" << html(f.id) << "</b></td><td>" << html(f.detail) << "</td><td>"
              << fmt(f.errorBefore) << "</td><td>" << fmt(f.errorAfter)
              << "</td><td style=\"text-align:left\">" << html(f.evidence) << "</td></tr>\n";
        o << "</table>\n<p>Error before: your table against the reference; after: against "
             "the reference computed with the mistake (mean texel error).</p>\n";
    }

    // Step 3: one section per material.
    o << "<h2>Radial profiles</h2>\n";
    for (const MaterialRun &run : r.materials) {
        const FurnaceMaterial &m = run.material;
        o << "<h3 id=\"" << html(m.name) << "\">" << html(m.label) << "</h3>\n";
        o << "<p>baseColor " << m.baseColor << ", metallic " << m.metallic << ", roughness "
          << m.roughness << ", specularFactor " << m.specularFactor << "</p>\n";
        o << "<img src=\"plot_" << html(m.name) << ".svg\" alt=\"radial profile of " << html(m.name)
          << "\" width=\"640\" height=\"380\">\n<div class=\"renders\">";
        const int zoom = std::max(1, 128 / std::max(1, r.options.size));
        for (const auto &b : run.beauty)
            o << "<figure><img src=\"" << html(b.first) << "_" << html(m.name) << ".png\" width=\""
              << r.options.size * zoom << "\" alt=\"" << html(b.first) << "\"><figcaption>"
              << html(b.first) << "</figcaption></figure>";
        o << "</div><p>Previews one stop down (the background is the environment, "
             "1).</p>\n<table><tr><th>renderer</th><th>curve</th><th>tolerance</th><th>pixels</th>"
             "<th>worst bin &mu;</th><th>its error</th><th>mean error</th><th>verdict</th>"
             "<th>note</th></tr>\n";
        for (const CurveCheck &c : run.checks) {
            std::string note = c.note;
            if (!c.causes.empty()) {
                note += note.empty() ? "named: " : "; named: ";
                for (size_t i = 0; i < c.causes.size(); ++i) note += (i ? ", " : "") + c.causes[i];
            }
            o << "<tr><td>"
              << html(c.renderer == "user" ? userSideLabel(r) : rendererLabel(c.renderer))
              << "</td><td>" << html(c.curve) << "</td><td>" << fmt(100 * c.tolerance, "%.2g")
              << "%" << (c.sigmas > 0 ? " + " + fmt(c.sigmas, "%g") + "&sigma;" : "") << "</td><td>"
              << c.pixels << "</td><td>" << fmt(c.worstMu, "%.3f") << "</td><td>"
              << pct(c.worstError) << "</td><td>" << pct(c.meanError) << "</td><td>"
              << verdictSpan(c.judged, c.pass) << "</td><td style=\"text-align:left\">"
              << html(note) << "</td></tr>\n";
        }
        o << "</table>\n<details><summary>bins</summary><table><tr><th>renderer</th><th>&mu;"
             "</th><th>pixels</th><th>value</th><th>expected</th><th>error</th><th>allowed"
             "</th><th>&sigma;</th></tr>\n";
        for (const CurveCheck &c : run.checks)
            for (const ProfileBin &b : c.bins)
                o << "<tr><td>" << html(c.renderer) << "</td><td>" << fmt(b.muLow, "%.2f")
                  << "&ndash;" << fmt(b.muHigh, "%.2f") << "</td><td>" << b.pixels << "</td><td>"
                  << fmt(b.value, "%.5f") << "</td><td>" << fmt(b.expected, "%.5f") << "</td><td"
                  << (b.pass() ? "" : " class=\"fail\"") << ">"
                  << fmt(b.value - b.expected, "%+.5f") << "</td><td>" << fmt(b.allowed, "%.5f")
                  << "</td><td>" << fmt(b.sigma, "%.2g") << "</td></tr>\n";
        o << "</table></details>\n";
    }

    // Step 4: the white-environment test of the precomputation.
    o << "<h2>White environment: the IBL precomputation, texel by texel</h2>\n"
         "<p>In a constant environment of radiance 1 the irradiance map and every prefiltered "
         "level must be 1 and the LUT must equal the CPU table (docs/CONVENTIONS.md "
         "&ldquo;Image-based lighting&rdquo;). Cubes: relative error per texel; LUT: absolute. "
         "Reference: "
         "<code>"
      << html(r.referencePrecompute) << "</code>.</p>\n";
    o << "<table><tr><th>program</th><th>table</th><th>texels</th><th>max error</th>"
         "<th>tolerance</th><th>mean error</th><th>tolerance</th><th>verdict</th>"
         "<th>worst texels</th></tr>\n";
    for (const TableRun &t : r.tables) {
        const TableCheck &c = t.check;
        auto tol = [](double v) {
            return v >= kNoTolerance ? std::string("not judged") : fmt(v, "%.3g");
        };
        o << "<tr><td>" << html(t.program) << "</td><td>" << html(c.table) << "</td><td>"
          << c.texels << "</td><td>" << fmt(c.maxError, "%.3g") << "</td><td>" << tol(c.tolerance)
          << "</td><td>" << fmt(c.meanError, "%.3g") << "</td><td>" << tol(c.meanTolerance)
          << "</td><td>" << verdictSpan(true, c.pass) << "</td><td style=\"text-align:left\">";
        for (const TexelError &w : c.worst) {
            if (w.face >= 0)
                o << kFaces[w.face] << " level " << w.level << " (" << w.x << ", " << w.y
                  << "): " << fmt(w.value.x) << " " << fmt(w.value.y) << " " << fmt(w.value.z)
                  << " vs " << fmt(w.reference.x) << " " << fmt(w.reference.y) << " "
                  << fmt(w.reference.z);
            else
                o << "(" << w.x << ", " << w.y << "): A B " << fmt(w.value.x) << " "
                  << fmt(w.value.y) << " vs " << fmt(w.reference.x) << " " << fmt(w.reference.y);
            o << " (error " << fmt(w.error, "%.3g") << ")<br>";
        }
        o << "</td></tr>\n";
    }
    o << "</table>\n<p>A constant environment cannot show prefilter-weighting-wrong (any "
         "average of a constant is the constant): <code>plumb diagnose</code> checks the "
         "prefilter on the scene's environment.</p>\n";
    if (!r.warnings.empty()) {
        o << "<h2>Warnings</h2><ul>\n";
        for (const std::string &w : r.warnings) o << "<li>" << html(w) << "</li>\n";
        o << "</ul>\n";
    }
    o << "</body></html>\n";
    writeText(dir + "/index.html", o.str());
}

std::string furnaceJson(const FurnaceResult &r) {
    using nlohmann::json;
    json j;
    j["pass"] = r.pass;
    j["profile"] = profileName(r.options.profile);
    j["settings"] = {{"size", r.options.size},
                     {"ssaa", r.options.ssaa},
                     {"spp", r.options.spp},
                     {"lutSize", r.options.lutSize},
                     {"seed", r.options.seed},
                     {"gl", r.gl},
                     {"userProgram", r.userProgram},
                     {"userPrecompute", r.userPrecompute},
                     {"minMu", kMinMu},
                     {"binWidth", kBinWidth}};
    j["seconds"] = {{"total", r.seconds},
                    {"quadrature", r.quadratureSeconds},
                    {"precompute", r.precomputeSeconds},
                    {"path", r.pathSeconds},
                    {"raster", r.rasterSeconds}};
    auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
    json materials = json::array();
    for (const MaterialRun &run : r.materials) {
        const FurnaceMaterial &m = run.material;
        json jm = {{"name", m.name},           {"label", m.label},
                   {"baseColor", m.baseColor}, {"metallic", m.metallic},
                   {"roughness", m.roughness}, {"specularFactor", m.specularFactor}};
        json curves = json::array();
        for (const CurveCheck &c : run.checks) {
            json bins = json::array();
            for (const ProfileBin &b : c.bins)
                bins.push_back({{"muLow", b.muLow},
                                {"muHigh", b.muHigh},
                                {"mu", b.mu},
                                {"pixels", b.pixels},
                                {"value", num(b.value)},
                                {"expected", b.expected},
                                {"sigma", b.sigma},
                                {"allowed", b.allowed},
                                {"pass", b.pass()}});
            curves.push_back({{"renderer", c.renderer},
                              {"curve", c.curve},
                              {"judged", c.judged},
                              {"pass", c.pass},
                              {"tolerance", c.tolerance},
                              {"sigmas", c.sigmas},
                              {"pixels", c.pixels},
                              {"nonFinite", c.nonFinite},
                              {"worstError", num(c.worstError)},
                              {"worstMu", c.worstMu},
                              {"meanError", num(c.meanError)},
                              {"note", c.note},
                              {"causes", c.causes},
                              {"bins", bins}});
        }
        jm["curves"] = curves;
        // The expected curves at the bins' centres and on a grid, for plotting elsewhere.
        json grid = json::array();
        for (int i = 1; i <= 20; ++i) {
            const double mu = i / 20.0;
            grid.push_back({{"mu", mu},
                            {"exact", run.curves.exact(mu)},
                            {"splitSum", run.curves.splitSum(mu)}});
        }
        jm["expected"] = grid;
        materials.push_back(jm);
    }
    j["materials"] = materials;
    json tables = json::array();
    for (const TableRun &t : r.tables) {
        const TableCheck &c = t.check;
        json worst = json::array();
        for (const TexelError &w : c.worst)
            worst.push_back({{"face", w.face},
                             {"level", w.level},
                             {"x", w.x},
                             {"y", w.y},
                             {"error", num(w.error)},
                             {"value", {num(w.value.x), num(w.value.y), num(w.value.z)}},
                             {"reference", {w.reference.x, w.reference.y, w.reference.z}}});
        tables.push_back(
            {{"program", t.program},
             {"table", c.table},
             {"measure", c.measure},
             {"pass", c.pass},
             {"maxError", num(c.maxError)},
             {"meanError", num(c.meanError)},
             {"tolerance", c.tolerance >= kNoTolerance ? json(nullptr) : json(c.tolerance)},
             {"meanTolerance",
              c.meanTolerance >= kNoTolerance ? json(nullptr) : json(c.meanTolerance)},
             {"texels", c.texels},
             {"levelMaxError", c.levelMaxError},
             {"worst", worst}});
    }
    j["tables"] = tables;
    json findings = json::array();
    for (const Finding &f : r.findings)
        findings.push_back({{"id", f.id},
                            {"detail", f.detail},
                            {"errorBefore", f.errorBefore},
                            {"errorAfter", f.errorAfter},
                            {"evidence", f.evidence},
                            {"stage", f.stage}});
    j["findings"] = findings;
    // What failed, one object each (for scripts and tests): curves, then tables.
    json failed = json::array();
    for (const MaterialRun &run : r.materials)
        for (const CurveCheck &c : run.checks)
            if (c.judged && !c.pass)
                failed.push_back({{"kind", "curve"},
                                  {"material", run.material.name},
                                  {"renderer", c.renderer},
                                  {"curve", c.curve},
                                  {"causes", c.causes}});
    for (const TableRun &t : r.tables)
        if (!t.check.pass)
            failed.push_back({{"kind", "table"}, {"program", t.program}, {"table", t.check.table}});
    j["failed"] = failed;
    j["failures"] = r.failures;
    j["warnings"] = r.warnings;
    return j.dump(2) + "\n";
}

}  // namespace plumb::furnace
