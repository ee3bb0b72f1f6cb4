// Loading environment sources into the one cube map both renderers read.
#include "env/env_loader.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cctype>
#include <exception>
#include <filesystem>
#include <memory>

#include "core/error.h"
#include "core/memory_budget.h"
#include "env/equirect.h"
#include "env/radiance_check.h"
#include "image/color.h"
#include "image/image_io.h"

namespace plumb {

namespace {

std::string lowerExtension(const std::string &path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char ch) { return char(std::tolower(ch)); });
    return ext;
}

std::string sizeText(const Image &img) {
    return std::to_string(img.width) + "x" + std::to_string(img.height);
}

// Resamples `source` to faces of `size` texels (docs/CONVENTIONS.md 7: `resolution`). Downsampling
// first box-filters by halving (the 2x2 mip chain, exact area averages) while the result
// stays at least `size`; what is left, a factor below 2 (or an upsampling), is one seamless
// bilinear lookup of that level at each new texel centre. A power-of-two factor (Yokohama
// 2048 -> 512) is therefore a pure box filter; bilinear lookups alone would skip texels
// (point-ish sampling) once the factor exceeds 2.
Cubemap resampleCube(Cubemap source, int size) {
    if (size == source.size()) return source;
    int level = 0;
    if (size < source.size()) {
        source.buildMipChain();
        while (level + 1 < source.levels() && source.levelSize(level + 1) >= size) ++level;
    }
    std::array<Image, 6> faces;
    if (source.levelSize(level) == size) {
        for (int f = 0; f < 6; ++f) faces[f] = std::move(source.face(f, level));
        return Cubemap(std::move(faces));
    }
    for (Image &face : faces) face = Image(size, size, 3);
    tbb::parallel_for(tbb::blocked_range<int>(0, 6 * size), [&](const tbb::blocked_range<int> &r) {
        for (int job = r.begin(); job < r.end(); ++job) {
            const int f = job / size, y = job % size;
            for (int x = 0; x < size; ++x) {
                // The unnormalised centre direction: cubeFaceSelect divides by |ma| anyway.
                const glm::vec3 d = cubeDirection(f, (x + 0.5f) / size, (y + 0.5f) / size);
                const glm::vec3 c = source.sampleBilinear(d, level);
                float *p = faces[f].at(x, y);
                p[0] = c.x, p[1] = c.y, p[2] = c.z;
            }
        }
    });
    return Cubemap(std::move(faces));
}

// The radiance check of one decoded source image (env_loader.h): throws, or clamps and
// returns the warning ("" when every texel is radiance).
std::string checkRadiance(Image &img, const std::string &file, bool clamp) {
    if (clamp) {
        const BadTexels b = clampBadTexels(img);
        return b.any() ? file + ": " + describeBadTexels(b) +
                             "; clamped (\"clamp\": true): NaN and negative to 0, Inf to the "
                             "largest finite value"
                       : std::string();
    }
    const BadTexels b = findBadTexels(img);
    if (b.any())
        throw InputError(file, describeBadTexels(b) +
                                   "; an environment must hold finite, non-negative radiance "
                                   "(\"clamp\": true in the scene's \"environment\" clamps "
                                   "them, with a warning)");
    return "";
}

void checkCubeBudget(const std::string &file, int faceSize) {
    checkMemoryBudget(file,
                      "the environment's cube map of face size " + std::to_string(faceSize) +
                          " (6 RGB float faces with mips)",
                      cubemapBytes(faceSize));
}

std::string outOfMemory(int faceSize) {
    return "out of memory while loading the environment" +
           (faceSize > 0 ? " (a cube map of face size " + std::to_string(faceSize) + ", " +
                               formatBytes(cubemapBytes(faceSize)) + ")"
                         : std::string());
}

