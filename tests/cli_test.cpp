// The command line as a user meets it: bad input gives exit code 2 and one line naming the
// file and the problem, never a crash, never an output file; good input gives what it says.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "image/image_io.h"
#include "test_util.h"

namespace plumb {
namespace {

namespace fs = std::filesystem;

struct Result {
    int code = -1;
    std::string out, err;
};

// Runs `plumb ARGS` with stdout and stderr captured to files.
Result plumb(const std::string &args) {
    const std::string dir = test::outputDir("cli");
    // ctest runs tests in parallel processes: each call captures into files of its own.
    static int call = 0;
    const std::string tag = std::to_string(getpid()) + "-" + std::to_string(call++);
    const std::string out = dir + "/stdout-" + tag + ".txt", err = dir + "/stderr-" + tag + ".txt";
    const std::string cmd = std::string(PLUMB_EXE) + " " + args + " >" + out + " 2>" + err;
    const int status = std::system(cmd.c_str());
    Result r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    auto slurp = [](const std::string &p) {
        std::ifstream in(p);
        std::stringstream s;
        s << in.rdbuf();
        return s.str();
    };
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
}

std::string write(const std::string &name, const std::string &text) {
    const std::string p = test::outputDir("cli") + "/" + name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
}

// Expects exit code 2, exactly one line on stderr that mentions every `needle`, and no
// file at `output` (when given).
void expectBadInput(const std::string &what, const std::string &args,
                    const std::vector<std::string> &needles, const std::string &output = "") {
    if (!output.empty()) fs::remove(output);
    const Result r = plumb(args);
    EXPECT_EQ(r.code, 2) << what << ": expected exit code 2, got " << r.code
                         << "; stderr: " << r.err;
    const size_t lines = std::count(r.err.begin(), r.err.end(), '\n');
    EXPECT_EQ(lines, 1u) << what << ": expected one line on stderr, got:\n" << r.err;
    for (const std::string &n : needles)
        EXPECT_NE(r.err.find(n), std::string::npos)
            << what << ": expected stderr to mention \"" << n << "\", got: " << r.err;
    if (!output.empty()) {
        EXPECT_FALSE(fs::exists(output)) << what << ": a failed run left " << output;
    }
}

std::string base64(const std::string &bytes) {
    static const char *t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        uint32_t v =
            (uint8_t(bytes[i]) << 16) | (uint8_t(bytes[i + 1]) << 8) | uint8_t(bytes[i + 2]);
        for (int k = 3; k >= 0; --k) out += t[(v >> (6 * k)) & 63];
    }
    if (i + 1 == bytes.size()) {
        uint32_t v = uint8_t(bytes[i]) << 16;
        out += t[(v >> 18) & 63];
        out += t[(v >> 12) & 63];
        out += "==";
    } else if (i + 2 == bytes.size()) {
        uint32_t v = (uint8_t(bytes[i]) << 16) | (uint8_t(bytes[i + 1]) << 8);
        out += t[(v >> 18) & 63];
        out += t[(v >> 12) & 63];
        out += t[(v >> 6) & 63];
        out += '=';
    }
    return out;
}

// A one-triangle glTF whose positions are `p` (9 floats), in a data-URI buffer.
std::string triangleGltf(const std::array<float, 9> &p) {
    std::string bytes(reinterpret_cast<const char *>(p.data()), sizeof(float) * 9);
    nlohmann::json j = {
        {"asset", {{"version", "2.0"}}},
        {"scene", 0},
        {"scenes", {{{"nodes", {0}}}}},
        {"nodes", {{{"mesh", 0}}}},
        {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}}},
        {"buffers",
         {{{"byteLength", 36}, {"uri", "data:application/octet-stream;base64," + base64(bytes)}}}},
        {"bufferViews", {{{"buffer", 0}, {"byteLength", 36}}}},
        {"accessors",
         {{{"bufferView", 0},
           {"componentType", 5126},
           {"count", 3},
           {"type", "VEC3"},
           {"min", {0, 0, 0}},
           {"max", {1, 1, 0}}}}}};
    return j.dump();
}

