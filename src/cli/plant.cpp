// --plant ID [--variant V], shared by plumb diagnose and plumb check: the catalogue's mutation
// (src/diagnose/mutations.h) planted, flattened, into a temporary folder, to be run as the
// user's program with the output encoding it declares. And --list-mutations (plumb check,
// hidden): the catalogue's mutations, one a line, for scripts (tools/calibrate.py).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>

#include "cli/command.h"
#include "core/error.h"
#include "materials/mistakes.h"

namespace plumb::cli {

namespace {

namespace fs = std::filesystem;

// A fresh folder under the system's temporary folder, removed with its contents on
// destruction.
class TemporaryFolder {
  public:
    TemporaryFolder() {
        std::error_code ec;
        path_ = (fs::temp_directory_path(ec) / ("plumb-plant-" + std::to_string(getpid()) + "-" +
                                                std::to_string(reinterpret_cast<uintptr_t>(this))))
                    .string();
    }
    ~TemporaryFolder() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    TemporaryFolder(const TemporaryFolder &) = delete;
    TemporaryFolder &operator=(const TemporaryFolder &) = delete;
    const std::string &path() const { return path_; }

  private:
    std::string path_;
};

}  // namespace

PlantedMutation plantForCommand(const std::string &id, const std::string &variant,
                                bool surfaceOnly) {
    // The catalogue says which stage the id belongs to (lut-axes-swapped, in both, is
    // planted in the surface program).
    const MistakeInfo *info = findMistake(id);
    const bool precompute = info && info->stage == MistakeStage::Precompute;
    const Mutation *m = findMutation(id, precompute, variant);
    if (!m) throw InputError(id, "no such mutation (catalogue id and variant)");
    if (surfaceOnly && m->precompute)
        throw InputError(id, "is a mistake of a precomputation shader (" + m->shader +
                                 "): plumb check checks surface programs only; "
                                 "plumb diagnose --plant " +
                                 id + " shows it");
    PlantedMutation p;
    p.mutation = *m;
    auto folder = std::make_shared<TemporaryFolder>();
    p.dir = folder->path();
    p.folder = folder;
    p.program = plantMutation(*m, p.dir);
    return p;
}

void copyPlanted(const PlantedMutation &p, const std::string &dir) {
    std::error_code ec;
    fs::copy(p.dir, fs::path(dir) / "planted",
             fs::copy_options::recursive | fs::copy_options::overwrite_existing, ec);
}

void printMutations() {
    for (const Mutation &m : mutations())
        std::printf("%s\t%s\t%s\t%s\t%s\t%s\n", m.id.c_str(),
                    m.variant.empty() ? "-" : m.variant.c_str(), m.shader.c_str(), m.scene.c_str(),
                    m.precompute ? "precompute" : "surface", m.outputEncoding.c_str());
}

}  // namespace plumb::cli
