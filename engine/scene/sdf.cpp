#include "scene/sdf.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "core/error.h"
#include "core/hash_noise.h"
#include "core/text.h"

namespace vkm {
namespace {

const std::map<std::string, SdfOp, std::less<>>& opNames() {
  static const std::map<std::string, SdfOp, std::less<>> names = {
      {"sphere", SdfOp::Sphere},       {"box", SdfOp::Box},
      {"round_box", SdfOp::RoundBox},  {"torus", SdfOp::Torus},
      {"capsule", SdfOp::Capsule},     {"cylinder", SdfOp::Cylinder},
      {"cone", SdfOp::Cone},           {"ellipsoid", SdfOp::Ellipsoid},
      {"plane", SdfOp::Plane},         {"hex_prism", SdfOp::HexPrism},
      {"union", SdfOp::Union},         {"intersection", SdfOp::Intersection},
      {"subtraction", SdfOp::Subtraction}, {"smooth_union", SdfOp::SmoothUnion},
      {"smooth_intersection", SdfOp::SmoothIntersection}, {"smooth_subtraction", SdfOp::SmoothSubtraction},
      {"displace", SdfOp::Displace},   {"repeat", SdfOp::Repeat},
      {"twist", SdfOp::Twist},         {"bend", SdfOp::Bend}};
  return names;
}

glm::dmat4 parseNodeTransform(const JsonObject& o) {
  if (!o.has("transform")) return glm::dmat4(1.0);
  JsonObject t = o.object("transform", {"translate", "rotate", "scale"});
  double scale = t.positive("scale", 1.0);  // uniform: distances stay exact
  if (scale < kMinScale || scale > kMaxScale)
    t.fail("scale", "must be in [1e-30, 1e30] (the shader uses the inverse too), got " + formatNumber(scale));
  glm::dvec3 rotate = t.vec3("rotate", glm::dvec3(0)), translate = t.vec3("translate", glm::dvec3(0));
  glm::dmat4 m = glm::translate(glm::dmat4(1.0), translate);
  m = glm::rotate(m, glm::radians(rotate.z), glm::dvec3(0, 0, 1));
  m = glm::rotate(m, glm::radians(rotate.y), glm::dvec3(0, 1, 0));
  m = glm::rotate(m, glm::radians(rotate.x), glm::dvec3(1, 0, 0));
  return glm::scale(m, glm::dvec3(scale));
}

double uniformScale(const glm::dmat4& m) { return glm::length(glm::dvec3(m[0])); }

bool isSmooth(SdfOp op) { return op >= SdfOp::SmoothUnion && op <= SdfOp::SmoothSubtraction; }

// The repeat node's domain map (compute: Emitter::emitUnary).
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
    std::string q = p;
    double scale = 1;
    if (n.worldFromLocal != glm::dmat4(1.0)) {
      glm::dmat4 inv = glm::inverse(n.worldFromLocal);
      scale = uniformScale(n.worldFromLocal);
      q = fresh("p");
      code_ << "  vec3r " << q << " = vec3r(";
      for (int r = 0; r < 3; ++r)
        code_ << (r ? ", " : "") << "dot(" << vec(glm::dvec3(inv[0][r], inv[1][r], inv[2][r])) << ", " << p << ") + "
              << num(inv[3][r]);
      code_ << ");\n";
    }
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
        code_ << "  " << d << " = " << acc;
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

namespace {

SdfNode parseNode(const Json& node, const std::string& pointer, const std::string& file, uint32_t depth,
                  uint32_t& sceneNodes) {
  if (depth > kMaxSdfDepth)
    failAt(file, pointer, "SDF tree nested deeper than " + std::to_string(kMaxSdfDepth) + " nodes");
  if (++sceneNodes > kMaxSdfNodes)
    failAt(file, pointer, "more than " + std::to_string(kMaxSdfNodes) + " SDF nodes in the scene");
  if (!node.is_object()) failAt(file, pointer, "expected an SDF node object, got " + jsonTypeName(node));
  if (!node.contains("type") || !node["type"].is_string()) failAt(file, pointer + "/type", "required: the node's type");
  std::string type = node["type"].get<std::string>();
  auto it = opNames().find(type);
  if (it == opNames().end()) {
    std::vector<std::string_view> names;
    for (const auto& [n, op] : opNames()) names.push_back(n);
    failAt(file, pointer + "/type", "unknown SDF node '" + type + "'" + didYouMean(type, names));
  }
  SdfNode n;
  n.op = it->second;
  n.where = pointer;
  std::initializer_list<std::string_view> common = {"type", "transform", "round", "onion", "step_scale"};
  auto fields = [&](std::initializer_list<std::string_view> extra) {
    std::vector<std::string_view> all(common);
    all.insert(all.end(), extra.begin(), extra.end());
    return all;
  };
  std::vector<std::string_view> allowed;
  switch (n.op) {
    case SdfOp::Sphere: allowed = fields({"radius"}); break;
    case SdfOp::Box: allowed = fields({"size"}); break;
    case SdfOp::RoundBox: allowed = fields({"size", "radius"}); break;
    case SdfOp::Torus: allowed = fields({"major", "minor"}); break;
    case SdfOp::Capsule: allowed = fields({"a", "b", "radius"}); break;
    case SdfOp::Cylinder:
    case SdfOp::Cone:
    case SdfOp::HexPrism: allowed = fields({"radius", "height"}); break;
    case SdfOp::Ellipsoid: allowed = fields({"radii"}); break;
    case SdfOp::Plane: allowed = fields({"normal", "offset"}); break;
    case SdfOp::Union:
    case SdfOp::Intersection:
    case SdfOp::Subtraction: allowed = fields({"children"}); break;
    case SdfOp::Displace: allowed = fields({"child", "amplitude", "frequency", "octaves"}); break;
    case SdfOp::Repeat: allowed = fields({"child", "period", "count"}); break;
    case SdfOp::Twist:
    case SdfOp::Bend: allowed = fields({"child", "rate"}); break;
    default: allowed = fields({"children", "k"}); break;
  }
  // JsonObject takes an initializer list; check the keys here against `allowed`.
  for (const auto& [key, value] : node.items()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    failAt(file, pointer + "/" + key, "unknown field" + didYouMean(key, allowed));
  }
  JsonObject o(node, pointer, file,
               {"type", "transform", "round", "onion", "radius", "size", "major", "minor", "a", "b", "height", "radii",
                "normal", "offset", "children", "k", "child", "amplitude", "frequency", "octaves", "period", "count",
                "rate", "step_scale"});
  n.worldFromLocal = parseNodeTransform(o);
  n.round = o.nonNegative("round", 0.0);
  n.onion = o.nonNegative("onion", 0.0);
  if (o.has("step_scale")) {
    n.stepScale = o.positive("step_scale");
    if (n.stepScale > 1) o.fail("step_scale", "must be in (0, 1]: larger steps would overshoot, got " + formatNumber(n.stepScale));
  }
  if (n.isUnary()) {
    if (!o.has("child")) o.fail("child", "required: the node this one deforms or displaces");
    n.children.push_back(parseNode(o.raw("child"), o.pointer("child"), file, depth + 1, sceneNodes));
  }
  // Edge lengths: one number for a cube, or [x, y, z].
  auto boxSize = [&] {
    return o.has("size") && o.raw("size").is_number() ? glm::dvec3(o.positive("size")) : o.vec3("size", glm::dvec3(1));
  };
  switch (n.op) {
    case SdfOp::Sphere: n.radius = o.positive("radius", 1.0); break;
    case SdfOp::Box: n.size = boxSize(); break;
    case SdfOp::RoundBox:
      n.size = boxSize();
      n.radius = o.nonNegative("radius", 0.1);
      if (2 * n.radius > std::min({n.size.x, n.size.y, n.size.z})) o.fail("radius", "more than half the box's smallest side");
      break;
    case SdfOp::Torus:
      n.major = o.positive("major", 1.0);
      n.minor = o.positive("minor", 0.25);
      break;
    case SdfOp::Capsule:
      n.a = o.vec3("a", glm::dvec3(0));
      n.b = o.vec3("b", glm::dvec3(0, 1, 0));
      n.radius = o.positive("radius", 0.25);
      break;
    case SdfOp::Cylinder:
    case SdfOp::Cone:
    case SdfOp::HexPrism:
      n.radius = o.positive("radius", 0.5);
      n.height = o.positive("height", 1.0);
      break;
    case SdfOp::Ellipsoid:
      n.radii = o.vec3("radii", glm::dvec3(1));
      for (int i = 0; i < 3; ++i)
        if (!(n.radii[i] > 0)) o.fail("radii", "every semi-axis must be greater than 0");
      break;
    case SdfOp::Plane:
      n.normal = o.direction("normal", glm::dvec3(0, 1, 0));
      n.offset = o.number("offset", 0.0);
      break;
    case SdfOp::Displace:
      n.amplitude = o.number("amplitude", 0.1);
      n.frequency = o.positive("frequency", 1.0);
      n.octaves = o.integer("octaves", 1, 8, 1u);
      break;
    case SdfOp::Repeat: {
      if (!o.has("period")) o.fail("period", "required: the spacing of the copies per axis (0: not repeated)");
      n.period = o.raw("period").is_number() ? glm::dvec3(o.positive("period")) : o.vec3("period");
      for (int a = 0; a < 3; ++a)
        if (!(n.period[a] >= 0)) o.fail("period", "every component must be 0 (not repeated) or greater");
      if (n.period == glm::dvec3(0)) o.fail("period", "repeats along no axis: give some period greater than 0");
      if (o.has("count")) {
        const Json& c = o.raw("count");
        auto axis = [&](const Json& v) {
          if (!v.is_number_unsigned() || v.get<uint64_t>() < 1 || v.get<uint64_t>() > 65536)
            o.fail("count", "copies per axis: an integer from 1 to 65536 (leave \"count\" out for infinite repetition)");
          return v.get<uint32_t>();
        };
        if (c.is_array() && c.size() == 3) n.count = {axis(c[0]), axis(c[1]), axis(c[2])};
        else n.count = glm::uvec3(axis(c));
      }
      break;
    }
    case SdfOp::Twist:
    case SdfOp::Bend:
      n.rate = o.number("rate", 0.5);
      break;
    default: {
      if (isSmooth(n.op)) n.k = o.positive("k", 0.1);
      const Json& children = o.raw("children");
      if (!children.is_array() || children.size() < 2) o.fail("children", "an operation needs at least two children");
      for (size_t i = 0; i < children.size(); ++i)
        n.children.push_back(
            parseNode(children[i], o.pointer("children") + "/" + std::to_string(i), file, depth + 1, sceneNodes));
    }
  }
  return n;
}

}  // namespace

SdfNode parseSdfNode(const Json& node, const std::string& pointer, const std::string& file, uint32_t& sceneNodes) {
  return parseNode(node, pointer, file, 1, sceneNodes);
}

BoundingSphere sdfBound(const SdfNode& n) {
  BoundingSphere b;
  switch (n.op) {
    case SdfOp::Sphere: b = {glm::dvec3(0), n.radius}; break;
    case SdfOp::Box:
    case SdfOp::RoundBox: b = {glm::dvec3(0), glm::length(n.size) * 0.5}; break;
    case SdfOp::Torus: b = {glm::dvec3(0), n.major + n.minor}; break;
    case SdfOp::Capsule: b = {(n.a + n.b) * 0.5, glm::length(n.b - n.a) * 0.5 + n.radius}; break;
    case SdfOp::Cylinder:
    case SdfOp::Cone: b = {glm::dvec3(0), std::hypot(n.radius, 0.5 * n.height)}; break;
    case SdfOp::HexPrism: b = {glm::dvec3(0), std::hypot(n.radius * 1.1547005383792515, 0.5 * n.height)}; break;
    case SdfOp::Ellipsoid: b = {glm::dvec3(0), std::max({n.radii.x, n.radii.y, n.radii.z})}; break;
    case SdfOp::Plane: return {};  // unbounded
    case SdfOp::Displace: {
      b = sdfBound(n.children[0]);
      if (b.radius < 0) return {};
      b.radius += std::abs(n.amplitude) * kNoiseMax * (2 - std::ldexp(1.0, 1 - int(n.octaves)));
      break;
    }
    case SdfOp::Repeat: {
      b = sdfBound(n.children[0]);
      if (b.radius < 0) return {};
      glm::dvec3 halfExtent(0);
      for (int a = 0; a < 3; ++a) {
        if (n.period[a] <= 0) continue;
        if (n.count[a] == 0) return {};  // infinite
        halfExtent[a] = 0.5 * n.period[a] * (n.count[a] - 1);
      }
      b.radius += glm::length(halfExtent);
      break;
    }
    case SdfOp::Twist:
    case SdfOp::Bend: {  // both rotate about an axis through the origin: distances to it stay
      b = sdfBound(n.children[0]);
      if (b.radius < 0) return {};
      bool twist = n.op == SdfOp::Twist;
      double axial = twist ? b.center.y : b.center.z;
      double radial = (twist ? glm::length(glm::dvec2(b.center.x, b.center.z)) : glm::length(glm::dvec2(b.center))) + b.radius;
      b = {twist ? glm::dvec3(0, axial, 0) : glm::dvec3(0, 0, axial), std::hypot(radial, b.radius)};
      break;
    }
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
      glm::dvec3 center(0);
      for (const BoundingSphere& s : all) center += s.center / double(all.size());
      double r = 0;
      for (const BoundingSphere& s : all) r = std::max(r, glm::length(s.center - center) + s.radius);
      b = {center, r};
    }
  }
  if (isSmooth(n.op)) b.radius += n.k;  // smooth blends bulge by at most k/4
  b.center = glm::dvec3(n.worldFromLocal * glm::dvec4(b.center, 1.0));
  b.radius *= uniformScale(n.worldFromLocal);
  b.radius += n.round + n.onion;  // applied to the scaled distance (Emitter::emit): world units
  return b;
}

namespace {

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

glm::dvec3 sdfAnchor(const SdfObjectDesc& object) { return sdfBound(object.root).center; }

std::string generateSdfCode(const std::vector<SdfObjectDesc>& objects) {
  std::string out = "// Generated by engine/scene/sdf.cpp from the scene's SDF objects.\n";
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

double sdfStepScale(const SdfObjectDesc& object, const std::string& file) {
  return std::min(object.stepScale, 1 / lipschitz(object.root, sdfBound(object.root), file));
}

double noise3(glm::dvec3 p) { return shared::gradientNoise(p); }

}  // namespace vkm
