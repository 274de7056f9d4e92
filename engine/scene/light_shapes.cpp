#include "scene/light_shapes.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <string>

namespace vkm {
namespace {

// The panel's thickness, relative to its smaller side: thin enough to read as a rectangle, thick
// enough that its faces are well apart in float.
constexpr double kPanelThickness = 1e-3;

void place(const LightDesc& light, PrimitiveDesc& p) {
  switch (light.shape.kind) {
    case LightShapeKind::Sphere:
      p.kind = PrimitiveKind::Sphere;
      p.center = light.position;
      p.radius = light.shape.radius;
      break;
    case LightShapeKind::Disk:
      p.kind = PrimitiveKind::Disk;
      p.center = light.position;
      p.normal = light.direction;
      p.radius = light.shape.radius;
      break;
    case LightShapeKind::Panel: {
      // A box in the light's frame (x along right, y along up, z along the axis), its front face
      // in the emitter plane and its body behind it.
      double t = kPanelThickness * std::min(light.size.x, light.size.y);
      glm::dvec3 up = glm::cross(light.direction, light.right);
      glm::dmat4 frame(glm::dvec4(light.right, 0), glm::dvec4(up, 0), glm::dvec4(light.direction, 0),
                       glm::dvec4(light.position - 0.5 * t * light.direction, 1));
      p.kind = PrimitiveKind::Box;
      p.center = glm::dvec3(0);
      p.size = glm::dvec3(light.size.x, light.size.y, t);
      p.worldFromObject = frame;
      break;
    }
    case LightShapeKind::None: break;
  }
}

}  // namespace

void addLightShapes(SceneDesc& scene) {
  for (uint32_t l = 0; l < scene.lights.size(); ++l) {
    LightDesc& light = scene.lights[l];
    if (light.shape.kind == LightShapeKind::None) continue;
    // Its own material: the named one's coefficients (or none: black but for the emission), with
    // the light's intensity as emission, on the side the light faces unless two-sided.
    MaterialDesc m;
    if (light.shape.material) {
      m = scene.materials[*light.shape.material];
    } else {
      m.color = glm::dvec3(0);
      m.ka = m.kd = m.ks = 0;
    }
    m.name = (light.shape.material ? m.name + " " : std::string()) + "(shape of light " + std::to_string(l) + ")";
    bool oneSided = light.shape.kind != LightShapeKind::Sphere && !light.shape.twoSided;
    m.emissionSide = oneSided ? light.direction : glm::dvec3(0);
    scene.materials.push_back(m);
    PrimitiveDesc p;
    p.where = light.where + "/shape";
    p.material = static_cast<uint32_t>(scene.materials.size() - 1);
    p.shapeOfLight = l;
    p.castsShadows = light.shape.castsShadows;
    light.shape.primitive = static_cast<uint32_t>(scene.primitives.size());
    scene.primitives.push_back(p);
  }
  placeLightShapes(scene);
}

void placeLightShapes(SceneDesc& scene) {
  for (const LightDesc& light : scene.lights) {
    if (light.shape.kind == LightShapeKind::None) continue;
    PrimitiveDesc& p = scene.primitives[light.shape.primitive];
    place(light, p);
    scene.materials[p.material].emission = light.intensity;  // the shape shows the light's intensity
  }
}

}  // namespace vkm
