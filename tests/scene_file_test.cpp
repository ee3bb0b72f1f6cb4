// The JSON scene file: what it builds, and the one-line errors it gives for bad input.
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "core/memory_budget.h"
#include "image/image_io.h"
#include "scene/procedural.h"
#include "scene/scene_file.h"
#include "test_util.h"

namespace plumb {
namespace {

std::string writeScene(const std::string &name, const std::string &text) {
    std::string path = test::outputDir("scene_file") + "/" + name;
    std::ofstream(path) << text;
    return path;
}

// Loads `text` as a scene and returns the InputError message (fails if none is thrown).
std::string loadError(const std::string &name, const std::string &text) {
    std::string path = writeScene(name, text);
    try {
        loadScene(path);
    } catch (const InputError &e) {
        std::string msg = e.what();
        EXPECT_EQ(msg.find('\n'), std::string::npos) << "error is not one line: " << msg;
        EXPECT_EQ(e.file(), path) << "error names the wrong file: " << msg;
        return msg;
    }
    ADD_FAILURE() << name << ": expected an InputError";
    return "";
}

TEST(SceneFile, ProceduralObjectsLightsCamera) {
    std::string path = writeScene("ok.json", R"({
      "objects": [
        {"shape": "sphere", "center": [1, 2, 3], "radius": 0.5, "scale": [2, 1, 1],
         "material": {"baseColor": [0.8, 0.1, 0.1], "metallic": 0, "roughness": 0.3,
                      "specularFactor": 0.5, "doubleSided": true}},
        {"shape": "plane", "center": [0, -1, 0], "normal": [0, 1, 0], "size": [10, 4]}
      ],
      "environment": {"constant": [0.25, 0.5, 1], "intensity": 2},
      "lights": [{"type": "point", "position": [2, 2, 2], "color": [1, 0.5, 1], "intensity": 20},
                 {"type": "spot", "position": [0, 3, 0], "direction": [0, -2, 0],
                  "innerConeAngle": 0.1, "outerConeAngle": 0.5}],
      "camera": {"position": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0], "yfovDeg": 30},
      "image": {"width": 320, "height": 200},
      "profile": "gltf"
    })");
    Scene s = loadScene(path);
    ASSERT_EQ(s.instances.size(), 2u);
    ASSERT_EQ(s.materials.size(), 2u);
    EXPECT_EQ(s.profile, Profile::Gltf);
    EXPECT_EQ(s.width, 320);
    EXPECT_EQ(s.height, 200);
    EXPECT_FLOAT_EQ(s.materials[0].roughnessFactor, 0.3f);
    EXPECT_FLOAT_EQ(s.materials[0].specularFactor, 0.5f);
    EXPECT_TRUE(s.materials[0].doubleSided);
    // Default material: glTF's (metallic 1, roughness 1, white).
    EXPECT_FLOAT_EQ(s.materials[1].metallicFactor, 1.f);
    // Non-uniform scale lives in the model matrix, and the normal matrix is its inverse
    // transpose: for scale (2, 1, 1), normals' x shrinks by 1/2.
    const Instance &sphere = s.instances[0];
    EXPECT_FLOAT_EQ(sphere.model[0][0], 2.f);
    EXPECT_FLOAT_EQ(sphere.model[3][0], 1.f);
    EXPECT_FLOAT_EQ(sphere.model[3][2], 3.f);
    EXPECT_FLOAT_EQ(sphere.normalMatrix[0][0], 0.5f);
    EXPECT_EQ(s.environment.kind, Environment::Kind::Constant);
    EXPECT_EQ(s.environment.radiance(glm::vec3(0, 1, 0)), glm::vec3(0.5f, 1.f, 2.f));
    ASSERT_EQ(s.lights.size(), 2u);
    EXPECT_EQ(s.lights[1].type, Light::Type::Spot);
    EXPECT_NEAR(s.lights[1].direction.y, -1.f, 1e-6f);
    EXPECT_NEAR(s.camera.yfov, glm::radians(30.f), 1e-6f);
    // The camera at (0, 0, 5) looking at the origin.
    EXPECT_NEAR(s.camera.cameraToWorld[3][2], 5.f, 1e-6f);
    EXPECT_NEAR(s.camera.cameraToWorld[2][2], 1.f, 1e-6f);  // local +Z (back) is world +Z
}

