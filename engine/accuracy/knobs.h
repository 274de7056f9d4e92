#pragma once
// The speed/accuracy knobs a sweep can turn, as one table: each knob's name (its CLI flag without
// "--"), which scenes it matters to, the values a sweep tries, and how a value is applied.
#include <map>
#include <string>
#include <vector>

#include "render/render_types.h"
#include "scene/scene_desc.h"

namespace vkm {

struct Knob {
  std::string name;                       // e.g. "spp", "max-depth", "warn-samples"
  std::string trades;                     // what it trades, one line
  bool (*usedBy)(const SceneDesc& scene);
  std::vector<double> sweep;              // values a sweep tries
  double (*current)(const SceneDesc& scene, const RenderSettings& settings);
  void (*apply)(double value, SceneDesc& scene, RenderSettings& settings);
};

const std::vector<Knob>& knobTable();
const Knob* findKnob(const std::string& name);

// Knob values by name; applied in table order.
using KnobValues = std::map<std::string, double>;

void applyKnobs(const KnobValues& values, SceneDesc& scene, RenderSettings& settings);
// "spp=4 max-depth=2" (the scene's own settings: "scene").
std::string describeKnobs(const KnobValues& values);

}  // namespace vkm
