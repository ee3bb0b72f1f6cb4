# glTF loading and tangent generation (src/scene/gltf_loader.cpp, src/scene/tangents.cpp).
plumb_test(gltf_test SOURCES gltf_loader_test.cpp tangents_test.cpp
           DEPS plumb_scene nlohmann_json::nlohmann_json)
