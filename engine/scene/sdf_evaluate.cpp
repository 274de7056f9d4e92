// The CPU twin of the generated SDF code: the same formulas in double, for tests and tools.
#include "scene/sdf.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/hash_noise.h"
#include "scene/sdf_node.h"

namespace vkm {
using namespace sdf_detail;
namespace {

// The repeat node's domain map (the GLSL: sdf_emit.cpp, Emitter::emitUnary).
glm::dvec3 repeatDomain(const SdfNode& n, glm::dvec3 p) {
  for (int a = 0; a < 3; ++a) {
    if (n.period[a] <= 0) continue;
    double cell = std::floor(p[a] / n.period[a] + 0.5 * (n.count[a] ? n.count[a] - 1 : 0) + 0.5);
    if (n.count[a]) cell = std::clamp(cell, 0.0, double(n.count[a] - 1)) - 0.5 * (n.count[a] - 1);
    p[a] -= n.period[a] * cell;
  }
  return p;
}

glm::dvec3 rotateDomain(const SdfNode& n, glm::dvec3 p) {
  if (n.op == SdfOp::Twist) {
    double c = std::cos(n.rate * p.y), s = std::sin(n.rate * p.y);
    return {c * p.x - s * p.z, p.y, s * p.x + c * p.z};
  }
  double c = std::cos(n.rate * p.x), s = std::sin(n.rate * p.x);
  return {c * p.x - s * p.y, s * p.x + c * p.y, p.z};
}

// CPU versions of compute/sdf/primitives.glsl.
double sdBox(glm::dvec3 p, glm::dvec3 h) {
  glm::dvec3 q = glm::abs(p) - h;
  return glm::length(glm::max(q, glm::dvec3(0))) + std::min(std::max({q.x, q.y, q.z}), 0.0);
}
double smoothUnion(double a, double b, double k) {
  double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - h * h * k * 0.25;
}

}  // namespace

double evaluateSdf(const SdfNode& n, glm::dvec3 world) {
  glm::dvec3 p(glm::inverse(n.worldFromLocal) * glm::dvec4(world, 1.0));
  double d = 0;
  switch (n.op) {
    case SdfOp::Sphere: d = glm::length(p) - n.radius; break;
    case SdfOp::Box: d = sdBox(p, n.size * 0.5); break;
    case SdfOp::RoundBox: d = sdBox(p, n.size * 0.5 - glm::dvec3(n.radius)) - n.radius; break;
    case SdfOp::Torus: d = glm::length(glm::dvec2(glm::length(glm::dvec2(p.x, p.z)) - n.major, p.y)) - n.minor; break;
    case SdfOp::Capsule: {
      glm::dvec3 pa = p - n.a, ba = n.b - n.a;
      double h = std::clamp(glm::dot(pa, ba) / glm::dot(ba, ba), 0.0, 1.0);
      d = glm::length(pa - ba * h) - n.radius;
      break;
    }
    case SdfOp::Cylinder: {
      glm::dvec2 q = glm::abs(glm::dvec2(glm::length(glm::dvec2(p.x, p.z)), p.y)) - glm::dvec2(n.radius, 0.5 * n.height);
      d = std::min(std::max(q.x, q.y), 0.0) + glm::length(glm::max(q, glm::dvec2(0)));
      break;
    }
    case SdfOp::Plane: d = glm::dot(p, glm::normalize(n.normal)) - n.offset; break;
    case SdfOp::Ellipsoid: d = (glm::length(p / n.radii) - 1) * std::min({n.radii.x, n.radii.y, n.radii.z}); break;
    case SdfOp::Cone:
    case SdfOp::HexPrism:
      fail(ErrorKind::Internal, "evaluateSdf: no CPU reference for this node");
    case SdfOp::Displace: {
      d = evaluateSdf(n.children[0], p);
      double amplitude = n.amplitude, frequency = n.frequency;
      for (uint32_t i = 0; i < n.octaves; ++i, amplitude *= 0.5, frequency *= 2) d += amplitude * noise3(p * frequency);
      break;
    }
    case SdfOp::Repeat: d = evaluateSdf(n.children[0], repeatDomain(n, p)); break;
    case SdfOp::Twist:
    case SdfOp::Bend: d = evaluateSdf(n.children[0], rotateDomain(n, p)); break;
    default: {
      d = evaluateSdf(n.children[0], p);
      for (size_t i = 1; i < n.children.size(); ++i) {
        double c = evaluateSdf(n.children[i], p);
        switch (n.op) {
          case SdfOp::Union: d = std::min(d, c); break;
          case SdfOp::Intersection: d = std::max(d, c); break;
          case SdfOp::Subtraction: d = std::max(d, -c); break;
          case SdfOp::SmoothUnion: d = smoothUnion(d, c, n.k); break;
          case SdfOp::SmoothIntersection: d = -smoothUnion(-d, -c, n.k); break;
          default: d = -smoothUnion(-d, c, n.k); break;
        }
      }
    }
  }
  d *= uniformScale(n.worldFromLocal);
  if (n.onion > 0) d = std::abs(d) - n.onion;
  return d - n.round;
}

double noise3(glm::dvec3 p) { return shared::gradientNoise(p); }

}  // namespace vkm
