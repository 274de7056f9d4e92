#pragma once
// Smooth interpolation of keyframed values: a cubic Hermite spline through the keys with
// Catmull-Rom tangents scaled for uneven key spacing (C1 continuous), constant before the first
// key and after the last.
#include <glm/glm.hpp>

#include <vector>

namespace vkm {

template <typename T>
struct Key {
  double frame;
  T value;
};

template <typename T>
T interpolate(const std::vector<Key<T>>& keys, double frame) {
  if (keys.size() == 1 || frame <= keys.front().frame) return keys.front().value;
  if (frame >= keys.back().frame) return keys.back().value;
  size_t i = 0;
  while (frame > keys[i + 1].frame) ++i;
  const Key<T>& a = keys[i];
  const Key<T>& b = keys[i + 1];
  auto tangent = [&](size_t k) {
    size_t lo = k == 0 ? 0 : k - 1, hi = k + 1 < keys.size() ? k + 1 : k;
    return (keys[hi].value - keys[lo].value) * (1.0 / (keys[hi].frame - keys[lo].frame));
  };
  double span = b.frame - a.frame, s = (frame - a.frame) / span;
  double s2 = s * s, s3 = s2 * s;
  double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  return a.value * h00 + tangent(i) * (h10 * span) + b.value * h01 + tangent(i + 1) * (h11 * span);
}

}  // namespace vkm
