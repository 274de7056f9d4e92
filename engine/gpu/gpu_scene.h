#pragma once
// Packs a placed scene into the byte images of the shared std430 layout, in the build's precision.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "scene/features.h"
#include "scene/placement.h"
#include "scene/scene_desc.h"

namespace vkm {

using Bytes = std::vector<std::byte>;

// Appends a value's bytes (a struct of the shared layout) to a buffer image.
template <typename T>
void appendBytes(Bytes& out, const T& value) {
  size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, &value, sizeof(T));
}

struct FrameSetup {
  uint32_t width = 0, height = 0, samplesPerPixel = 1;
  // Multi-view: viewCount > 1 views of viewWidth x viewHeight tile the width x height image.
  uint32_t viewWidth = 0, viewHeight = 0, viewsX = 1, viewCount = 1;
  bool operator==(const FrameSetup&) const = default;
};

// The scene's buffers: the header and the arrays of compute/shared/constants.h's bindings.
struct GpuSceneData {
  Bytes header;
  Bytes primitives, transforms, materials, lights, sdfObjects;
  std::array<Bytes, kPrimitiveKindCount> kinds;  // each analytic kind's records, by PrimitiveKind

  static constexpr size_t kArrayCount = 5 + kPrimitiveKindCount;
  // The arrays, and their bindings, in one order (upload, update and bind walk them together).
  std::array<const Bytes*, kArrayCount> arrays() const;
  static std::array<uint32_t, kArrayCount> arrayBindings();
};

// Where the mesh arrays live on the device (buffer device addresses), for the header.
struct MeshAddresses {
  uint64_t nodes = 0, triangles = 0, infos = 0, vertices = 0;
};

GpuSceneData packScene(const SceneDesc& scene, const PlacedScene& placed, Precision precision, FrameSetup frame,
                       const MeshAddresses& meshes = {});

// The cameras of a multi-view frame, one View each (camera conventions as in the header).
Bytes packViews(std::span<const CameraDesc> cameras, Precision precision, FrameSetup frame);

// Columns of the stratification grid: the largest divisor of spp not above sqrt(spp).
uint32_t strataColumns(uint32_t samplesPerPixel);

}  // namespace vkm
