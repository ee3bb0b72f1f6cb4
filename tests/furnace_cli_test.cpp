// plumb furnace (issue 7): the expected curves' quadrature (src/furnace/quadrature.h)
// against the independent tables of tools/albedo_quadrature.cpp and
// tools/brdf_lut_quadrature.cpp (tests/data) and closed forms; and the command end to end:
// the reference programs pass, mutated precompute shaders and a mutated surface program
// (src/diagnose/mutations.h) fail with the right curve, table and named mistake in the
// JSON, bad input exits 2 with one line and no report.
//
// The command runs at 64 x 64, GL 2 x 2, path 64 spp, a 64^2 LUT: about 6 s a run on two
// llvmpipe cores.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "diagnose/mutations.h"
#include "diagnose/precompute_findings.h"
#include "furnace/furnace.h"
#include "furnace/quadrature.h"
#include "test_util.h"

namespace plumb {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// ---- The quadrature ---------------------------------------------------------------------

// Rows of a tools/ CSV (comment lines start with '#', the header with a letter).
std::vector<std::vector<double>> readCsv(const std::string &name) {
    std::ifstream in(test::testData(name));
    EXPECT_TRUE(in) << "cannot read tests/data/" << name;
    std::vector<std::vector<double>> rows;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#' || std::isalpha(uint8_t(line[0]))) continue;
        std::vector<double> row;
        std::istringstream s(line);
        std::string cell;
        while (std::getline(s, cell, ',')) row.push_back(std::stod(cell));
        rows.push_back(row);
    }
    return rows;
}

// E(mu, r) = A + B for F = 1: tools/albedo_quadrature's tables (mu, r, E), both profiles,
// 448 rows each. The two rules share no code; measured worst difference 2.1e-8.
TEST(FurnaceQuadrature, AlbedoMatchesToolTables) {
    for (Profile p : {Profile::LearnOpenGL, Profile::Gltf}) {
        const auto rows = readCsv(std::string("albedo_") + profileName(p) + ".csv");
        ASSERT_GT(rows.size(), 400u);
        double worst = 0;
        for (const auto &r : rows) {
            const furnace::DfgIntegrals d = furnace::dfgIntegrals(p, r[0], r[1]);
            worst = std::max(worst, std::abs(d.A + d.B - r[2]));
            EXPECT_NEAR(d.A + d.B, r[2], 2e-7)
                << profileName(p) << " mu " << r[0] << " roughness " << r[1];
        }
        std::cout << "[ measured ] FurnaceQuadrature " << profileName(p)
                  << " albedo: worst |E - table| " << worst << "\n";
    }
}

// (A, B): tools/brdf_lut_quadrature's tables (i, j, NoV, r, A, B), 1156 texels each,
// NoV and roughness down to 1/1024. Measured worst 1.4e-8.
TEST(FurnaceQuadrature, DfgMatchesToolTables) {
    for (Profile p : {Profile::LearnOpenGL, Profile::Gltf}) {
        const auto rows = readCsv(std::string("brdf_lut_") + profileName(p) + ".csv");
        ASSERT_GT(rows.size(), 1000u);
        double worst = 0;
        for (const auto &r : rows) {
            const furnace::DfgIntegrals d = furnace::dfgIntegrals(p, r[2], r[3]);
            worst = std::max({worst, std::abs(d.A - r[4]), std::abs(d.B - r[5])});
            EXPECT_NEAR(d.A, r[4], 2e-7) << profileName(p) << " NoV " << r[2] << " r " << r[3];
            EXPECT_NEAR(d.B, r[5], 2e-7) << profileName(p) << " NoV " << r[2] << " r " << r[3];
        }
        std::cout << "[ measured ] FurnaceQuadrature " << profileName(p)
                  << " DFG: worst |A, B - table| " << worst << "\n";
    }
}

