// Colour encodings, EXR layers and OpenColorIO previews (src/image).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "core/error.h"
#include "core/input_file.h"
#include "core/memory_budget.h"
#include "image/color.h"
#include "image/image_io.h"
#include "image/preview.h"
#include "test_util.h"

namespace fs = std::filesystem;

namespace plumb {
namespace {

// Files in `dir` other than the ones a test meant to leave (temporaries of atomic writes
// are ".<stem>.tmp-<pid><ext>").
std::vector<std::string> tempFilesIn(const std::string &dir) {
    std::vector<std::string> found;
    for (const auto &e : fs::directory_iterator(dir))
        if (e.path().filename().string().find(".tmp-") != std::string::npos)
            found.push_back(e.path().string());
    return found;
}

std::string freshDir(const std::string &name) {
    const std::string dir = test::outputDir(name);
    for (const auto &e : fs::directory_iterator(dir)) fs::remove_all(e.path());
    return dir;
}

// IEC 61966-2-1 values, evaluated in double from the standard's formulas
// (c <= 0.04045: c / 12.92, else ((c + 0.055) / 1.055)^2.4; its inverse with the break
// at 0.0031308), not through plumb.
TEST(Image, SrgbKnownValues) {
    struct Pair {
        float encoded;
        double linear;
    };
    const Pair decode[] = {
        {0.f, 0.0},
        {1.f / 255, 0.0003035269835488375},  // linear branch: (1/255) / 12.92
        {0.04045f, 0.0031308049535603713},   // the break, linear branch
        {0.2f, 0.033104766570885055},
        {64.f / 255, 0.05126945837404324},
        {0.5f, 0.21404114048223255},
        {128.f / 255, 0.21586050011389926},
        {0.9f, 0.7874122893956174},
        {1.f, 1.0},
    };
    for (const Pair &p : decode)
        EXPECT_NEAR(srgbToLinear(p.encoded), p.linear, 1e-6 * std::max(p.linear, 1e-3))
            << "srgbToLinear(" << p.encoded << ")";
    const Pair encode[] = {
        {0.f, 0.0},
        {0.012920000000000001f, 0.001},  // linear branch: 12.92 x 0.001
        {0.040449936f, 0.0031308},       // the break, linear branch
        {0.09985282273412832f, 0.01},
        {0.46135612950044164f, 0.18},
        {0.7353569830524495f, 0.5},
        {1.f, 1.0},
    };
    for (const Pair &p : encode)
        EXPECT_NEAR(linearToSrgb(float(p.linear)), p.encoded, 1e-6f)
            << "linearToSrgb(" << p.linear << ")";
    // The two branches meet at the break (continuity to 3e-9 in the standard's constants).
    EXPECT_NEAR(srgbToLinear(0.04045f), std::pow((0.04045 + 0.055) / 1.055, 2.4), 1e-8);
    EXPECT_NEAR(srgbToLinear(0.04046f), std::pow((0.04046 + 0.055) / 1.055, 2.4), 1e-9);
    EXPECT_NEAR(linearToSrgb(0.0031309f), 1.055 * std::pow(0.0031309, 1 / 2.4) - 0.055, 1e-7);
}

TEST(Image, SrgbRoundTrip) {
    for (int i = 0; i <= 1000; ++i) {
        const float c = i / 1000.f;
        EXPECT_NEAR(linearToSrgb(srgbToLinear(c)), c, 2e-6f) << "c " << c;
        EXPECT_NEAR(srgbToLinear(linearToSrgb(c)), c, 2e-6f) << "l " << c;
    }
    // decodeSrgb decodes colour, keeps alpha (glTF: alpha is linear).
    Image rgba(1, 1, 4);
    rgba.pixels = {0.5f, 0.25f, 1.f, 0.5f};
    const Image lin = decodeSrgb(rgba);
    EXPECT_FLOAT_EQ(lin.pixels[0], srgbToLinear(0.5f));
    EXPECT_FLOAT_EQ(lin.pixels[1], srgbToLinear(0.25f));
    EXPECT_FLOAT_EQ(lin.pixels[2], 1.f);
    EXPECT_FLOAT_EQ(lin.pixels[3], 0.5f);
    // decodeSrgb is srgbToLinear bit for bit, also on its 8-bit fast path (OIIO's k x
    // (1/255), and k / 255, which can differ from it by one ulp).
    Image ramp(256, 2, 1);
    for (int k = 0; k < 256; ++k) {
        ramp.pixels[k] = float(k) * (1.f / 255.f);
        ramp.pixels[256 + k] = float(k) / 255.f;
    }
    const Image decoded = decodeSrgb(ramp);
    for (size_t i = 0; i < ramp.pixels.size(); ++i)
        ASSERT_EQ(decoded.pixels[i], srgbToLinear(ramp.pixels[i])) << "value " << ramp.pixels[i];
}

// Layers with dotted names (docs/CONVENTIONS.md "Layers both renderers write") and metadata
// survive a write and a read.
TEST(Image, ExrLayersRoundTrip) {
    const std::string dir = freshDir("image_exr_roundtrip");
    const std::string path = dir + "/layers.exr";
    const int w = 5, h = 3;
    auto ramp = [&](int c, float scale) {
        Image img(w, h, c);
        for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = scale * float(i) - 1.5f;
        return img;
    };
    std::vector<ExrLayer> layers = {
        {"", {"R", "G", "B", "A"}, ramp(4, 0.5f)},   {"N", {"X", "Y", "Z"}, ramp(3, 0.25f)},
        {"uv", {"U", "V"}, ramp(2, 0.125f)},         {"brdf.D", {"Y"}, ramp(1, 3.f)},
        {"brdf.F", {"R", "G", "B"}, ramp(3, 0.01f)}, {"T", {"X", "Y", "Z", "W"}, ramp(4, -0.3f)},
    };
    layers[3].image.pixels[2] = std::numeric_limits<float>::infinity();  // depth-like +inf
    const std::map<std::string, std::string> meta = {
        {"integrator", "path"}, {"spp", "64"}, {"scene", "scenes/default/default.json"}};
    writeExr(path, layers, meta);
    ASSERT_TRUE(fs::exists(path));
    EXPECT_TRUE(tempFilesIn(dir).empty());

    std::map<std::string, std::string> metaBack;
    const std::vector<ExrLayer> back = readExrLayers(path, &metaBack);
    ASSERT_EQ(back.size(), layers.size());
    EXPECT_EQ(back[0].name, "") << "beauty first";
    EXPECT_EQ(back[0].channels, (std::vector<std::string>{"R", "G", "B", "A"}));
    for (const ExrLayer &want : layers) {
        auto it = std::find_if(back.begin(), back.end(),
                               [&](const ExrLayer &l) { return l.name == want.name; });
        ASSERT_NE(it, back.end()) << "layer \"" << want.name << "\" missing";
        ASSERT_EQ(it->channels.size(), want.channels.size()) << "layer " << want.name;
        ASSERT_EQ(it->image.width, w);
        ASSERT_EQ(it->image.height, h);
        for (size_t k = 0; k < want.channels.size(); ++k) {
            auto ck = std::find(it->channels.begin(), it->channels.end(), want.channels[k]);
            ASSERT_NE(ck, it->channels.end()) << want.name << "." << want.channels[k] << " missing";
            const size_t kb = ck - it->channels.begin();
            for (int p = 0; p < w * h; ++p)
                ASSERT_EQ(it->image.pixels[p * it->image.channels + kb],
                          want.image.pixels[p * want.image.channels + k])
                    << want.name << "." << want.channels[k] << " pixel " << p;
        }
        // Within a layer the channels come back in the order they were written.
        EXPECT_EQ(it->channels, want.channels) << "layer " << want.name;
    }
    for (const auto &[key, value] : meta) EXPECT_EQ(metaBack[key], value) << "metadata " << key;
}

TEST(Image, ExrWriteFailsCleanly) {
    const std::vector<ExrLayer> layers = {{"", {"R", "G", "B"}, Image(2, 2, 3, 1.f)}};
    const std::string dir = freshDir("image_exr_fail");

    // A folder that does not exist.
    const std::string missing = dir + "/no/such/folder/out.exr";
    try {
        writeExr(missing, layers);
        ADD_FAILURE() << "writeExr into a missing folder did not throw";
    } catch (const InputError &e) {
        EXPECT_EQ(e.file(), missing);
        EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(missing));

    // A path that is a folder.
    const std::string folder = dir + "/taken.exr";
    fs::create_directories(folder);
    EXPECT_THROW(writeExr(folder, layers), InputError);
    EXPECT_TRUE(fs::is_directory(folder));

    // A read-only folder (root may write anyway: then only the other cases are checked).
    const std::string ro = dir + "/readonly";
    fs::create_directories(ro);
    chmod(ro.c_str(), 0555);
    if (access(ro.c_str(), W_OK) != 0) {
        const std::string target = ro + "/out.exr";
        try {
            writeExr(target, layers);
            ADD_FAILURE() << "writeExr into a read-only folder did not throw";
        } catch (const InputError &e) {
            EXPECT_NE(std::string(e.what()).find(target), std::string::npos) << e.what();
        }
        EXPECT_TRUE(fs::is_empty(ro));
    }
    chmod(ro.c_str(), 0755);

    // A writer that fails half way leaves neither the file nor its temporary.
    const std::string target = dir + "/half.exr";
    EXPECT_THROW(writeAtomically(target,
                                 [](const std::string &tmp) {
                                     FILE *f = std::fopen(tmp.c_str(), "wb");
                                     ASSERT_NE(f, nullptr);
                                     std::fputs("partial", f);
                                     std::fclose(f);
                                     throw InputError(tmp, "simulated failure");
                                 }),
                 InputError);
    EXPECT_FALSE(fs::exists(target));
    EXPECT_TRUE(tempFilesIn(dir).empty()) << "a temporary file was left in " << dir;
}

// ---- Previews through the bundled OpenColorIO config ------------------------------------

class Preview : public ::testing::Test {
  protected:
    void SetUp() override { setenv("OCIO", PLUMB_SOURCE_DIR "/src/image/ocio/config.ocio", 1); }
    void TearDown() override { unsetenv("OCIO"); }

