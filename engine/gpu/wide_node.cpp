#include "gpu/wide_node.h"

#include <algorithm>
#include <bit>

#include "core/error.h"

namespace vkm::gpu {
namespace {

// Normal powers of two, so q * 2^e is exact for every 8-bit q and the shader's
// origin + q * 2^e rounds once, fused or not, as this file's does.
constexpr int kMinExponent = -126, kMaxExponent = 127;

float dequantised(float origin, float scale, uint32_t q) { return origin + float(q) * scale; }
// 2^e for a normal exponent, from its bits (std::ldexp's value, without the library call).
float powerOfTwo(int e) { return std::bit_cast<float>(uint32_t(e + 127) << 23); }
double powerOfTwoDouble(int e) { return std::bit_cast<double>(uint64_t(e + 1023) << 52); }
// floor(log2(x)) of a positive normal double: its exponent bits (std::ilogb without the call).
int binaryExponent(double x) { return int((std::bit_cast<uint64_t>(x) >> 52) & 0x7ff) - 1023; }

// The smallest step 2^e whose 255 steps from `origin` reach `top`. The estimate from the extent's
// binary exponent (taken in double: a float box from -3e38 to 3e38 spans more than float holds)
// is at most one off; the loops settle it, so the result is the smallest e whatever the estimate.
// At 2^127, 255 steps overflow to +inf, which reaches any top, so the search always ends.
int stepExponent(float origin, float top) {
  double extent = double(top) - double(origin);
  int e = extent > 0 ? std::clamp(binaryExponent(extent / 255.0) + 1, kMinExponent, kMaxExponent) : kMinExponent;
  while (e > kMinExponent && dequantised(origin, powerOfTwo(e - 1), 255) >= top) --e;
  while (e < kMaxExponent && dequantised(origin, powerOfTwo(e), 255) < top) ++e;
  return e;
}

// The largest q whose value is at most `lo`, and the smallest whose value is at least `hi`; the
// estimate (scale is a power of two, so its reciprocal is exact) is settled by the loops.
uint32_t quantiseDown(float origin, double inverseScale, float scale, float lo) {
  // lo >= origin, so the conversion's truncation is the floor.
  auto q = static_cast<uint32_t>(std::clamp((double(lo) - double(origin)) * inverseScale, 0.0, 255.0));
  while (q < 255 && dequantised(origin, scale, q + 1) <= lo) ++q;
  while (q > 0 && dequantised(origin, scale, q) > lo) --q;
  return q;
}
uint32_t quantiseUp(float origin, double inverseScale, float scale, float hi) {
  double x = std::clamp((double(hi) - double(origin)) * inverseScale, 0.0, 255.0);
  auto q = static_cast<uint32_t>(x);
  q += double(q) < x ? 1 : 0;  // the ceiling (x >= 0)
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
    float scale = powerOfTwo(e);
    double inverseScale = powerOfTwoDouble(-e);
    component(n.origin, a) = origin;
    exponents |= uint32_t(e + 127) << (8 * a);
    uint32_t lower = 0, upper = 0;
    for (size_t c = 0; c < boxes.size(); ++c) {
      lower |= quantiseDown(origin, inverseScale, scale, boxes[c].min[a]) << (8 * c);
      upper |= quantiseUp(origin, inverseScale, scale, boxes[c].max[a]) << (8 * c);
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
