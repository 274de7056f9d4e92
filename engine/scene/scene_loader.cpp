#include "scene/scene_loader.h"

#include <functional>

#include "mesh/mesh_generator.h"
#include "mesh/mesh_loader.h"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <filesystem>
#include <map>

#include "core/embedded_files.h"
#include "core/error.h"
#include "core/text.h"
#include "scene/camera_fields.h"
#include "scene/kinds/primitive_kind.h"
#include "scene/light_shapes.h"
#include "scene/model_scene.h"
#include "scene/scene_bounds.h"
#include "shared/constants.h"

namespace vkm {
namespace {

constexpr uint32_t kMaxImageSize = 1u << 15;  // device limits are checked again at render time
constexpr uint32_t kMaxSamples = 1u << 16;

void parseImage(const JsonObject& root, SceneDesc& scene) {
  if (!root.has("image")) return;
  JsonObject image = root.object("image", {"width", "height", "samples"});
  scene.width = image.integer("width", 1, kMaxImageSize, scene.width);
  scene.height = image.integer("height", 1, kMaxImageSize, scene.height);
  scene.samplesPerPixel = image.integer("samples", 1, kMaxSamples, scene.samplesPerPixel);
}

// A `from` field: "FILE" or "FILE#NAME", read by buildScene.
ModelReference modelReference(const JsonObject& o) {
  std::string text = o.string("from");
  if (text.empty()) o.fail("from", "expected a model file, FILE or FILE#NAME");
  return {o.pointer(), text};
}

void parseCamera(const JsonObject& root, SceneDesc& scene) {
  if (!root.has("camera")) return;
  JsonObject cam = root.object("camera", {"position", "look_at", "up", "fov", "from"});
  if (cam.has("from")) {
    // A camera of a model file (glTF and others), which the other fields then edit: buildScene.
    scene.cameraFromModel = CameraFromModel{modelReference(cam), readCameraEdit(cam)};
  } else {
    scene.camera = parseCameraFields(cam, scene.camera);
  }
}

// A `lights` entry {"from": "FILE" or "FILE#NAME", "intensity_scale": s, "shadows": b}: the model
// file's lights (all, or the one named), intensities times s, in this entry's place.
void parseModelLights(const Json& node, const std::string& pointer, SceneDesc& scene) {
  JsonObject o(node, pointer, scene.file, {"from", "intensity_scale", "shadows"});
  scene.lightsFromModels.push_back(
      {modelReference(o), scene.lights.size(), o.nonNegative("intensity_scale", 1.0), o.boolean("shadows", true)});
}

template <typename Enum>
Enum parseChoice(const JsonObject& o, std::string_view key, std::initializer_list<std::pair<const char*, Enum>> choices,
                 Enum fallback) {
  if (!o.has(key)) return fallback;
  std::string value = o.string(key);
  std::vector<std::string_view> names;
  for (const auto& [name, e] : choices) {
    if (value == name) return e;
    names.push_back(name);
  }
  std::string list;
  for (std::string_view n : names) list += (list.empty() ? "" : ", ") + std::string(n);
  o.fail(key, "unknown value '" + value + "' (expected one of: " + list + ")" +
                  didYouMean(value, names));
}

// A material's "texture": a procedural pattern or an image file, what it modulates, its scale
// and offset in texture space.
TextureDesc parseTexture(const JsonObject& m) {
  JsonObject t = m.object("texture", {"type", "target", "color", "scale", "offset", "file", "filter", "wrap"});
  TextureDesc tex;
  tex.where = t.pointer();
  tex.kind = parseChoice(t, "type",
                         {{"checker", TextureKind::Checker},
                          {"stripes", TextureKind::Stripes},
                          {"noise", TextureKind::Noise},
                          {"image", TextureKind::Image}},
                         TextureKind::None);
  if (tex.kind == TextureKind::None) t.fail("type", "required: checker, stripes, noise or image");
  if (tex.kind == TextureKind::Image) {
    std::filesystem::path file = t.string("file");
    if (file.is_relative()) file = std::filesystem::path(t.file()).parent_path() / file;
    tex.file = file.lexically_normal().string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(tex.file, ec)) t.fail("file", "cannot read image '" + tex.file + "'");
    tex.filter = parseChoice(t, "filter",
                             {{"nearest", TextureFilter::Nearest},
                              {"bilinear", TextureFilter::Bilinear},
                              {"trilinear", TextureFilter::Trilinear}},
                             tex.filter);
    tex.clamp = parseChoice(t, "wrap", {{"repeat", false}, {"clamp", true}}, tex.clamp);
  }
  tex.target = parseChoice(t, "target",
                           {{"diffuse", TextureTarget::Diffuse},
                            {"specular", TextureTarget::Specular},
                            {"transparency", TextureTarget::Transparency}},
                           tex.target);
  tex.color = t.rgb("color", tex.color);
  auto pair = [&](std::string_view key, glm::dvec2 fallback, bool positive) {
    if (!t.has(key)) return fallback;
    if (t.raw(key).is_number()) {
      double v = positive ? t.positive(key) : t.number(key);
      return glm::dvec2(v);
    }
    glm::dvec2 v = t.pair(key, "a number or [u, v]");
    if (positive && !(v.x > 0 && v.y > 0)) t.fail(key, "must be greater than 0");
    return v;
  };
  tex.scale = pair("scale", tex.scale, true);
  tex.offset = pair("offset", tex.offset, false);
  return tex;
}

MaterialDesc parseMaterial(const JsonObject& m, const std::string& name) {
  MaterialDesc d;
  d.name = name;
  d.cullBackFaces = parseChoice(m, "backfaces", {std::pair{"show", false}, std::pair{"cull", true}}, false);
  d.color = m.rgb("color", d.color);
  d.specularColor = m.rgb("specular_color", d.specularColor);
  d.ka = m.nonNegative("ka", d.ka);
  d.kd = m.nonNegative("kd", d.kd);
  d.ks = m.nonNegative("ks", d.ks);
  d.shininess = m.nonNegative("shininess", d.shininess);
  d.specularModel = parseChoice(m, "specular_model", {{"phong", SpecularModel::Phong}, {"blinn", SpecularModel::Blinn}},
                                d.specularModel);
  d.fresnel = parseChoice(m, "fresnel",
                          {{"none", FresnelMode::None},
                           {"schlick", FresnelMode::Schlick},
                           {"dielectric", FresnelMode::Dielectric},
                           {"conductor", FresnelMode::Conductor}},
                          d.fresnel);
  d.f0 = m.rgb("f0", d.f0);
  for (int i = 0; i < 3; ++i)
    if (d.f0[i] > 1) m.fail("f0", "reflectance at normal incidence must be in [0, 1], got " + formatNumber(d.f0[i]));
  d.conductorN = m.rgb("conductor_n", d.conductorN);
  d.conductorK = m.rgb("conductor_k", d.conductorK);
  if (d.fresnel == FresnelMode::Conductor && !m.has("conductor_n"))
    m.fail("conductor_n", "a conductor needs its complex index: conductor_n and conductor_k (RGB)");
  d.ior = m.positive("ior", d.ior);
  d.kr = m.nonNegative("kr", d.kr);
  d.kt = m.nonNegative("kt", d.kt);
  d.absorption = m.rgb("absorption", d.absorption);
  d.emission = m.rgb("emission", d.emission);
  for (int i = 0; i < 3; ++i)
    if (d.emission[i] < 0) m.fail("emission", "radiance must not be negative, got " + formatNumber(d.emission[i]));
  if (m.has("texture")) d.texture = parseTexture(m);
  return d;
}

void parseMaterials(const JsonObject& root, SceneDesc& scene) {
  scene.materials.push_back(MaterialDesc{"default"});
  if (!root.has("materials")) return;
  const Json& mats = root.raw("materials");
  if (!mats.is_object()) root.fail("materials", "expected an object of named materials, got " + jsonTypeName(mats));
  for (const auto& [name, value] : mats.items()) {
    JsonObject m(value, root.pointer("materials") + "/" + name, root.file(),
                 {"color", "specular_color", "ka", "kd", "ks", "shininess", "specular_model", "fresnel", "f0",
                  "conductor_n", "conductor_k", "ior", "kr", "kt", "absorption", "texture", "backfaces", "emission"});
    if (name == "default") scene.materials[0] = parseMaterial(m, name);
    else scene.materials.push_back(parseMaterial(m, name));
  }
}

// scale, then rotate (degrees about x, then y, then z), then translate.
glm::dmat4 parseTransform(const JsonObject& obj) {
  if (!obj.has("transform")) return glm::dmat4(1.0);
  JsonObject t = obj.object("transform", {"translate", "rotate", "scale"});
  glm::dvec3 scale(1.0);
  if (t.has("scale") && t.raw("scale").is_number()) scale = glm::dvec3(t.number("scale"));
  else scale = t.vec3("scale", glm::dvec3(1.0));
  for (int i = 0; i < 3; ++i) {
    if (scale[i] == 0) t.fail("scale", "a zero scale collapses the object; components must be non-zero");
    if (std::abs(scale[i]) < kMinScale || std::abs(scale[i]) > kMaxScale)
      t.fail("scale", "component magnitudes must be in [1e-30, 1e30] (the shader uses the inverse too), got " +
                          formatNumber(scale[i]));
  }
  glm::dvec3 rotate = t.vec3("rotate", glm::dvec3(0.0));
  glm::dvec3 translate = t.vec3("translate", glm::dvec3(0.0));
  glm::dmat4 m = glm::translate(glm::dmat4(1.0), translate);
  m = glm::rotate(m, glm::radians(rotate.z), glm::dvec3(0, 0, 1));
  m = glm::rotate(m, glm::radians(rotate.y), glm::dvec3(0, 1, 0));
  m = glm::rotate(m, glm::radians(rotate.x), glm::dvec3(1, 0, 0));
  return glm::scale(m, scale);
}

uint32_t materialIndex(const JsonObject& obj, const SceneDesc& scene) {
  if (!obj.has("material")) return 0;
  std::string name = obj.string("material");
  std::vector<std::string_view> names;
  for (uint32_t i = 0; i < scene.materials.size(); ++i) {
    if (scene.materials[i].name == name) return i;
    names.push_back(scene.materials[i].name);
  }
  obj.fail("material", "unknown material '" + name + "'" + didYouMean(name, names));
}

// A mesh object: a file (relative to the scene) or a generator, placed by its transform. The
// first object naming a file or generator describes the mesh (buildScene loads it); later ones
// are instances of the same mesh.
void parseMeshObject(const Json& node, const std::string& pointer, SceneDesc& scene,
                     std::map<std::string, uint32_t>& cache) {
  JsonObject o(node, pointer, scene.file, {"type", "file", "generator", "material", "transform"});
  if (o.has("file") == o.has("generator")) o.failHere("a mesh needs exactly one of \"file\" and \"generator\"");
  MeshSource from;
  from.where = pointer;
  std::string key;
  if (o.has("file")) {
    std::filesystem::path file = o.string("file");
    if (file.is_relative()) file = std::filesystem::path(scene.file).parent_path() / file;
    from.path = file.lexically_normal().string();
    key = "file:" + from.path;
  } else {
    JsonObject g = o.object("generator", {"type", "subdivisions", "triangles", "p", "q", "radius", "tube"});
    std::string type = parseChoice(g, "type", {std::pair{"icosphere", std::string("icosphere")},
                                               std::pair{"torus_knot", std::string("torus_knot")}},
                                   std::string());
    if (type.empty()) g.fail("type", "required: icosphere or torus_knot");
    from.radius = g.positive("radius", 1.0);
    if (type == "icosphere") {
      from.kind = MeshSource::Kind::Icosphere;
      from.subdivisions = g.integer("subdivisions", 0, 10, 3u);
      key = "icosphere:" + std::to_string(from.subdivisions) + ":" + formatNumber(from.radius);
    } else {
      from.kind = MeshSource::Kind::TorusKnot;
      from.triangles = g.integer("triangles", 64, 1u << 27, 100000u);
      from.p = g.integer("p", 1, 64, 2u);
      from.q = g.integer("q", 1, 64, 3u);
      from.tube = g.positive("tube", 0.3);
      key = "torus_knot:" + std::to_string(from.triangles) + ":" + std::to_string(from.p) + ":" +
            std::to_string(from.q) + ":" + formatNumber(from.radius) + ":" + formatNumber(from.tube);
    }
  }
  MeshInstanceDesc instance;
  instance.where = pointer;
  instance.worldFromObject = parseTransform(o);
  if (o.has("material")) instance.material = materialIndex(o, scene);
  auto [cached, added] = cache.emplace(key, static_cast<uint32_t>(scene.meshes.size()));
  if (added) scene.meshes.push_back({from, "", nullptr, {}});
  instance.mesh = cached->second;
  scene.meshInstances.push_back(std::move(instance));
}

// An analytic object's kind from its "type" (sdf and mesh objects are parsed apart).
PrimitiveKind objectKind(const Json& node, const std::string& pointer, const SceneDesc& scene) {
  static const std::map<std::string, PrimitiveKind, std::less<>> kinds = [] {
    std::map<std::string, PrimitiveKind, std::less<>> m;
    for (size_t k = 0; k < kPrimitiveKindCount; ++k) m.emplace(kPrimitiveKindNames[k], static_cast<PrimitiveKind>(k));
    return m;
  }();
  if (!node.is_object()) failAt(scene.file, pointer, "expected an object, got " + jsonTypeName(node));
  if (!node.contains("type")) failAt(scene.file, pointer + "/type", "required field is missing");
  if (!node["type"].is_string()) failAt(scene.file, pointer + "/type", "expected a string, got " + jsonTypeName(node["type"]));
  std::string type = node["type"].get<std::string>();
  auto kind = kinds.find(type);
  if (kind == kinds.end()) {
    std::vector<std::string_view> names;
    for (const auto& [n, k] : kinds) names.push_back(n);
    names.push_back("sdf");
    names.push_back("mesh");
    failAt(scene.file, pointer + "/type",
           "unknown object type '" + type + "'" + didYouMean(type, names));
  }
  return kind->second;
}

PrimitiveDesc parseObject(const Json& node, const std::string& pointer, const SceneDesc& scene) {
  PrimitiveDesc p;
  p.kind = objectKind(node, pointer, scene);
  p.where = pointer;
  JsonObject o = kinds::readFields(p.kind, node, pointer, scene.file, p);  // scene/kinds/KIND.cpp
  // Every kind's material and transform, after its own fields.
  p.material = materialIndex(o, scene);
  p.worldFromObject = parseTransform(o);
  return p;
}

// a0 + a1 d + a2 d^2 > 0 for every d >= 0.
bool attenuationPositive(glm::dvec3 a) {
  if (!(a.x > 0) || a.z < 0) return false;
  if (a.y >= 0) return true;
  return a.z > 0 && a.y * a.y < 4 * a.x * a.z;  // minimum at d = -a1 / (2 a2) stays positive
}

glm::dvec3 parseAttenuation(const JsonObject& o) {
  glm::dvec3 a = o.vec3("attenuation", glm::dvec3(1, 0, 0));
  for (int i = 0; i < 3; ++i)
    if (a[i] != 0 && std::abs(a[i]) < 1.1754943508222875e-38)  // FLT_MIN: it would be 0 in the shader
      failAt(o.file(), o.pointer("attenuation") + "/" + std::to_string(i),
             "below the float range (non-zero magnitudes must be at least 1.2e-38), got " + formatNumber(a[i]));
  if (!attenuationPositive(a))
    o.fail("attenuation", "a0 + a1*d + a2*d^2 must be positive for every distance d >= 0 (needs a0 > 0, a2 >= 0, "
                          "and a1^2 < 4*a0*a2 when a1 < 0); got [" +
                              formatNumber(a.x) + ", " + formatNumber(a.y) + ", " + formatNumber(a.z) + "]");
  return a;
}

// A light's "shape": {"type": sphere|disk (point, spot) or panel (warn), "radius", "two_sided",
// "shadows", "material"}.
LightShapeDesc parseLightShape(const JsonObject& light, LightKind kind, const SceneDesc& scene) {
  LightShapeDesc shape;
  if (!light.has("shape")) return shape;
  JsonObject o = light.object("shape", {"type", "radius", "two_sided", "shadows", "material"});
  if (o.has("material")) shape.material = materialIndex(o, scene);
  if (kind == LightKind::Warn) {
    shape.kind = parseChoice(o, "type", {std::pair{"panel", LightShapeKind::Panel}}, LightShapeKind::Panel);
    if (o.has("radius")) o.fail("radius", "a Warn light's panel is its emitter rectangle (size), it has no radius");
  } else {
    shape.kind = parseChoice(o, "type", {std::pair{"sphere", LightShapeKind::Sphere}, std::pair{"disk", LightShapeKind::Disk}},
                             LightShapeKind::Sphere);
    if (shape.kind == LightShapeKind::Disk && kind == LightKind::Point)
      o.fail("type", "a point light has no direction for a disk to face: use a sphere");
    shape.radius = o.positive("radius", shape.radius);
  }
  shape.twoSided = o.boolean("two_sided", false);
  if (shape.twoSided && shape.kind == LightShapeKind::Sphere) o.fail("two_sided", "a sphere has no sides");
  shape.castsShadows = o.boolean("shadows", true);
  return shape;
}

// A Warn light: a grid of point sources over a rectangle, its cos^exponent falloff cut off at
// `cutoff`, and flaps bounding its light in its own frame.
void parseWarnLight(const Json& node, const std::string& pointer, const SceneDesc& scene, LightDesc& l) {
  JsonObject o(node, pointer, scene.file,
               {"type", "position", "direction", "right", "size", "intensity", "attenuation", "exponent", "cutoff",
                "grid", "samples", "flaps", "shadows", "penumbra", "shape"});
  l.kind = LightKind::Warn;
  l.shape = parseLightShape(o, l.kind, scene);
  l.position = o.vec3("position");
  l.direction = o.direction("direction");
  glm::dvec3 right = o.vec3("right", std::abs(l.direction.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 0, 1));
  right -= glm::dot(right, l.direction) * l.direction;  // made perpendicular to the axis
  if (!(glm::length(right) > 1e-9)) o.fail("right", "must not be parallel to direction");
  l.right = glm::normalize(right);
  if (o.has("size")) {
    l.size = o.pair("size", "[width, height]");
    if (!(l.size.x > 0 && l.size.y > 0)) o.fail("size", "width and height must be greater than 0");
  }
  l.intensity = o.rgb("intensity", glm::dvec3(1.0));
  l.attenuation = parseAttenuation(o);
  l.coneExponent = o.nonNegative("exponent", 1.0);
  l.cutoff = o.number("cutoff", 90.0);
  if (!(l.cutoff > 0 && l.cutoff <= 90)) o.fail("cutoff", "must be in (0, 90] degrees, got " + formatNumber(l.cutoff));
  if (o.has("grid")) {
    const char* shape = "[nx, ny], each an integer in [1, 64]";
    glm::dvec2 g = o.pair("grid", shape);
    for (double n : {g.x, g.y})
      if (!(n >= 1 && n <= 64 && n == std::floor(n))) o.fail("grid", std::string("expected ") + shape);
    l.grid = {uint32_t(g.x), uint32_t(g.y)};
  }
  l.samples = o.integer("samples", 0, 64 * 64, 0);
  if (o.has("flaps")) {
    JsonObject f = o.object("flaps", {"x", "y", "z"});
    for (int axis = 0; axis < 3; ++axis) {
      const char* key = axis == 0 ? "x" : axis == 1 ? "y" : "z";
      if (!f.has(key)) continue;
      glm::dvec2 range = f.pair(key, "[min, max] in the light's frame");
      l.flapMin[axis] = range.x;
      l.flapMax[axis] = range.y;
      if (!(l.flapMin[axis] < l.flapMax[axis])) f.fail(key, "min must be less than max");
    }
  }
  l.castsShadows = o.boolean("shadows", true);
  l.penumbra = o.nonNegative("penumbra", 0.0);
}

LightDesc parseLight(const Json& node, const std::string& pointer, const SceneDesc& scene) {
  if (!node.is_object()) failAt(scene.file, pointer, "expected an object, got " + jsonTypeName(node));
  std::string type = node.contains("type") && node["type"].is_string() ? node["type"].get<std::string>() : "";
  LightDesc l;
  l.where = pointer;
  if (type == "point") {
    JsonObject o(node, pointer, scene.file,
                 {"type", "position", "intensity", "attenuation", "shadows", "penumbra", "shape"});
    l.kind = LightKind::Point;
    l.shape = parseLightShape(o, l.kind, scene);
    l.position = o.vec3("position");
    l.intensity = o.rgb("intensity", glm::dvec3(1.0));
    l.attenuation = parseAttenuation(o);
    l.castsShadows = o.boolean("shadows", true);
    l.penumbra = o.nonNegative("penumbra", 0.0);
  } else if (type == "directional") {
    if (node.contains("shape")) failAt(scene.file, pointer + "/shape", "a directional light is infinitely far: it has no shape");
    JsonObject o(node, pointer, scene.file, {"type", "direction", "intensity", "shadows", "penumbra"});
    l.kind = LightKind::Directional;
    l.direction = o.direction("direction");
    l.intensity = o.rgb("intensity", glm::dvec3(1.0));
    l.castsShadows = o.boolean("shadows", true);
    l.penumbra = o.nonNegative("penumbra", 0.0);
  } else if (type == "spot") {
    JsonObject o(node, pointer, scene.file,
                 {"type", "position", "direction", "intensity", "attenuation", "angle", "exponent", "shadows", "penumbra",
                  "shape"});
    l.kind = LightKind::Spot;
    l.shape = parseLightShape(o, l.kind, scene);
    l.position = o.vec3("position");
    l.direction = o.direction("direction");
    l.intensity = o.rgb("intensity", glm::dvec3(1.0));
    l.attenuation = parseAttenuation(o);
    l.coneAngle = o.number("angle", l.coneAngle);
    if (!(l.coneAngle > 0 && l.coneAngle <= 90))
      o.fail("angle", "the cone half-angle must be in (0, 90] degrees, got " + formatNumber(l.coneAngle));
    l.coneExponent = o.nonNegative("exponent", l.coneExponent);
    l.castsShadows = o.boolean("shadows", true);
    l.penumbra = o.nonNegative("penumbra", 0.0);
  } else if (type == "warn") {
    parseWarnLight(node, pointer, scene, l);
  } else {
    std::vector<std::string_view> names = {"point", "directional", "spot", "warn"};
    if (!node.contains("type"))
      failAt(scene.file, pointer + "/type", "required field is missing (point, directional, spot or warn)");
    failAt(scene.file, pointer + "/type",
           "unknown light type '" + (type.empty() ? jsonTypeName(node["type"]) : type) +
               "' (expected point, directional, spot or warn)" + didYouMean(type, names));
  }
  return l;
}

template <typename Parse, typename Out>
void parseArray(const JsonObject& root, std::string_view key, const SceneDesc& scene, Parse parse, Out& out) {
  if (!root.has(key)) return;
  const Json& arr = root.raw(key);
  if (!arr.is_array()) root.fail(key, "expected an array, got " + jsonTypeName(arr));
  for (size_t i = 0; i < arr.size(); ++i) out.push_back(parse(arr[i], root.pointer(key) + "/" + std::to_string(i), scene));
}

// The "quality" block: the knobs, each over the scene's default.
void parseQuality(const JsonObject& root, SceneDesc& scene) {
  if (!root.has("quality")) return;
  JsonObject q = root.object("quality", {"max_depth", "min_contribution", "sdf_max_steps", "sdf_threshold", "light_cutoff",
                                         "seed", "sampler", "aa_threshold", "aa_samples",
                                         "sdf_threshold_absolute", "sdf_max_distance", "sdf_relaxation",
                                         "sdf_normals", "sdf_bounds", "bvh_quality", "bvh_width"});
  scene.quality.maxDepth = q.integer("max_depth", 0, VKM_RAY_STACK_SIZE - 1, scene.quality.maxDepth);
  scene.quality.minContribution = q.nonNegative("min_contribution", scene.quality.minContribution);
  scene.quality.sdfMaxSteps = q.integer("sdf_max_steps", 1, 1u << 20, scene.quality.sdfMaxSteps);
  scene.quality.sdfThreshold = q.positive("sdf_threshold", scene.quality.sdfThreshold);
  scene.quality.sdfMaxDistance = q.positive("sdf_max_distance", scene.quality.sdfMaxDistance);
  scene.quality.sdfRelaxation = q.number("sdf_relaxation", scene.quality.sdfRelaxation);
  if (!(scene.quality.sdfRelaxation >= 1 && scene.quality.sdfRelaxation < 2))
    q.fail("sdf_relaxation", "must be in [1, 2), got " + formatNumber(scene.quality.sdfRelaxation));
  scene.quality.sdfThresholdAbsolute = q.nonNegative("sdf_threshold_absolute", scene.quality.sdfThresholdAbsolute);
  scene.quality.sdfNormals = parseChoice(q, "sdf_normals", {std::pair{"tetrahedron", SdfNormals::Tetrahedron},
                                                            std::pair{"central", SdfNormals::Central}},
                                         scene.quality.sdfNormals);
  scene.quality.sdfBounds = q.boolean("sdf_bounds", scene.quality.sdfBounds);
  scene.quality.bvhQuality = parseChoice(q, "bvh_quality",
                                         {std::pair{"fast", BvhQuality::Fast},
                                          std::pair{"balanced", BvhQuality::Balanced},
                                          std::pair{"high", BvhQuality::High}},
                                         scene.quality.bvhQuality);
  scene.quality.bvhWidth = q.integer("bvh_width", 2, 4, scene.quality.bvhWidth);
  if (scene.quality.bvhWidth == 3) q.fail("bvh_width", "must be 2 or 4, got 3");
  scene.quality.lightCutoff = q.nonNegative("light_cutoff", scene.quality.lightCutoff);
  scene.quality.seed = q.integer("seed", 0, 0xffffffffu, scene.quality.seed);
  scene.quality.aaThreshold = q.nonNegative("aa_threshold", scene.quality.aaThreshold);
  scene.quality.aaSamples = q.integer("aa_samples", 1, 65536, scene.quality.aaSamples);
  scene.quality.sampler = parseChoice(q, "sampler",
                                      {std::pair{"stratified", SamplerKind::Stratified},
                                       std::pair{"regular", SamplerKind::Regular}, std::pair{"sobol", SamplerKind::Sobol}},
                                      scene.quality.sampler);
}

// The "objects" array: analytic primitives, SDF objects and meshes, in the file's order.
void parseObjects(const JsonObject& root, SceneDesc& scene) {
  if (!root.has("objects")) return;
  const Json& objects = root.raw("objects");
  std::map<std::string, uint32_t> meshCache;  // one load per file or generator, however many instances
  uint32_t sdfNodes = 0;
  if (!objects.is_array()) root.fail("objects", "expected an array, got " + jsonTypeName(objects));
  for (size_t i = 0; i < objects.size(); ++i) {
    std::string pointer = root.pointer("objects") + "/" + std::to_string(i);
    const Json& o = objects[i];
    if (o.is_object() && o.contains("type") && o["type"] == "sdf") {
      JsonObject sdf(o, pointer, scene.file, {"type", "material", "shape", "step_scale"});
      SdfObjectDesc d;
      d.where = pointer;
      d.material = materialIndex(sdf, scene);
      d.root = parseSdfNode(sdf.raw("shape"), sdf.pointer("shape"), scene.file, sdfNodes);
      d.stepScale = sdf.positive("step_scale", 1.0);  // buildScene adds what its deformations need
      if (d.stepScale > 1) sdf.fail("step_scale", "must be in (0, 1]: larger steps would overshoot, got " + formatNumber(d.stepScale));
      scene.sdfObjects.push_back(std::move(d));
    } else if (o.is_object() && o.contains("type") && o["type"] == "mesh") {
      parseMeshObject(o, pointer, scene, meshCache);
    } else {
      scene.primitives.push_back(parseObject(o, pointer, scene));
    }
  }
}

}  // namespace