// Dd(1) = (1/pi) int (1 - VoH)^5 NoL dl at v = n. With c = VoH = cos(t/2): NoL = cos t =
// 2c^2 - 1, sin t dt = 4c dc, c from 1/sqrt(2) to 1, so Dd(1) = 2 int 4c (1 - c)^5
// (2c^2 - 1) dc: a polynomial of degree 8, integrated exactly by 5-point Gauss-Legendre.
// At other mu, a plain midpoint rule over (cos t, phi) with 2000^2 points.
TEST(FurnaceQuadrature, DiffuseFresnelMomentClosedForm) {
    const double x[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                         0.9061798459386640};
    const double w[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                         0.4786286704993665, 0.2369268850561891};
    const double a = 1 / std::sqrt(2.0), h = 0.5 * (1 - a);
    double exact = 0;
    for (int i = 0; i < 5; ++i) {
        const double c = a + h * (1 + x[i]);
        exact += w[i] * h * 8 * c * std::pow(1 - c, 5) * (2 * c * c - 1);
    }
    EXPECT_NEAR(furnace::diffuseFresnelMoment(1.0), exact, 1e-12) << "closed form " << exact;
    for (double mu : {0.2, 0.6}) {
        const int n = 2000;
        const double sinV = std::sqrt(1 - mu * mu);
        double sum = 0;
        for (int i = 0; i < n; ++i) {
            const double ct = (i + 0.5) / n, st = std::sqrt(1 - ct * ct);
            for (int j = 0; j < n; ++j) {
                const double phi = M_PI * (j + 0.5) / n;
                const double VoH = std::sqrt(0.5 * (1 + sinV * st * std::cos(phi) + mu * ct));
                sum += std::pow(1 - VoH, 5) * ct;
            }
        }
        const double brute = sum * (1.0 / n) * (M_PI / n) * 2 / M_PI;
        EXPECT_NEAR(furnace::diffuseFresnelMoment(mu), brute, 1e-7) << "mu " << mu;
    }
}

// The tabulated curves read back within 2e-6 of direct evaluation over the judged range
// (mu >= kMinMu);
// the F0 = 1 metal's split sum is exact in a white environment (both are A + B) and the
// Lambertian is 1 on both sides.
TEST(FurnaceQuadrature, CurvesInterpolateAndMetalSplitSumIsExact) {
    const std::vector<furnace::FurnaceMaterial> materials = furnace::furnaceMaterials();
    for (Profile p : {Profile::LearnOpenGL, Profile::Gltf}) {
        const auto curves = furnace::expectedCurves(p, materials);
        ASSERT_EQ(curves.size(), materials.size());
        for (size_t k = 0; k < materials.size(); ++k) {
            const furnace::FurnaceMaterial &m = materials[k];
            for (double mu = furnace::kMinMu; mu <= 1.0; mu += 0.0731) {
                const furnace::DfgIntegrals d = furnace::dfgIntegrals(p, mu, m.roughness);
                const double Dd = furnace::diffuseFresnelMoment(mu);
                EXPECT_NEAR(curves[k].exact(mu), furnace::exactAlbedo(p, m, d, Dd), 2e-6)
                    << profileName(p) << " " << m.name << " mu " << mu;
                EXPECT_NEAR(curves[k].splitSum(mu), furnace::splitSumValue(p, m, d, mu), 2e-6)
                    << profileName(p) << " " << m.name << " mu " << mu;
                if (m.metallic == 1) {
                    EXPECT_NEAR(curves[k].splitSum(mu), curves[k].exact(mu), 1e-12) << m.name;
                }
                if (m.specularFactor == 0) {
                    EXPECT_NEAR(curves[k].exact(mu), 1.0, 1e-12);
                    EXPECT_NEAR(curves[k].splitSum(mu), 1.0, 1e-12);
                }
            }
        }
    }
}

// ---- The precompute findings (CPU only) -------------------------------------------------