TEST(Cli, HelpAndUsage) {
    Result r = plumb("--help");
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.out.find("info"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("render"), std::string::npos) << r.out;
    r = plumb("info --help");
    EXPECT_EQ(r.code, 0);
    r = plumb("");
    EXPECT_EQ(r.code, 2) << "no subcommand is a usage error";
    r = plumb("render");
    EXPECT_EQ(r.code, 2) << "a missing required argument is a usage error";
    r = plumb("frobnicate");
    EXPECT_EQ(r.code, 2);
}

TEST(Cli, InfoOnBoxTexturedMatchesItsJson) {
    PLUMB_REQUIRE_SHARED_ASSET(glb, "models/BoxTextured/BoxTextured.glb");
    // Independent count from the GLB's JSON chunk: indices accessor count / 3 per
    // primitive, summed over the nodes that use each mesh.
    std::ifstream in(glb, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    uint32_t jsonLen;
    std::memcpy(&jsonLen, bytes.data() + 12, 4);
    nlohmann::json g = nlohmann::json::parse(bytes.substr(20, jsonLen));
    size_t tris = 0;
    for (const auto &node : g["nodes"]) {
        if (!node.contains("mesh")) continue;
        for (const auto &prim : g["meshes"][node["mesh"].get<int>()]["primitives"])
            tris += g["accessors"][prim["indices"].get<int>()]["count"].get<size_t>() / 3;
    }
    Result r = plumb("info --json " + glb);
    ASSERT_EQ(r.code, 0) << r.err;
    nlohmann::json info = nlohmann::json::parse(r.out);
    EXPECT_EQ(info["triangles"].get<size_t>(), tris);
    EXPECT_EQ(info["materials"].size(), g["materials"].size());
    EXPECT_EQ(info["materials"][0]["baseColorTexture"]["role"], "sRGB colour");
    r = plumb("info " + glb);
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.out.find(std::to_string(tris) + " triangles"), std::string::npos) << r.out;
}

TEST(Cli, InfoOnBundledDefaultScene) {
    Result r =
        plumb("info --json " + std::string(PLUMB_SOURCE_DIR) + "/scenes/default/default.json");
    ASSERT_EQ(r.code, 0) << r.err;
    nlohmann::json info = nlohmann::json::parse(r.out);
    EXPECT_EQ(info["instances"].get<int>(), 4);
    EXPECT_EQ(info["environment"]["kind"], "equirect");
    EXPECT_EQ(info["lights"].size(), 1u);
}

TEST(Cli, BadInputGivesOneLineAndExitTwo) {
    const std::string dir = test::outputDir("cli");
    const std::string out = dir + "/should_not_exist.exr";
    // A scene key typo.
    std::string typo =
        write("typo.json", R"({"objects": [{"shape": "sphere"}], "enviroment": {}})");
    expectBadInput("key typo", "info " + typo, {typo, "unknown key 'enviroment'"});
    // Malformed JSON.
    std::string bad = write("malformed.json", "{\"objects\": [}");
    expectBadInput("malformed JSON", "info " + bad, {bad, "malformed JSON"});
    // NaN positions.
    const float nan = std::nanf("");
    std::string nanGltf = write("nan.gltf", triangleGltf({0, 0, 0, 1, 0, 0, 0, nan, 0}));
    expectBadInput("NaN position", "info " + nanGltf, {nanGltf, "non-finite"});
    // A missing scene file.
    expectBadInput("missing scene", "info " + dir + "/nope.json", {"nope.json", "not found"});
    // A missing texture.
    std::string tex =
        write("missing_tex.json",
              R"({"objects": [{"shape": "plane", "material": {"normalTexture": "gone.png"}}]})");
    expectBadInput("missing texture", "info " + tex, {tex, "gone.png"});
    // Mismatched cubemap faces: five 8x8 faces and one 4x4.
    std::vector<std::string> faces;
    for (int i = 0; i < 6; ++i) {
        int s = i == 3 ? 4 : 8;
        faces.push_back(dir + "/face" + std::to_string(i) + ".png");
        writeImage8(faces.back(), Image(s, s, 3, 0.5f));
    }
    nlohmann::json cube = {{"environment", {{"cubemap", faces}}}};
    std::string cubeScene = write("cube.json", cube.dump());
    expectBadInput("mismatched cube faces", "info " + cubeScene, {"face3.png", "8"});
}

