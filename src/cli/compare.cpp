// plumb compare TEST.exr REFERENCE.exr -o DIR: metrics per region, error maps and an HTML
// report; exit 0 when every threshold holds, 1 when one is past, 2 on bad input.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "cli/command.h"
#include "compare/comparison.h"
#include "compare/report.h"
#include "core/error.h"
#include "core/staged_folder.h"
#include "image/image_io.h"

namespace plumb::cli {

namespace {

struct CompareArgs {
    std::string test, reference, outDir, json;
    std::vector<std::string> thresholds;
    double tolerance = std::numeric_limits<double>::quiet_NaN();
    bool quiet = false;
};

std::string cell(double v) {
    char buf[32];
    if (std::isnan(v)) return "-";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return buf;
}

void printTable(const Comparison &c) {
    std::printf("%-14s %9s %10s %10s %10s %8s %7s %7s %7s %10s\n", "region", "pixels", "mae",
                "rmse", "relmse", "psnr", "ssim", "flip", "flipLdr", "max");
    for (const RegionFigures &f : c.figures)
        std::printf("%-14s %9zu %10s %10s %10s %8s %7s %7s %7s %10s\n", f.name.c_str(), f.pixels,
                    cell(f.rgb.mae).c_str(), cell(f.rgb.rmse).c_str(), cell(f.rgb.relmse).c_str(),
                    cell(f.rgb.psnr).c_str(), cell(f.ssim).c_str(), cell(f.flip).c_str(),
                    cell(f.flipLdr).c_str(), cell(f.rgb.maxAbs).c_str());
    if (c.regions.backfacesExcluded)
        std::printf(
            "backface: left out of the other regions and of pass/fail (the program "
            "does not read gl_FrontFacing)\n");
    for (const Threshold &t : c.thresholds)
        std::printf("%s: %s (seen %s)\n", t.toString().c_str(), verdictName(t.verdict),
                    cell(t.seen).c_str());
    std::printf("%s\n", c.pass ? "PASS" : c.verdict == Verdict::Fail ? "FAIL" : "CANNOT JUDGE");
}

}  // namespace

Command registerCompare(CLI::App &app) {
    auto a = std::make_shared<CompareArgs>();
    CLI::App *sub = app.add_subcommand(
        "compare", "Compare a test EXR with a reference EXR: metrics, error maps, HTML report");
    sub->add_option("test", a->test, "Test EXR (e.g. from plumb raster)")->required();
    sub->add_option("reference", a->reference, "Reference EXR (e.g. from plumb render)")
        ->required();
    sub->add_option("-o,--output", a->outDir, "Report folder (index.html and maps)")->required();
    sub->add_option("--json", a->json, "Write every figure as JSON to this file");
    sub->add_option(
        "--threshold", a->thresholds,
        "[REGION.]METRIC=VALUE (metric: mae rmse relmse psnr ssim flip flipLdr max p50 "
        "p90 p99 rell1 failed nonFinite coverage significant; region default interior; "
        "object:* for every object); default: the calibrated set for the test's texture "
        "format (README)");
    sub->add_option(
           "--tolerance", a->tolerance,
           "Per-pixel relative error past which a pixel fails (the `failed` "
           "figures); default: the calibrated value for the test's texture format (README)")
        ->check(CLI::PositiveNumber);
    sub->add_flag("--quiet", a->quiet, "No table on the terminal");
    return {sub, [a]() {
                std::vector<Threshold> thresholds;
                for (const std::string &s : a->thresholds) thresholds.push_back(parseThreshold(s));
                for (const std::string &in : {a->test, a->reference})
                    if (!a->json.empty()) checkNotSameFile(a->json, in);
                checkReportFolder(a->outDir);
                if (!a->json.empty()) checkJsonPath(a->json, a->outDir);
                const Comparison c = compareFiles(a->test, a->reference, thresholds, a->tolerance);
                // Fail closed: a comparison that cannot be judged writes nothing.
                if (c.verdict == Verdict::CannotJudge) throw InputError(c.testPath, c.summary());
                StagedFolder out(a->outDir);
                writeReport(out.path(), c);
                if (!a->json.empty()) {
                    const std::string text = toJson(c).dump(2) + "\n";
                    writeAtomically(stagedPath(a->json, a->outDir, out),
                                    [&](const std::string &tmp) {
                                        std::ofstream f(tmp, std::ios::binary);
                                        f << text;
                                        if (!f) throw InputError(a->json, "cannot write");
                                    });
                }
                out.commit();
                if (!a->quiet && !globalOptions().quiet) printTable(c);
                if (!c.pass) std::fprintf(stderr, "plumb compare: %s\n", c.summary().c_str());
                return c.pass ? 0 : 1;
            }};
}

}  // namespace plumb::cli