SceneDesc describeScene(const Json& json, const std::string& file) {
  SceneDesc scene;
  scene.file = file;
  JsonObject root(json, "", scene.file,
                  {"image", "camera", "background", "ambient", "materials", "objects", "lights", "quality"});
  parseImage(root, scene);
  parseQuality(root, scene);
  parseCamera(root, scene);
  scene.background = root.rgb("background", scene.background);
  scene.ambient = root.rgb("ambient", scene.ambient);
  parseMaterials(root, scene);
  parseObjects(root, scene);
  if (root.has("lights")) {
    const Json& arr = root.raw("lights");
    if (!arr.is_array()) root.fail("lights", "expected an array, got " + jsonTypeName(arr));
    for (size_t i = 0; i < arr.size(); ++i) {
      std::string pointer = root.pointer("lights") + "/" + std::to_string(i);
      if (arr[i].is_object() && arr[i].contains("from")) parseModelLights(arr[i], pointer, scene);
      else scene.lights.push_back(parseLight(arr[i], pointer, scene));
    }
  }
  return scene;
}

SceneDesc sceneFromJson(const Json& json, const std::string& file) {
  SceneDesc scene = describeScene(json, file);
  buildScene(scene);
  return scene;
}

SceneDesc parseScene(const std::string& text, const std::string& file) { return sceneFromJson(parseJson(text, file), file); }