TEST(Cli, TruncatedGlb) {
    PLUMB_REQUIRE_SHARED_ASSET(glb, "models/BoxTextured/BoxTextured.glb");
    std::ifstream in(glb, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::string cut = write("truncated.glb", bytes.substr(0, bytes.size() / 2));
    expectBadInput("truncated .glb", "info " + cut, {cut});
}

TEST(Cli, RenderToUnwritablePathFailsFirst) {
    std::string scene = write("tiny.json", R"({"objects": [{"shape": "sphere"}],
        "image": {"width": 8, "height": 8}})");
    // /dev/null is a file, so /dev/null/x.exr has no folder to go in, even for root.
    expectBadInput("unwritable output", "render " + scene + " -o /dev/null/x.exr --spp 1",
                   {"/dev/null/x.exr", "cannot write"});
    const std::string missingDir = test::outputDir("cli") + "/no/such/folder/out.exr";
    expectBadInput("missing output folder", "render " + scene + " -o " + missingDir,
                   {missingDir, "does not exist"}, missingDir);
}

TEST(Cli, RenderIsDeterministicAcrossThreadCounts) {
    std::string scene = write("det.json", R"({
        "objects": [{"shape": "sphere", "material": {"metallic": 0.5, "roughness": 0.4}},
                    {"shape": "plane", "center": [0, -1, 0], "size": [6, 6]}],
        "environment": {"constant": [0.8, 0.9, 1.0]},
        "lights": [{"type": "point", "position": [2, 3, 2], "intensity": 10}],
        "image": {"width": 24, "height": 16}})");
    const std::string dir = test::outputDir("cli");
    Result a =
        plumb("--quiet render " + scene + " -o " + dir + "/t1.exr --spp 4 --seed 3 --threads 1");
    ASSERT_EQ(a.code, 0) << a.err;
    Result b =
        plumb("--quiet render " + scene + " -o " + dir + "/t2.exr --spp 4 --seed 3 --threads 2");
    ASSERT_EQ(b.code, 0) << b.err;
    auto la = readExrLayers(dir + "/t1.exr"), lb = readExrLayers(dir + "/t2.exr");
    ASSERT_EQ(la.size(), lb.size());
    for (size_t i = 0; i < la.size(); ++i)
        EXPECT_EQ(la[i].image.pixels, lb[i].image.pixels)
            << "layer '" << la[i].name << "' differs between --threads 1 and 2 (see " << dir
            << "/t1.exr, t2.exr)";
    Result c = plumb("--quiet render " + scene + " -o " + dir + "/t3.exr --spp 4 --seed 4");
    ASSERT_EQ(c.code, 0) << c.err;
    EXPECT_NE(readExrLayers(dir + "/t3.exr")[0].image.pixels, la[0].image.pixels)
        << "another seed should give another image";
    std::map<std::string, std::string> meta;
    auto layers = readExrLayers(dir + "/t1.exr", &meta);
    EXPECT_EQ(meta["seed"], "3");
    EXPECT_EQ(meta["spp"], "4");
    EXPECT_NE(meta["integrator"].find("path"), std::string::npos);
    std::vector<std::string> names;
    for (auto &l : layers) names.push_back(l.name);
    EXPECT_NE(std::find(names.begin(), names.end(), "variance"), names.end());
    EXPECT_NE(std::find(names.begin(), names.end(), "spp"), names.end());
}

