#pragma once
// Named sets of quality-knob values (`--quality`): what each trades is documented in
// scenes/README.md ("Quality presets"). Explicit knobs on the command line apply after a preset.
#include <optional>
#include <string>
#include <string_view>

#include "scene/features.h"
#include "scene/scene_desc.h"

namespace vkm {

enum class QualityPreset { Draft, Preview, Final, Reference };

std::optional<QualityPreset> parseQualityPreset(std::string_view name);  // draft preview final reference
const char* qualityPresetName(QualityPreset preset);

// Samples per pixel of a reference unless --spp says otherwise.
inline constexpr uint32_t kReferenceSamples = 256;

// The seed a reference renders with: never the tested render's, so the two share no sample positions.
uint32_t referenceSeed(uint32_t seed);

// Applies the preset to the scene's knobs (final: the scene's own settings, unchanged) and returns
// the precision it renders in (reference: double; the others: float).
Precision applyQualityPreset(SceneDesc& scene, QualityPreset preset);

}  // namespace vkm
