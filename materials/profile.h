// The BRDF profiles of docs/CONVENTIONS.md "Shading models": which Smith term and which Fresnel
// composition a program uses. `learnopengl` is the course's Cook-Torrance (Schlick-GGX G
// with k by light kind); `gltf` is the glTF Sample Viewer's metallic-roughness BRDF with
// height-correlated Smith visibility.
#pragma once

#include <optional>
#include <string>

namespace plumb {

enum class Profile { LearnOpenGL, Gltf };

inline const char *profileName(Profile p) {
    return p == Profile::Gltf ? "gltf" : "learnopengl";
}

inline std::optional<Profile> parseProfile(const std::string &s) {
    if (s == "learnopengl") return Profile::LearnOpenGL;
    if (s == "gltf") return Profile::Gltf;
    return std::nullopt;
}

}  // namespace plumb