namespace {

// A scene file's JSON, or the scene wrapped around a model file (model_scene.h).
Json sceneRoot(const std::string& path) { return isMeshFile(path) ? modelSceneJson(path) : readJsonFile(path); }

}  // namespace

namespace {

SceneDraft describeSceneFile(const std::string& path, const SceneOverrides& overrides) {
  const bool model = isMeshFile(path);
  Json root = model ? modelSceneJson(path) : readJsonFile(path);
  bool ownCamera = model && modelSceneHasCamera(root);
  applyOverrides(root, overrides, path);
  return {describeScene(root, path), model && !ownCamera, overrides};
}

}  // namespace

SceneDesc finishScene(SceneDraft draft) {
  SceneDesc& scene = draft.scene;
  buildScene(scene);
  if (!draft.frameModel) return std::move(scene);
  // A lone model's camera looks at all of it, unless the file has its own. Edits apply on top: an
  // edited position still looks at the model's centre, an edited look_at is seen from the framed
  // distance, edited fov and up are framed with, and both placed is the user's camera as written.
  auto edited = [&](const std::string& field) {
    for (const SceneOverride& o : draft.overrides)
      if (o.pointer == "/camera" || o.pointer == "/camera/" + field || o.pointer.rfind("/camera/" + field + "/", 0) == 0)
        return true;
    return false;
  };
  const bool position = edited("position"), lookAt = edited("look_at");
  CameraDesc framed = framedCamera(scene.camera, sceneBounds(scene), double(scene.width) / double(scene.height));
  if (!position && !lookAt) scene.camera = framed;
  else if (!position) scene.camera.position = scene.camera.lookAt + (framed.position - framed.lookAt);
  else if (!lookAt) scene.camera.lookAt = framed.lookAt;
  return std::move(scene);
}