TEST(Cli, CheckPassesTheReferenceAndFailsAPlantedBug) {
    const std::string dir = test::outputDir("cli");
    const std::string src = PLUMB_SOURCE_DIR;
    const std::string scene = src + "/scenes/normal_map_plane.json";
    const std::string small = " --width 64 --height 40 --ssaa 2 --no-path";
    // The reference program against the reference formula: pass, with a report.
    Result r = plumb("--quiet check " + scene + " -o " + dir + "/check_ref" + small + " --json " +
                     dir + "/check_ref.json");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(dir + "/check_ref/index.html"));
    nlohmann::json j = nlohmann::json::parse(std::ifstream(dir + "/check_ref.json"));
    EXPECT_TRUE(j["pass"].get<bool>());
    // The course-style program (Blinn-Phong with a normal map) through its bindings: pass.
    const std::string course = src + "/examples/course/";
    const std::string user = " --vert " + course + "normal_mapping.vert --bindings " + course +
                             "bindings.json --output-encoding gamma2.2 --model blinn-phong";
    r = plumb("--quiet check " + scene + " -o " + dir + "/check_course" + small + user +
              " --frag " + course + "normal_mapping.frag");
    EXPECT_EQ(r.code, 0) << "the course example should match blinn-phong: " << r.err;
    // The same program with the normal map's green channel flipped: exit 1.
    std::ifstream in(course + "normal_mapping.frag");
    std::string frag((std::istreambuf_iterator<char>(in)), {});
    const std::string line = "    normal = normalize(mat3(T, B, N) * normal);";
    ASSERT_NE(frag.find(line), std::string::npos) << "the example changed: update this test";
    frag.replace(frag.find(line), 0, "    normal.y = -normal.y;  // planted bug\n");
    const std::string bad = write("normal_mapping_green_flipped.frag", frag);
    r = plumb("--quiet check " + scene + " -o " + dir + "/check_bug" + small + user + " --frag " +
              bad);
    EXPECT_EQ(r.code, 1) << "a flipped green channel must fail the check (see " << dir
                         << "/check_bug/index.html); stderr: " << r.err;
}

