// Light you can see: emissive materials (I = E + ...) and lights' shapes, against closed forms.
// Scenes are 33 x 33 so the centre pixel's camera ray goes exactly through look_at.
#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "scene/scene_loader.h"
#include "support/gpu_test.h"

namespace vkm::test {
namespace {

class EmissionTest : public ValidationGuard {};

SceneDesc scene(const std::string& body) {
  return parseScene(R"({"image": {"width": 33, "height": 33}, "background": 0, )" + body + "}", "<test>");
}

void expectRgb(glm::dvec3 got, glm::dvec3 want, double tolerance, const std::string& what) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], tolerance) << what << ", channel " << c;
}

// Seen head-on, an emissive plane is its emission E (no light, no ambient: k_a = 0); seen in a
// mirror of k_r = 0.5, half of it.
TEST_F(EmissionTest, EmissivePlaneHeadOnAndInAMirror) {
  const glm::dvec3 e(0.3, 0.5, 0.7);
  SceneDesc direct = scene(R"("camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
    "materials": {"glow": {"color": 0, "ka": 0, "kd": 0, "emission": [0.3, 0.5, 0.7]}},
    "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1], "material": "glow"}])");
  SceneDesc mirrored = scene(R"("camera": {"position": [0, 0, 5], "look_at": [0, 0, 0]},
    "materials": {"glow": {"color": 0, "ka": 0, "kd": 0, "emission": [0.3, 0.5, 0.7]},
                  "mirror": {"color": 0, "ka": 0, "kd": 0, "kr": 0.5}},
    "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1], "material": "mirror"},
                {"type": "plane", "point": [0, 0, 10], "normal": [0, 0, -1], "material": "glow"}])");
  for (Precision p : {Precision::Float, Precision::Double}) {
    expectRgb(pixel(renderScene(direct, p), 16, 16), e, 1e-6, "head-on");
    expectRgb(pixel(renderScene(mirrored, p), 16, 16), 0.5 * e, 1e-6, "in the mirror");
  }
}

// A Warn light's panel seen from below is the emitter's intensity; from above, its back, black.
// The panel does not shadow its own light (the floor under it reads as without the panel), and
// the flaps still cut the light (a floor point outside them gets nothing).
TEST_F(EmissionTest, WarnPanelShowsTheEmitterAndItsFlapsStillCut) {
  auto room = [](const std::string& camera, bool shape) {
    return scene(camera + R"(, "ambient": 0,
      "materials": {"floor": {"color": 1, "ka": 0, "kd": 1}},
      "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "floor"}],
      "lights": [{"type": "warn", "position": [0, 3, 0], "direction": [0, -1, 0], "size": [2, 2],
                  "intensity": [0.8, 0.6, 0.4], "grid": [4, 4], "flaps": {"x": [-1, 1]})" +
                 std::string(shape ? R"(, "shape": {"type": "panel"})" : "") + "}]");
  };
  const std::string below = R"("camera": {"position": [0, 0.5, 0], "look_at": [0, 3, 0], "up": [0, 0, -1]})";
  const std::string above = R"("camera": {"position": [0, 5, 0], "look_at": [0, 3, 0], "up": [0, 0, -1]})";
  expectRgb(pixel(renderScene(room(below, true)), 16, 16), {0.8, 0.6, 0.4}, 1e-6, "the panel from below");
  expectRgb(pixel(renderScene(room(above, true)), 16, 16), {0, 0, 0}, 1e-6, "the panel's back");
  const std::string floor = R"("camera": {"position": [0, 2, 2], "look_at": [0, 0, 0]})";
  const std::string outside = R"("camera": {"position": [2.5, 2, 2], "look_at": [2.5, 0, 0]})";
  glm::dvec3 lit = pixel(renderScene(room(floor, true)), 16, 16);
  EXPECT_GT(lit.x, 0.05) << "the floor under the panel is lit";
  expectRgb(lit, pixel(renderScene(room(floor, false)), 16, 16), 1e-6, "under its own panel, as without it");
  expectRgb(pixel(renderScene(room(outside, true)), 16, 16), {0, 0, 0}, 1e-6, "outside the flaps");
}

// A lamp's sphere does not shadow its own light, but shadows the other lights like any object,
// unless it casts no shadows. Closed form at the floor point under both lights (N.L = 1, k_d = 1,
// attenuation 1): each unshadowed light adds its intensity.
TEST_F(EmissionTest, LampShapeShadowsOtherLightsOnly) {
  auto lamp = [](const std::string& shape) {
    return scene(R"("camera": {"position": [0, 1, 3], "look_at": [0, 0, 0]}, "ambient": 0,
      "materials": {"floor": {"color": 1, "ka": 0, "kd": 1}},
      "objects": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 1, 0], "material": "floor"}],
      "lights": [{"type": "point", "position": [0, 2, 0], "intensity": 0.5)" + shape + R"(},
                 {"type": "point", "position": [0, 4, 0], "intensity": 0.25}])");
  };
  SceneDesc plain = lamp(""), shaded = lamp(R"(, "shape": {"type": "sphere", "radius": 0.3})"),
            open = lamp(R"(, "shape": {"type": "sphere", "radius": 0.3, "shadows": false})");
  EXPECT_EQ(shaded.primitives.size(), 2u) << "the shape is a primitive of the scene";
  for (Precision p : {Precision::Float, Precision::Double}) {
    EXPECT_NEAR(pixel(renderScene(plain, p), 16, 16).x, 0.75, 1e-6) << "both lights";
    EXPECT_NEAR(pixel(renderScene(shaded, p), 16, 16).x, 0.5, 1e-6) << "the lamp's own light only";
    EXPECT_NEAR(pixel(renderScene(open, p), 16, 16).x, 0.75, 1e-6) << "a shape that casts no shadows";
  }
  // Seen by the camera, the lamp is its light's intensity.
  SceneDesc look = lamp(R"(, "shape": {"type": "sphere", "radius": 0.3})");
  look.camera.lookAt = {0, 2, 0};
  expectRgb(pixel(renderScene(look), 16, 16), glm::dvec3(0.5), 1e-6, "the lamp");
}

TEST(LightShapeParsing, ShapesFitTheirLights) {
  auto errorOf = [](const std::string& light) {
    try {
      parseScene(R"({"lights": [)" + light + "]}", "s.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(errorOf(R"({"type": "point", "position": [0, 1, 0], "shape": {"type": "disk"}})"),
            "s.json: /lights/0/shape/type: a point light has no direction for a disk to face: use a sphere");
  EXPECT_EQ(errorOf(R"({"type": "warn", "position": [0, 1, 0], "direction": [0, -1, 0], "shape": {"radius": 1}})"),
            "s.json: /lights/0/shape/radius: a Warn light's panel is its emitter rectangle (size), it has no radius");
  EXPECT_EQ(errorOf(R"({"type": "directional", "direction": [0, -1, 0], "shape": {}})"),
            "s.json: /lights/0/shape: a directional light is infinitely far: it has no shape");
  EXPECT_EQ(errorOf(R"({"type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0],
                        "shape": {"type": "disk", "radius": 0.2, "material": "nope"}})"),
            "s.json: /lights/0/shape/material: unknown material 'nope'");
}

}  // namespace
}  // namespace vkm::test
