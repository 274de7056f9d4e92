// Compile-time checks that the C++ structs match std430 (and std140 for the header block).
#include "gpu/layout.h"

namespace vkm::gpu {
namespace {

// The primitives' records and transforms.
template <typename L>
constexpr bool checkPrimitiveLayout() {
  constexpr size_t r4 = sizeof(typename L::real4);  // 16 or 32
  using P = typename L::Primitive;
  static_assert(sizeof(P) == 32 && offsetof(P, kind) == 0 && offsetof(P, index) == 4 &&
                offsetof(P, material) == 8 && offsetof(P, transform) == 12 && offsetof(P, shadowLight) == 16);
  static_assert(sizeof(typename L::Sphere) == r4);
  static_assert(sizeof(typename L::Plane) == 2 * r4);
  static_assert(offsetof(typename L::Plane, uvOrigin) == r4);
  static_assert(sizeof(typename L::Box) == 2 * r4 && offsetof(typename L::Box, boxMax) == r4);
  static_assert(sizeof(typename L::Disk) == 2 * r4 && offsetof(typename L::Disk, normal) == r4);
  static_assert(sizeof(typename L::Cylinder) == 2 * r4 && offsetof(typename L::Cylinder, axisHeight) == r4);
  static_assert(sizeof(typename L::Cone) == 3 * r4 && offsetof(typename L::Cone, axisHeight) == r4 &&
                offsetof(typename L::Cone, topRadius) == 2 * r4);
  static_assert(sizeof(typename L::Capsule) == 2 * r4 && offsetof(typename L::Capsule, axisHeight) == r4);
  static_assert(sizeof(typename L::Transform) == 3 * r4 && offsetof(typename L::Transform, row1) == r4 &&
                offsetof(typename L::Transform, row2) == 2 * r4);
  return true;
}

// Materials and lights.
template <typename L>
constexpr bool checkMaterialAndLightLayout() {
  constexpr size_t r4 = sizeof(typename L::real4);  // 16 or 32
  using M = typename L::Material;
  static_assert(offsetof(M, flags) == 0 && offsetof(M, fresnel) == 4 && offsetof(M, texture) == 8 &&
                offsetof(M, textureTarget) == 12 && offsetof(M, image) == 16 && offsetof(M, trilinear) == 20);
  // Eight uints (32 bytes), then real4s: the first at 32 in both precisions.
  constexpr size_t m0 = 32;
  static_assert(offsetof(M, colorAmbient) == m0 && offsetof(M, specularKs) == m0 + r4 &&
                offsetof(M, diffuseShine) == m0 + 2 * r4 && offsetof(M, optics) == m0 + 3 * r4 &&
                offsetof(M, fresnelF0) == m0 + 4 * r4 && offsetof(M, conductorN) == m0 + 5 * r4 &&
                offsetof(M, conductorK) == m0 + 6 * r4 && offsetof(M, absorption) == m0 + 7 * r4 &&
                offsetof(M, textureColor) == m0 + 8 * r4 && offsetof(M, textureScale) == m0 + 9 * r4 &&
                offsetof(M, emission) == m0 + 10 * r4 && sizeof(M) == m0 + 11 * r4);
  // Light: four uints, then real4s aligned to their own size (16 bytes of padding with doubles).
  using Li = typename L::Light;
  static_assert(offsetof(Li, kind) == 0 && offsetof(Li, flags) == 4 && offsetof(Li, gridX) == 8 &&
                offsetof(Li, gridY) == 12);
  static_assert(offsetof(Li, position) == r4 && offsetof(Li, direction) == 2 * r4 &&
                offsetof(Li, intensity) == 3 * r4 && offsetof(Li, attenuation) == 4 * r4 &&
                offsetof(Li, cone) == 5 * r4 && offsetof(Li, extentU) == 6 * r4 &&
                offsetof(Li, extentV) == 7 * r4 && offsetof(Li, flapMin) == 8 * r4 && offsetof(Li, flapMax) == 9 * r4 &&
                sizeof(Li) == 10 * r4);
  return true;
}

template <typename L>
constexpr bool checkHeaderLayout() {
  constexpr size_t r4 = sizeof(typename L::real4);  // 16 or 32
  using H = typename L::SceneHeader;
  static_assert(offsetof(H, cameraOrigin) == 0 && offsetof(H, cameraRight) == r4 && offsetof(H, cameraUp) == 2 * r4 &&
                offsetof(H, cameraForward) == 3 * r4 && offsetof(H, background) == 4 * r4 &&
                offsetof(H, ambient) == 5 * r4 && offsetof(H, quality) == 6 * r4);
  static_assert(offsetof(H, kindCount0) == 7 * r4 && offsetof(H, kindCount1) == 7 * r4 + 4 &&
                offsetof(H, kindCount2) == 7 * r4 + 8 && offsetof(H, kindCount3) == 7 * r4 + 12 &&
                offsetof(H, kindCount4) == 7 * r4 + 16 && offsetof(H, kindCount5) == 7 * r4 + 20 &&
                offsetof(H, kindCount6) == 7 * r4 + 24 && offsetof(H, kindCount7) == 7 * r4 + 28 &&
                offsetof(H, imageWidth) == 7 * r4 + 32 && offsetof(H, imageHeight) == 7 * r4 + 36 &&
                offsetof(H, samplesPerPixel) == 7 * r4 + 40 && offsetof(H, strataX) == 7 * r4 + 44);
  static_assert(offsetof(H, viewWidth) == 7 * r4 + 48 && offsetof(H, seed) == 7 * r4 + 60);
  static_assert(offsetof(H, cutoffs) == 7 * r4 + 64 && offsetof(H, meshNodesLo) == 8 * r4 + 64 &&
                offsetof(H, maxDepth) == 8 * r4 + 96 && offsetof(H, sdfMaxSteps) == 8 * r4 + 100 &&
                offsetof(H, samplePattern) == 8 * r4 + 104 && offsetof(H, lightCount) == 8 * r4 + 108 &&
                offsetof(H, headerPad3) == 8 * r4 + 124 && sizeof(H) == 8 * r4 + 128);
  return true;
}

// Meshes, views, dispatch parameters, SDF objects and probes.
template <typename L>
constexpr bool checkMeshAndPassLayout() {
  constexpr size_t r4 = sizeof(typename L::real4);  // 16 or 32
  static_assert(sizeof(typename L::BvhNode) == 64 && offsetof(typename L::BvhNode, rightMax) == 48);
  // Same size as a binary node: the node array, its texel view and its bounds serve both.
  static_assert(sizeof(typename L::BvhWideNode) == sizeof(typename L::BvhNode) &&
                offsetof(typename L::BvhWideNode, lower) == 16 && offsetof(typename L::BvhWideNode, children) == 48);
  static_assert(sizeof(typename L::MeshTriangle) == 48 && sizeof(typename L::MeshTriangleInfo) == 16 &&
                sizeof(typename L::MeshVertex) == 32);
  using MI = typename L::MeshInstance;
  static_assert(offsetof(MI, row0) == r4 && offsetof(MI, row2) == 3 * r4 && sizeof(MI) == 4 * r4);
  using V = typename L::View;
  static_assert(sizeof(V) == 4 * r4 && offsetof(V, right) == r4 && offsetof(V, up) == 2 * r4 &&
                offsetof(V, forward) == 3 * r4);
  using D = typename L::DispatchParams;
  static_assert(sizeof(D) == 76 && offsetof(D, outputLo) == 44 && offsetof(D, refineHi) == 64 && offsetof(D, aovHi) == 72 && offsetof(D, sampleBegin) == 16 && offsetof(D, counterSlot) == 24 &&
                offsetof(D, firstPass) == 28 && offsetof(D, blocksX) == 32 && offsetof(D, rows) == 40);
  using SO = typename L::SdfObject;
  static_assert(offsetof(SO, material) == 0 && offsetof(SO, bound) == r4 && offsetof(SO, params) == 2 * r4 &&
                sizeof(SO) == 3 * r4);
  using PR = typename L::ProbeRay;
  static_assert(sizeof(PR) == 2 * r4 && offsetof(PR, direction) == r4);
  using PH = typename L::ProbeHit;
  static_assert(offsetof(PH, anyHit) == 4 && offsetof(PH, normalT) == r4 && sizeof(PH) == 2 * r4);
  return true;
}

template <typename L>
constexpr bool checkLayout() {
  return checkPrimitiveLayout<L>() && checkMaterialAndLightLayout<L>() && checkHeaderLayout<L>() &&
         checkMeshAndPassLayout<L>();
}

static_assert(checkLayout<LayoutF>());
static_assert(checkLayout<LayoutD>());

}  // namespace
}  // namespace vkm::gpu