TEST(SceneFile, MaterialOverrideReplacesEveryMaterial) {
    Scene s = loadScene(writeScene("override.json", R"({
      "objects": [{"shape": "sphere", "material": {"baseColor": [1, 0, 0], "roughness": 0.9}},
                  {"shape": "sphere", "center": [3, 0, 0]}],
      "materialOverride": {"baseColor": [1, 1, 1], "metallic": 1, "roughness": 0}
    })"));
    for (const Material &m : s.materials) {
        EXPECT_EQ(m.baseColorFactor, glm::vec4(1.f));
        EXPECT_EQ(m.roughnessFactor, 0.f);
        EXPECT_EQ(m.metallicFactor, 1.f);
    }
}

TEST(SceneFile, NoCameraFramesTheBounds) {
    Scene s = loadScene(writeScene("framed.json", R"({"objects": [{"shape": "sphere",
        "center": [10, 0, 0], "radius": 0.01}]})"));
    EXPECT_EQ(s.camera.source, "framed on bounds");
    EXPECT_NEAR(s.camera.cameraToWorld[3][0], 10.f, 1e-4f);
}

TEST(SceneFile, ErrorsNameTheKeyAndProblem) {
    struct Bad {
        const char *name, *text, *mustMention;
    };
    const Bad cases[] = {
        {"typo.json", R"({"objetcs": []})", "unknown key 'objetcs'"},
        {"typo_nested.json", R"({"objects": [{"shape": "sphere", "material": {"roughnes": 1}}]})",
         "objects[0].material.roughnes"},
        {"type.json", R"({"objects": [{"shape": "sphere", "radius": "big"}]})",
         "'objects[0].radius' must be a number"},
        {"range.json", R"({"objects": [{"shape": "sphere", "material": {"metallic": 2}}]})",
         "'objects[0].material.metallic' is 2, allowed 0 to 1"},
        {"shape.json", R"({"objects": [{"shape": "cube"}]})", "allowed: sphere, plane"},
        {"vec.json", R"({"lights": [{"position": [1, 2]}]})",
         "'lights[0].position' must be an array of 3"},
        {"malformed.json", "{\"objects\": [\n{\"shape\": \"sphere\",,}]}", "malformed JSON"},
        {"missing_gltf.json", R"({"gltf": "nope/model.gltf"})", "does not exist"},
        {"missing_tex.json",
         R"({"objects": [{"shape": "plane", "material": {"baseColorTexture": "no.png"}}]})",
         "'objects[0].material.baseColorTexture' names"},
        {"env.json", R"({"environment": {"constant": [1, 1, 1], "equirect": "a.hdr"}})",
         "exactly one of"},
        {"faces.json", R"({"environment": {"cubemap": ["a.jpg", "b.jpg"]}})", "must list 6 files"},
        {"profile.json", R"({"profile": "unreal"})", "allowed: learnopengl, gltf"},
        {"camera.json", R"({"gltfCamera": 0})", "unknown key 'gltfCamera'"},
        {"gltfcam.json", R"({"camera": {"gltfCamera": 2}})", "glTF has 0 cameras"},
        {"image.json", R"({"image": {"width": 0}})", "'image.width' is 0"},
        {"scale.json", R"({"objects": [{"shape": "sphere", "scale": [1, 0, 1]}]})",
         "zero component"},
    };
    for (const Bad &b : cases) {
        std::string msg = loadError(b.name, b.text);
        EXPECT_NE(msg.find(b.mustMention), std::string::npos)
            << b.name << ": expected the error to mention \"" << b.mustMention
            << "\", got: " << msg;
    }
}

TEST(SceneFile, MissingSceneFile) {
    try {
        loadScene("/nonexistent/scene.json");
        FAIL() << "expected an InputError";
    } catch (const InputError &e) {
        EXPECT_EQ(std::string(e.what()), "/nonexistent/scene.json: file not found");
    }
}

// ---- Bad input that must be a clear error (docs/VERDICTS.md "Verdicts fail closed") -----------

