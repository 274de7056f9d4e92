#include "batch/job.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <map>

#include "batch/keyframes.h"
#include "core/error.h"
#include "io/image_writer.h"
#include "io/aov_output.h"
#include "core/text.h"
#include "io/atomic_file.h"
#include "scene/light_shapes.h"
#include "scene/camera_fields.h"
#include "scene/json_reader.h"
#include "scene/quality_preset.h"
#include "scene/scene_loader.h"

namespace vkm {
namespace {

namespace fs = std::filesystem;

std::string resolve(const std::string& jobFile, const std::string& path) {
  fs::path p(path);
  if (p.is_relative()) p = fs::path(jobFile).parent_path() / p;
  return p.lexically_normal().string();
}

// Scenes are loaded once per file and set of edits; errors in them name the scene file itself.
const SceneDesc& sceneFile(std::map<std::string, SceneDesc>& cache, const std::string& path,
                           const SceneOverrides& edits = {}) {
  std::string key = path + "\n" + overridesText(edits);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, loadScene(path, edits)).first;
  return it->second;
}

// `set`: {"/json/pointer": value, ...}, edits of the scene as --set makes them.
SceneOverrides sceneEdits(const JsonObject& o) {
  SceneOverrides edits;
  if (!o.has("set")) return edits;
  const Json& set = o.raw("set");
  if (!set.is_object()) o.fail("set", "expected an object of {\"/json/pointer\": value}, got " + jsonTypeName(set));
  for (const auto& [pointer, value] : set.items()) {
    if (pointer.empty() || pointer[0] != '/')
      failAt(o.file(), o.pointer("set"), "'" + pointer + "': a scene edit's pointer must start with '/'");
    edits.push_back({pointer, value});
  }
  return edits;
}

// The frame settings a render, animation or variant may give: quality preset, precision, AOVs,
// alpha (each over what `task` has).
void applyFrameSettings(const JsonObject& o, FrameTask& task) {
  if (o.has("quality")) {
    std::string name = o.string("quality");
    std::optional<QualityPreset> preset = parseQualityPreset(name);
    if (!preset) o.fail("quality", "expected draft, preview, final or reference, got '" + name + "'");
    Precision p = applyQualityPreset(task.scene, *preset);
    if (!task.precision || *preset == QualityPreset::Reference) task.precision = p;
  }
  if (o.has("precision")) {
    std::string p = o.string("precision");
    if (p != "float" && p != "double") o.fail("precision", "expected float or double, got '" + p + "'");
    task.precision = p == "double" ? Precision::Double : Precision::Float;
  }
  if (o.has("aov")) {
    const Json& list = o.raw("aov");
    if (!list.is_array()) o.fail("aov", "expected an array of names (depth, normal, albedo, position, id, steps)");
    task.aovs.clear();
    for (size_t i = 0; i < list.size(); ++i) {
      const auto& names = aovNames();
      if (!list[i].is_string() || std::find(names.begin(), names.end(), list[i].get<std::string>()) == names.end())
        failAt(o.file(), o.pointer("aov") + "/" + std::to_string(i),
               "expected one of depth, normal, albedo, position, id, steps");
      if (list[i] == "steps" && task.scene.sdfObjects.empty())
        failAt(o.file(), o.pointer("aov") + "/" + std::to_string(i), "steps: the scene has no SDF objects");
      task.aovs.push_back(list[i].get<std::string>());
    }
  }
  if (o.has("alpha")) task.alpha = o.boolean("alpha");
  if (!task.output.empty())
    if (auto problem = imageFormatProblem(task.output, ImageFormat{.alpha = task.alpha}))
      o.fail(problem->field, task.output + ": " + problem->reason);
}

// width, height, samples overrides shared by renders and animations.
void applyImageOverrides(const JsonObject& o, SceneDesc& scene) {
  scene.width = o.integer("width", 1, 1u << 15, scene.width);
  scene.height = o.integer("height", 1, 1u << 15, scene.height);
  scene.samplesPerPixel = o.integer("samples", 1, 1u << 16, scene.samplesPerPixel);
}

const Json& arrayField(const JsonObject& o, std::string_view key) {
  const Json& a = o.raw(key);
  if (!a.is_array() || a.empty()) o.fail(key, "expected a non-empty array");
  return a;
}

// Keys of one value: [{"frame": f, NAME: value}, ...] in increasing frame order.
template <typename T, typename Read>
std::vector<Key<T>> readKeys(const std::vector<JsonObject>& keys, std::string_view name, Read read) {
  std::vector<Key<T>> out;
  for (const JsonObject& k : keys)
    if (k.has(name)) {
      double frame = k.number("frame");
      if (!out.empty() && frame <= out.back().frame) k.fail("frame", "keyframes must be in increasing frame order");
      out.push_back({frame, read(k, name)});
    }
  return out;
}

std::vector<JsonObject> keyObjects(const JsonObject& o, std::string_view key,
                                   std::initializer_list<std::string_view> allowed) {
  std::vector<JsonObject> keys;
  const Json& a = arrayField(o, key);
  for (size_t i = 0; i < a.size(); ++i) keys.emplace_back(a[i], o.pointer(key) + "/" + std::to_string(i), o.file(), allowed);
  return keys;
}

// An animation's [first, last] frame numbers, checked: within +-kMaxFrameNumber (exact as doubles
// for keyframe interpolation, and the loop over them cannot overflow), and within the limits of
// one animation and one job.
std::pair<int64_t, int64_t> frameRange(const JsonObject& a, const JobDesc& job) {
  const Json& range = a.raw("frames");
  auto frameNumber = [&](size_t i) -> int64_t {
    const Json& v = range[i];
    bool ok = v.is_number_integer() && !(v.is_number_unsigned() && v.get<uint64_t>() > uint64_t(kMaxFrameNumber)) &&
              v.get<int64_t>() >= -kMaxFrameNumber && v.get<int64_t>() <= kMaxFrameNumber;
    if (!ok)
      a.fail("frames", "expected [first, last] integers with first <= last, each within +-" +
                           std::to_string(kMaxFrameNumber));
    return v.get<int64_t>();
  };
  if (!range.is_array() || range.size() != 2) a.fail("frames", "expected [first, last] integers with first <= last");
  int64_t first = frameNumber(0), last = frameNumber(1);
  if (first > last) a.fail("frames", "expected [first, last] integers with first <= last");
  if (last - first >= kMaxAnimationFrames)
    a.fail("frames", "more than " + std::to_string(kMaxAnimationFrames) + " frames in one animation");
  if (job.frames.size() + size_t(last - first + 1) > kMaxJobFrames)
    a.fail("frames", "the job would have more than " + std::to_string(kMaxJobFrames) + " frames");
  return {first, last};
}

glm::dvec3 vecField(const JsonObject& k, std::string_view n) { return k.vec3(n); }
glm::dvec3 rgbField(const JsonObject& k, std::string_view n) { return k.rgb(n); }
glm::dvec3 directionField(const JsonObject& k, std::string_view n) { return k.direction(n); }

// Camera keys: position, look_at, up (interpolated, then made unit), fov.
struct CameraTrack {
  std::vector<Key<glm::dvec3>> positions, targets, ups;
  std::vector<Key<double>> fovs;
};
// Light keys: position, direction (made unit) and intensity (an RGB colour) of light `light`.
struct LightTrack {
  size_t light;
  std::vector<Key<glm::dvec3>> positions, intensities, directions;
};
// Object keys: the centre (sphere, box, disk) or base (cylinder, cone) of object `object`, and a
// rotation (degrees about x, y, z, applied as the scene's `transform.rotate`: z, then y, then x)
// and scale (a number or per axis) about that point, on top of the object's own transform.
struct ObjectTrack {
  size_t object;
  std::vector<Key<glm::dvec3>> centers, rotations, scales;
};
// Material keys: the diffuse colour of the material named `material`.
struct MaterialTrack {
  size_t material;
  std::vector<Key<glm::dvec3>> colors;
};

CameraTrack readCameraTrack(const JsonObject& a) {
  CameraTrack t;
  if (!a.has("camera")) return t;
  auto keys = keyObjects(a, "camera", {"frame", "position", "look_at", "up", "fov"});
  t.positions = readKeys<glm::dvec3>(keys, "position", vecField);
  t.targets = readKeys<glm::dvec3>(keys, "look_at", vecField);
  t.ups = readKeys<glm::dvec3>(keys, "up", directionField);
  t.fovs = readKeys<double>(keys, "fov", [](const JsonObject& k, std::string_view n) {
    double f = k.number(n);
    if (!(f > 0 && f < 180)) k.fail(n, "must be in (0, 180) degrees, got " + formatNumber(f));
    return f;
  });
  return t;
}

// Each entry of a.key: {"NAME": index or name, "keys": [...]}, read by `read`.
template <typename Track, typename Read>
std::vector<Track> readTracks(const JsonObject& a, std::string_view key, std::string_view name, Read read) {
  std::vector<Track> tracks;
  if (!a.has(key)) return tracks;
  const Json& list = arrayField(a, key);
  for (size_t t = 0; t < list.size(); ++t)
    tracks.push_back(read(JsonObject(list[t], a.pointer(key) + "/" + std::to_string(t), a.file(), {name, "keys"})));
  return tracks;
}

std::vector<LightTrack> readLightTracks(const JsonObject& a, const SceneDesc& base) {
  return readTracks<LightTrack>(a, "lights", "light", [&](const JsonObject& track) {
    uint32_t index = track.integer("light", 0, 1u << 20);
    if (index >= base.lights.size()) track.fail("light", "the scene has " + std::to_string(base.lights.size()) + " lights");
    auto keys = keyObjects(track, "keys", {"frame", "position", "intensity", "direction"});
    return LightTrack{index, readKeys<glm::dvec3>(keys, "position", vecField),
                      readKeys<glm::dvec3>(keys, "intensity", rgbField),
                      readKeys<glm::dvec3>(keys, "direction", directionField)};
  });
}

std::vector<ObjectTrack> readObjectTracks(const JsonObject& a, const SceneDesc& base) {
  auto scale = [](const JsonObject& k, std::string_view n) {
    glm::dvec3 s = k.raw(n).is_number() ? glm::dvec3(k.number(n)) : k.vec3(n);
    for (int i = 0; i < 3; ++i)
      if (!(std::abs(s[i]) >= 1e-30 && std::abs(s[i]) <= 1e30))
        k.fail(n, "component magnitudes must be in [1e-30, 1e30] (a zero scale collapses the object)");
    return s;
  };
  return readTracks<ObjectTrack>(a, "objects", "object", [&](const JsonObject& track) {
    uint32_t index = track.integer("object", 0, 1u << 24);
    if (index >= base.primitives.size())
      track.fail("object", "the scene has " + std::to_string(base.primitives.size()) + " objects");
    auto keys = keyObjects(track, "keys", {"frame", "center", "rotate", "scale"});
    return ObjectTrack{index, readKeys<glm::dvec3>(keys, "center", vecField), readKeys<glm::dvec3>(keys, "rotate", vecField),
                       readKeys<glm::dvec3>(keys, "scale", scale)};
  });
}

std::vector<MaterialTrack> readMaterialTracks(const JsonObject& a, const SceneDesc& base) {
  return readTracks<MaterialTrack>(a, "materials", "material", [&](const JsonObject& track) {
    std::string name = track.string("material");
    size_t index = base.materials.size();
    for (size_t m = 0; m < base.materials.size(); ++m)
      if (base.materials[m].name == name) index = m;
    if (index == base.materials.size()) track.fail("material", "the scene has no material named '" + name + "'");
    auto keys = keyObjects(track, "keys", {"frame", "color"});
    return MaterialTrack{index, readKeys<glm::dvec3>(keys, "color", rgbField)};
  });
}

// The camera at frame f (x = f), checked: a failure names the animation's camera and the frame.
void applyCameraKeys(const JsonObject& a, const CameraTrack& t, int64_t f, CameraDesc& cam) {
  double x = double(f);
  if (!t.positions.empty()) cam.position = interpolate(t.positions, x);
  if (!t.targets.empty()) cam.lookAt = interpolate(t.targets, x);
  if (!t.fovs.empty()) cam.fovY = interpolate(t.fovs, x);
  if (!t.ups.empty()) {
    glm::dvec3 up = interpolate(t.ups, x);
    if (!(glm::length(up) > 1e-9)) a.fail("camera", "at frame " + std::to_string(f) + " the interpolated up direction vanishes");
    cam.up = glm::normalize(up);
  }
  glm::dvec3 view = cam.lookAt - cam.position;
  if (!(glm::length(view) > 0)) a.fail("camera", "at frame " + std::to_string(f) + " the camera position meets look_at");
  if (!(glm::length(glm::cross(view / glm::length(view), cam.up)) > 1e-9))
    a.fail("camera", "at frame " + std::to_string(f) + " the camera looks along its up direction");
}

void applyLightKeys(const JsonObject& a, const std::vector<LightTrack>& tracks, int64_t f, SceneDesc& scene) {
  double x = double(f);
  for (const LightTrack& t : tracks) {
    LightDesc& l = scene.lights[t.light];
    if (!t.positions.empty()) l.position = interpolate(t.positions, x);
    if (!t.intensities.empty()) l.intensity = glm::max(interpolate(t.intensities, x), glm::dvec3(0));
    if (!t.directions.empty()) {
      glm::dvec3 d = interpolate(t.directions, x);
      if (!(glm::length(d) > 1e-9)) a.fail("lights", "at frame " + std::to_string(f) + " an interpolated light direction vanishes");
      l.direction = glm::normalize(d);
    }
  }
}

// Each tracked object moved, then turned and scaled about its (moved) centre, over its own transform in `base`.
void applyObjectKeys(const JsonObject& a, const std::vector<ObjectTrack>& tracks, int64_t f, const SceneDesc& base,
                     SceneDesc& scene) {
  double x = double(f);
  for (const ObjectTrack& t : tracks) {
    PrimitiveDesc& p = scene.primitives[t.object];
    if (!t.centers.empty()) p.center = interpolate(t.centers, x);
    if (t.rotations.empty() && t.scales.empty()) continue;
    glm::dvec3 pivot(base.primitives[t.object].worldFromObject * glm::dvec4(p.center, 1.0));
    glm::dvec3 r = t.rotations.empty() ? glm::dvec3(0) : interpolate(t.rotations, x);
    glm::dvec3 s = t.scales.empty() ? glm::dvec3(1) : interpolate(t.scales, x);
    for (int i = 0; i < 3; ++i)
      if (!(std::abs(s[i]) >= 1e-30))
        a.fail("objects", "at frame " + std::to_string(f) + " the interpolated scale of object " +
                              std::to_string(t.object) + " collapses it");
    glm::dmat4 m = glm::translate(glm::dmat4(1.0), pivot);
    m = glm::rotate(m, glm::radians(r.z), glm::dvec3(0, 0, 1));
    m = glm::rotate(m, glm::radians(r.y), glm::dvec3(0, 1, 0));
    m = glm::rotate(m, glm::radians(r.x), glm::dvec3(1, 0, 0));
    m = glm::scale(m, s);
    p.worldFromObject = glm::translate(m, -pivot) * base.primitives[t.object].worldFromObject;
  }
}

void expandAnimation(const JsonObject& a, const std::string& label, int animation, JobDesc& job,
                     std::map<std::string, SceneDesc>& scenes) {
  std::string scenePath = resolve(job.file, a.string("scene"));
  SceneDesc base = sceneFile(scenes, scenePath, sceneEdits(a));
  applyImageOverrides(a, base);
  FrameTask settings{0, a.string("output"), "", scenePath, base};
  applyFrameSettings(a, settings);
  base = settings.scene;
  auto [first, last] = frameRange(a, job);
  std::string pattern = a.string("output");
  if (first != last) formatFramePath(pattern, first, job.file, a.pointer("output"));  // checks the pattern
  CameraTrack camera = readCameraTrack(a);
  std::vector<LightTrack> lightTracks = readLightTracks(a, base);
  std::vector<ObjectTrack> objectTracks = readObjectTracks(a, base);
  std::vector<MaterialTrack> materialTracks = readMaterialTracks(a, base);

  for (int64_t f = first; f <= last; ++f) {
    FrameTask task{static_cast<uint32_t>(job.frames.size()), "", label + " frame " + std::to_string(f), scenePath, base};
    task.precision = settings.precision;
    task.aovs = settings.aovs;
    task.alpha = settings.alpha;
    applyCameraKeys(a, camera, f, task.scene.camera);
    applyLightKeys(a, lightTracks, f, task.scene);
    for (const MaterialTrack& t : materialTracks)
      if (!t.colors.empty()) task.scene.materials[t.material].color = glm::max(interpolate(t.colors, double(f)), glm::dvec3(0));
    applyObjectKeys(a, objectTracks, f, base, task.scene);
    if (!lightTracks.empty()) placeLightShapes(task.scene);  // shapes follow their lights
    if (lightTracks.empty() && objectTracks.empty() && materialTracks.empty()) task.views = animation;  // only the camera moves
    task.output = resolve(job.file, first == last ? pattern : formatFramePath(pattern, f, job.file, a.pointer("output")));
    job.frames.push_back(std::move(task));
  }
}

// A render's or a variant's image size, samples, camera and frame settings, over what the task has.
void applyRenderFields(const JsonObject& o, FrameTask& task) {
  applyImageOverrides(o, task.scene);
  if (o.has("camera"))
    task.scene.camera = parseCameraFields(o.object("camera", {"position", "look_at", "up", "fov"}), task.scene.camera);
  applyFrameSettings(o, task);
}

// A render's frames into job.frames: one, or one a variant (each variant's fields over the
// render's).
void expandRender(const JsonObject& r, const std::string& label, JobDesc& job, std::map<std::string, SceneDesc>& scenes) {
  std::string scenePath = resolve(job.file, r.string("scene"));
  SceneOverrides edits = sceneEdits(r);
  std::vector<std::optional<JsonObject>> variants{std::nullopt};
  std::string output = r.string("output");
  if (r.has("variants")) {
    const Json& list = arrayField(r, "variants");
    if (output.find("{variant}") == std::string::npos)
      r.fail("output", "a render with variants needs {variant} in its output, e.g. out_{variant}.png");
    variants.clear();
    for (size_t v = 0; v < list.size(); ++v)
      variants.emplace_back(JsonObject(list[v], r.pointer("variants") + "/" + std::to_string(v), job.file,
                                       {"name", "width", "height", "samples", "camera", "set", "quality",
                                        "precision", "aov", "alpha"}));
  }
  for (const std::optional<JsonObject>& v : variants) {
    std::string name, path = output;
    SceneOverrides all = edits;
    if (v) {
      name = v->string("name");
      if (name.empty() || name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") !=
                              std::string::npos)
        v->fail("name", "expected letters, digits, '_', '-' or '.', got '" + name + "'");
      for (size_t at = path.find("{variant}"); at != std::string::npos; at = path.find("{variant}", at + name.size()))
        path.replace(at, 9, name);
      SceneOverrides mine = sceneEdits(*v);
      all.insert(all.end(), mine.begin(), mine.end());
    }
    FrameTask task{static_cast<uint32_t>(job.frames.size()), resolve(job.file, path),
                   v ? label + " variant " + name : label, scenePath, sceneFile(scenes, scenePath, all)};
    applyRenderFields(r, task);
    if (v) applyRenderFields(*v, task);  // a variant's fields over the render's
    job.frames.push_back(std::move(task));
  }
}

}  // namespace