// Starts `plumb ARGS` as a child, sends `sig` after `delay` seconds, returns its exit code.
int interrupted(const std::vector<std::string> &args, int sig, double delay) {
    const pid_t pid = fork();
    if (pid == 0) {
        std::vector<char *> argv = {const_cast<char *>(PLUMB_EXE)};
        for (const std::string &a : args) argv.push_back(const_cast<char *>(a.c_str()));
        argv.push_back(nullptr);
        const int devnull = open("/dev/null", O_WRONLY);
        dup2(devnull, 1);
        dup2(devnull, 2);
        execv(PLUMB_EXE, argv.data());
        _exit(127);
    }
    usleep(useconds_t(delay * 1e6));
    kill(pid, sig);
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Entries of `dir` whose name starts with `prefix` (the hidden staging siblings).
std::vector<std::string> entriesStartingWith(const std::string &dir, const std::string &prefix) {
    std::vector<std::string> out;
    for (const auto &e : fs::directory_iterator(dir))
        if (e.path().filename().string().rfind(prefix, 0) == 0)
            out.push_back(e.path().filename().string());
    return out;
}

// SIGINT and SIGTERM in the middle of the work: exit 130 / 143, no report folder, no
// staging folder, no temporary file (docs/VERDICTS.md).
TEST(Cli, InterruptLeavesNothingBehind) {
    const std::string dir = test::outputDir("cli/interrupt");
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string scene = std::string(PLUMB_SOURCE_DIR) + "/scenes/default/default.json";
    // check spends seconds in the path tracer after writing raster.exr and reference.exr
    // into its staging folder: the signal lands there.
    for (int sig : {SIGINT, SIGTERM}) {
        const std::string report = dir + "/report";
        const int code = interrupted({"--quiet", "check", scene, "-o", report, "--width", "160",
                                      "--height", "100", "--spp", "100000"},
                                     sig, 4.0);
        EXPECT_EQ(code, 128 + sig) << "signal " << sig;
        EXPECT_FALSE(fs::exists(report)) << "a report folder after signal " << sig;
        EXPECT_TRUE(entriesStartingWith(dir, ".report").empty())
            << "a staging folder is left after signal " << sig;
        const std::string exr = dir + "/render.exr";
        const int rc = interrupted({"--quiet", "render", scene, "-o", exr, "--width", "160",
                                    "--height", "100", "--spp", "100000"},
                                   sig, 2.0);
        EXPECT_EQ(rc, 128 + sig);
        EXPECT_FALSE(fs::exists(exr));
        EXPECT_TRUE(entriesStartingWith(dir, ".render").empty());
    }
}

// A staging folder whose process is gone (SIGKILL) is removed by the next run writing the
// same report; one of a live process is left alone.
TEST(Cli, StaleStagingFolderIsRemovedByTheNextRun) {
    const std::string dir = test::outputDir("cli/stale");
    fs::remove_all(dir);
    fs::create_directories(dir);
    // A PID far above pid_max's default (2^22) belongs to no process.
    const std::string stale = dir + "/.report.plumb-staging-99999999";
    const std::string live = dir + "/.report.plumb-staging-1";  // init: alive
    fs::create_directories(stale + "/partial");
    fs::create_directories(live);
    const std::string scene = std::string(PLUMB_SOURCE_DIR) + "/scenes/normal_map_plane.json";
    const Result r = plumb("--quiet check " + scene + " -o " + dir +
                           "/report --width 48 --height 32 --ssaa 2 --no-path");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_FALSE(fs::exists(stale)) << "the killed run's staging folder is still there";
    EXPECT_TRUE(fs::exists(live)) << "a live process's staging folder was removed";
    EXPECT_TRUE(fs::exists(dir + "/report/index.html"));
    fs::remove_all(live);
}

// A report into a folder that already holds other files (here: the inputs) replaces its
// own files and leaves the others.
TEST(Cli, ReportIntoAnExistingFolderKeepsItsOtherFiles) {
    const std::string dir = test::outputDir("cli/existing");
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string scene = std::string(PLUMB_SOURCE_DIR) + "/scenes/normal_map_plane.json";
    const std::string small = " --width 48 --height 32 --ssaa 2";
    ASSERT_EQ(plumb("--quiet raster " + scene + " -o " + dir + "/t.exr" + small).code, 0);
    ASSERT_EQ(plumb("--quiet render " + scene + " -o " + dir +
                    "/r.exr --integrator raster-equivalent" + small)
                  .code,
              0);
    std::ofstream(dir + "/notes.txt") << "mine";
    const Result r = plumb("compare " + dir + "/t.exr " + dir + "/r.exr -o " + dir + " --quiet");
    EXPECT_EQ(r.code, 0) << r.err;
    for (const char *f : {"t.exr", "r.exr", "notes.txt", "index.html", "test.png"})
        EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
    EXPECT_TRUE(entriesStartingWith(test::outputDir("cli"), ".existing").empty());
}

// A fragment shader that writes NaN, and one whose vertex shader draws nothing, fail the
// check (exit 1) with the reason on one line; the report is written whole.
TEST(Cli, CheckFailsNanAndEmptyPrograms) {
    const std::string dir = test::outputDir("cli");
    const std::string src = PLUMB_SOURCE_DIR;
    const std::string course = src + "/examples/course/";
    auto edited = [&](const std::string &file, const std::string &from, const std::string &to,
                      const std::string &name) {
        std::ifstream in(course + file);
        std::string text((std::istreambuf_iterator<char>(in)), {});
        EXPECT_NE(text.find(from), std::string::npos) << file << " changed: update this test";
        if (text.find(from) != std::string::npos) text.replace(text.find(from), from.size(), to);
        return write(name, text);
    };
    const std::string nanFrag =
        edited("normal_mapping.frag", "FragColor = vec4(pow(result, vec3(1.0 / 2.2)), 1.0);",
               "FragColor = vec4(result, 1.0) * (0.0 / 0.0);", "nan.frag");
    const std::string offscreen = edited(
        "normal_mapping.vert", "gl_Position = projection * view * vec4(vs_out.FragPos, 1.0);",
        "gl_Position = vec4(5.0, 5.0, 0.0, 1.0);", "offscreen.vert");
    const std::string scene = src + "/scenes/normal_map_plane.json";
    const std::string common = " --width 48 --height 32 --ssaa 2 --no-path --bindings " + course +
                               "bindings.json --output-encoding gamma2.2";
    Result r = plumb("--quiet check " + scene + " -o " + dir + "/check_nan" + common + " --vert " +
                     course + "normal_mapping.vert --frag " + nanFrag);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("all.nonFinite"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::exists(dir + "/check_nan/index.html"));
    r = plumb("--quiet check " + scene + " -o " + dir + "/check_empty" + common + " --vert " +
              offscreen + " --frag " + course + "normal_mapping.frag");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("all.coverage"), std::string::npos) << r.err;
}