SceneDesc loadScene(const std::string& path, const SceneOverrides& overrides) {
  return finishScene(describeSceneFile(path, overrides));
}

std::string sceneIdentity(const std::string& path, const SceneOverrides& overrides) {
  if (path.empty())
    return "<built-in default scene>\n" + std::string(*findEmbedded(builtin_scenes::embeddedFiles(), "default.json")) +
           overridesText(overrides);
  // The canonical path: the same file named two ways (relative, through "..") is one scene.
  std::error_code ec;
  std::filesystem::path canonical = std::filesystem::weakly_canonical(path, ec);
  Json root = sceneRoot(path);
  applyOverrides(root, overrides, path);
  return (ec ? path : canonical.string()) + "\n" + root.dump();
}

namespace {

SceneDraft describeDefaultScene(const SceneOverrides& overrides) {
  const std::string file = "<built-in default scene>";
  auto text = findEmbedded(builtin_scenes::embeddedFiles(), "default.json");
  if (!text) fail(ErrorKind::Internal, "the built-in default scene is missing from this build");
  Json root = parseJson(std::string(*text), file);
  applyOverrides(root, overrides, file);
  return {describeScene(root, file), false, overrides};
}

}  // namespace

SceneDesc defaultScene(const SceneOverrides& overrides) { return finishScene(describeDefaultScene(overrides)); }

SceneDraft describeSceneOrDefault(const std::string& path, const SceneOverrides& overrides) {
  return path.empty() ? describeDefaultScene(overrides) : describeSceneFile(path, overrides);
}

SceneDesc loadSceneOrDefault(const std::string& path, const SceneOverrides& overrides) {
  return finishScene(describeSceneOrDefault(path, overrides));
}

}  // namespace vkm