TEST(SceneFile, StrictJsonNamesDuplicatesAndOverflows) {
    struct Bad {
        const char *name, *text, *mustMention;
    };
    const Bad cases[] = {
        {"dup_top.json", R"({"image": {"width": 8}, "image": {"width": 9}})",
         "duplicate key 'image'"},
        {"dup_nested.json",
         R"({"objects": [{"shape": "sphere"}, {"shape": "sphere", "material":
             {"roughness": 0.2, "roughness": 0.9}}]})",
         "duplicate key 'objects[1].material.roughness'"},
        {"dup_light.json", R"({"lights": [{"type": "point", "type": "spot"}]})",
         "duplicate key 'lights[0].type'"},
        {"overflow.json", "{\"camera\": {\n  \"position\": [0, 0, 1e400]}}",
         "number 1e400 at line 2, column 22 (at 'camera.position[2]') does not fit a double"},
        {"overflow_neg.json", R"({"lights": [{"intensity": -1e999}]})",
         "(at 'lights[0].intensity') does not fit a double"},
        {"float_range.json", R"({"objects": [{"shape": "sphere", "radius": 1e39}]})",
         "'objects[0].radius' is 1e+39"},
        {"float_vec.json", R"({"lights": [{"position": [0, 4e38, 0]}]})",
         "'lights[0].position' holds 4e+38, beyond the float range"},
        {"syntax.json", "{\"objects\": [\n{\"shape\": \"sphere\",}]}", "malformed JSON at line 2"},
        {"bytes.json", "{\"description\": \"\xff\"}", "\\xff"},
    };
    for (const Bad &b : cases) {
        std::string msg = loadError(b.name, b.text);
        EXPECT_NE(msg.find(b.mustMention), std::string::npos)
            << b.name << ": expected the error to mention \"" << b.mustMention
            << "\", got: " << msg;
    }
    // Equal keys in different objects are fine.
    EXPECT_NO_THROW(loadScene(writeScene("no_dup.json", R"({"objects": [
        {"shape": "sphere", "center": [0, 0, 0]}, {"shape": "sphere", "center": [3, 0, 0]}]})")));
}

TEST(SceneFile, CameraPlanesAndNonFiniteGeometry) {
    struct Bad {
        const char *name, *text, *mustMention;
    };
    const Bad cases[] = {
        {"near_far.json", R"({"camera": {"znear": 10, "zfar": 1}})",
         "'camera.znear' is 10, not below 'zfar' (1)"},
        {"near_eq.json", R"({"camera": {"znear": 2, "zfar": 2}})", "not below 'zfar'"},
        {"near_zero.json", R"({"camera": {"znear": 0}})", "'camera.znear' is 0; the near plane"},
        {"near_neg.json", R"({"camera": {"znear": -0.5}})", "must be in front of the camera"},
        {"far_neg.json", R"({"camera": {"zfar": -1}})", "'camera.zfar' is -1"},
        {"cam_far.json", R"({"camera": {"position": [3e38, 0, 0], "target": [-3e38, 0, 0]}})",
         "'camera.target' is too far"},
        {"cam_up.json",
         R"({"camera": {"position": [0, 0, 3e38], "target": [0, 3e38, 0], "up": [3e38, 0, 0]}})",
         "camera matrix that is not finite"},
        {"light.json", R"({"lights": [{"color": [3e38, 1, 1], "intensity": 100}]})",
         "'lights[0].intensity' times 'color' is beyond the float range"},
        {"emissive.json",
         R"({"objects": [{"shape": "sphere", "material": {"emissive": [1e30, 0, 0], "emissiveStrength": 1e30}}]})",
         "'objects[0].material.emissiveStrength' times 'emissive'"},
        {"scale.json", R"({"objects": [{"shape": "sphere", "scale": [1e-39, 1, 1]}]})",
         "'objects[0]' has a transform"},
        {"huge.json", R"({"objects": [{"shape": "plane", "size": [3e38, 1], "scale": [4, 1, 1]}]})",
         "'objects[0]' reaches beyond the float range"},
        {"clamp_const.json", R"({"environment": {"constant": [1, 1, 1], "clamp": true}})",
         "'environment.clamp' applies to image environments"},
    };
    for (const Bad &b : cases) {
        std::string msg = loadError(b.name, b.text);
        EXPECT_NE(msg.find(b.mustMention), std::string::npos)
            << b.name << ": expected the error to mention \"" << b.mustMention
            << "\", got: " << msg;
    }
    Scene s = loadScene(writeScene("planes.json", R"({"camera": {"znear": 0.5, "zfar": 50}})"));
    EXPECT_EQ(s.camera.znear, 0.5f);
    EXPECT_EQ(s.camera.zfar, 50.f);
}

