#include "gpu/gpu_scene.h"

#include <cmath>
#include <algorithm>
#include <cstring>

#include "gpu/affine_rows.h"
#include "gpu/layout.h"
#include "scene/image_textures.h"
#include "scene/camera_basis.h"

namespace vkm {
namespace {

template <typename L>
typename L::real4 r4(glm::dvec4 v) {
  using R = typename L::real;
  return {static_cast<R>(v.x), static_cast<R>(v.y), static_cast<R>(v.z), static_cast<R>(v.w)};
}

template <typename L>
typename L::real4 r4(glm::dvec3 v, double w = 0) {
  using R = typename L::real;
  return {static_cast<R>(v.x), static_cast<R>(v.y), static_cast<R>(v.z), static_cast<R>(w)};
}

// The header: camera, background, quality knobs, counts, image and view sizes, mesh addresses.
template <typename L>
typename L::SceneHeader packHeader(const SceneDesc& scene, const PlacedScene& placed, FrameSetup frame,
                                   const MeshAddresses& meshes) {
  // Camera basis: right and up scaled so that ndc in [-1, 1] spans the field of view.
  CameraBasis cam = cameraBasis(scene.camera);
  bool multi = frame.viewCount > 1;
  uint32_t viewHeight = multi ? frame.viewHeight : frame.height;
  double aspect = multi ? double(frame.viewWidth) / double(frame.viewHeight) : double(frame.width) / double(frame.height);

  typename L::SceneHeader h{};
  h.cameraOrigin = r4<L>(scene.camera.position);
  h.cameraRight = r4<L>(cam.right * cam.tanHalfFov * aspect);
  h.cameraUp = r4<L>(cam.up * cam.tanHalfFov);
  h.cameraForward = r4<L>(cam.forward);
  h.background = r4<L>(scene.background);
  h.ambient = r4<L>(scene.ambient);
  // The pixel spread angle sets the footprint of a ray for texture filtering (ray cones).
  double spread = 2.0 * cam.tanHalfFov / double(viewHeight);
  h.quality = r4<L>(glm::dvec3(scene.quality.minContribution, spread, scene.quality.sdfThreshold),
                    scene.quality.sdfMaxDistance);
  h.cutoffs = r4<L>(glm::dvec3(scene.quality.sdfThresholdAbsolute, scene.quality.lightCutoff, 0));
  h.maxDepth = scene.quality.maxDepth;
  h.sdfMaxSteps = scene.quality.sdfMaxSteps;
  h.seed = scene.quality.seed;
  h.samplePattern = static_cast<uint32_t>(scene.quality.sampler);
  auto split = [](uint64_t address, uint32_t& lo, uint32_t& hi) {
    lo = static_cast<uint32_t>(address);
    hi = static_cast<uint32_t>(address >> 32);
  };
  split(meshes.nodes, h.meshNodesLo, h.meshNodesHi);
  split(meshes.triangles, h.meshTrianglesLo, h.meshTrianglesHi);
  split(meshes.infos, h.meshInfosLo, h.meshInfosHi);
  split(meshes.vertices, h.meshVerticesLo, h.meshVerticesHi);
  uint32_t* kindCounts[] = {&h.kindCount0, &h.kindCount1, &h.kindCount2, &h.kindCount3,
                            &h.kindCount4, &h.kindCount5, &h.kindCount6, &h.kindCount7};
  static_assert(kPrimitiveKindCount <= std::size(kindCounts), "SceneHeader counts at most 8 analytic kinds");
  for (size_t k = 0; k < kPrimitiveKindCount; ++k) *kindCounts[k] = placed.kindCounts[k];
  h.lightCount = static_cast<uint32_t>(scene.lights.size());
  h.imageWidth = frame.width;
  h.imageHeight = frame.height;
  h.samplesPerPixel = frame.samplesPerPixel;
  h.strataX = strataColumns(frame.samplesPerPixel);
  h.viewWidth = multi ? frame.viewWidth : frame.width;
  h.viewHeight = viewHeight;
  h.viewsX = multi ? frame.viewsX : 1;
  return h;

}

// Every record is real4 members only (structs.h): how many, by kind.
template <typename L>
constexpr std::array<size_t, kPrimitiveKindCount> recordVectors = {
#define VKM_RECORD_VECTORS_(ID, Kind, kind, KIND, array, ANCHOR) sizeof(typename L::Kind) / sizeof(typename L::real4),
    VKM_ANALYTIC_KINDS(VKM_RECORD_VECTORS_)
#undef VKM_RECORD_VECTORS_
};
#define VKM_RECORD_IS_VECTORS_(ID, Kind, kind, KIND, array, ANCHOR)                                  \
  static_assert(sizeof(gpu::LayoutF::Kind) % sizeof(gpu::LayoutF::real4) == 0 &&                     \
                    sizeof(gpu::LayoutD::Kind) % sizeof(gpu::LayoutD::real4) == 0 &&                 \
                    sizeof(gpu::LayoutF::Kind) <= kMaxRecordVectors * sizeof(gpu::LayoutF::real4), \
                #Kind " must be real4 members only, at most kMaxRecordVectors of them");
VKM_ANALYTIC_KINDS(VKM_RECORD_IS_VECTORS_)
#undef VKM_RECORD_IS_VECTORS_

// The primitive list, each kind's records and the transforms of those kept in object space.
template <typename L>
void packPrimitives(const SceneDesc& scene, const PlacedScene& placed, GpuSceneData& out) {
  std::array<uint32_t, kPrimitiveKindCount> next{};
  uint32_t transformCount = 0;
  for (const PlacedPrimitive& p : placed.primitives) {
    auto kind = static_cast<size_t>(p.kind);
    const PrimitiveDesc& desc = scene.primitives[p.source];
    uint32_t shadowLight = !desc.castsShadows                                  ? VKM_ANY_LIGHT
                           : desc.shapeOfLight != PrimitiveDesc::kNotALightShape ? desc.shapeOfLight
                                                                                 : VKM_NO_LIGHT;
    typename L::Primitive prim{static_cast<uint32_t>(kind), next[kind]++, p.material, VKM_NO_TRANSFORM, shadowLight,
                               0u, 0u, 0u};
    if (p.objectFromWorld) {
      prim.transform = transformCount++;
      auto [row0, row1, row2] = gpu::affineRows<L>(*p.objectFromWorld);
      typename L::Transform t{row0, row1, row2};
      appendBytes(out.transforms, t);
    }
    appendBytes(out.primitives, prim);
    for (size_t v = 0; v < recordVectors<L>[kind]; ++v) appendBytes(out.kinds[kind], r4<L>(p.record[v]));
  }
}

template <typename L>
typename L::SdfObject packSdfObject(const SceneDesc& scene, const SdfObjectDesc& o) {
  BoundingSphere b = sdfBound(o.root);
  typename L::SdfObject g{};
  g.material = o.material;
  if (!scene.quality.sdfBounds) b.radius = -1;  // march the whole ray (to measure what the bounds save)
  g.bound = r4<L>(sdfAnchor(o) - scene.origin, b.radius);  // the anchor is the bound's centre
  g.params = r4<L>(glm::dvec3(o.stepScale, scene.quality.sdfRelaxation, 0));
  return g;
}

template <typename L>
typename L::Material packMaterial(const SceneDesc& scene, const MaterialDesc& m) {
  typename L::Material g{};
  g.flags = (m.specularModel == SpecularModel::Blinn ? VKM_MATERIAL_BLINN : 0u) |
            (m.cullBackFaces ? VKM_MATERIAL_CULL_BACKFACES : 0u);
  g.fresnel = static_cast<uint32_t>(m.fresnel);  // FresnelMode matches VKM_FRESNEL_*
  g.colorAmbient = r4<L>(m.color, m.ka);
  g.specularKs = r4<L>(m.specularColor, m.ks);
  g.diffuseShine = r4<L>(glm::dvec3(m.kd, m.shininess, m.kr), m.kt);
  g.optics = r4<L>(glm::dvec3(m.ior, m.emissionSide.x, m.emissionSide.y), m.emissionSide.z);
  g.emission = r4<L>(m.emission);
  g.fresnelF0 = r4<L>(m.f0);
  g.conductorN = r4<L>(m.conductorN);
  g.conductorK = r4<L>(m.conductorK);
  g.absorption = r4<L>(m.absorption);
  g.texture = static_cast<uint32_t>(m.texture.kind);  // TextureKind matches VKM_TEXTURE_*
  if (m.texture.kind == TextureKind::Image) {
    g.image = imageTextureIndex(scene, m.texture);
    g.trilinear = m.texture.filter == TextureFilter::Trilinear ? 1u : 0u;
  }
  g.textureTarget = m.texture.target == TextureTarget::Specular       ? VKM_TARGET_SPECULAR
                    : m.texture.target == TextureTarget::Transparency ? VKM_TARGET_TRANSPARENCY
                                                                      : VKM_TARGET_DIFFUSE;
  g.textureColor = r4<L>(m.texture.color);
  g.textureScale = {typename L::real(m.texture.scale.x), typename L::real(m.texture.scale.y),
                    typename L::real(m.texture.offset.x), typename L::real(m.texture.offset.y)};
  return g;
}

template <typename L>
typename L::Light packLight(const LightDesc& l) {
  typename L::Light g{};
  g.kind = l.kind == LightKind::Point ? VKM_LIGHT_POINT
           : l.kind == LightKind::Spot ? VKM_LIGHT_SPOT
           : l.kind == LightKind::Warn ? VKM_LIGHT_WARN
                                       : VKM_LIGHT_DIRECTIONAL;
  g.flags = l.castsShadows ? VKM_LIGHT_CASTS_SHADOWS : 0u;
  g.position = r4<L>(l.position, l.penumbra);
  g.direction = r4<L>(l.direction);
  g.intensity = r4<L>(l.intensity);
  g.attenuation = r4<L>(l.attenuation);
  double cone = l.kind == LightKind::Warn ? l.cutoff : l.coneAngle;
  double sinCone = std::sin(glm::radians(cone));
  g.cone = r4<L>(glm::dvec3(std::cos(glm::radians(cone)), l.coneExponent, double(l.samples)),
                 cone >= 90 ? 1.0 : sinCone * sinCone);
  if (l.kind == LightKind::Warn) {
    glm::dvec3 lightY = glm::cross(l.direction, l.right);  // the light's own y axis
    g.gridX = l.grid.x;
    g.gridY = l.grid.y;
    g.extentU = r4<L>(l.right * (0.5 * l.size.x));
    g.extentV = r4<L>(lightY * (0.5 * l.size.y));
    g.flapMin = r4<L>(glm::clamp(l.flapMin, glm::dvec3(-1e30), glm::dvec3(1e30)));
    g.flapMax = r4<L>(glm::clamp(l.flapMax, glm::dvec3(-1e30), glm::dvec3(1e30)));
    // Each of the grid's points carries an equal share of the intensity.
    g.intensity = r4<L>(l.intensity / double(l.grid.x * l.grid.y));
  }
  return g;
}

template <typename L>
GpuSceneData pack(const SceneDesc& scene, const PlacedScene& placed, FrameSetup frame, const MeshAddresses& meshes) {
  GpuSceneData out;
  appendBytes(out.header, packHeader<L>(scene, placed, frame, meshes));
  packPrimitives<L>(scene, placed, out);
  for (const SdfObjectDesc& o : scene.sdfObjects) appendBytes(out.sdfObjects, packSdfObject<L>(scene, o));
  for (const MaterialDesc& m : scene.materials) appendBytes(out.materials, packMaterial<L>(scene, m));
  for (const LightDesc& l : scene.lights) appendBytes(out.lights, packLight<L>(l));
  return out;
}

static_assert(uint32_t(TextureKind::Checker) == VKM_TEXTURE_CHECKER && uint32_t(TextureKind::Noise) == VKM_TEXTURE_NOISE &&
              uint32_t(TextureKind::Image) == VKM_TEXTURE_IMAGE);
static_assert(uint32_t(FresnelMode::Schlick) == VKM_FRESNEL_SCHLICK &&
              uint32_t(FresnelMode::Dielectric) == VKM_FRESNEL_DIELECTRIC &&
              uint32_t(FresnelMode::Conductor) == VKM_FRESNEL_CONDUCTOR);

template <typename L>
Bytes packViewsAs(std::span<const CameraDesc> cameras, FrameSetup frame) {
  Bytes out;
  double aspect = double(frame.viewWidth) / double(frame.viewHeight);
  for (uint32_t v = 0; v < frame.viewCount; ++v) {
    const CameraDesc& c = cameras[std::min<size_t>(v, cameras.size() - 1)];  // unused views repeat the last
    CameraBasis b = cameraBasis(c);
    appendBytes(out, typename L::View{r4<L>(c.position, double(cameras.size())), r4<L>(b.right * b.tanHalfFov * aspect), r4<L>(b.up * b.tanHalfFov),
                                 r4<L>(b.forward)});
  }
  return out;
}

}  // namespace

Bytes packViews(std::span<const CameraDesc> cameras, Precision precision, FrameSetup frame) {
  return precision == Precision::Double ? packViewsAs<gpu::LayoutD>(cameras, frame)
                                        : packViewsAs<gpu::LayoutF>(cameras, frame);
}

uint32_t strataColumns(uint32_t spp) {
  uint32_t best = 1;
  for (uint32_t d = 1; d * d <= spp; ++d)
    if (spp % d == 0) best = d;
  return best;
}

std::array<const Bytes*, GpuSceneData::kArrayCount> GpuSceneData::arrays() const {
  std::array<const Bytes*, kArrayCount> a{&primitives, &transforms, &materials, &lights, &sdfObjects};
  for (size_t k = 0; k < kPrimitiveKindCount; ++k) a[5 + k] = &kinds[k];
  return a;
}

std::array<uint32_t, GpuSceneData::kArrayCount> GpuSceneData::arrayBindings() {
  std::array<uint32_t, kArrayCount> b{VKM_BINDING_PRIMITIVES, VKM_BINDING_TRANSFORMS, VKM_BINDING_MATERIALS,
                                      VKM_BINDING_LIGHTS, VKM_BINDING_SDF_OBJECTS};
  for (uint32_t k = 0; k < kPrimitiveKindCount; ++k) b[5 + k] = VKM_BINDING_FIRST_KIND + k;
  return b;
}

GpuSceneData packScene(const SceneDesc& scene, const PlacedScene& placed, Precision precision, FrameSetup frame,
                       const MeshAddresses& meshes) {
  return precision == Precision::Double ? pack<gpu::LayoutD>(scene, placed, frame, meshes)
                                        : pack<gpu::LayoutF>(scene, placed, frame, meshes);
}

}  // namespace vkm