    static Image grey(const std::vector<float> &values) {
        Image img(int(values.size()), 1, 3);
        for (size_t i = 0; i < values.size(); ++i)
            for (int k = 0; k < 3; ++k) img.pixels[i * 3 + k] = values[i];
        return img;
    }
};

TEST_F(Preview, ConfigPathPrecedence) {
    unsetenv("OCIO");
    unsetenv("PLUMB_DATA_DIR");
    EXPECT_EQ(ocioConfigPath(), PLUMB_SOURCE_DIR "/src/image/ocio/config.ocio");
    setenv("PLUMB_DATA_DIR", "/opt/plumb/share", 1);
    EXPECT_EQ(ocioConfigPath(), "/opt/plumb/share/ocio/config.ocio");
    setenv("OCIO", "/studio/config.ocio", 1);
    EXPECT_EQ(ocioConfigPath(), "/studio/config.ocio");
    unsetenv("PLUMB_DATA_DIR");
    // A config that is not there is an input error naming it.
    try {
        previewViews();
        ADD_FAILURE() << "a missing OCIO config did not throw";
    } catch (const InputError &e) {
        EXPECT_EQ(e.file(), "/studio/config.ocio") << e.what();
    }
}

TEST_F(Preview, ViewsOfBundledConfig) {
    EXPECT_EQ(previewViews(), (std::vector<std::string>{"Standard", "Filmic", "Raw"}));
}

// Standard is the sRGB transfer function: 0.5 -> 0.7353569830524495 (1.055 x 0.5^(1/2.4)
// - 0.055, evaluated in double), 0.001 -> 0.01292 (linear branch), 0.18 -> 0.4613561.
TEST_F(Preview, StandardIsSrgb) {
    const Image out = makePreview(grey({0.5f, 0.001f, 0.18f, 0.f, 1.f, 4.f}));
    ASSERT_EQ(out.channels, 3);
    const double want[] = {0.7353569830524495, 0.01292, 0.46135612950044164, 0, 1, 1};
    for (int i = 0; i < 6; ++i)
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(out.pixels[i * 3 + k], want[i], 1.0 / 255) << "pixel " << i;
    EXPECT_NEAR(out.pixels[0], 0.7353569830524495, 1e-4) << "exact sRGB, not a gamma";
    // Exposure is in stops, applied in linear: 0.25 at +1 stop is 0.5.
    PreviewOptions plusOne;
    plusOne.exposure = 1.f;
    EXPECT_NEAR(makePreview(grey({0.25f}), plusOne).pixels[0], 0.7353569830524495, 1e-4);
}

TEST_F(Preview, RawPassesThrough) {
    PreviewOptions raw;
    raw.view = "Raw";
    Image rgba(2, 1, 4);
    rgba.pixels = {0.1f, 0.5f, 0.9f, 0.3f, 0.f, 0.25f, 1.f, 1.f};
    const Image out = makePreview(rgba, raw);
    ASSERT_EQ(out.channels, 3) << "alpha is dropped";
    const float want[] = {0.1f, 0.5f, 0.9f, 0.f, 0.25f, 1.f};
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(out.pixels[i], want[i], 1e-6f) << "value " << i;
}

TEST_F(Preview, FilmicIsMonotonicAndBelowOne) {
    PreviewOptions filmic;
    filmic.view = "Filmic";
    std::vector<float> ramp = {0.f};
    for (float stops = -12; stops <= 14; stops += 0.125f) ramp.push_back(0.18f * std::exp2(stops));
    const Image out = makePreview(grey(ramp), filmic);
    EXPECT_LT(out.pixels[0], 1e-3f) << "Filmic maps 0 to " << out.pixels[0];
    for (size_t i = 1; i < ramp.size(); ++i)
        EXPECT_GT(out.pixels[i * 3], out.pixels[(i - 1) * 3])
            << "not increasing between " << ramp[i - 1] << " and " << ramp[i];
    EXPECT_LT(out.pixels[(ramp.size() - 1) * 3], 1.f) << "0.18 x 2^14 reaches 1";
    // Middle grey stays (about) where Standard puts it, and highlights roll off.
    const Image mid = makePreview(grey({0.18f, 4.f, 1e6f}), filmic);
    EXPECT_NEAR(mid.pixels[0], 0.4613561f, 0.01f) << "Filmic middle grey";
    EXPECT_LT(mid.pixels[3], 1.f);
    EXPECT_GT(mid.pixels[3], 0.9f);
    EXPECT_LT(mid.pixels[6], 1.f);
}

TEST_F(Preview, UnknownViewThrows) {
    PreviewOptions bad;
    bad.view = "ACES";
    try {
        makePreview(grey({0.5f}), bad);
        ADD_FAILURE() << "unknown view did not throw";
    } catch (const InputError &e) {
        const std::string what = e.what();
        EXPECT_EQ(e.file(), ocioConfigPath());
        for (const char *s : {"ACES", "Standard", "Filmic", "Raw"})
            EXPECT_NE(what.find(s), std::string::npos) << "\"" << s << "\" missing in: " << what;
    }
}

TEST_F(Preview, WritesPng) {
    const std::string dir = freshDir("image_preview");
    const std::string path = dir + "/preview.png";
    writePreview(path, grey({0.f, 0.5f, 1.f}));
    const Image back = readImage(path);
    ASSERT_EQ(back.width, 3);
    EXPECT_NEAR(back.at(1, 0)[0], 0.7353569830524495, 0.5 / 255 + 1e-6);
    EXPECT_TRUE(tempFilesIn(dir).empty());
}

// ---- Inputs checked before work (docs/VERDICTS.md "Verdicts fail closed") --------------------

// A PNG whose IHDR claims `w` x `h` RGBA pixels, with a few bytes of data (PNG, ISO/IEC
// 15948 sections 5.3 and 11.2.2): the header alone is valid.
std::string claimingPng(uint32_t w, uint32_t h) {
    auto be32 = [](uint32_t v) {
        return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)};
    };
    auto chunk = [&](const std::string &type, const std::string &data) {
        // CRC-32 (ISO 3309) of type and data, bitwise.
        uint32_t crc = 0xFFFFFFFFu;
        for (unsigned char c : type + data) {
            crc ^= c;
            for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
        }
        return be32(uint32_t(data.size())) + type + data + be32(crc ^ 0xFFFFFFFFu);
    };
    const std::string ihdr = be32(w) + be32(h) + std::string{8, 6, 0, 0, 0};
    return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) +
           chunk("IDAT", std::string("\x78\x01\x03\x00\x00\x00\x00\x01", 8)) + chunk("IEND", "");
}

