#include "mesh/mesh_generator.h"

#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>

namespace vkm {

TriangleMesh icosphere(uint32_t subdivisions, double radius) {
  const float t = (1.0f + std::sqrt(5.0f)) * 0.5f;
  std::vector<glm::vec3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                              {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (glm::vec3& p : v) p = glm::normalize(p);
  std::vector<glm::uvec3> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                               {11, 10, 2}, {10, 7, 6}, {7, 1, 8},   {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                               {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (uint32_t s = 0; s < subdivisions; ++s) {
    std::unordered_map<uint64_t, uint32_t> midpoints;
    auto midpoint = [&](uint32_t a, uint32_t b) {
      uint64_t key = (uint64_t(std::min(a, b)) << 32) | std::max(a, b);
      auto [it, inserted] = midpoints.try_emplace(key, static_cast<uint32_t>(v.size()));
      if (inserted) v.push_back(glm::normalize(v[a] + v[b]));
      return it->second;
    };
    std::vector<glm::uvec3> next;
    next.reserve(f.size() * 4);
    for (const glm::uvec3& tri : f) {
      uint32_t ab = midpoint(tri.x, tri.y), bc = midpoint(tri.y, tri.z), ca = midpoint(tri.z, tri.x);
      next.insert(next.end(), {{tri.x, ab, ca}, {tri.y, bc, ab}, {tri.z, ca, bc}, {ab, bc, ca}});
    }
    f = std::move(next);
  }
  TriangleMesh mesh;
  mesh.source = "icosphere(" + std::to_string(subdivisions) + ")";
  for (const glm::vec3& n : v) {
    mesh.positions.push_back(n * float(radius));
    mesh.normals.push_back(n);
    mesh.uvs.emplace_back(0.5f + std::atan2(n.z, n.x) / (2 * glm::pi<float>()), std::acos(std::clamp(n.y, -1.0f, 1.0f)) / glm::pi<float>());
  }
  mesh.triangles = std::move(f);
  mesh.triangleMaterial.assign(mesh.triangles.size(), 0);
  mesh.materials.emplace_back();
  return mesh;
}

TriangleMesh torusKnot(uint64_t triangles, uint32_t p, uint32_t q, double radius, double tube) {
  uint32_t radial = static_cast<uint32_t>(std::clamp(std::round(std::sqrt(double(triangles) / 32.0)), 3.0, 4096.0));
  uint32_t tubular = static_cast<uint32_t>(std::max<uint64_t>(3, (triangles + 2 * radial - 1) / (2 * radial)));
  auto curve = [&](double u) {
    double cu = std::cos(u), su = std::sin(u), quOverP = double(q) / double(p) * u, cs = std::cos(quOverP);
    return glm::dvec3(radius * (2 + cs) * 0.5 * cu, radius * (2 + cs) * 0.5 * su, radius * std::sin(quOverP) * 0.5);
  };
  TriangleMesh mesh;
  mesh.source = "torus_knot(" + std::to_string(2ull * tubular * radial) + " triangles, p " + std::to_string(p) +
                ", q " + std::to_string(q) + ")";
  mesh.positions.reserve(size_t(tubular) * radial);
  mesh.normals.reserve(size_t(tubular) * radial);
  mesh.uvs.reserve(size_t(tubular) * radial);
  for (uint32_t i = 0; i < tubular; ++i) {
    double u = double(i) / tubular * p * 2 * glm::pi<double>();
    glm::dvec3 c = curve(u), next = curve(u + 0.01);
    glm::dvec3 tangent = next - c, sum = next + c;
    glm::dvec3 binormal = glm::normalize(glm::cross(tangent, sum)), normal = glm::normalize(glm::cross(binormal, tangent));
    for (uint32_t j = 0; j < radial; ++j) {
      double v = double(j) / radial * 2 * glm::pi<double>();
      glm::dvec3 n = -std::cos(v) * normal + std::sin(v) * binormal;
      mesh.positions.emplace_back(c + tube * radius * n);
      mesh.normals.emplace_back(n);
      mesh.uvs.emplace_back(float(i) / float(tubular), float(j) / float(radial));
    }
  }
  mesh.triangles.reserve(2 * size_t(tubular) * radial);
  for (uint32_t i = 0; i < tubular; ++i)
    for (uint32_t j = 0; j < radial; ++j) {
      uint32_t i1 = (i + 1) % tubular, j1 = (j + 1) % radial;
      uint32_t a = i * radial + j, b = i1 * radial + j, c = i1 * radial + j1, d = i * radial + j1;
      mesh.triangles.emplace_back(a, b, d);
      mesh.triangles.emplace_back(b, c, d);
    }
  mesh.triangleMaterial.assign(mesh.triangles.size(), 0);
  mesh.materials.emplace_back();
  return mesh;
}

}  // namespace vkm
