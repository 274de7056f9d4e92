#include "accuracy/knobs.h"

#include <cstdio>

namespace vkm {
namespace {

bool always(const SceneDesc&) { return true; }
bool hasSecondaryRays(const SceneDesc& s) {
  for (const MaterialDesc& m : s.materials)
    if (m.kr > 0 || m.kt > 0) return true;
  return false;
}
bool hasWarn(const SceneDesc& s) {
  for (const LightDesc& l : s.lights)
    if (l.kind == LightKind::Warn) return true;
  return false;
}
bool hasSdf(const SceneDesc& s) { return !s.sdfObjects.empty(); }
bool hasAttenuatedLights(const SceneDesc& s) {
  for (const LightDesc& l : s.lights)
    if (l.kind != LightKind::Directional && (l.attenuation.y > 0 || l.attenuation.z > 0)) return true;
  return false;
}

uint32_t firstWarn(const SceneDesc& s, uint32_t LightDesc::*field) {
  for (const LightDesc& l : s.lights)
    if (l.kind == LightKind::Warn) return l.*field;
  return 0;
}

const std::vector<Knob> kKnobs = {
    {"spp", "samples per pixel: antialiasing and every sampled effect, cost linear", always,
     {1, 2, 4, 8, 16, 32, 64},
     [](const SceneDesc& s, const RenderSettings& r) { return double(r.samplesPerPixel ? r.samplesPerPixel : s.samplesPerPixel); },
     [](double v, SceneDesc&, RenderSettings& r) { r.samplesPerPixel = uint32_t(v); }},
    {"max-depth", "reflection and refraction bounces", hasSecondaryRays, {0, 1, 2, 3, 5, 8},
     [](const SceneDesc& s, const RenderSettings&) { return double(s.quality.maxDepth); },
     [](double v, SceneDesc& s, RenderSettings&) { s.quality.maxDepth = uint32_t(v); }},
    {"min-contribution", "secondary rays weighing less are not traced", hasSecondaryRays, {0, 1e-3, 1e-2, 0.05, 0.2},
     [](const SceneDesc& s, const RenderSettings&) { return s.quality.minContribution; },
     [](double v, SceneDesc& s, RenderSettings&) { s.quality.minContribution = v; }},
    {"warn-samples", "Warn grid points shadow-tested per camera sample (0: all)", hasWarn, {1, 2, 4, 8, 0},
     [](const SceneDesc& s, const RenderSettings&) { return double(firstWarn(s, &LightDesc::samples)); },
     [](double v, SceneDesc& s, RenderSettings&) {
       for (LightDesc& l : s.lights)
         if (l.kind == LightKind::Warn) l.samples = uint32_t(v);
     }},
    {"sdf-max-steps", "sphere-tracing steps per ray and object", hasSdf, {16, 32, 64, 128, 256, 512},
     [](const SceneDesc& s, const RenderSettings&) { return double(s.quality.sdfMaxSteps); },
     [](double v, SceneDesc& s, RenderSettings&) { s.quality.sdfMaxSteps = uint32_t(v); }},
    {"sdf-threshold", "SDF hit threshold relative to t", hasSdf, {1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5},
     [](const SceneDesc& s, const RenderSettings&) { return s.quality.sdfThreshold; },
     [](double v, SceneDesc& s, RenderSettings&) { s.quality.sdfThreshold = v; }},
    {"sdf-relaxation", "over-relaxation of sphere tracing (1: plain)", hasSdf, {1.0, 1.2, 1.5, 1.8},
     [](const SceneDesc& s, const RenderSettings&) { return s.quality.sdfRelaxation; },
     [](double v, SceneDesc& s, RenderSettings&) { s.quality.sdfRelaxation = v; }},
    {"light-cutoff", "light samples weaker than this are skipped with their shadow ray", hasAttenuatedLights,
     {0, 1e-3, 1e-2, 0.05},
     [](const SceneDesc& s, const RenderSettings&) { return s.quality.lightCutoff; },
     [](double v, SceneDesc& s, RenderSettings&) { s.quality.lightCutoff = v; }},
    {"aa-threshold", "adaptive antialiasing: contrast above which a pixel gets aa-samples (16) more samples (0: off)",
     always, {0, 0.3, 0.1, 0.03},
     [](const SceneDesc& s, const RenderSettings&) { return s.quality.aaThreshold; },
     [](double v, SceneDesc& s, RenderSettings&) { s.quality.aaThreshold = v; }},
    {"sampler", "sample pattern: 0 stratified, 1 regular grid, 2 scrambled Sobol", always, {0, 1, 2},
     [](const SceneDesc& s, const RenderSettings&) { return double(s.quality.sampler); },
     [](double v, SceneDesc& s, RenderSettings&) { s.quality.sampler = static_cast<SamplerKind>(uint32_t(v)); }},
    {"precision", "shader arithmetic: 0 float, 1 double", always, {0, 1},
     [](const SceneDesc&, const RenderSettings& r) { return r.precision == Precision::Double ? 1.0 : 0.0; },
     [](double v, SceneDesc&, RenderSettings& r) { r.precision = v > 0.5 ? Precision::Double : Precision::Float; }},
};

}  // namespace

const std::vector<Knob>& knobTable() { return kKnobs; }

const Knob* findKnob(const std::string& name) {
  for (const Knob& k : kKnobs)
    if (k.name == name) return &k;
  return nullptr;
}

void applyKnobs(const KnobValues& values, SceneDesc& scene, RenderSettings& settings) {
  for (const Knob& k : kKnobs)
    if (auto it = values.find(k.name); it != values.end()) k.apply(it->second, scene, settings);
}

std::string describeKnobs(const KnobValues& values) {
  if (values.empty()) return "scene";
  std::string s;
  for (const Knob& k : kKnobs) {
    auto it = values.find(k.name);
    if (it == values.end()) continue;
    char text[64];
    if (k.name == "precision") std::snprintf(text, sizeof text, "%s", it->second > 0.5 ? "double" : "float");
    else if (k.name == "sampler")
      std::snprintf(text, sizeof text, "%s", it->second > 1.5 ? "sobol" : it->second > 0.5 ? "regular" : "stratified");
    else std::snprintf(text, sizeof text, "%s=%g", k.name.c_str(), it->second);
    s += (s.empty() ? "" : " ") + std::string(text);
  }
  return s;
}

}  // namespace vkm