std::string writeBytes(const std::string &path, const std::string &bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
}

// Restores the default budget when a test that set one ends.
struct BudgetReset {
    ~BudgetReset() { setMemoryBudget(0); }
};

TEST(MemoryBudget, ParsesSizes) {
    EXPECT_EQ(parseByteSize("512M"), uint64_t(512) << 20);
    EXPECT_EQ(parseByteSize("8G"), uint64_t(8) << 30);
    EXPECT_EQ(parseByteSize("8GiB"), uint64_t(8) << 30);
    EXPECT_EQ(parseByteSize("64kb"), uint64_t(64) << 10);
    EXPECT_EQ(parseByteSize("1.5G"), uint64_t(3) << 29);
    EXPECT_EQ(parseByteSize("1T"), uint64_t(1) << 40);
    EXPECT_EQ(parseByteSize("1048576"), uint64_t(1) << 20);
    for (const char *bad : {"", "G", "0", "0M", "-1G", "8Q", "1..5G", "8 G", "99999999999T"})
        EXPECT_FALSE(parseByteSize(bad)) << "\"" << bad << "\" should not parse";
}

TEST(MemoryBudget, DefaultIsHalfThePhysicalMemory) {
    const uint64_t phys = uint64_t(sysconf(_SC_PHYS_PAGES)) * uint64_t(sysconf(_SC_PAGESIZE));
    EXPECT_EQ(memoryBudget(), phys / 2);
    BudgetReset reset;
    setMemoryBudget(uint64_t(1) << 20);
    EXPECT_EQ(memoryBudget(), uint64_t(1) << 20);
    EXPECT_EQ(overMemoryBudget(uint64_t(1) << 20), "");
    EXPECT_NE(overMemoryBudget((uint64_t(1) << 20) + 1).find("over the memory budget of 1.0 MiB"),
              std::string::npos);
    EXPECT_EQ(saturatingProduct({uint64_t(1) << 40, uint64_t(1) << 40}), UINT64_MAX);
    EXPECT_EQ(formatBytes(900), "900 bytes");
    EXPECT_EQ(formatBytes(uint64_t(64) << 30), "64 GiB");
}

