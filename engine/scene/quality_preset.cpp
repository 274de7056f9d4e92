#include "scene/quality_preset.h"

#include <algorithm>

namespace vkm {

std::optional<QualityPreset> parseQualityPreset(std::string_view name) {
  if (name == "draft") return QualityPreset::Draft;
  if (name == "preview") return QualityPreset::Preview;
  if (name == "final") return QualityPreset::Final;
  if (name == "reference") return QualityPreset::Reference;
  return std::nullopt;
}

const char* qualityPresetName(QualityPreset preset) {
  switch (preset) {
    case QualityPreset::Draft: return "draft";
    case QualityPreset::Preview: return "preview";
    case QualityPreset::Reference: return "reference";
    default: return "final";
  }
}

uint32_t referenceSeed(uint32_t seed) { return seed ^ 0x5eed5eedu; }

Precision applyQualityPreset(SceneDesc& scene, QualityPreset preset) {
  QualityDesc& q = scene.quality;
  auto warnSamples = [&](uint32_t budget) {  // 0: every grid point
    for (LightDesc& l : scene.lights)
      if (l.kind == LightKind::Warn) l.samples = budget;
  };
  switch (preset) {
    case QualityPreset::Draft:  // one sample, one bounce, one Warn point, coarse marching
      scene.samplesPerPixel = 1;
      q.maxDepth = std::min(q.maxDepth, 1u);
      q.minContribution = std::max(q.minContribution, 0.05);
      q.sdfMaxSteps = std::min(q.sdfMaxSteps, 64u);
      q.sdfThreshold *= 4;
      warnSamples(1);
      return Precision::Float;
    case QualityPreset::Preview:  // a few samples and bounces
      scene.samplesPerPixel = std::min(scene.samplesPerPixel, 4u);
      q.maxDepth = std::min(q.maxDepth, 3u);
      q.minContribution = std::max(q.minContribution, 0.01);
      q.sdfThreshold *= 2;
      for (LightDesc& l : scene.lights)
        if (l.kind == LightKind::Warn) l.samples = l.samples == 0 ? 4 : std::min(l.samples, 4u);
      return Precision::Float;
    case QualityPreset::Reference:  // double, many samples, every ray, tight marching
      scene.samplesPerPixel = std::max(scene.samplesPerPixel, kReferenceSamples);
      q.maxDepth = 15;
      q.minContribution = 0;
      q.sdfMaxSteps = std::min(std::max(q.sdfMaxSteps * 8, 1024u), 1u << 20);
      q.sdfThreshold /= 10;
      q.sdfThresholdAbsolute = 0;
      q.lightCutoff = 0;
      q.seed = referenceSeed(q.seed);
      warnSamples(0);
      return Precision::Double;
    default: return Precision::Float;
  }
}

}  // namespace vkm
