#pragma once
// A material and its texture as a scene file or a model file (mesh loaders) gives them.
#include <glm/glm.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace vkm {

enum class SpecularModel : uint32_t { Phong, Blinn };
enum class FresnelMode : uint32_t { None, Schlick, Dielectric, Conductor };

enum class TextureKind : uint32_t { None, Checker, Stripes, Noise, Image };
enum class TextureFilter : uint32_t { Nearest, Bilinear, Trilinear };
enum class TextureTarget : uint32_t { Diffuse, Specular, Transparency };

struct TextureDesc {
  TextureKind kind = TextureKind::None;
  TextureTarget target = TextureTarget::Diffuse;
  glm::dvec3 color{0.1};        // where the pattern is 1
  glm::dvec2 scale{1, 1};       // cells per unit of u, v
  glm::dvec2 offset{0, 0};
  // Image textures.
  std::string file;             // resolved against the scene file's folder
  std::string where;            // JSON pointer of the texture, for load errors
  // An image a model file holds (a .glb's textures): its encoded bytes (PNG, JPEG), read from
  // memory; `file` then names it (MODEL#texture N.EXT).
  std::shared_ptr<const std::vector<unsigned char>> embedded;
  TextureFilter filter = TextureFilter::Trilinear;
  bool clamp = false;           // wrap (repeat) by default
};

struct MaterialDesc {
  std::string name;
  glm::dvec3 color{0.8};          // diffuse colour C
  glm::dvec3 specularColor{1.0};  // S
  double ka = 0.1, kd = 0.9, ks = 0.0, shininess = 32;
  SpecularModel specularModel = SpecularModel::Phong;
  FresnelMode fresnel = FresnelMode::None;  // W(theta) = k_s, or k_s * F(theta)
  glm::dvec3 f0{0.04};                      // Schlick
  glm::dvec3 conductorN{1.0}, conductorK{0.0};
  double ior = 1.5;                         // dielectric Fresnel and refraction
  double kr = 0, kt = 0;                    // mirror reflection, transparency
  glm::dvec3 absorption{0.0};               // Beer-Lambert coefficient inside, per unit length
  TextureDesc texture;
  bool cullBackFaces = false;               // mesh triangles seen from behind are not hit
  glm::dvec3 emission{0.0};                 // E: radiance the surface adds where a ray sees it
  glm::dvec3 emissionSide{0.0};             // unit normal of the one side that emits (0: every side)
};

}  // namespace vkm