// A 100-byte PNG that claims 65535 x 65535 RGBA pixels: refused from its header, before
// any decode (64 GiB), naming the file, its size and the budget.
TEST(MemoryBudget, DecompressionBombIsRefusedFromTheHeader) {
    const std::string dir = freshDir("image_bomb");
    const std::string bomb = writeBytes(dir + "/bomb.png", claimingPng(65535, 65535));
    EXPECT_LT(fs::file_size(bomb), 120u);
    BudgetReset reset;
    setMemoryBudget(uint64_t(8) << 30);
    try {
        readImage(bomb);
        ADD_FAILURE() << "a 65535x65535 PNG was read";
    } catch (const InputError &e) {
        EXPECT_EQ(e.file(), bomb);
        const std::string m = e.message();
        EXPECT_NE(m.find("65535x65535 x 4 channels"), std::string::npos) << m;
        EXPECT_NE(m.find("needs 64 GiB"), std::string::npos) << m;
        EXPECT_NE(m.find("memory budget of 8.0 GiB"), std::string::npos) << m;
    }
    // The same bytes embedded (a .glb image) are held to the same budget.
    const std::string bytes = claimingPng(65535, 65535);
    EXPECT_THROW(readImageFromMemory(bytes.data(), bytes.size(), "model.glb#image 0"), InputError);
    // A small image under a small budget: the budget is what decides.
    const std::string small = dir + "/small.png";
    writeImage8(small, Image(64, 64, 3, 0.5f));
    EXPECT_NO_THROW(readImage(small));
    setMemoryBudget(1024);
    EXPECT_THROW(readImage(small), InputError);
}

