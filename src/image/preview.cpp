// PNG previews through OpenColorIO (CPU processor, packed RGB). Previews never enter a
// comparison (docs/CONVENTIONS.md "Colour and textures").
#include "image/preview.h"

#include <OpenColorIO/OpenColorIO.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <mutex>

#include "core/error.h"
#include "image/image_io.h"

namespace OCIO = OCIO_NAMESPACE;

namespace plumb {

namespace {

// The config at `path`, loaded once per path (an $OCIO change between calls is honoured).
OCIO::ConstConfigRcPtr loadConfig(const std::string &path) {
    static std::mutex mutex;
    static std::map<std::string, OCIO::ConstConfigRcPtr> cache;
    std::lock_guard<std::mutex> lock(mutex);
    auto it = cache.find(path);
    if (it != cache.end()) return it->second;
    try {
        OCIO::ConstConfigRcPtr config = OCIO::Config::CreateFromFile(path.c_str());
        cache.emplace(path, config);
        return config;
    } catch (const OCIO::Exception &e) {
        throw InputError(path, std::string("cannot load OpenColorIO config: ") + e.what());
    }
}

std::vector<std::string> viewsOf(const OCIO::Config &config, const char *display) {
    std::vector<std::string> views;
    for (int i = 0; i < config.getNumViews(display); ++i)
        views.push_back(config.getView(display, i));
    return views;
}

std::string joined(const std::vector<std::string> &items) {
    std::string out;
    for (const std::string &s : items) out += (out.empty() ? "" : ", ") + s;
    return out;
}

}  // namespace

std::string ocioConfigPath() {
    if (const char *ocio = std::getenv("OCIO"); ocio && *ocio) return ocio;
    if (const char *data = std::getenv("PLUMB_DATA_DIR"); data && *data)
        return std::string(data) + "/ocio/config.ocio";
    return PLUMB_SOURCE_DIR "/src/image/ocio/config.ocio";
}

std::vector<std::string> previewViews() {
    OCIO::ConstConfigRcPtr config = loadConfig(ocioConfigPath());
    return viewsOf(*config, config->getDefaultDisplay());
}

Image makePreview(const Image &image, const PreviewOptions &options) {
    const std::string path = ocioConfigPath();
    OCIO::ConstConfigRcPtr config = loadConfig(path);
    const char *display = config->getDefaultDisplay();
    const std::vector<std::string> views = viewsOf(*config, display);
    if (std::find(views.begin(), views.end(), options.view) == views.end())
        throw InputError(path, "unknown preview view \"" + options.view + "\" of display \"" +
                                   display + "\"; the views are: " + joined(views));

    // Exposure in linear, then scene_linear -> (display, view).
    Image out(image.width, image.height, 3);
    const float gain = std::exp2(options.exposure);
    const size_t count = size_t(image.width) * image.height;
    for (size_t p = 0; p < count; ++p) {
        const float *src = &image.pixels[p * image.channels];
        for (int k = 0; k < 3; ++k)
            out.pixels[p * 3 + k] = gain * (image.channels >= 3 ? src[k] : src[0]);
    }
    if (count == 0) return out;
    try {
        OCIO::ConstProcessorRcPtr processor = config->getProcessor(
            OCIO::ROLE_SCENE_LINEAR, display, options.view.c_str(), OCIO::TRANSFORM_DIR_FORWARD);
        OCIO::ConstCPUProcessorRcPtr cpu = processor->getDefaultCPUProcessor();
        OCIO::PackedImageDesc desc(out.pixels.data(), out.width, out.height, 3);
        cpu->apply(desc);
    } catch (const OCIO::Exception &e) {
        throw InputError(path, "cannot build the preview transform for view \"" + options.view +
                                   "\": " + e.what());
    }
    // Display-referred values for 8 bits: [0, 1], NaN as 0.
    for (float &v : out.pixels)
        v = std::isfinite(v) ? std::clamp(v, 0.f, 1.f) : (v > 0 ? 1.f : 0.f);
    return out;
}

void writePreview(const std::string &path, const Image &image, const PreviewOptions &options) {
    writeImage8(path, makePreview(image, options));
}

}  // namespace plumb
