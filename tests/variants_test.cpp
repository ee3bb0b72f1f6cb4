// The diagnosis on programs written outside plumb (issue 13, "Measured acceptance"): the
// corpus of tests/data/variants/ (its README says how it was made: from the course material
// and the families' descriptions only, never from plumb's detectors or kernels). Each
// program is a clean course program or one with exactly one bug of a named family, in its
// own style (own names through a bindings file, own structure, its own output encoding).
// `plumb diagnose` must name the family first (exit 1) for every buggy program and find
// nothing (exit 0) for every clean one. The expected id comes from the manifest, which the
// corpus's author wrote with the bug; nothing here is read from the code under test.
//
// One test per clean program's family of variants (the manifest's first path component:
// ibl_a, ibl_b, ...), so that ctest runs them in parallel. Each writes its rows of the
// confusion table to test-output/variants/confusion-<group>.md (docs/DIAGNOSIS.md copies
// them) and keeps each diagnosis's report there.
#include <sys/wait.h>

#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "test_util.h"

namespace plumb {
namespace {

using json = nlohmann::json;

std::string variantsDir() {
    return test::testData("variants");
}

std::string slurp(const std::string &path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

json manifest() {
    return json::parse(slurp(variantsDir() + "/manifest.json"));
}

// The groups: each program's folder (the clean program it was made from).
std::vector<std::string> groups() {
    std::vector<std::string> g;
    for (const json &e : manifest()) {
        const std::string vert = e["vert"];
        const std::string group = vert.substr(0, vert.find('/'));
        if (std::find(g.begin(), g.end(), group) == g.end()) g.push_back(group);
    }
    return g;
}

struct Outcome {
    std::string name, expect, got, form;
    std::string fix = "-";  // the top finding's edit: "line N, verified", or why not
    int code = -1;
    double before = 0, after = 0;
    bool heldout = false;
};

// `plumb diagnose` of one manifest entry at 64 pixels wide (the scene's aspect kept).
Outcome diagnose(const json &e, const std::string &outDir) {
    const std::string root = PLUMB_SOURCE_DIR, dir = variantsDir();
    const std::string scene = root + "/" + e["scene"].get<std::string>();
    const json sj = json::parse(slurp(scene));
    const int w = 64;
    int h = w;
    if (sj.contains("image"))
        h = std::max(8, int(std::lround(double(w) * sj["image"]["height"].get<double>() /
                                        sj["image"]["width"].get<double>())));
    Outcome o;
    o.name = e["name"];
    o.expect = e["expect"];
    o.form = e.value("form", "");
    o.heldout = e.value("heldout", false);
    const std::string out = outDir + "/" + o.name, log = out + ".log";
    std::filesystem::remove_all(out);
    std::string cmd = std::string(PLUMB_EXE) + " diagnose " + scene + " --vert " + dir + "/" +
                      e["vert"].get<std::string>() + " --frag " + dir + "/" +
                      e["frag"].get<std::string>() + " --output-encoding " +
                      e["outputEncoding"].get<std::string>() + " --width " + std::to_string(w) +
                      " --height " + std::to_string(h) + " -q -o " + out + " --json " + out +
                      ".json";
    if (e["bindings"].is_string())
        cmd += " --bindings " + dir + "/" + e["bindings"].get<std::string>();
    const int status = std::system((cmd + " > " + log + " 2>&1").c_str());
    o.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    o.got = "(no JSON: " + slurp(log) + ")";
    if (!std::filesystem::exists(out + ".json")) return o;
    const json d = json::parse(slurp(out + ".json"));
    o.before = d["errorBefore"];
    o.got = "clean";
    for (const json &f : d["findings"])
        if (f["id"] != "unused-input") {
            o.got = f["id"];
            o.after = f["errorAfter"];
            if (f["fix"].is_object() && f["location"].is_object())
                o.fix = "line " + std::to_string(f["location"]["line"].get<int>()) +
                        (f["fix"]["verified"].get<bool>() ? ", verified" : ", not verified");
            break;
        }
    return o;
}

class Corpus : public testing::TestWithParam<std::string> {};

TEST_P(Corpus, EachProgramDiagnosedAsItsFamily) {
    const std::string group = GetParam();
    const std::string outDir = test::outputDir("variants");
    std::vector<Outcome> outcomes;
    for (const json &e : manifest()) {
        const std::string vert = e["vert"];
        if (vert.substr(0, vert.find('/')) == group) outcomes.push_back(diagnose(e, outDir));
    }
    ASSERT_FALSE(outcomes.empty()) << "no program of group " << group;
    std::ostringstream table;
    int right = 0;
    for (const Outcome &o : outcomes) {
        const bool clean = o.expect == "clean";
        const bool ok = o.got == o.expect && o.code == (clean ? 0 : 1);
        right += ok;
        table << "| " << o.name << (o.heldout ? " (held out)" : "") << " | " << o.form << " | "
              << o.expect << " | " << o.got << " | " << o.before << " | " << o.after << " | "
              << o.fix << " |\n";
        EXPECT_TRUE(ok) << o.name << " (" << o.form << "): expected " << o.expect << " (exit "
                        << (clean ? 0 : 1) << "), diagnosed " << o.got << " (exit " << o.code
                        << "); report: " << outDir << "/" << o.name << "/index.html";
    }
    std::ofstream(outDir + "/confusion-" + group + ".md")
        << "| program | the bug as written | expected | diagnosed first | error before | "
           "after | edit |\n|---|---|---|---|---|---|---|\n"
        << table.str() << "\n"
        << right << " of " << outcomes.size() << " programs of " << group
        << " diagnosed as written.\n";
}

INSTANTIATE_TEST_SUITE_P(Variants, Corpus, testing::ValuesIn(groups()),
                         [](const testing::TestParamInfo<std::string> &p) { return p.param; });

}  // namespace
}  // namespace plumb