// The prefilter-weighting-wrong table (PrefilterWeighting::Unweighted) against its closed
// form for L = 1 + 0.5 d.y: a zonal kernel w(mu) about r averages l to m1 r, so the texel is
// 1 + 0.5 r.y m1 with m1 = int_0^1 D(mu) mu dmu / int_0^1 D(mu) dmu (NoH^2 = (1 + mu) / 2,
// D_GGX; the reference's weight D mu gives int D mu^2 / int D mu instead). Midpoint rule
// in mu with 200000 points.
TEST(PrecomputeFindings, UnweightedPrefilterMatchesClosedForm) {
    const int n = 32;
    std::array<Image, 6> faces;
    for (int f = 0; f < 6; ++f) {
        faces[f] = Image(n, n, 3);
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const glm::vec3 d = glm::normalize(cubeTexelDirection(f, x, y, n));
                for (int c = 0; c < 3; ++c) faces[f].at(x, y)[c] = 1 + 0.5f * d.y;
            }
    }
    const Cubemap env(std::move(faces));
    const Cubemap wrong = computePrefilterMap(env, n, 3, true, PrefilterWeighting::Unweighted);
    const Cubemap right = computePrefilterMap(env, n, 3, true);
    ASSERT_EQ(wrong.levels(), 3);
    for (int level : {1, 2}) {
        const double r = level / 2.0, a2 = std::pow(r * r, 2);
        double m0 = 0, m1 = 0, m2 = 0;
        const int N = 200000;
        for (int i = 0; i < N; ++i) {
            const double mu = (i + 0.5) / N, q = ((1 + mu) * a2 + 1 - mu) / 2;
            const double D = a2 / (M_PI * q * q);
            m0 += D, m1 += D * mu, m2 += D * mu * mu;
        }
        double worstWrong = 0, worstRight = 0;
        const int size = wrong.levelSize(level);
        for (int f = 0; f < 6; ++f)
            for (int y = 0; y < size; ++y)
                for (int x = 0; x < size; ++x) {
                    const glm::vec3 d = glm::normalize(cubeTexelDirection(f, x, y, size));
                    worstWrong = std::max(worstWrong, std::abs(wrong.texel(f, level, x, y).x -
                                                               (1 + 0.5 * d.y * m1 / m0)));
                    worstRight = std::max(worstRight, std::abs(right.texel(f, level, x, y).x -
                                                               (1 + 0.5 * d.y * m2 / m1)));
                }
        std::cout << "[ measured ] roughness " << r << ": unweighted max error " << worstWrong
                  << ", NoL-weighted " << worstRight << "; the two differ by up to "
                  << 0.5 * std::abs(m1 / m0 - m2 / m1) << "\n";
        // Both within the 32^2 cube's bilinear discretisation of L (measured 2e-4 for
        // either), far below the 0.03 to 0.08 the weighting makes.
        EXPECT_LT(worstWrong, 1e-3) << "roughness " << r;
        EXPECT_LT(worstRight, 1e-3) << "roughness " << r;
        EXPECT_GT(0.5 * std::abs(m1 / m0 - m2 / m1), 20 * worstWrong) << "roughness " << r;
    }
}

// Synthetic user tables (CPU, no GPU): each table mistake is named first for its table,
// with errorAfter ~0; a correct table gives no finding.
TEST(PrecomputeFindings, NamesEachTableMistake) {
    Environment white;
    white.kind = Environment::Kind::Constant;
    IblOptions io;
    io.useCache = false;
    io.brdfLutSize = 32;
    const IblTables reference = buildIblTables(white, Profile::LearnOpenGL, io);
    struct Case {
        std::string id;
        IblTables user;
    };
    std::vector<Case> cases(3, {"", reference});
    cases[0].id = "irradiance-missing-inv-pi";
    for (int f = 0; f < 6; ++f)
        for (float &v : cases[0].user.irradiance.face(f, 0).pixels) v *= float(M_PI);
    cases[1].id = "lut-uses-k-direct";
    cases[1].user.brdfLut = computeBrdfLut(Profile::LearnOpenGL, 32, true, LutSmith::KDirect);
    cases[2].id = "lut-axes-swapped";
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x)
            for (int c = 0; c < 2; ++c)
                cases[2].user.brdfLut.at(x, y)[c] = reference.brdfLut.at(y, x)[c];
    for (const Case &c : cases) {
        const std::vector<TableCheck> checks = checkIblTables(c.user, reference);
        const std::vector<Finding> f = explainPrecomputeTables(c.user, reference, checks, white);
        ASSERT_FALSE(f.empty()) << c.id;
        EXPECT_EQ(f[0].id, c.id);
        EXPECT_LT(f[0].errorAfter, 1e-6) << c.id;
        EXPECT_GT(f[0].errorBefore, 1e-2) << c.id;
        EXPECT_EQ(f[0].stage, "precomputation");
    }
    EXPECT_TRUE(
        explainPrecomputeTables(reference, reference, checkIblTables(reference, reference), white)
            .empty());
}

