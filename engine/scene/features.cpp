#include "scene/features.h"

#include "scene/image_textures.h"
#include "scene/placement.h"

namespace vkm {

FeatureSet analyseFeatures(const SceneDesc& scene, const PlacedScene& placed) {
  FeatureSet f;
  for (const PlacedPrimitive& p : placed.primitives) {
    f.primitiveKinds[static_cast<size_t>(p.kind)] = true;
    if (p.objectFromWorld) f.transformedKinds[static_cast<size_t>(p.kind)] = true;
  }
  for (const MaterialDesc& m : scene.materials) {
    // Only materials some object uses shape the shader (the default material may be unused).
    bool used = false;
    for (const PlacedPrimitive& p : placed.primitives) used = used || &scene.materials[p.material] == &m;
    for (const SdfObjectDesc& o : scene.sdfObjects) used = used || &scene.materials[o.material] == &m;
    for (const MeshInstanceDesc& inst : scene.meshInstances) {
      if (inst.material) {
        used = used || &scene.materials[*inst.material] == &m;
      } else {
        for (uint32_t k : scene.meshes[inst.mesh].materials) used = used || &scene.materials[k] == &m;
      }
    }
    if (used && m.cullBackFaces && !scene.meshInstances.empty()) f.backfaceCulling = true;
    if (!used) continue;
    f.blinn = f.blinn || (m.specularModel == SpecularModel::Blinn && m.ks > 0);
    f.emission = f.emission || m.emission != glm::dvec3(0);
    f.fresnel[static_cast<size_t>(m.fresnel)] = true;
    bool deep = scene.quality.maxDepth > 0;
    f.reflection = f.reflection || (deep && m.kr > 0);
    f.transparency = f.transparency || (m.kt > 0);
    if (m.texture.kind != TextureKind::Image) f.textures[static_cast<size_t>(m.texture.kind)] = true;
    f.absorption = f.absorption || (m.kt > 0 && (m.absorption.x > 0 || m.absorption.y > 0 || m.absorption.z > 0));
    f.texturedTransparency = f.texturedTransparency ||
                             (m.kt > 0 && m.texture.kind != TextureKind::None && m.texture.target == TextureTarget::Transparency);
  }
  for (const PrimitiveDesc& p : scene.primitives)
    f.lightShapes = f.lightShapes || p.shapeOfLight != PrimitiveDesc::kNotALightShape || !p.castsShadows;
  f.imageTextures = static_cast<uint32_t>(imageTextures(scene).size());
  if (!scene.sdfObjects.empty()) {
    f.sdfCode = generateSdfCode(scene.sdfObjects);
    f.sdfCentralNormals = scene.quality.sdfNormals == SdfNormals::Central;
  }
  for (const LightDesc& l : scene.lights) {
    if (l.kind == LightKind::Point) f.pointLights = true;
    if (l.kind == LightKind::Directional) f.directionalLights = true;
    if (l.kind == LightKind::Spot) f.spotLights = true;
    if (l.kind == LightKind::Warn) f.warnLights = true;
    f.shadows = f.shadows || (l.castsShadows && (!placed.primitives.empty() || !scene.sdfObjects.empty() ||
                                                 !scene.meshInstances.empty()));
    f.softShadows = f.softShadows || (l.castsShadows && l.penumbra > 0 && !scene.sdfObjects.empty());
  }
  f.meshes = !scene.meshInstances.empty();
  f.oneMeshInstance = scene.meshInstances.size() == 1;
  f.meshWideNodes = f.meshes && scene.quality.bvhWidth == 4;
  return f;
}

ShaderPlan scenePlan(const SceneDesc& scene, const PlacedScene& placed, Precision precision) {
  ShaderPlan plan{analyseFeatures(scene, placed)};
  plan.precision = precision;
  return plan;
}

bool packetsFit(const ShaderPlan& f) {
  return f.meshes && !f.meshRayQuery && f.meshTexels && f.precision == Precision::Float &&
         !f.reflection && !f.transparency && f.sdfCode.empty() && !f.warnLights && !f.multiView && !f.sdfStats;
}

ShaderPlan uberFeatures(ShaderPlan f) {
  f.primitiveKinds.fill(true);
  f.transformedKinds.fill(true);
  f.pointLights = f.directionalLights = f.spotLights = f.warnLights = true;
  f.blinn = f.emission = f.lightShapes = true;
  f.fresnel.fill(true);
  f.reflection = f.transparency = f.absorption = f.texturedTransparency = true;
  f.textures.fill(true);
  f.shadows = true;
  f.runtimeCounts = true;
  f.constantKnobs = false;
  f.meshPackets = false;  // packets are for direct light only; the über shader has every bounce
  return f;
}

std::vector<ShaderDefine> ShaderPlan::defines() const {
  auto flag = [](bool b) { return std::string(b ? "1" : "0"); };
  std::vector<ShaderDefine> d;
  d.push_back({"VKM_DOUBLE", flag(precision == Precision::Double)});
  bool anyTransform = false;
  for (size_t k = 0; k < kPrimitiveKindCount; ++k) {
    d.push_back({std::string("VKM_HAS_") + kPrimitiveKindDefineNames[k], flag(primitiveKinds[k])});
    d.push_back({std::string("VKM_XFORM_") + kPrimitiveKindDefineNames[k], flag(transformedKinds[k])});
    anyTransform = anyTransform || transformedKinds[k];
  }
  d.push_back({"VKM_HAS_TRANSFORMS", flag(anyTransform)});
  d.push_back({"VKM_HAS_POINT_LIGHT", flag(pointLights)});
  d.push_back({"VKM_HAS_DIRECTIONAL_LIGHT", flag(directionalLights)});
  d.push_back({"VKM_MULTI_VIEW", flag(multiView)});
  d.push_back({"VKM_HAS_SDF", flag(!sdfCode.empty())});
  d.push_back({"VKM_HAS_SOFT_SHADOWS", flag(softShadows)});
  d.push_back({"VKM_SDF_CENTRAL_NORMALS", flag(sdfCentralNormals)});
  d.push_back({"VKM_SDF_STATS", flag(countsSdfSteps())});
  d.push_back({"VKM_AOVS", flag(aovs)});
  d.push_back({"VKM_TRANSPARENT_BACKGROUND", flag(transparentBackground)});
  d.push_back({"VKM_HAS_MESH", flag(meshes)});
  d.push_back({"VKM_MESH_RAYQUERY", flag(meshes && meshRayQuery)});
  d.push_back({"VKM_MESH_TEXELS", flag(meshes && !meshRayQuery && meshTexels)});
  d.push_back({"VKM_MESH_ONE_INSTANCE", flag(meshes && oneMeshInstance)});
  d.push_back({"VKM_BVH_WIDE", flag(meshes && !meshRayQuery && meshWideNodes)});
  d.push_back({"VKM_MESH_PACKETS", flag(meshes && !meshRayQuery && meshTexels && meshPackets)});
  d.push_back({"VKM_PACKET_RAYS", std::to_string(kPacketRays)});
  d.push_back({"VKM_HAS_BACKFACE_CULLING", flag(meshes && backfaceCulling)});
  d.push_back({"VKM_HAS_SPOT_LIGHT", flag(spotLights)});
  d.push_back({"VKM_HAS_WARN_LIGHT", flag(warnLights)});
  d.push_back({"VKM_HAS_SHADOWS", flag(shadows)});
  d.push_back({"VKM_HAS_BLINN", flag(blinn)});
  d.push_back({"VKM_HAS_EMISSION", flag(emission)});
  d.push_back({"VKM_HAS_LIGHT_SHAPES", flag(lightShapes)});
  d.push_back({"VKM_HAS_FRESNEL_SCHLICK", flag(fresnel[1])});
  d.push_back({"VKM_HAS_FRESNEL_DIELECTRIC", flag(fresnel[2])});
  d.push_back({"VKM_HAS_FRESNEL_CONDUCTOR", flag(fresnel[3])});
  d.push_back({"VKM_HAS_REFLECTION", flag(reflection)});
  d.push_back({"VKM_HAS_TRANSPARENCY", flag(transparency)});
  d.push_back({"VKM_HAS_ABSORPTION", flag(absorption)});
  d.push_back({"VKM_HAS_TEXTURED_TRANSPARENCY", flag(transparency && texturedTransparency)});
  d.push_back({"VKM_HAS_CHECKER", flag(textures[1])});
  d.push_back({"VKM_HAS_STRIPES", flag(textures[2])});
  d.push_back({"VKM_HAS_NOISE", flag(textures[3])});
  d.push_back({"VKM_IMAGE_TEXTURE_COUNT", std::to_string(imageTextures)});
  d.push_back({"VKM_HAS_TEXTURES", flag(textures[1] || textures[2] || textures[3] || imageTextures > 0)});
  d.push_back({"VKM_CONSTANT_KNOBS", flag(constantKnobs)});
  d.push_back({"VKM_RUNTIME_COUNTS", flag(runtimeCounts)});
  d.push_back({"VKM_REFINE_LIST", flag(refineList)});
  d.push_back({"VKM_ONE_SAMPLE_PASS", flag(oneSamplePass)});
  d.push_back({"VKM_OUTPUT_ADDRESSES", flag(outputAddresses)});
  return d;
}

std::string ShaderPlan::describe() const {
  std::string s;
  for (size_t k = 0; k < kPrimitiveKindCount; ++k)
    if (primitiveKinds[k])
      s += std::string(s.empty() ? "" : " ") + primitiveKindName(static_cast<PrimitiveKind>(k)) +
           (transformedKinds[k] ? "(xf)" : "");
  s += " |";
  if (pointLights) s += " point";
  if (directionalLights) s += " directional";
  if (spotLights) s += " spot";
  if (warnLights) s += " warn";
  if (blinn) s += " | blinn";
  if (emission) s += " | emission";
  if (lightShapes) s += " | light shapes";
  if (fresnel[1] || fresnel[2] || fresnel[3]) s += " | fresnel";
  if (reflection) s += " | reflection";
  if (transparency) s += absorption ? " | transparency+absorption" : " | transparency";
  if (textures[1] || textures[2] || textures[3] || imageTextures) s += " | textures";
  if (!sdfCode.empty()) s += std::string(" | sdf") + (sdfCentralNormals ? "(central)" : "") + (sdfStats ? "(stats)" : "");
  if (softShadows) s += " | soft shadows";
  if (meshes)
    s += std::string(" | mesh(") +
         (meshRayQuery ? "rayquery"
                       : std::string(meshWideNodes ? "bvh4" : "bvh") + (meshTexels ? ", texels" : "") +
                             (meshPackets ? ", packets" : "")) +
         ")";
  if (shadows) s += " | shadows";
  if (aovs) s += transparentBackground ? " | aovs(alpha)" : " | aovs";
  s += precision == Precision::Double ? " | double" : " | float";
  if (runtimeCounts) s += " | uber";
  if (outputAddresses) s += " | output(addresses)";
  return s;
}

}  // namespace vkm
