// An SDF tree's bounding sphere and Lipschitz bound, and the step scale derived from them.
#include "scene/sdf.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "scene/sdf_node.h"

namespace vkm {
using namespace sdf_detail;
namespace {

// The Lipschitz constant of node n over `region` (a sphere in n's parent frame; radius < 0:
// everywhere). Primitives and the CSG operations keep 1; deformations multiply by the norm of
// their Jacobian over the region, displacement adds the noise's slope.
double lipschitz(const SdfNode& n, BoundingSphere region, const std::string& file) {
  if (n.stepScale > 0) return 1 / n.stepScale;
  if (region.radius >= 0) {
    region.center = glm::dvec3(glm::inverse(n.worldFromLocal) * glm::dvec4(region.center, 1.0));
    region.radius /= uniformScale(n.worldFromLocal);
  }
  switch (n.op) {
    case SdfOp::Displace:
      return lipschitz(n.children[0], region, file) + std::abs(n.amplitude) * n.frequency * kNoiseLipschitz * n.octaves;
    case SdfOp::Repeat: {
      // The child sees |q| <= period / 2 along infinitely repeated axes, and at most max(period / 2,
      // |p|) along the others: a box around the origin, held in a sphere.
      glm::dvec3 extent(0);
      bool bounded = true;
      for (int a = 0; a < 3; ++a) {
        double cell = n.period[a] > 0 ? 0.5 * n.period[a] : 0;
        if (n.period[a] > 0 && n.count[a] == 0) extent[a] = cell;
        else if (region.radius >= 0) extent[a] = std::max(cell, std::abs(region.center[a]) + region.radius);
        else bounded = false;
      }
      return lipschitz(n.children[0], {glm::dvec3(0), bounded ? glm::length(extent) : -1.0}, file);
    }
    case SdfOp::Twist:
    case SdfOp::Bend: {
      bool twist = n.op == SdfOp::Twist;
      if (region.radius < 0)
        failAt(file, n.where + "/step_scale",
               std::string("a ") + (twist ? "twist" : "bend") +
                   " in an unbounded object needs a declared step_scale (its distortion grows without bound)");
      const glm::dvec3& c = region.center;
      double radial = (twist ? std::hypot(c.x, c.z) : std::hypot(c.x, c.y)) + region.radius;
      double half = 0.5 * std::abs(n.rate) * radial;  // |J| = k rho / 2 + sqrt(1 + (k rho / 2)^2)
      BoundingSphere child{twist ? glm::dvec3(0, c.y, 0) : glm::dvec3(0, 0, c.z), std::hypot(radial, region.radius)};
      return (half + std::sqrt(1 + half * half)) * lipschitz(n.children[0], child, file);
    }
    default: {
      double l = 1;
      for (const SdfNode& child : n.children) l = std::max(l, lipschitz(child, region, file));
      return l;
    }
  }
}

// A leaf shape's sphere, in its local space.
BoundingSphere shapeBound(const SdfNode& n) {
  switch (n.op) {
    case SdfOp::Sphere: return {glm::dvec3(0), n.radius};
    case SdfOp::Box:
    case SdfOp::RoundBox: return {glm::dvec3(0), glm::length(n.size) * 0.5};
    case SdfOp::Torus: return {glm::dvec3(0), n.major + n.minor};
    case SdfOp::Capsule: return {(n.a + n.b) * 0.5, glm::length(n.b - n.a) * 0.5 + n.radius};
    case SdfOp::Cylinder:
    case SdfOp::Cone: return {glm::dvec3(0), std::hypot(n.radius, 0.5 * n.height)};
    case SdfOp::HexPrism: return {glm::dvec3(0), std::hypot(n.radius * 1.1547005383792515, 0.5 * n.height)};
    case SdfOp::Ellipsoid: return {glm::dvec3(0), std::max({n.radii.x, n.radii.y, n.radii.z})};
    default: fail(ErrorKind::Internal, "shapeBound: not a leaf shape");
  }
}

// A finite repetition of a bounded child: its sphere grown by the copies' half extent; infinite
// repetition (a count of 0) is unbounded.
BoundingSphere repeatBound(const SdfNode& n, BoundingSphere child) {
  if (child.radius < 0) return {};
  glm::dvec3 halfExtent(0);
  for (int a = 0; a < 3; ++a) {
    if (n.period[a] <= 0) continue;
    if (n.count[a] == 0) return {};  // infinite
    halfExtent[a] = 0.5 * n.period[a] * (n.count[a] - 1);
  }
  child.radius += glm::length(halfExtent);
  return child;
}

// Twist (about y) and bend (about z) rotate about an axis through the origin: distances to it
// stay, so the child's sphere becomes one on the axis holding every rotation of it.
BoundingSphere rotatedBound(bool twist, const BoundingSphere& b) {
  double axial = twist ? b.center.y : b.center.z;
  double radial = (twist ? glm::length(glm::dvec2(b.center.x, b.center.z)) : glm::length(glm::dvec2(b.center))) + b.radius;
  return {twist ? glm::dvec3(0, axial, 0) : glm::dvec3(0, 0, axial), std::hypot(radial, b.radius)};
}

// A sphere around every one of `all` (centred on their mean).
BoundingSphere enclosing(const std::vector<BoundingSphere>& all) {
  glm::dvec3 center(0);
  for (const BoundingSphere& s : all) center += s.center / double(all.size());
  double r = 0;
  for (const BoundingSphere& s : all) r = std::max(r, glm::length(s.center - center) + s.radius);
  return {center, r};
}

}  // namespace

BoundingSphere sdfBound(const SdfNode& n) {
  BoundingSphere b;
  switch (n.op) {
    case SdfOp::Sphere:
    case SdfOp::Box:
    case SdfOp::RoundBox:
    case SdfOp::Torus:
    case SdfOp::Capsule:
    case SdfOp::Cylinder:
    case SdfOp::Cone:
    case SdfOp::HexPrism:
    case SdfOp::Ellipsoid: b = shapeBound(n); break;
    case SdfOp::Plane: return {};  // unbounded
    case SdfOp::Displace: {
      b = sdfBound(n.children[0]);
      if (b.radius < 0) return {};
      b.radius += std::abs(n.amplitude) * kNoiseMax * (2 - std::ldexp(1.0, 1 - int(n.octaves)));
      break;
    }
    case SdfOp::Repeat:
      b = repeatBound(n, sdfBound(n.children[0]));
      if (b.radius < 0) return {};
      break;
    case SdfOp::Twist:
    case SdfOp::Bend:
      b = sdfBound(n.children[0]);
      if (b.radius < 0) return {};
      b = rotatedBound(n.op == SdfOp::Twist, b);
      break;
    case SdfOp::Intersection:
    case SdfOp::SmoothIntersection: {  // inside every child: the smallest bounded child bounds it
      for (const SdfNode& c : n.children) {
        BoundingSphere cb = sdfBound(c);
        if (cb.radius >= 0 && (b.radius < 0 || cb.radius < b.radius)) b = cb;
      }
      if (b.radius < 0) return {};
      break;
    }
    case SdfOp::Subtraction:
    case SdfOp::SmoothSubtraction: b = sdfBound(n.children[0]); if (b.radius < 0) return {}; break;
    default: {  // unions: a sphere around every child's
      std::vector<BoundingSphere> all;
      for (const SdfNode& c : n.children) {
        all.push_back(sdfBound(c));
        if (all.back().radius < 0) return {};
      }
      b = enclosing(all);
    }
  }
  if (isSmooth(n.op)) b.radius += n.k;  // smooth blends bulge by at most k/4
  b.center = glm::dvec3(n.worldFromLocal * glm::dvec4(b.center, 1.0));
  b.radius *= uniformScale(n.worldFromLocal);
  b.radius += n.round + n.onion;  // applied to the scaled distance (Emitter::emit): world units
  return b;
}

glm::dvec3 sdfAnchor(const SdfObjectDesc& object) { return sdfBound(object.root).center; }

double sdfStepScale(const SdfObjectDesc& object, const std::string& file) {
  return std::min(object.stepScale, 1 / lipschitz(object.root, sdfBound(object.root), file));
}

}  // namespace vkm
