#include "image/image_io.h"

#include <unistd.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "core/error.h"
#include "core/input_file.h"
#include "core/interrupt.h"
#include "core/memory_budget.h"
#include "image/quiet_stderr.h"

namespace plumb {

namespace fs = std::filesystem;

namespace {

int bitsOf(const OIIO::ImageSpec &spec) {
    switch (spec.format.basetype) {
        case OIIO::TypeDesc::UINT8:
        case OIIO::TypeDesc::INT8:
            return 8;
        case OIIO::TypeDesc::UINT16:
        case OIIO::TypeDesc::INT16:
            return 16;
        case OIIO::TypeDesc::HALF:
            return 16;
        default:
            return 32;
    }
}

// The header first (docs/VERDICTS.md "Verdicts fail closed"): ImageInput::open has read only the
// header, so the size the decode would allocate (width x height x channels floats: all
// plumb's decodes are to float) is held to the memory budget before any pixel is read. A
// decompression bomb (a 100-byte PNG whose IHDR claims 65535 x 65535) stops here, named.
Image readFrom(OIIO::ImageInput &in, const std::string &name, int *bitsPerChannel) {
    const OIIO::ImageSpec &spec = in.spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
        throw InputError(name, "image has no pixels (" + std::to_string(spec.width) + "x" +
                                   std::to_string(spec.height) + ", " +
                                   std::to_string(spec.nchannels) + " channels)");
    const uint64_t bytes = saturatingProduct(
        {uint64_t(spec.width), uint64_t(spec.height), uint64_t(spec.nchannels), sizeof(float)});
    const std::string what = "image " + std::to_string(spec.width) + "x" +
                             std::to_string(spec.height) + " x " + std::to_string(spec.nchannels) +
                             " channels, decoded as float,";
    checkMemoryBudget(name, what, bytes);
    // OpenImageIO 2.4's read_image converts through a buffer of at least 256 native
    // scanlines whatever the height (ImageInput::read_scanlines, "read_chunk"): a
    // 16777216 x 1 float EXR has it allocate 16 GiB. Held to the budget with the decode.
    const uint64_t scratch =
        saturatingProduct({256, uint64_t(spec.width), uint64_t(spec.pixel_bytes(true))});
    checkMemoryBudget(name, what + " through OpenImageIO's read buffer of 256 scanlines,",
                      bytes > UINT64_MAX - scratch ? UINT64_MAX : bytes + scratch);
    Image img;
    try {
        img = Image(spec.width, spec.height, spec.nchannels);
        if (!in.read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, img.pixels.data())) {
            std::string err = oneLine(in.geterror());
            throw InputError(name, "cannot decode image: " + (err.empty() ? "unknown error" : err));
        }
    } catch (const std::bad_alloc &) {
        throw InputError(name,
                         "out of memory while loading (" + what + " " + formatBytes(bytes) + ")");
    }
    if (bitsPerChannel) *bitsPerChannel = bitsOf(spec);
    return img;
}

}  // namespace

