// Each subcommand lives in its own file and registers itself on the CLI11 app; its
// callback returns the process exit code: 0 success, 1 the job ran but failed its check,
// 2 bad input or usage (InputError is caught once, in main.cpp).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "core/staged_folder.h"
#include "diagnose/mutations.h"
#include "scene/scene.h"

namespace plumb::cli {

using Run = std::function<int()>;

struct Command {
    CLI::App *sub = nullptr;  // the subcommand CLI11 parsed into
    Run run;                  // runs it; called only when sub->parsed()
};

// Options every command shares.
struct GlobalOptions {
    bool quiet = false;
    // --memory-limit SIZE ("512M", "8G"): the memory budget of one input (an image, a cube
    // map, a mesh; core/memory_budget.h); "" keeps the default, half the physical memory.
    std::string memoryLimit;
};
// Applies --memory-limit (setMemoryBudget); CLI::ValidationError when `size` is not a size.
void applyMemoryLimit(const std::string &size);
GlobalOptions &globalOptions();

// Registration functions, one per subcommand file.
Command registerInfo(CLI::App &app);
Command registerRender(CLI::App &app);
Command registerRaster(CLI::App &app);
Command registerCompare(CLI::App &app);
Command registerCheck(CLI::App &app);
Command registerDiagnose(CLI::App &app);
Command registerFurnace(CLI::App &app);
Command registerCapture(CLI::App &app);

// Runs one subcommand of a fresh command line (`args` without the program name), as if
// typed: `plumb check` composes render, raster and compare this way, so that each keeps
// one implementation. Returns its exit code.
int runSubcommand(const std::vector<std::string> &args);

// --plant ID [--variant V] (plumb diagnose, plumb check; src/cli/plant.cpp): the catalogue's
// mutation planted into a temporary folder, removed with the last copy of `folder`. InputError
// naming the id when there is no such mutation, or (`surfaceOnly`) when it is a precompute one.
struct PlantedMutation {
    Mutation mutation;
    PlantedProgram program;
    std::string dir;
    std::shared_ptr<void> folder;
};
PlantedMutation plantForCommand(const std::string &id, const std::string &variant,
                                bool surfaceOnly);
void copyPlanted(const PlantedMutation &p, const std::string &dir);  // into dir/planted
// One line per mutation: id, variant ("-"), shader, scene, stage, output encoding (tabs).
void printMutations();

// The command line as typed (for EXR metadata).
std::string &invocation();

// What the render and raster commands share: the scene with the command line's
// overrides (profile, width, height; empty / 0 keeps the scene's), its warnings printed
// on stderr; and the EXR metadata every output carries (scene, command, profile, time).
Scene loadSceneWithOverrides(const std::string &path, const std::string &profile, int width,
                             int height);
std::map<std::string, std::string> commonMetadata(const Scene &scene);

// Checks before long work that report folder `dir` can be written: it is a writable
// folder, or its nearest existing ancestor is one (the report commands create it only
// when everything is computed: no half output). InputError naming `dir` otherwise.
void checkReportFolder(const std::string &dir);
// --json FILE: its folder exists and is writable, or is (inside) the report folder `dir`.
void checkJsonPath(const std::string &json, const std::string &dir);
// `file` inside the report folder `dir` is written into its staging folder instead (the
// report appears whole at commit); any other path is returned as it is.
std::string stagedPath(const std::string &file, const std::string &dir, const StagedFolder &staged);
// An output must not be one of the inputs: InputError naming `output` when it is the same
// file as `input` (equal paths, or the same file through links).
void checkNotSameFile(const std::string &output, const std::string &input);
// Checks before long work that the files a command writes destroy none of its inputs and
// not each other: every output (a file) against every other and against `inputs` (the
// files the scene read, Scene::inputFiles, and the command's own: shaders, bindings); and
// each table folder (--write-tables, --write-precompute) against the inputs in it that a
// table file would replace. InputError naming the output.
void checkOutputs(const std::vector<std::string> &outputs,
                  const std::vector<std::string> &tableFolders,
                  const std::vector<std::string> &inputs);

}  // namespace plumb::cli