// ---- The command ------------------------------------------------------------------------

struct FurnaceRun {
    int code = -1;
    std::string out, err;
    json report;
};

std::string slurp(const std::string &p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// `plumb furnace` at the test size into test-output/furnace_cli/<name>/, with extra args.
FurnaceRun furnace(const std::string &name, const std::string &args) {
    const std::string dir = test::outputDir("furnace_cli") + "/" + name;
    fs::remove_all(dir);
    const std::string capture = test::outputDir("furnace_cli") + "/" + name;
    const std::string cmd = std::string(PLUMB_EXE) +
                            " furnace --quiet --size 64 --ssaa 2 --spp 64 "
                            "--lut-size 64 -o " +
                            dir + " --json " + dir + "/furnace.json " + args + " >" + capture +
                            ".stdout 2>" + capture + ".stderr";
    const int status = std::system(cmd.c_str());
    FurnaceRun r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = slurp(capture + ".stdout");
    r.err = slurp(capture + ".stderr");
    if (fs::exists(dir + "/furnace.json")) r.report = json::parse(slurp(dir + "/furnace.json"));
    return r;
}

// The curve of `renderer` for `material` in the JSON (null when absent).
const json *curveOf(const json &report, const std::string &material, const std::string &renderer) {
    for (const json &m : report["materials"])
        if (m["name"] == material)
            for (const json &c : m["curves"])
                if (c["renderer"] == renderer) return &c;
    return nullptr;
}

bool tableFailed(const json &report, const std::string &program, const std::string &table) {
    for (const json &f : report["failed"])
        if (f["kind"] == "table" && f["program"] == program && f["table"] == table) return true;
    return false;
}

// Where the mutation's planted shaders go.
PlantedProgram plant(const std::string &id, bool precompute) {
    const Mutation *m = findMutation(id, precompute);
    EXPECT_TRUE(m) << "no mutation " << id;
    if (!m) return {};
    return plantMutation(
        *m, test::outputDir("furnace_cli") + "/planted_" + id + (precompute ? "_precompute" : ""));
}

TEST(FurnaceCli, ReferenceProgramsPass) {
    const FurnaceRun r = furnace("reference", "");
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    ASSERT_TRUE(r.report.is_object()) << "no JSON";
    EXPECT_TRUE(r.report["pass"].get<bool>());
    EXPECT_TRUE(r.report["failed"].empty()) << r.report["failed"].dump();
    int curves = 0;
    for (const json &m : r.report["materials"])
        for (const json &c : m["curves"]) {
            EXPECT_TRUE(c["pass"].get<bool>())
                << m["name"] << " " << c["renderer"] << ": " << c.dump();
            EXPECT_GT(c["pixels"].get<int>(), 1000) << m["name"] << " " << c["renderer"];
            ++curves;
        }
    EXPECT_EQ(curves, 14);  // 7 materials x (path, reference)
    ASSERT_EQ(r.report["tables"].size(), 3u);
    for (const json &t : r.report["tables"]) EXPECT_TRUE(t["pass"].get<bool>()) << t.dump();
    const std::string dir = test::outputDir("furnace_cli") + "/reference";
    for (const char *f : {"index.html", "plot_metal-r0.25.svg", "plot_lambert.svg",
                          "path_lambert.png", "reference_dielectric-r0.50.png"})
        EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
    const std::string svg = slurp(dir + "/plot_metal-r0.50.svg");
    EXPECT_NE(svg.find("<svg"), std::string::npos);
    EXPECT_NE(svg.find("mu = n.v"), std::string::npos) << "axis label";
    EXPECT_NE(svg.find("exact E(mu)"), std::string::npos) << "legend";
}

// The --irradiance shader without its 1/pi: the white environment's irradiance is pi, so
// the Lambertian and the dielectric (diffuse lobes) fail on the user side and the metals
// (no diffuse lobe) pass; the irradiance table fails and the mistake is named.
TEST(FurnaceCli, IrradianceMissingInvPiIsNamed) {
    const PlantedProgram p = plant("irradiance-missing-inv-pi", true);
    const FurnaceRun r = furnace("irradiance_missing_inv_pi", "--irradiance " + p.irradiance);
    ASSERT_EQ(r.code, 1) << r.out << r.err;
    EXPECT_TRUE(tableFailed(r.report, "user", "irradiance")) << r.report["failed"].dump();
    ASSERT_FALSE(r.report["findings"].empty());
    EXPECT_EQ(r.report["findings"][0]["id"], "irradiance-missing-inv-pi");
    for (const char *m : {"lambert", "dielectric-r0.50"}) {
        const json *c = curveOf(r.report, m, "user");
        ASSERT_TRUE(c) << m;
        EXPECT_FALSE((*c)["pass"].get<bool>()) << m;
        EXPECT_NE((*c)["causes"].dump().find("irradiance-missing-inv-pi"), std::string::npos)
            << m << ": " << c->dump();
    }
    const json *lambert = curveOf(r.report, "lambert", "user");
    ASSERT_FALSE((*lambert)["bins"].empty());
    EXPECT_NEAR((*lambert)["bins"][0]["value"].get<double>(), M_PI, 0.01) << "pi x 1";
    for (const char *m : {"metal-r0.25", "metal-r1.00"})
        EXPECT_TRUE((*curveOf(r.report, m, "user"))["pass"].get<bool>()) << m;
    EXPECT_TRUE((*curveOf(r.report, "lambert", "reference"))["pass"].get<bool>());
}

// The --brdf-lut shader with the punctual k: the LUT fails, and every metal's split-sum
// curve on the user side (A + B is the metal's whole value), the mirror's too: its LUT row
// (roughness 0.5 / 64) gets k = (r + 1)^2 / 8 ~ 1/8, not ~0.
TEST(FurnaceCli, LutUsesKDirectIsNamed) {
    const PlantedProgram p = plant("lut-uses-k-direct", true);
    const FurnaceRun r = furnace("lut_uses_k_direct", "--brdf-lut " + p.brdfLut);
    ASSERT_EQ(r.code, 1) << r.out << r.err;
    EXPECT_TRUE(tableFailed(r.report, "user", "brdfLUT")) << r.report["failed"].dump();
    ASSERT_FALSE(r.report["findings"].empty());
    EXPECT_EQ(r.report["findings"][0]["id"], "lut-uses-k-direct") << r.report["findings"].dump();
    for (const char *m :
         {"metal-r0.00", "metal-r0.25", "metal-r0.50", "metal-r0.75", "metal-r1.00"}) {
        const json *c = curveOf(r.report, m, "user");
        ASSERT_TRUE(c) << m;
        EXPECT_FALSE((*c)["pass"].get<bool>()) << m;
        EXPECT_NE((*c)["causes"].dump().find("lut-uses-k-direct"), std::string::npos) << m;
    }
    EXPECT_TRUE((*curveOf(r.report, "lambert", "user"))["pass"].get<bool>());
    EXPECT_TRUE((*curveOf(r.report, "metal-r0.50", "reference"))["pass"].get<bool>());
}

// The --brdf-lut shader writing the table transposed.
TEST(FurnaceCli, LutAxesSwappedIsNamed) {
    const PlantedProgram p = plant("lut-axes-swapped", true);
    const FurnaceRun r = furnace("lut_axes_swapped", "--brdf-lut " + p.brdfLut);
    ASSERT_EQ(r.code, 1) << r.out << r.err;
    EXPECT_TRUE(tableFailed(r.report, "user", "brdfLUT")) << r.report["failed"].dump();
    ASSERT_FALSE(r.report["findings"].empty());
    EXPECT_EQ(r.report["findings"][0]["id"], "lut-axes-swapped") << r.report["findings"].dump();
    for (const char *m : {"metal-r0.25", "metal-r0.50"}) {
        const json *c = curveOf(r.report, m, "user");
        ASSERT_TRUE(c) << m;
        EXPECT_FALSE((*c)["pass"].get<bool>()) << m;
    }
}

// A surface program that divides the irradiance by pi once more: the Lambertian (which
// it can draw: it reads specularFactor) is 1/pi on the user side; no table is involved.
TEST(FurnaceCli, SurfaceMutationFailsItsCurve) {
    const PlantedProgram p = plant("irradiance-extra-inv-pi", false);
    ASSERT_FALSE(p.frag.empty());
    const FurnaceRun r =
        furnace("surface_irradiance_extra_inv_pi", "--vert " + p.vert + " --frag " + p.frag);
    ASSERT_EQ(r.code, 1) << r.out << r.err;
    const json *lambert = curveOf(r.report, "lambert", "user");
    ASSERT_TRUE(lambert);
    EXPECT_TRUE((*lambert)["judged"].get<bool>());
    EXPECT_FALSE((*lambert)["pass"].get<bool>());
    ASSERT_FALSE((*lambert)["bins"].empty());
    EXPECT_NEAR((*lambert)["bins"][0]["value"].get<double>(), 1 / M_PI, 0.01);
    EXPECT_TRUE((*curveOf(r.report, "metal-r0.50", "user"))["pass"].get<bool>());
    EXPECT_TRUE((*curveOf(r.report, "lambert", "reference"))["pass"].get<bool>());
    EXPECT_EQ(r.report["tables"].size(), 3u) << "the reference precompute only";
}

// Bad input: exit 2, an error line naming the file, no report folder.
TEST(FurnaceCli, BadInputGivesOneLineAndNoReport) {
    const std::string dir = test::outputDir("furnace_cli");
    const std::string bad = dir + "/broken_irradiance.frag";
    std::ofstream(bad) << "#version 410 core\nout vec4 FragColor;\nvoid main() { FragColor = "
                          "vec4(undefinedThing, 1.0); }\n";
    struct Case {
        std::string name, args, needle;
    };
    const std::vector<Case> cases = {
        {"compile_error", "--irradiance " + bad, "broken_irradiance.frag"},
        {"missing_shader", "--brdf-lut " + dir + "/no_such_file.frag", "no_such_file.frag"},
    };
    for (const Case &c : cases) {
        const FurnaceRun r = furnace("bad_" + c.name, c.args);
        EXPECT_EQ(r.code, 2) << c.name << ": " << r.out << r.err;
        EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.name << ": " << r.err;
        // The first line names the file (a compile error adds the compiler's lines).
        EXPECT_EQ(r.err.rfind("plumb: error: ", 0), 0u) << r.err;
        EXPECT_NE(r.err.substr(0, r.err.find('\n')).find(c.needle), std::string::npos) << r.err;
        if (c.name != "compile_error") {
            EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        }
        EXPECT_FALSE(fs::exists(dir + "/bad_" + c.name)) << c.name << " left a report folder";
    }
    // A report folder that is a file.
    const std::string file = dir + "/a_file";
    std::ofstream(file) << "x";
    const std::string cmd =
        std::string(PLUMB_EXE) + " furnace -q -o " + file + " 2>" + dir + "/a_file.stderr";
    const int status = std::system(cmd.c_str());
    EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2);
    const std::string err = slurp(dir + "/a_file.stderr");
    EXPECT_NE(err.find("not a folder"), std::string::npos) << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
}

}  // namespace
}  // namespace plumb
