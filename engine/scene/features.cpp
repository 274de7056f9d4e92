#include "scene/features.h"

#include "scene/placement.h"

namespace vkm {

FeatureSet analyseFeatures(const SceneDesc& scene, const PlacedScene& placed, Precision precision) {
  FeatureSet f;
  for (const PlacedPrimitive& p : placed.primitives) {
    f.primitiveKinds[static_cast<size_t>(p.kind)] = true;
    if (p.objectFromWorld) f.transformedKinds[static_cast<size_t>(p.kind)] = true;
  }
  for (const LightDesc& l : scene.lights) {
    (l.kind == LightKind::Point ? f.pointLights : f.directionalLights) = true;
    f.shadows = f.shadows || (l.castsShadows && !placed.primitives.empty());
  }
  f.precision = precision;
  return f;
}

std::vector<ShaderDefine> FeatureSet::defines() const {
  static const char* kindNames[] = {"SPHERE", "PLANE", "BOX", "DISK", "CYLINDER", "CONE"};
  auto flag = [](bool b) { return std::string(b ? "1" : "0"); };
  std::vector<ShaderDefine> d;
  d.push_back({"VKM_DOUBLE", flag(precision == Precision::Double)});
  bool anyTransform = false;
  for (size_t k = 0; k < 6; ++k) {
    d.push_back({std::string("VKM_HAS_") + kindNames[k], flag(primitiveKinds[k])});
    d.push_back({std::string("VKM_XFORM_") + kindNames[k], flag(transformedKinds[k])});
    anyTransform = anyTransform || transformedKinds[k];
  }
  d.push_back({"VKM_HAS_TRANSFORMS", flag(anyTransform)});
  d.push_back({"VKM_HAS_POINT_LIGHT", flag(pointLights)});
  d.push_back({"VKM_HAS_DIRECTIONAL_LIGHT", flag(directionalLights)});
  d.push_back({"VKM_HAS_SHADOWS", flag(shadows)});
  return d;
}

std::string FeatureSet::describe() const {
  std::string s;
  for (size_t k = 0; k < 6; ++k)
    if (primitiveKinds[k])
      s += std::string(s.empty() ? "" : " ") + primitiveKindName(static_cast<PrimitiveKind>(k)) +
           (transformedKinds[k] ? "(xf)" : "");
  s += " |";
  if (pointLights) s += " point";
  if (directionalLights) s += " directional";
  if (shadows) s += " | shadows";
  s += precision == Precision::Double ? " | double" : " | float";
  return s;
}

}  // namespace vkm
