// FrameInputs (src/scene/frame_inputs.h): what one frame gives a program, the values both
// renderers read. Each figure below is the closed form of KHR_lights_punctual or of the
// contract (docs/CONTRACT.md "Uniforms"), computed here, not read from the code.
#include <gtest/gtest.h>

#include <cmath>

#include "materials/lights.h"
#include "scene/frame_inputs.h"
#include "scene/scene.h"

namespace plumb {
namespace {

Scene sceneWithLights() {
    Scene s;
    Light dir;
    dir.type = Light::Type::Directional;
    dir.color = glm::vec3(1.f, 0.5f, 0.25f);
    dir.intensity = 3.f;
    dir.direction = glm::normalize(glm::vec3(0.f, -1.f, -1.f));
    Light point;
    point.type = Light::Type::Point;
    point.color = glm::vec3(0.2f, 0.4f, 0.8f);
    point.intensity = 8.f;
    point.position = glm::vec3(0.f, 2.f, 0.f);
    Light second = point;
    second.position = glm::vec3(5.f, 0.f, 0.f);
    s.lights = {dir, point, second};
    s.environment.intensity = 0.7f;
    return s;
}

TEST(FrameInputs, LightsAsUploaded) {
    const Scene s = sceneWithLights();
    const FrameInputs f = frameInputs(s, nullptr, 0);
    ASSERT_EQ(f.lights.size(), 3u);
    // The single light is the first point light (index 1), not the directional one.
    EXPECT_EQ(f.singleLight, 1);
    // Directional: l is the direction towards the light, E = colour x intensity (lux).
    const LightSample d = illuminate(f.lights[0], glm::vec3(4.f, -3.f, 2.f));
    EXPECT_NEAR(d.l.y, std::sqrt(0.5f), 1e-6f);
    EXPECT_NEAR(d.l.z, std::sqrt(0.5f), 1e-6f);
    EXPECT_NEAR(d.E.x, 3.f, 1e-6f);
    EXPECT_NEAR(d.E.y, 1.5f, 1e-6f);
    EXPECT_TRUE(std::isinf(d.distance));
    // Point at distance 2 straight up: E = I colour / d^2 = 8 colour / 4.
    const LightSample p = illuminate(f.lights[1], glm::vec3(0.f));
    EXPECT_NEAR(p.distance, 2.f, 1e-6f);
    EXPECT_NEAR(p.l.y, 1.f, 1e-6f);
    EXPECT_NEAR(p.E.x, 0.4f, 1e-6f);
    EXPECT_NEAR(p.E.z, 1.6f, 1e-6f);
    EXPECT_FLOAT_EQ(f.environmentIntensity, 0.7f);
}

TEST(FrameInputs, ProgramThatReadsNoLightsGetsNone) {
    ShadeInputs in;
    in.punctualLights = false;
    const FrameInputs f = frameInputs(sceneWithLights(), nullptr, 0, in);
    EXPECT_TRUE(f.lights.empty());
    EXPECT_EQ(f.singleLight, -1);
}

TEST(FrameInputs, PrefilterMaxLodIsTheBoundTablesLevelsMinusOne) {
    const Scene s = sceneWithLights();
    for (int levels : {1, 3, 5, 8})
        EXPECT_EQ(frameInputs(s, nullptr, levels).prefilterMaxLod, float(levels - 1))
            << levels << " levels";
    // No table bound: the course's MAX_REFLECTION_LOD (the value is never read).
    EXPECT_EQ(frameInputs(s, nullptr, 0).prefilterMaxLod, 4.f);
}

TEST(FrameInputs, LightAttenuationMissingKeepsTheSpotCone) {
    // light-attenuation-missing: E = colour x intensity, no 1 / d^2; a spot's cone still
    // applies (the axis points at the shading point: attenuation 1).
    Light spot;
    spot.type = Light::Type::Spot;
    spot.intensity = 5.f;
    spot.position = glm::vec3(0.f, 0.f, 3.f);
    spot.direction = glm::vec3(0.f, 0.f, -1.f);
    Mistakes m;
    m.set(MistakeId::LightAttenuationMissing);
    const LightSample s = illuminate(frameLight(spot), glm::vec3(0.f), m);
    EXPECT_NEAR(s.E.x, 5.f, 1e-6f);
    EXPECT_NEAR(illuminate(frameLight(spot), glm::vec3(0.f)).E.x, 5.f / 9.f, 1e-6f);
    // light-direction-flipped: l from the light towards the point.
    Mistakes f;
    f.set(MistakeId::LightDirectionFlipped);
    EXPECT_NEAR(illuminate(frameLight(spot), glm::vec3(0.f), f).l.z, -1.f, 1e-6f);
}

}  // namespace
}  // namespace plumb
