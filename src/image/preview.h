// PNG previews of linear renders through OpenColorIO. The repo ships a small OCIO config
// (src/image/ocio/config.ocio): scene-referred linear Rec.709, an sRGB display with the
// views "Standard" (sRGB transfer), "Filmic" (a filmic tone curve) and "Raw" (no
// transform). $OCIO, when set, points at the user's own config instead. Previews never
// enter a comparison.
#pragma once

#include <string>
#include <vector>

#include "image/image.h"

namespace plumb {

struct PreviewOptions {
    std::string view = "Standard";  // a view of the config's default display
    float exposure = 0.f;           // stops, applied in linear before the view
};

// The display-referred 8-bit-ready image (values in [0, 1]) of linear `image` (RGB or
// RGBA; alpha is dropped). Throws InputError naming the config when the view is unknown.
Image makePreview(const Image &image, const PreviewOptions &options = {});

// Writes makePreview(image) as PNG, atomically.
void writePreview(const std::string &path, const Image &image, const PreviewOptions &options = {});

// The views of the active config's default display (for --help and errors).
std::vector<std::string> previewViews();

// Path of the OCIO config in use ($OCIO or the bundled one).
std::string ocioConfigPath();

}  // namespace plumb
