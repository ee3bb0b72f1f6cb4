# glTF loading and tangent generation (src/scene/gltf_loader.cpp, src/scene/tangents.cpp).
plumb_test(gltf_test SOURCES gltf_loader_test.cpp tangents_test.cpp
           DEPS plumb_scene nlohmann_json::nlohmann_json)
plumb_test_labels(gltf_test TESTS GltfLoader.OrientationTestWorldTransforms
                  GltfLoader.TruncatedGlbIsInputError GltfLoader.CorruptedGlbNeverCrashes
                  LABELS assets)
plumb_test_labels(gltf_test TESTS GltfLoader.AllSharedModelsLoad GltfLoader.TexturesDecodedByRole
                  Tangents.OrthonormalFramesOnAllModels Tangents.MatchStoredOn* LABELS assets slow)
