// An environment is radiance: finite and non-negative in every texel plumb reads (docs/VERDICTS.md
// "Verdicts fail closed": environments free of NaN, Inf and negative texels). One NaN texel
// would turn every IBL table entry that integrates over it into NaN, and a negative one
// would subtract light; either makes both renderers agree on nonsense. So such texels are
// an input error naming the file, or, when the scene asks (`environment.clamp`), clamped
// with a warning.
#pragma once

#include <cstddef>
#include <string>

#include "image/image.h"

namespace plumb {

// The texels of `image` with a NaN, an Inf or a negative value in a channel plumb reads:
// RGB of 3 and 4 channels (alpha is dropped), channel 0 of 1 and 2 (grey is replicated).
struct BadTexels {
    size_t count = 0;    // texels with at least one bad channel value
    int x = -1, y = -1;  // the first one in row-major order (row 0 = the top row)
    int channel = -1;    // its first bad channel
    float value = 0.f;   // and that channel's value
    bool any() const { return count > 0; }
};

// The channels of `image` that an environment reads (see above).
int radianceChannels(const Image &image);

BadTexels findBadTexels(const Image &image);

// "3 texels are NaN, Inf or negative (the first at x 5, y 7, channel G: nan)".
std::string describeBadTexels(const BadTexels &bad);

// Replaces every bad value in the read channels: NaN and negative values (-Inf included) by
// 0, +Inf by the largest finite value of those channels of the image (0 when none), so a
// sun that overflowed to Inf stays the brightest texel instead of going dark. Returns what
// it found (before the repair).
BadTexels clampBadTexels(Image &image);

}  // namespace plumb