// The skybox program draws the environment alone: plumb check renders its reference with
// `--no-objects` and, the reference showing no geometry, judges every pixel. A correct
// skybox passes; a skybox 3% too bright (an environment intensity the program ignores) and
// a program that draws the objects over it fail.
TEST(Cli, CheckJudgesTheSkyboxOnEveryPixel) {
    const std::string dir = test::outputDir("cli");
    const std::string src = PLUMB_SOURCE_DIR;
    const std::string scene = src + "/scenes/normal_map_plane.json";
    const std::string small = " --width 64 --height 48 --ssaa 2";
    Result r = plumb("--quiet check " + scene + " --shader skybox --no-path -o " + dir +
                     "/check_skybox" + small + " --json " + dir + "/check_skybox.json");
    ASSERT_EQ(r.code, 0) << "the reference skybox should pass (see " << dir
                         << "/check_skybox/index.html): " << r.err;
    nlohmann::json j = nlohmann::json::parse(std::ifstream(dir + "/check_skybox.json"));
    EXPECT_TRUE(j["environmentOnly"].get<bool>());
    ASSERT_TRUE(j["regions"].contains("all"));
    EXPECT_EQ(j["regions"]["all"]["pixels"].get<int>(), 64 * 48)
        << "every pixel is judged for a skybox";
    bool judgesAll = false;
    for (const auto &t : j["thresholds"])
        judgesAll |= t.dump().find("all.rell1") != std::string::npos;
    EXPECT_TRUE(judgesAll) << "expected a default all.rell1 bound, got " << j["thresholds"].dump();

    // The same view with the environment 3% brighter, as the reference of the skybox image.
    nlohmann::json brighter = nlohmann::json::parse(std::ifstream(scene));
    brighter["environment"]["equirect"] = src + "/scenes/default/studio_small_03_1k.hdr";
    brighter["environment"]["intensity"] = 1.03;
    for (auto &o : brighter["objects"])
        for (const char *k : {"baseColorTexture", "normalTexture"})
            o["material"][k] = src + "/scenes/" + o["material"][k].get<std::string>();
    const std::string brighterScene = write("skybox_brighter.json", brighter.dump());
    const std::string sky = dir + "/check_skybox/raster.exr";
    r = plumb("--quiet render " + brighterScene +
              " --integrator raster-equivalent --model unlit "
              "--no-objects -o " +
              dir + "/skybox_brighter.exr" + small);
    ASSERT_EQ(r.code, 0) << r.err;
    r = plumb("--quiet compare " + sky + " " + dir + "/skybox_brighter.exr -o " + dir +
              "/skybox_brighter_report");
    EXPECT_EQ(r.code, 1) << "a skybox 3% off must fail (see " << dir
                         << "/skybox_brighter_report/index.html): " << r.err;
    EXPECT_NE(r.err.find("all."), std::string::npos) << r.err;

    // A program that draws the objects where the skybox reference has none: coverage.
    r = plumb("--quiet raster " + scene + " --shader unlit-texture -o " + dir +
              "/skybox_with_objects.exr" + small);
    ASSERT_EQ(r.code, 0) << r.err;
    r = plumb("--quiet compare " + dir + "/skybox_with_objects.exr " + dir +
              "/check_skybox/reference.exr -o " + dir + "/skybox_with_objects_report");
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("all.coverage"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace plumb