TEST(InputFiles, OnlyRegularFilesAreRead) {
    const std::string dir = freshDir("image_special");
    const std::string fifo = dir + "/fifo.png", folder = dir + "/folder.png";
    ASSERT_EQ(mkfifo(fifo.c_str(), 0644), 0);
    fs::create_directories(folder);
    auto messageOf = [](const std::string &path) {
        try {
            readImage(path);
        } catch (const InputError &e) {
            EXPECT_EQ(e.file(), path);
            return e.message();
        }
        ADD_FAILURE() << path << " was read";
        return std::string();
    };
    // The FIFO is refused without being opened (opening it would block: no writer).
    EXPECT_EQ(messageOf(fifo), "is not a regular file (a FIFO); only regular files are read");
    EXPECT_EQ(messageOf("/dev/zero"),
              "is not a regular file (a character device); only regular files are read");
    EXPECT_EQ(messageOf(folder), "is a folder, not an image");
    EXPECT_EQ(messageOf(dir + "/missing.png"), "file not found");
    EXPECT_THROW(readExrLayers(fifo), InputError);
    // A link to a regular file is a regular file.
    const std::string real = dir + "/real.png", link = dir + "/link.png";
    writeImage8(real, Image(2, 2, 3, 0.5f));
    fs::create_symlink(real, link);
    EXPECT_EQ(regularFileProblem(link, "an image"), "");
    EXPECT_NO_THROW(readImage(link));
}

TEST(InputFiles, ExrLayersAreReadFromExrOnly) {
    const std::string dir = freshDir("image_not_exr");
    const std::string png = dir + "/test.png";
    writeImage8(png, Image(4, 4, 3, 0.5f));
    try {
        readExrLayers(png);
        ADD_FAILURE() << "a PNG was read as EXR layers";
    } catch (const InputError &e) {
        EXPECT_NE(e.message().find("not an OpenEXR image"), std::string::npos) << e.what();
    }
}

TEST(InputFiles, OutputsAreNeverRenamedOverSpecialFiles) {
    // writeAtomically renames over its target: over /dev/null that would replace the device.
    EXPECT_THROW(checkWritable("/dev/null"), InputError);
    const std::string dir = freshDir("image_out_special");
    const std::string fifo = dir + "/out.exr";
    ASSERT_EQ(mkfifo(fifo.c_str(), 0644), 0);
    EXPECT_THROW(writeImageFloat(fifo, Image(1, 1, 3)), InputError);
    EXPECT_EQ(fs::status(fifo).type(), fs::file_type::fifo);
}

}  // namespace
}  // namespace plumb