bool isFloatImageFile(const std::string &path, int bitsPerChannel) {
    std::string ext = fs::path(path).extension().string();
    for (char &c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext == ".hdr" || ext == ".exr" || bitsPerChannel == 32;
}

Image readImage(const std::string &path, int *bitsPerChannel) {
    checkRegularFile(path, "an image");
    const QuietStderr quiet;  // libpng prints its errors itself (quiet_stderr.h)
    auto in = OIIO::ImageInput::open(path);
    if (!in) {
        std::string err = oneLine(OIIO::geterror());
        throw InputError(path, "cannot read image: " + (err.empty() ? "unknown format" : err));
    }
    return readFrom(*in, path, bitsPerChannel);
}

Image readImageFromMemory(const void *data, size_t size, const std::string &name,
                          int *bitsPerChannel) {
    if (!data || size == 0) throw InputError(name, "embedded image is empty");
    const QuietStderr quiet;  // libpng prints its errors itself (quiet_stderr.h)
    OIIO::Filesystem::IOMemReader reader(data, size);
    // OIIO picks the decoder from the file name's extension, then tries every format when
    // that one fails; a name without one makes it probe.
    std::string ext = fs::path(name).extension().string();
    std::string probeName = "embedded" + (ext.empty() ? std::string(".png") : ext);
    OIIO::ImageSpec config;
    // The attribute copies the pointer value it is handed: pass the address of a pointer.
    void *proxy = &reader;
    config.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
    auto in = OIIO::ImageInput::open(probeName, &config);
    if (!in) {
        // Probe the common formats by content.
        for (const char *e : {".png", ".jpg", ".hdr", ".exr", ".tga", ".bmp"}) {
            reader.seek(0);
            in = OIIO::ImageInput::open(std::string("embedded") + e, &config);
            if (in) break;
        }
    }
    if (!in) {
        std::string err = oneLine(OIIO::geterror());
        throw InputError(name,
                         "cannot decode embedded image: " + (err.empty() ? "unknown format" : err));
    }
    return readFrom(*in, name, bitsPerChannel);
}

void checkWritable(const std::string &path) {
    fs::path target(path);
    fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
        throw InputError(path, "cannot write: folder " + dir.string() + " does not exist");
    if (access(dir.c_str(), W_OK) != 0)
        throw InputError(path, "cannot write: folder " + dir.string() + " is not writable");
    if (fs::is_directory(target, ec)) throw InputError(path, "cannot write: is a folder");
    // The file is renamed over `path`: a device or FIFO there (/dev/null) would be replaced,
    // not written to.
    const fs::file_type type = fs::status(target, ec).type();
    if (type != fs::file_type::not_found && type != fs::file_type::regular &&
        type != fs::file_type::none)
        throw InputError(path, "cannot write: exists and is not a regular file");
}

void writeAtomically(const std::string &path,
                     const std::function<void(const std::string &tmpPath)> &write) {
    checkWritable(path);
    fs::path target(path);
    fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
    std::error_code ec;
    // Same folder (rename stays atomic), same extension (OIIO picks the format from it).
    fs::path tmp = dir / ("." + target.stem().string() + ".tmp-" + std::to_string(getpid()) +
                          target.extension().string());
    registerPartial(tmp.string());  // removed on SIGINT / SIGTERM (core/interrupt.h)
    try {
        write(tmp.string());
    } catch (...) {
        fs::remove(tmp, ec);
        unregisterPartial(tmp.string());
        throw;
    }
    fs::rename(tmp, target, ec);
    unregisterPartial(tmp.string());
    if (ec) {
        fs::remove(tmp, ec);
        throw InputError(path, "cannot write: " + ec.message());
    }
}

namespace {

void writeSpec(const std::string &tmp, const std::string &path, const OIIO::ImageSpec &spec,
               const float *pixels) {
    auto out = OIIO::ImageOutput::create(tmp);
    if (!out) throw InputError(path, "cannot write: no writer for this file type");
    if (!out->open(tmp, spec)) throw InputError(path, "cannot write: " + out->geterror());
    bool ok = out->write_image(OIIO::TypeDesc::FLOAT, pixels);
    ok = out->close() && ok;
    if (!ok) throw InputError(path, "cannot write: " + out->geterror());
}

}  // namespace

void writeExr(const std::string &path, const std::vector<ExrLayer> &layers,
              const std::map<std::string, std::string> &metadata) {
    PLUMB_CHECK(!layers.empty(), "writeExr needs at least one layer");
    const int w = layers[0].image.width, h = layers[0].image.height;
    std::vector<std::string> names;
    for (const ExrLayer &layer : layers) {
        PLUMB_CHECK(layer.image.width == w && layer.image.height == h,
                    "EXR layers must share one size");
        PLUMB_CHECK(int(layer.channels.size()) == layer.image.channels,
                    "EXR layer channel names must match its channel count");
        for (const std::string &c : layer.channels)
            names.push_back(layer.name.empty() ? c : layer.name + "." + c);
    }
    const int n = int(names.size());
    std::vector<float> interleaved(size_t(w) * h * n);
    size_t offset = 0;
    for (const ExrLayer &layer : layers) {
        const int c = layer.image.channels;
        for (size_t p = 0; p < size_t(w) * h; ++p)
            for (int k = 0; k < c; ++k)
                interleaved[p * n + offset + k] = layer.image.pixels[p * c + k];
        offset += c;
    }
    OIIO::ImageSpec spec(w, h, n, OIIO::TypeDesc::FLOAT);
    spec.channelnames = names;
    spec.alpha_channel = -1;
    for (int i = 0; i < n; ++i)
        if (names[i] == "A") spec.alpha_channel = i;
    spec.attribute("compression", "zip");
    for (const auto &[key, value] : metadata) spec.attribute("plumb/" + key, value);
    writeAtomically(
        path, [&](const std::string &tmp) { writeSpec(tmp, path, spec, interleaved.data()); });
}

namespace {

// The channels of one decoded EXR grouped into layers as writeExr names them.
std::vector<ExrLayer> splitLayers(const Image &all, const OIIO::ImageSpec &spec,
                                  std::map<std::string, std::string> *metadata) {
    if (metadata) {
        for (const auto &p : spec.extra_attribs) {
            std::string name = p.name().string();
            if (name.rfind("plumb/", 0) == 0) (*metadata)[name.substr(6)] = p.get_string();
        }
    }
    std::vector<ExrLayer> layers;
    std::vector<std::vector<int>> members;
    for (int i = 0; i < spec.nchannels; ++i) {
        std::string full = i < int(spec.channelnames.size()) ? spec.channelnames[i]
                                                             : "channel" + std::to_string(i);
        size_t dot = full.rfind('.');
        std::string layer = dot == std::string::npos ? "" : full.substr(0, dot);
        std::string chan = dot == std::string::npos ? full : full.substr(dot + 1);
        auto it = std::find_if(layers.begin(), layers.end(),
                               [&](const ExrLayer &l) { return l.name == layer; });
        if (it == layers.end()) {
            layers.push_back({layer, {}, {}});
            members.emplace_back();
            it = layers.end() - 1;
        }
        it->channels.push_back(chan);
        members[it - layers.begin()].push_back(i);
    }
    for (size_t l = 0; l < layers.size(); ++l) {
        Image img(all.width, all.height, int(members[l].size()));
        for (size_t p = 0; p < size_t(all.width) * all.height; ++p)
            for (size_t k = 0; k < members[l].size(); ++k)
                img.pixels[p * img.channels + k] = all.pixels[p * all.channels + members[l][k]];
        layers[l].image = std::move(img);
    }
    // Beauty (the unnamed layer) first, in R G B A order, as writeExr writes it.
    std::stable_sort(layers.begin(), layers.end(), [](const ExrLayer &a, const ExrLayer &b) {
        return a.name.empty() && !b.name.empty();
    });
    return layers;
}

}  // namespace

std::vector<ExrLayer> readExrLayers(const std::string &path,
                                    std::map<std::string, std::string> *metadata) {
    checkRegularFile(path, "an EXR image");
    const QuietStderr quiet;  // libpng prints its errors itself (quiet_stderr.h)
    auto in = OIIO::ImageInput::open(path);
    if (!in) throw InputError(path, "cannot read image: " + oneLine(OIIO::geterror()));
    // Layers, metadata and float data are what an EXR holds: a PNG read as "layers" would
    // be compared as if it were a render.
    if (std::string(in->format_name()) != "openexr")
        throw InputError(path, std::string("is a ") + in->format_name() +
                                   " file, not an OpenEXR image (plumb render and plumb "
                                   "raster write EXR)");
    const OIIO::ImageSpec spec = in->spec();
    // The decode, then its copy split into layers: twice the decoded size at the peak.
    checkMemoryBudget(
        path,
        "EXR " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + " x " +
            std::to_string(spec.nchannels) + " channels, decoded and split into layers,",
        saturatingProduct({uint64_t(std::max(spec.width, 0)), uint64_t(std::max(spec.height, 0)),
                           uint64_t(std::max(spec.nchannels, 0)), 2 * sizeof(float)}));
    Image all = readFrom(*in, path, nullptr);
    try {
        return splitLayers(all, spec, metadata);
    } catch (const std::bad_alloc &) {
        throw InputError(path, "out of memory while splitting the EXR into layers (" +
                                   std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                                   " x " + std::to_string(spec.nchannels) + " channels)");
    }
}

void writeImage8(const std::string &path, const Image &image) {
    OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::UINT8);
    std::vector<float> clamped(image.pixels.size());
    for (size_t i = 0; i < clamped.size(); ++i) {
        float v = image.pixels[i];
        clamped[i] = std::isfinite(v) ? std::clamp(v, 0.f, 1.f) : 0.f;
    }
    writeAtomically(path,
                    [&](const std::string &tmp) { writeSpec(tmp, path, spec, clamped.data()); });
}

void writeImageFloat(const std::string &path, const Image &image) {
    OIIO::ImageSpec spec(image.width, image.height, image.channels, OIIO::TypeDesc::FLOAT);
    writeAtomically(
        path, [&](const std::string &tmp) { writeSpec(tmp, path, spec, image.pixels.data()); });
}

}  // namespace plumb
