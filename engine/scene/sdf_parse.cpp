// Parsing an SDF object's "shape" tree, with its JSON locations and limits.
#include "scene/sdf.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.h"
#include "core/text.h"
#include "scene/sdf_node.h"

namespace vkm {
using namespace sdf_detail;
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

// The node's operation, from its "type".
SdfOp nodeOp(const Json& node, const std::string& pointer, const std::string& file) {
  if (!node.is_object()) failAt(file, pointer, "expected an SDF node object, got " + jsonTypeName(node));
  if (!node.contains("type") || !node["type"].is_string()) failAt(file, pointer + "/type", "required: the node's type");
  std::string type = node["type"].get<std::string>();
  auto it = opNames().find(type);
  if (it == opNames().end()) {
    std::vector<std::string_view> names;
    for (const auto& [n, op] : opNames()) names.push_back(n);
    failAt(file, pointer + "/type", "unknown SDF node '" + type + "'" + didYouMean(type, names));
  }
  return it->second;
}

// The keys a node of `op` may have: every node's, and its own.
std::vector<std::string_view> allowedFields(SdfOp op) {
  std::vector<std::string_view> all = {"type", "transform", "round", "onion", "step_scale"};
  auto with = [&](std::initializer_list<std::string_view> extra) {
    all.insert(all.end(), extra.begin(), extra.end());
    return all;
  };
  switch (op) {
    case SdfOp::Sphere: return with({"radius"});
    case SdfOp::Box: return with({"size"});
    case SdfOp::RoundBox: return with({"size", "radius"});
    case SdfOp::Torus: return with({"major", "minor"});
    case SdfOp::Capsule: return with({"a", "b", "radius"});
    case SdfOp::Cylinder:
    case SdfOp::Cone:
    case SdfOp::HexPrism: return with({"radius", "height"});
    case SdfOp::Ellipsoid: return with({"radii"});
    case SdfOp::Plane: return with({"normal", "offset"});
    case SdfOp::Union:
    case SdfOp::Intersection:
    case SdfOp::Subtraction: return with({"children"});
    case SdfOp::Displace: return with({"child", "amplitude", "frequency", "octaves"});
    case SdfOp::Repeat: return with({"child", "period", "count"});
    case SdfOp::Twist:
    case SdfOp::Bend: return with({"child", "rate"});
    default: return with({"children", "k"});
  }
}

// A primitive's own fields; false for an operation.
bool readPrimitiveFields(const JsonObject& o, SdfNode& n) {
  // Edge lengths: one number for a cube, or [x, y, z].
  auto boxSize = [&] {
    return o.has("size") && o.raw("size").is_number() ? glm::dvec3(o.positive("size")) : o.vec3("size", glm::dvec3(1));
  };
  switch (n.op) {
    case SdfOp::Sphere: n.radius = o.positive("radius", 1.0); return true;
    case SdfOp::Box: n.size = boxSize(); return true;
    case SdfOp::RoundBox:
      n.size = boxSize();
      n.radius = o.nonNegative("radius", 0.1);
      if (2 * n.radius > std::min({n.size.x, n.size.y, n.size.z})) o.fail("radius", "more than half the box's smallest side");
      return true;
    case SdfOp::Torus:
      n.major = o.positive("major", 1.0);
      n.minor = o.positive("minor", 0.25);
      return true;
    case SdfOp::Capsule:
      n.a = o.vec3("a", glm::dvec3(0));
      n.b = o.vec3("b", glm::dvec3(0, 1, 0));
      n.radius = o.positive("radius", 0.25);
      return true;
    case SdfOp::Cylinder:
    case SdfOp::Cone:
    case SdfOp::HexPrism:
      n.radius = o.positive("radius", 0.5);
      n.height = o.positive("height", 1.0);
      return true;
    case SdfOp::Ellipsoid:
      n.radii = o.vec3("radii", glm::dvec3(1));
      for (int i = 0; i < 3; ++i)
        if (!(n.radii[i] > 0)) o.fail("radii", "every semi-axis must be greater than 0");
      return true;
    case SdfOp::Plane:
      n.normal = o.direction("normal", glm::dvec3(0, 1, 0));
      n.offset = o.number("offset", 0.0);
      return true;
    default: return false;
  }
}

// A repeat's period per axis (0: not repeated) and its copies per axis (none: infinite).
void readRepeat(const JsonObject& o, SdfNode& n) {
  if (!o.has("period")) o.fail("period", "required: the spacing of the copies per axis (0: not repeated)");
  n.period = o.raw("period").is_number() ? glm::dvec3(o.positive("period")) : o.vec3("period");
  for (int a = 0; a < 3; ++a)
    if (!(n.period[a] >= 0)) o.fail("period", "every component must be 0 (not repeated) or greater");
  if (n.period == glm::dvec3(0)) o.fail("period", "repeats along no axis: give some period greater than 0");
  if (!o.has("count")) return;
  const Json& c = o.raw("count");
  auto axis = [&](const Json& v) {
    if (!v.is_number_unsigned() || v.get<uint64_t>() < 1 || v.get<uint64_t>() > 65536)
      o.fail("count", "copies per axis: an integer from 1 to 65536 (leave \"count\" out for infinite repetition)");
    return v.get<uint32_t>();
  };
  if (c.is_array() && c.size() == 3) n.count = {axis(c[0]), axis(c[1]), axis(c[2])};
  else n.count = glm::uvec3(axis(c));
}

SdfNode parseNode(const Json& node, const std::string& pointer, const std::string& file, uint32_t depth,
                  uint32_t& sceneNodes);

// An operation's own fields and its children (a unary one's child is already read).
void readOperationFields(const JsonObject& o, SdfNode& n, uint32_t depth, uint32_t& sceneNodes) {
  switch (n.op) {
    case SdfOp::Displace:
      n.amplitude = o.number("amplitude", 0.1);
      n.frequency = o.positive("frequency", 1.0);
      n.octaves = o.integer("octaves", 1, 8, 1u);
      break;
    case SdfOp::Repeat: readRepeat(o, n); break;
    case SdfOp::Twist:
    case SdfOp::Bend: n.rate = o.number("rate", 0.5); break;
    default: {
      if (isSmooth(n.op)) n.k = o.positive("k", 0.1);
      const Json& children = o.raw("children");
      if (!children.is_array() || children.size() < 2) o.fail("children", "an operation needs at least two children");
      for (size_t i = 0; i < children.size(); ++i)
        n.children.push_back(
            parseNode(children[i], o.pointer("children") + "/" + std::to_string(i), o.file(), depth + 1, sceneNodes));
    }
  }
}

SdfNode parseNode(const Json& node, const std::string& pointer, const std::string& file, uint32_t depth,
                  uint32_t& sceneNodes) {
  if (depth > kMaxSdfDepth)
    failAt(file, pointer, "SDF tree nested deeper than " + std::to_string(kMaxSdfDepth) + " nodes");
  if (++sceneNodes > kMaxSdfNodes)
    failAt(file, pointer, "more than " + std::to_string(kMaxSdfNodes) + " SDF nodes in the scene");
  SdfNode n;
  n.op = nodeOp(node, pointer, file);
  n.where = pointer;
  // JsonObject takes an initializer list; check the keys here against the node's own.
  std::vector<std::string_view> allowed = allowedFields(n.op);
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
  if (!readPrimitiveFields(o, n)) readOperationFields(o, n, depth, sceneNodes);
  return n;
}

}  // namespace

SdfNode parseSdfNode(const Json& node, const std::string& pointer, const std::string& file, uint32_t& sceneNodes) {
  return parseNode(node, pointer, file, 1, sceneNodes);
}

}  // namespace vkm
