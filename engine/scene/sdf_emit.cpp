// GLSL from SDF trees: one function per object, anchored at its bound's centre.
#include "scene/sdf.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "scene/sdf_node.h"

namespace vkm {
using namespace sdf_detail;
namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << "R(" << v << (std::floor(v) == v && std::abs(v) < 1e15 ? ".0" : "") << ")";
  return s.str();
}
std::string vec(glm::dvec3 v) { return "vec3r(" + num(v.x) + ", " + num(v.y) + ", " + num(v.z) + ")"; }

class Emitter {
 public:
  // Emits statements computing the node's distance at point variable `p`; returns its variable.
  std::string emit(const SdfNode& n, const std::string& p) {
    double scale = n.worldFromLocal != glm::dmat4(1.0) ? uniformScale(n.worldFromLocal) : 1.0;
    std::string q = emitLocalPoint(n, p);
    std::string d = fresh("d");
    code_ << "  real " << d << " = ";
    switch (n.op) {
      case SdfOp::Sphere: code_ << "sdSphere(" << q << ", " << num(n.radius) << ")"; break;
      case SdfOp::Box: code_ << "sdBox(" << q << ", " << vec(n.size * 0.5) << ")"; break;
      case SdfOp::RoundBox: code_ << "sdRoundBox(" << q << ", " << vec(n.size * 0.5) << ", " << num(n.radius) << ")"; break;
      case SdfOp::Torus: code_ << "sdTorus(" << q << ", " << num(n.major) << ", " << num(n.minor) << ")"; break;
      case SdfOp::Capsule:
        code_ << "sdCapsule(" << q << ", " << vec(n.a) << ", " << vec(n.b) << ", " << num(n.radius) << ")";
        break;
      case SdfOp::Cylinder: code_ << "sdCylinder(" << q << ", " << num(n.radius) << ", " << num(n.height) << ")"; break;
      case SdfOp::Cone: code_ << "sdCone(" << q << ", " << num(n.radius) << ", " << num(n.height) << ")"; break;
      case SdfOp::Ellipsoid: code_ << "sdEllipsoid(" << q << ", " << vec(n.radii) << ")"; break;
      case SdfOp::Plane: code_ << "sdPlane(" << q << ", " << vec(glm::normalize(n.normal)) << ", " << num(n.offset) << ")"; break;
      case SdfOp::HexPrism: code_ << "sdHexPrism(" << q << ", " << num(n.radius) << ", " << num(n.height) << ")"; break;
      case SdfOp::Displace:
      case SdfOp::Repeat:
      case SdfOp::Twist:
      case SdfOp::Bend: {
        code_ << "R(0.0);\n";
        std::string c = emitUnary(n, q);
        code_ << "  " << d << " = " << c;
        break;
      }
      default: {
        code_ << "R(0.0);\n";
        std::string c = emitCombination(n, q);
        code_ << "  " << d << " = " << c;
      }
    }
    code_ << ";\n";
    if (scale != 1) code_ << "  " << d << " *= " << num(scale) << ";\n";
    if (n.onion > 0) code_ << "  " << d << " = abs(" << d << ") - " << num(n.onion) << ";\n";
    if (n.round > 0) code_ << "  " << d << " -= " << num(n.round) << ";\n";
    return d;
  }
  std::string take() { return code_.str(); }

 private:
  // The node's point: `p` itself, or a new variable of p in the node's local space.
  std::string emitLocalPoint(const SdfNode& n, const std::string& p) {
    if (n.worldFromLocal == glm::dmat4(1.0)) return p;
    glm::dmat4 inv = glm::inverse(n.worldFromLocal);
    std::string q = fresh("p");
    code_ << "  vec3r " << q << " = vec3r(";
    for (int r = 0; r < 3; ++r)
      code_ << (r ? ", " : "") << "dot(" << vec(glm::dvec3(inv[0][r], inv[1][r], inv[2][r])) << ", " << p << ") + "
            << num(inv[3][r]);
    code_ << ");\n";
    return q;
  }

  // A combination of the children (union, intersection, subtraction, smooth or not), folded left
  // to right; returns the variable holding it.
  std::string emitCombination(const SdfNode& n, const std::string& q) {
    std::string acc;
    for (size_t i = 0; i < n.children.size(); ++i) {
      std::string c = emit(n.children[i], q);
      if (i == 0) {
        acc = c;
        continue;
      }
      std::string next = fresh("d");
      code_ << "  real " << next << " = ";
      switch (n.op) {
        case SdfOp::Union: code_ << "opUnion(" << acc << ", " << c << ")"; break;
        case SdfOp::Intersection: code_ << "opIntersection(" << acc << ", " << c << ")"; break;
        case SdfOp::Subtraction: code_ << "opSubtraction(" << acc << ", " << c << ")"; break;
        case SdfOp::SmoothUnion: code_ << "opSmoothUnion(" << acc << ", " << c << ", " << num(n.k) << ")"; break;
        case SdfOp::SmoothIntersection:
          code_ << "opSmoothIntersection(" << acc << ", " << c << ", " << num(n.k) << ")";
          break;
        default: code_ << "opSmoothSubtraction(" << acc << ", " << c << ", " << num(n.k) << ")"; break;
      }
      code_ << ";\n";
      acc = next;
    }
    return acc;
  }