std::string formatFramePath(const std::string& pattern, int64_t frame, const std::string& file, const std::string& where) {
  size_t at = pattern.find('%');
  if (at != std::string::npos) {
    size_t end = at + 1;
    int width = 0;
    bool zero = end < pattern.size() && pattern[end] == '0';
    while (end < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[end])) && width <= 12)
      width = width * 10 + (pattern[end++] - '0');  // stops past 12: no overflow
    if (end < pattern.size() && pattern[end] == 'd' && width <= 12 && pattern.find('%', end) == std::string::npos) {
      std::string number = std::to_string(frame);
      if (int(number.size()) < width) number.insert(0, size_t(width) - number.size(), zero ? '0' : ' ');
      return pattern.substr(0, at) + number + pattern.substr(end + 1);
    }
  }
  failAt(file, where, "an animation's output needs one frame number such as %04d, got '" + pattern + "'");
}

JobDesc jobFromJson(const Json& json, const std::string& file) {
  JobDesc job;
  job.file = file;
  JsonObject root(json, "", job.file, {"renders", "animations"});
  if (!root.has("renders") && !root.has("animations")) root.failHere("a job needs renders or animations");
  std::map<std::string, SceneDesc> scenes;
  if (root.has("renders")) {
    const Json& renders = arrayField(root, "renders");
    for (size_t i = 0; i < renders.size(); ++i) {
      std::string label = "/renders/" + std::to_string(i);
      JsonObject r(renders[i], label, job.file,
                   {"scene", "output", "width", "height", "samples", "camera", "set", "quality", "precision", "aov",
                    "alpha", "variants"});
      expandRender(r, label, job, scenes);
    }
  }
  if (root.has("animations")) {
    const Json& animations = arrayField(root, "animations");
    for (size_t i = 0; i < animations.size(); ++i) {
      std::string label = "/animations/" + std::to_string(i);
      JsonObject a(animations[i], label, job.file,
                   {"scene", "output", "frames", "width", "height", "samples", "camera", "lights", "objects", "materials", "set",
                    "quality", "precision", "aov", "alpha"});
      expandAnimation(a, label, static_cast<int>(i), job, scenes);
    }
  }
  // Two frames writing one file would lose one of them.
  std::map<std::string, std::string> outputs;
  for (const FrameTask& t : job.frames)
    if (auto [it, fresh] = outputs.emplace(fileIdentity(t.output), t.label); !fresh)
      failAt(job.file, t.label, "writes " + t.output + ", which " + it->second + " writes too");
  return job;
}

JobDesc parseJob(const std::string& text, const std::string& file) { return jobFromJson(parseJson(text, file), file); }

JobDesc loadJob(const std::string& path) { return jobFromJson(readJsonFile(path), path); }

}  // namespace vkm