TEST(SceneFile, SizesAreHeldToTheMemoryBudget) {
    setMemoryBudget(uint64_t(64) << 20);
    struct Bad {
        const char *name, *text, *mustMention;
    };
    const Bad cases[] = {
        {"rings.json", R"({"objects": [{"shape": "sphere", "rings": 4096}]})",
         "'objects[0].rings' is 4096: the mesh needs 2.3 GiB, over the memory budget of 64 MiB"},
        {"cells.json", R"({"objects": [{"shape": "plane", "cells": 4096}]})",
         "'objects[0].cells' is 4096: the mesh needs"},
        {"resolution.json", R"({"environment": {"constant": [1, 1, 1], "resolution": 16384}})",
         "'environment.resolution' is 16384: the cube map (6 RGB float faces with mips) needs 24 "
         "GiB"},
    };
    for (const Bad &b : cases) {
        std::string msg = loadError(b.name, b.text);
        EXPECT_NE(msg.find(b.mustMention), std::string::npos)
            << b.name << ": expected the error to mention \"" << b.mustMention
            << "\", got: " << msg;
    }
    EXPECT_NO_THROW(loadScene(
        writeScene("rings_ok.json", R"({"objects": [{"shape": "sphere", "rings": 64}]})")));
    setMemoryBudget(0);
    // The estimate is what makeSphere allocates (its arrays are reserved to size).
    const Mesh m = makeSphere(1.f, 32);
    const uint64_t bytes =
        m.positions.capacity() * sizeof(glm::vec3) + m.normals.capacity() * sizeof(glm::vec3) +
        m.tangents.capacity() * sizeof(glm::vec4) + m.uv0.capacity() * sizeof(glm::vec2) +
        m.indices.capacity() * sizeof(uint32_t);
    EXPECT_EQ(sphereBytes(32), bytes);
}

TEST(SceneFile, OnlyRegularFilesAreRead) {
    const std::string dir = test::outputDir("scene_file");
    const std::string fifo = dir + "/pipe.png";
    std::filesystem::remove(fifo);
    ASSERT_EQ(mkfifo(fifo.c_str(), 0644), 0);
    const std::string msg = loadError(
        "fifo_tex.json",
        R"({"objects": [{"shape": "plane", "material": {"baseColorTexture": "pipe.png"}}]})");
    EXPECT_NE(msg.find("'objects[0].material.baseColorTexture' names " + fifo +
                       ", which is not a regular file (a FIFO)"),
              std::string::npos)
        << msg;
    const std::string dev = loadError(
        "dev_tex.json",
        R"({"objects": [{"shape": "plane", "material": {"baseColorTexture": "/dev/zero"}}]})");
    EXPECT_NE(dev.find("(a character device)"), std::string::npos) << dev;
    try {
        loadScene(fifo);
        ADD_FAILURE() << "a FIFO was loaded as a scene";
    } catch (const InputError &e) {
        EXPECT_EQ(e.message(), "is not a regular file (a FIFO); only regular files are read");
    }
}

TEST(SceneFile, InputFilesListWhatWasRead) {
    const std::string dir = test::outputDir("scene_file");
    writeImageFloat(dir + "/inputs_env.exr", Image(8, 4, 3, 1.f));
    writeImage8(dir + "/inputs_tex.png", Image(2, 2, 3, 0.5f));
    const std::string path = writeScene("inputs.json", R"({
      "objects": [{"shape": "plane", "material": {"baseColorTexture": "inputs_tex.png"}}],
      "environment": {"equirect": "inputs_env.exr"}})");
    const Scene s = loadScene(path);
    for (const std::string &f : {path, dir + "/inputs_tex.png", dir + "/inputs_env.exr"})
        EXPECT_NE(std::find(s.inputFiles.begin(), s.inputFiles.end(), f), s.inputFiles.end())
            << f << " is not among the scene's input files";
}

}  // namespace
}  // namespace plumb
