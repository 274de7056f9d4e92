#include "gpu/wide_node.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "core/error.h"

namespace vkm::gpu {
namespace {

// Normal powers of two, so q * 2^e is exact for every 8-bit q and the shader's
// origin + q * 2^e rounds once, fused or not, as this file's does.
constexpr int kMinExponent = -126, kMaxExponent = 127;

float dequantised(float origin, float scale, uint32_t q) { return origin + float(q) * scale; }

// The smallest step 2^e whose 255 steps from `origin` reach `top`.
// The extent is taken in double (a float box from -3e38 to 3e38 spans more than float holds) and
// the estimate clamped before it becomes an int. At 2^127, 255 steps overflow to +inf, which
// reaches any top, so the search always ends.
int stepExponent(float origin, float top) {
  double extent = double(top) - double(origin);
  int e = extent > 0 ? int(std::clamp(std::ceil(std::log2(extent / 255.0)), double(kMinExponent), double(kMaxExponent)))
                     : kMinExponent;
  while (e > kMinExponent && dequantised(origin, std::ldexp(1.0f, e - 1), 255) >= top) --e;
  while (e < kMaxExponent && dequantised(origin, std::ldexp(1.0f, e), 255) < top) ++e;
  return e;
}

// The largest q whose value is at most `lo`, and the smallest whose value is at least `hi`.
uint32_t quantiseDown(float origin, float scale, float lo) {
  auto q = static_cast<uint32_t>(std::clamp(std::floor((double(lo) - double(origin)) / double(scale)), 0.0, 255.0));
  while (q < 255 && dequantised(origin, scale, q + 1) <= lo) ++q;
  while (q > 0 && dequantised(origin, scale, q) > lo) --q;
  return q;
}
uint32_t quantiseUp(float origin, float scale, float hi) {
  auto q = static_cast<uint32_t>(std::clamp(std::ceil((double(hi) - double(origin)) / double(scale)), 0.0, 255.0));
  while (q > 0 && dequantised(origin, scale, q - 1) >= hi) --q;
  while (q < 255 && dequantised(origin, scale, q) < hi) ++q;
  return q;
}

float& component(LayoutF::f32x4& v, int a) { return a == 0 ? v.x : a == 1 ? v.y : v.z; }
float component(const LayoutF::f32x4& v, int a) { return a == 0 ? v.x : a == 1 ? v.y : v.z; }
uint32_t bits(float f) { return std::bit_cast<uint32_t>(f); }

}  // namespace

WideNode quantiseWideNode(std::span<const Aabb> boxes, std::span<const uint32_t> refs) {
  if (boxes.empty() || boxes.size() > 4 || refs.size() != boxes.size())
    fail(ErrorKind::Internal, "quantiseWideNode: 1 to 4 children, each with a box and a reference");
  Aabb all;
  for (const Aabb& b : boxes) all.grow(b);
  WideNode n{};
  uint32_t exponents = 0;
  for (int a = 0; a < 3; ++a) {
    float origin = all.min[a];
    int e = stepExponent(origin, all.max[a]);
    float scale = std::ldexp(1.0f, e);
    component(n.origin, a) = origin;
    exponents |= uint32_t(e + 127) << (8 * a);
    uint32_t lower = 0, upper = 0;
    for (size_t c = 0; c < boxes.size(); ++c) {
      lower |= quantiseDown(origin, scale, boxes[c].min[a]) << (8 * c);
      upper |= quantiseUp(origin, scale, boxes[c].max[a]) << (8 * c);
    }
    component(n.lower, a) = std::bit_cast<float>(lower);
    component(n.upper, a) = std::bit_cast<float>(upper);
  }
  n.origin.w = std::bit_cast<float>(exponents);
  float* children[4] = {&n.children.x, &n.children.y, &n.children.z, &n.children.w};
  for (size_t c = 0; c < 4; ++c) *children[c] = std::bit_cast<float>(c < refs.size() ? refs[c] : VKM_BVH_EMPTY);
  return n;
}

Aabb dequantisedBox(const WideNode& node, uint32_t c) {
  Aabb box;
  uint32_t exponents = bits(node.origin.w);
  for (int a = 0; a < 3; ++a) {
    float scale = std::bit_cast<float>(((exponents >> (8 * a)) & 255u) << 23);
    float origin = component(node.origin, a);
    box.min[a] = dequantised(origin, scale, (bits(component(node.lower, a)) >> (8 * c)) & 255u);
    box.max[a] = dequantised(origin, scale, (bits(component(node.upper, a)) >> (8 * c)) & 255u);
  }
  return box;
}

}  // namespace vkm::gpu
