// All image reading and writing goes through OpenImageIO (here and nowhere else).
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "image/image.h"

namespace plumb {

// Float image files (.hdr, .exr, or 32-bit data) hold linear values; everything else
// (8/16-bit PNG, JPEG, TIFF) holds display-encoded values (sRGB for colour). Decided by
// extension first, since readImage reports half-float EXRs as 16 bits like 16-bit PNGs.
bool isFloatImageFile(const std::string &path, int bitsPerChannel);

// Reads an image file as float, channel values as stored (8- and 16-bit integers scaled
// to [0, 1], no colour conversion). `bitsPerChannel`, when given, receives the file's bit
// depth (32 for float files). Throws InputError naming the file when it is missing,
// unreadable or not an image.
Image readImage(const std::string &path, int *bitsPerChannel = nullptr);

// The same from an in-memory encoded file (an image embedded in a .glb or a data URI);
// `name` is what errors call it.
Image readImageFromMemory(const void *data, size_t size, const std::string &name,
                          int *bitsPerChannel = nullptr);

// One named layer of an EXR: channel names are written as "<layer>.<channel>" (or just
// "<channel>" for the unnamed beauty layer: R G B A).
struct ExrLayer {
    std::string name;                   // "" for beauty, else "N", "uv", "brdf.D", ...
    std::vector<std::string> channels;  // "R", "G", "B", "A" / "X", "Y", "Z" / "U", "V"
    Image image;                        // channels.size() channels
};

// Writes a multi-layer float32 EXR atomically: the file is written under a temporary name
// in the same folder and renamed over `path` only when complete, so a failed run never
// leaves a half file. `metadata` entries become string attributes ("plumb/<key>").
// Throws InputError naming the path when it cannot be written.
void writeExr(const std::string &path, const std::vector<ExrLayer> &layers,
              const std::map<std::string, std::string> &metadata = {});

// Reads every channel of an EXR back, grouped into layers as writeExr names them.
std::vector<ExrLayer> readExrLayers(const std::string &path,
                                    std::map<std::string, std::string> *metadata = nullptr);

// Writes an 8-bit image (PNG, or any format OIIO picks from the extension) atomically.
// `image` holds display-referred values in [0, 1] (clamped and rounded here).
void writeImage8(const std::string &path, const Image &image);

// Writes `image` as float (EXR, HDR) atomically, no layers.
void writeImageFloat(const std::string &path, const Image &image);

// Throws InputError naming `path` when a file could not be written there (missing or
// read-only folder, or a folder by that name). Commands call it before long work, so that
// a bad output path fails at once rather than after the render.
void checkWritable(const std::string &path);

// Atomic-write helper used by the functions above and by report writers: calls
// `write(tmpPath)`, then renames tmpPath over `path`; removes tmpPath on any failure.
// Throws InputError naming `path` when the folder is not writable.
void writeAtomically(const std::string &path,
                     const std::function<void(const std::string &tmpPath)> &write);

}  // namespace plumb