  // The child of a unary node: its domain deformed first (repeat, twist, bend), or its distance
  // displaced after.
  std::string emitUnary(const SdfNode& n, const std::string& q) {
    if (n.op == SdfOp::Displace) {
      std::string c = emit(n.children[0], q);
      double amplitude = n.amplitude, frequency = n.frequency;
      for (uint32_t i = 0; i < n.octaves; ++i, amplitude *= 0.5, frequency *= 2)
        code_ << "  " << c << " += " << num(amplitude) << " * gradientNoise(" << q << " * " << num(frequency) << ");\n";
      return c;
    }
    std::string r = fresh("p");
    switch (n.op) {
      case SdfOp::Twist: code_ << "  vec3r " << r << " = opTwist(" << q << ", " << num(n.rate) << ");\n"; break;
      case SdfOp::Bend: code_ << "  vec3r " << r << " = opBend(" << q << ", " << num(n.rate) << ");\n"; break;
      default: {  // repeat: to the nearest copy's cell, axis by axis (clamped to the copies that exist)
        code_ << "  vec3r " << r << " = " << q << ";\n";
        static const char* axes[] = {"x", "y", "z"};
        for (int a = 0; a < 3; ++a) {
          if (n.period[a] <= 0) continue;
          std::string c = r + "." + axes[a], period = num(n.period[a]);
          if (n.count[a] == 0) {
            code_ << "  " << c << " -= " << period << " * floor(" << c << " / " << period << " + R(0.5));\n";
          } else {
            std::string half = num(0.5 * (n.count[a] - 1));
            code_ << "  " << c << " -= " << period << " * (clamp(floor(" << c << " / " << period << " + " << half
                  << " + R(0.5)), R(0.0), " << num(n.count[a] - 1) << ") - " << half << ");\n";
          }
        }
      }
    }
    return emit(n.children[0], r);
  }

  std::string fresh(const char* prefix) { return prefix + std::to_string(counter_++); }
  std::ostringstream code_;
  int counter_ = 0;
};

// The tree as seen from `anchor`: every shape's local point one affine map of p - anchor. The move
// by -anchor is pushed through pure translations of the operations that pass their point on
// unchanged, so no shape's point is p - anchor plus a large offset (float would lose what the
// anchor was chosen to keep); elsewhere it folds into the node's own transform.
void anchorNode(SdfNode& n, const glm::dmat4& shift) {
  glm::dmat4 w = shift * n.worldFromLocal;
  bool passesPoint = !n.isPrimitive() && !n.isUnary();
  if (passesPoint && glm::dmat3(n.worldFromLocal) == glm::dmat3(1.0)) {
    n.worldFromLocal = glm::dmat4(1.0);
    for (SdfNode& c : n.children) anchorNode(c, w);
  } else {
    n.worldFromLocal = w;
  }
}

}  // namespace

std::string generateSdfCode(const std::vector<SdfObjectDesc>& objects) {
  std::string out = "// Generated by engine/scene/sdf_emit.cpp from the scene's SDF objects.\n";
  for (size_t i = 0; i < objects.size(); ++i) {
    SdfNode root = objects[i].root;
    anchorNode(root, glm::translate(glm::dmat4(1.0), -sdfAnchor(objects[i])));
    Emitter e;
    std::string d = e.emit(root, "p");
    out += "real sdfObject" + std::to_string(i) + "(vec3r p) {\n" + e.take() + "  return " + d + ";\n}\n";
  }
  // Each object's code takes points relative to its anchor, which the bound's centre holds in
  // the scene's coordinates (camera-relative: it moves with the camera, the code does not).
  out += "real sdfDistance(uint object, vec3r p) {\n  switch (object) {\n";
  for (size_t i = 0; i < objects.size(); ++i)
    out += "    case " + std::to_string(i) + "u: return sdfObject" + std::to_string(i) + "(p - vec3r(sdfObjects[" +
           std::to_string(i) + "u].bound.xyz));\n";
  out += "    default: return VKM_REAL_MAX;\n  }\n}\n";
  return out;
}

}  // namespace vkm
