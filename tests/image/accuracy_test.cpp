// What the speed/accuracy measurements stand on: references converge, seeds decorrelate sample
// sequences, run-time knobs and the über shader render exactly what the specialized constant
// build renders, and light culling removes exactly the lights below the cut-off.
#include <gtest/gtest.h>

#include "accuracy/image_metrics.h"
#include "scene/quality_preset.h"
#include "scene/scene_loader.h"
#include "support/gpu_test.h"

namespace vkm::test {
namespace {

SceneDesc shipped(const std::string& name, uint32_t w = 64, uint32_t h = 36) {
  SceneDesc s = loadScene(std::string(VKMARCH_TEST_SOURCE_DIR) + "/../scenes/" + name);
  s.width = w;
  s.height = h;
  return s;
}

RenderedImage render(const SceneDesc& scene, RenderSettings settings, FrameStats* stats = nullptr) {
  settings.tileSize = 64;
  return Renderer(gpu(), scene, settings).render(stats);
}

class AccuracyTest : public ValidationGuard {};

// A fixed noisy setting against references of growing sample counts (double, their own seed):
// the reference's noise shrinks, so the measured error falls toward the setting's own.
TEST_F(AccuracyTest, ErrorAgainstGrowingReferencesFalls) {
  SceneDesc scene = shipped("spheres.json", 96, 54);
  RenderSettings test;
  test.samplesPerPixel = 4;
  RenderedImage image = render(scene, test);
  double previous = 1e9;
  for (uint32_t spp : {4u, 16u, 64u, 256u}) {
    SceneDesc ref = scene;
    RenderSettings settings;
    settings.precision = applyQualityPreset(ref, QualityPreset::Reference);
    settings.samplesPerPixel = spp;
    double rmse = compareImages(image, render(ref, settings)).rmse;
    EXPECT_LT(rmse, previous) << "reference of " << spp << " spp";
    previous = rmse;
  }
  EXPECT_GT(previous, 0.0);
}

// Renders with different seeds share no sample positions: the same setting differs in its noisy
// pixels, while seed 0 is the historical sequence (the golden images).
TEST_F(AccuracyTest, SeedsDecorrelateSamples) {
  SceneDesc a = shipped("spheres.json"), b = a;
  b.quality.seed = 7;
  RenderSettings settings;
  settings.samplesPerPixel = 4;
  RenderedImage x = render(a, settings), y = render(b, settings), z = render(a, settings);
  EXPECT_EQ(x.rgb, z.rgb);
  ImageMetrics m = compareImages(x, y);
  EXPECT_GT(m.over1e3, 0.01) << "different seeds, same samples?";
  EXPECT_LT(m.rmse, 0.05);  // the same image, differently sampled
}

// Each scene at 2 spp with the default settings and with `variant`: the same pixels, bit for bit.
void expectSamePixels(std::initializer_list<const char*> names, RenderSettings variant, const char* what) {
  for (const char* name : names) {
    SceneDesc scene = shipped(name);
    RenderSettings base;
    base.samplesPerPixel = variant.samplesPerPixel = 2;
    RenderedImage r = render(scene, base), v = render(scene, variant);
    EXPECT_EQ(r.rgb, v.rgb) << name << ", " << what << ": max diff " << compareImages(r, v).maxAbs;
  }
}

// The default run-time knobs against the same knobs as specialization constants.
TEST_F(AccuracyTest, RuntimeKnobsRenderWhatConstantsRender) {
  RenderSettings constant;
  constant.constantKnobs = true;
  expectSamePixels({"spheres.json", "warn.json", "refraction.json", "textures.json", "sdf.json"}, constant,
                   "specialization constants");
}

// The über shader against the specialized one, on scenes that share its one pipeline (float, no
// image textures, no SDF objects: its cold JIT costs 25-90 s on lavapipe, so one is enough). The
// scenes cover every kind of light and primitive and every material feature between them (box.json
// and reflection.json add none: transforms and spot have boxes, refraction and fresnel mirrors).
// (textures.json, with its own über pipeline, measured a largest difference of 3e-8, one float
// rounding, where LLVM contracts the bigger shader differently.)
TEST_F(AccuracyTest, UberShaderRendersWhatSpecializedRenders) {
  RenderSettings uber;
  uber.uberShader = true;
  expectSamePixels({"spheres.json", "transforms.json", "spot.json", "fresnel.json", "refraction.json", "warn.json",
                    "cone.json"},
                   uber, "über shader");
}

// Light culling: a cut-off above every light sample's radiance leaves the ambient term alone, as
// if the lights were black, and traces no shadow ray; a cut-off of 0 changes nothing.
TEST_F(AccuracyTest, LightCutoffSkipsExactlyTheWeakSamples) {
  SceneDesc scene = shipped("spheres.json"), culled = scene, dark = scene, zero = scene;
  culled.quality.lightCutoff = 1e30;
  for (LightDesc& l : dark.lights) l.intensity = glm::dvec3(0);
  zero.quality.lightCutoff = 0;
  FrameStats culledStats, baseStats;
  RenderedImage base = render(scene, {}, &baseStats);
  EXPECT_EQ(render(culled, {}, &culledStats).rgb, render(dark, {}).rgb);
  EXPECT_EQ(culledStats.secondaryRays, 0u);
  EXPECT_GT(baseStats.secondaryRays, 0u);
  EXPECT_EQ(render(zero, {}).rgb, base.rgb);
}

// Adaptive antialiasing: pixels past the contrast threshold become the mean of the first pass's
// samples and the refinement pass's (its own seed), exactly; the others keep the first pass's
// value; a threshold nothing passes refines nothing.
TEST_F(AccuracyTest, AdaptiveAntialiasingRefinesHighContrastPixelsOnly) {
  SceneDesc scene = shipped("whitted.json", 80, 45);
  RenderSettings one;
  one.samplesPerPixel = 1;
  RenderedImage first = render(scene, one);
  SceneDesc extra = scene;
  extra.quality.seed = refinementSeed(scene.quality.seed);
  RenderSettings sixteen;
  sixteen.samplesPerPixel = 16;
  RenderedImage more = render(extra, sixteen);

  SceneDesc adaptive = scene;
  adaptive.quality.aaThreshold = 0.1;
  adaptive.quality.aaSamples = 16;
  FrameStats stats;
  RenderedImage refined = render(adaptive, one, &stats);
  ASSERT_GT(stats.refinedPixels, 0u);
  ASSERT_LT(stats.refinedPixels, uint64_t(80 * 45));
  uint64_t changed = 0;
  for (size_t p = 0; p < size_t(80 * 45); ++p) {
    bool same = true;
    for (int c = 0; c < 3; ++c) same = same && refined.rgb[p * 3 + c] == first.rgb[p * 3 + c];
    if (same) continue;
    ++changed;
    for (int c = 0; c < 3; ++c)
      EXPECT_FLOAT_EQ(refined.rgb[p * 3 + c], (first.rgb[p * 3 + c] + 16 * more.rgb[p * 3 + c]) / 17) << "pixel " << p;
  }
  EXPECT_LE(changed, stats.refinedPixels);
  EXPECT_GT(changed, stats.refinedPixels / 2);  // a refined pixel rarely keeps its value exactly

  adaptive.quality.aaThreshold = 1.0;  // no pair of display values differs by more than 1
  FrameStats none;
  EXPECT_EQ(render(adaptive, one, &none).rgb, first.rgb);
  EXPECT_EQ(none.refinedPixels, 0u);
}

}  // namespace
}  // namespace vkm::test