Environment loadCubemap(const std::array<std::string, 6> &files, int resolution, bool clamp,
                        Warnings *warnings) {
    // Step 1: read, check and decode the six faces in parallel (2048^2 JPEGs dominate the
    // load); errors are kept per face and the first in GL order is thrown, so the message
    // does not depend on thread timing.
    std::array<Image, 6> faces;
    std::array<bool, 6> isFloat{};
    std::array<std::exception_ptr, 6> errors;
    std::array<std::string, 6> clamped;
    tbb::parallel_for(0, 6, [&](int f) {
        try {
            int bits = 0;
            Image stored = readImage(files[f], &bits);
            // Cubemap stores RGB: it drops alpha and replicates grey, nothing else.
            if (stored.channels > 4)
                throw InputError(files[f], "cube face has " + std::to_string(stored.channels) +
                                               " channels; a face has 1 to 4 (grey, grey + "
                                               "alpha, RGB, RGBA)");
            isFloat[f] = isFloatImageFile(files[f], bits);
            clamped[f] = checkRadiance(stored, files[f], clamp);
            // LDR faces are sRGB-decoded on the CPU before any filtering
            // (docs/CONVENTIONS.md "Colour and textures").
            faces[f] = isFloat[f] ? std::move(stored) : decodeSrgb(std::move(stored));
        } catch (...) {
            errors[f] = std::current_exception();
        }
    });
    for (const std::exception_ptr &e : errors)
        if (e) std::rethrow_exception(e);
    if (warnings)
        for (const std::string &w : clamped)
            if (!w.empty()) warnings->add(w);

    // Step 2: faces square, of one size and of one encoding.
    for (int f = 0; f < 6; ++f) {
        const Image &img = faces[f];
        if (img.width != img.height)
            throw InputError(files[f], "cube face is " + sizeText(img) +
                                           ", not square; all six faces must be square "
                                           "and of one size");
        if (f > 0 && img.width != faces[0].width)
            throw InputError(files[f], "cube face is " + sizeText(img) + " but the first face (" +
                                           files[0] + ") is " + sizeText(faces[0]) +
                                           "; all six faces must be square and of one size");
        if (isFloat[f] != isFloat[0])
            throw InputError(files[f], std::string("cube face is ") +
                                           (isFloat[f] ? "float (linear)" : "8/16-bit (sRGB)") +
                                           " but the first face (" + files[0] + ") is " +
                                           (isFloat[0] ? "float (linear)" : "8/16-bit (sRGB)") +
                                           "; all six faces must be of one kind");
    }

    Environment env;
    env.kind = Environment::Kind::Cubemap;
    env.sources.assign(files.begin(), files.end());
    env.sourceIsSrgb = !isFloat[0];
    env.sourceWidth = faces[0].width;
    env.sourceHeight = faces[0].height;

    // Step 3: resample to `resolution` if asked, then the mip chain.
    Cubemap cube(std::move(faces));
    if (resolution > 0) cube = resampleCube(std::move(cube), resolution);
    cube.buildMipChain();
    env.cubemap = std::make_shared<const Cubemap>(std::move(cube));
    return env;
}

Environment loadEquirect(const std::string &file, int resolution, bool clamp, Warnings *warnings) {
    const std::string ext = lowerExtension(file);
    if (ext != ".hdr" && ext != ".exr")
        throw InputError(file,
                         "an equirect environment must be a float .hdr or .exr file "
                         "(linear radiance), not \"" +
                             ext + "\"");
    int bits = 0;
    Image img = readImage(file, &bits);
    if (img.width != 2 * img.height)
        throw InputError(file, "equirect image is " + sizeText(img) +
                                   "; an equirect map must be 2:1 (width = 2 x height)");
    const std::string clamped = checkRadiance(img, file, clamp);
    if (warnings && !clamped.empty()) warnings->add(clamped);

    Environment env;
    env.kind = Environment::Kind::Equirect;
    env.sources = {file};
    env.sourceIsSrgb = false;
    env.sourceWidth = img.width;
    env.sourceHeight = img.height;
    const int faceSize = resolution > 0 ? resolution : equirectFaceSize(img.width);
    checkCubeBudget(file, faceSize);
    Cubemap cube = equirectToCubemap(img, faceSize);
    cube.buildMipChain();
    env.cubemap = std::make_shared<const Cubemap>(std::move(cube));
    return env;
}

}  // namespace

uint64_t cubemapBytes(int faceSize) {
    // 6 faces x size^2 x RGB float, and the mip chain: 1 + 1/4 + 1/16 + ... < 4/3.
    const uint64_t n = uint64_t(std::max(faceSize, 0));
    return saturatingProduct({6, n, n, 3 * sizeof(float), 4}) / 3;
}

Environment loadCubemapEnvironment(const std::array<std::string, 6> &files, int resolution,
                                   bool clampBadTexels, Warnings *warnings) {
    if (resolution > 0) checkCubeBudget(files[0], resolution);
    try {
        return loadCubemap(files, resolution, clampBadTexels, warnings);
    } catch (const std::bad_alloc &) {
        throw InputError(files[0], outOfMemory(resolution));
    }
}

Environment loadEquirectEnvironment(const std::string &file, int resolution, bool clampBadTexels,
                                    Warnings *warnings) {
    if (resolution > 0) checkCubeBudget(file, resolution);
    try {
        return loadEquirect(file, resolution, clampBadTexels, warnings);
    } catch (const std::bad_alloc &) {
        throw InputError(file, outOfMemory(resolution));
    }
}

}  // namespace plumb
