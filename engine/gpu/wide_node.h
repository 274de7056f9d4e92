#pragma once
// Quantised 4-wide BVH nodes (BvhWideNode in compute/shared/structs.h): children's boxes as 8-bit
// offsets from the node's minimum in power-of-two steps, rounded outward, so the box the shader
// computes (origin + q * 2^e, exact product, one rounding) always holds the child's box.
#include <cstdint>
#include <span>

#include "gpu/layout.h"
#include "mesh/bvh.h"

namespace vkm::gpu {

using WideNode = LayoutF::BvhWideNode;

// A node over 1..4 children: their boxes and references (the rest become VKM_BVH_EMPTY).
WideNode quantiseWideNode(std::span<const Aabb> boxes, std::span<const uint32_t> refs);

// Child `c`'s box as the shader dequantises it.
Aabb dequantisedBox(const WideNode& node, uint32_t c);

}  // namespace vkm::gpu
