// The entry points the fuzz harnesses drive (docs/FUZZING.md), shared with the regression
// test (tests/fuzz_regression_test.cpp) so that a minimised crash input replays through
// exactly the calls that found it. No libFuzzer here: this file builds with gcc too.
//
// Each target writes the input to a file in a private work folder (plumb's loaders take
// paths) and calls plumb's loader on it. An InputError is the expected outcome of bad
// input and propagates to the caller; anything else escaping (another exception, a
// PLUMB_CHECK abort, a sanitizer report) is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace plumb::fuzz {

// plumb's per-input memory budget while fuzzing (core/memory_budget.h, the CLI's
// `--memory-limit`), set by the harness and by the regression test: well under libFuzzer's
// -malloc_limit_mb (tools/fuzz.sh: 2048), so that an input plumb accepts as within budget
// cannot be an out-of-memory report, and one it should have refused is.
constexpr uint64_t kMemoryBudget = uint64_t(512) << 20;

enum class Outcome {
    Loaded,   // plumb accepted the input
    Skipped,  // the harness declined it (see each target): not worth fuzzing, not a bug
};

// The private work folder (created on first use, removed at exit) holding copies of the
// fixture files of fuzz/fixtures/ (tiny images, a glTF and its buffer), so that scene and
// glTF inputs naming "tex.png", "env.hdr", "tri.gltf", ... reach the texture, environment
// and glTF loaders.
const std::string &workDir();

// The descriptor harness messages go to (2, stderr, unless the harness moves it: plumb
// points descriptor 2 at /dev/null while it decodes images, src/image/quiet_stderr.h).
int &messageFd();
// "plumb fuzz: <what>" on messageFd().
void message(const std::string &what);

// Writes `size` bytes to workDir()/name and returns the path.
std::string writeInput(const std::string &name, const uint8_t *data, size_t size);

// sceneFile and gltf also check the scene they load against what the renderers take for
// granted (attribute arrays per vertex, indices and material/texture references in range,
// finite geometry, lights, camera): breaking one is a finding, as a crash would be.
//
// A scene file (.json) through loadScene (src/scene/scene_file.h). Skipped: inputs whose
// JSON names a path with a '/' (they could reach /dev or /proc) or asks for meshes or
// cube maps larger than 256 (rings, cells, resolution: valid, but slow to build).
Outcome sceneFile(const uint8_t *data, size_t size);

// A glTF through loadScene, as `plumb render model.gltf` does: input.glb when the bytes
// start with the GLB magic "glTF", else input.gltf. Skipped: inputs naming /dev, /proc
// or /sys.
Outcome gltf(const uint8_t *data, size_t size);

// An image file as plumb reads textures and environments: readImage (from a file whose
// extension follows the bytes' magic: .png .jpg .hdr .exr, else .png) and
// readImageFromMemory (as for a .glb's embedded image), each made into a Texture
// (makeTexture); a 2:1 .hdr/.exr is also loaded as an equirect environment (face size 8).
// Cube faces are reached from scene files (sceneFile, "cubemap"): six reads per input
// would make this target six times slower (each OIIO read to float costs a 64 MiB
// scratch buffer, docs/FUZZING.md). Skipped: EXRs declaring an attribute larger than the
// file (OpenEXR 3.1 allocates it first: seconds and gigabytes per read, upstream).
Outcome image(const uint8_t *data, size_t size);

// A bindings file through readBindings (src/raster/shader_contract.h).
Outcome bindings(const uint8_t *data, size_t size);

// An EXR through readExrLayers (src/image/image_io.h), as `plumb compare` reads renders;
// the layers must agree with what readExrLayers promises (channel counts, one size).
// Skipped: as for image, EXRs declaring an attribute larger than the file.
Outcome exr(const uint8_t *data, size_t size);

struct Target {
    const char *name;  // the folder name under fuzz/corpus/ and tests/data/fuzz/
    Outcome (*run)(const uint8_t *data, size_t size);
};
const std::vector<Target> &targets();

}  // namespace plumb::fuzz
