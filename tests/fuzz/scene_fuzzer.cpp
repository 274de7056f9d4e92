// libFuzzer target: scene files. Every input either parses, places and generates its SDF code,
// or fails with vkm::Error (the one-line message a user sees); anything else (a crash, another
// exception, a hang, generated GLSL with a non-finite number) is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/error.h"
#include "scene/features.h"
#include "scene/placement.h"
#include "scene/scene_loader.h"
#include "scene/sdf.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  try {
    // Relative mesh and texture paths resolve in this folder (the seeds use ../../scenes/...).
    vkm::SceneDesc scene = vkm::parseScene(text, VKMARCH_FUZZ_DIR "/fuzz.json");
    vkm::PlacedScene placed = vkm::placeScene(scene);
    (void)vkm::analyseFeatures(scene, placed);
    std::string code = vkm::generateSdfCode(scene.sdfObjects);
    for (const char* bad : {"R(nan", "R(-nan", "R(inf", "R(-inf"})
      if (code.find(bad) != std::string::npos) std::abort();
  } catch (const vkm::Error&) {
  }
  return 0;
}
