// The per-pixel outputs (accumulator, SDF step counts, refinement list) reached by device address,
// as images past maxStorageBufferRange use them, give exactly what the bound buffers give.
#include <gtest/gtest.h>

#include "render/renderer.h"
#include "scene/scene_loader.h"
#include "support/gpu_test.h"

namespace vkm::test {
namespace {

SceneDesc shipped(const std::string& name, uint32_t w, uint32_t h) {
  SceneDesc s = loadScene(std::string(VKMARCH_TEST_SOURCE_DIR) + "/../scenes/" + name);
  s.width = w;
  s.height = h;
  return s;
}

class OutputBuffersTest : public ValidationGuard {};

TEST_F(OutputBuffersTest, AddressedOutputsEqualBoundOutputs) {
  if (!gpu().info().bufferDeviceAddress) GTEST_SKIP() << gpu().info().name << " has no bufferDeviceAddress";
  // SDF step counts and adaptive antialiasing (the refinement list) on one scene; mesh packets on another.
  SceneDesc sdf = shipped("sdf_showcase.json", 80, 45);
  sdf.quality.aaThreshold = 0.05;
  sdf.quality.aaSamples = 4;
  for (const SceneDesc& scene : {sdf, shipped("mesh.json", 64, 36)}) {
    SCOPED_TRACE(scene.file);
    RenderSettings settings;
    settings.tileSize = 32;  // several tiles: the addressed writes land at every tile's offset
    settings.sdfStats = !scene.sdfObjects.empty();
    RenderSettings addressed = settings;
    addressed.outputAddresses = true;
    FrameStats boundStats, addressedStats;
    Renderer boundRenderer(gpu(), scene, settings), addressedRenderer(gpu(), scene, addressed);
    EXPECT_EQ(boundRenderer.setupStats().features.find("output(addresses)"), std::string::npos);
    EXPECT_NE(addressedRenderer.setupStats().features.find("output(addresses)"), std::string::npos);
    RenderedImage a = boundRenderer.render(&boundStats), b = addressedRenderer.render(&addressedStats);
    EXPECT_EQ(a.rgb, b.rgb);
    EXPECT_EQ(a.sdfSteps, b.sdfSteps);
    EXPECT_EQ(boundStats.tracedRays, addressedStats.tracedRays);
    EXPECT_EQ(boundStats.refinedPixels, addressedStats.refinedPixels);
    if (!scene.sdfObjects.empty()) {
      EXPECT_GT(boundStats.refinedPixels, 0u) << "the refinement pass ran";
      EXPECT_GT(boundStats.sdf.steps, 0u);
      EXPECT_EQ(boundStats.sdf.steps, addressedStats.sdf.steps);
    }
  }
}

// A frame handed back by recycle() lends the next frame its memory: the same pixels as a frame
// rendered into fresh memory, in the recycled block, and a recycled frame of another size (a
// bigger or a smaller one) leaves the next frame whole.
TEST_F(OutputBuffersTest, RecycledFramesGiveTheSamePixels) {
  SceneDesc scene = shipped("spheres.json", 96, 54);
  Renderer renderer(gpu(), scene, RenderSettings{});
  RenderedImage fresh = renderer.render();
  RenderedImage first = renderer.render();
  const float* block = first.rgb.data();
  renderer.recycle(std::move(first));
  RenderedImage second = renderer.render();
  EXPECT_EQ(second.rgb.data(), block) << "the recycled memory was not reused";
  EXPECT_EQ(second.rgb, fresh.rgb);
  for (uint32_t w : {192u, 32u}) {
    RenderedImage other;
    other.rgb.assign(size_t(w) * w * 3, 7.0f);  // stale values where the frame has no pixel of its own
    renderer.recycle(std::move(other));
    RenderedImage next = renderer.render();
    EXPECT_EQ(next.rgb, fresh.rgb) << "after recycling a frame of " << w << " x " << w;
  }
}

}  // namespace
}  // namespace vkm::test
