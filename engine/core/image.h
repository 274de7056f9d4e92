#pragma once
// The image every stage passes on: what a render reads back, what files are read into and
// written from.
#include <cstdint>
#include <string>
#include <vector>

namespace vkm {

// What camera rays met, per pixel (RenderSettings::aovs): means over the pixel's samples that hit
// something (0 where none did), and the share that did.
struct AovImage {
  std::vector<float> position;  // 3 a pixel: world space
  std::vector<float> normal;    // 3: unit, world space, facing the camera
  std::vector<float> depth;     // 1: distance from the camera along the ray
  std::vector<float> albedo;    // 3: the material's base colour C where the ray hit (textures applied)
  std::vector<uint32_t> id;     // 1: 1 + the index of the scene object (/objects/N) the pixel's first
                                // hitting sample met; lights' shapes follow the objects; 0: nothing
  std::vector<float> alpha;     // 1: the share of samples that hit something (coverage)
  bool empty() const { return alpha.empty(); }
};

// Linear RGB, row-major from the top-left, 3 floats a pixel.
struct RenderedImage {
  uint32_t width = 0, height = 0;
  std::vector<float> rgb;
  std::vector<float> sdfSteps;  // RenderSettings::sdfStats: sphere-tracing steps per pixel and sample
  AovImage aovs;                // RenderSettings::aovs
  std::vector<std::string> idNames;  // with aovs: the JSON pointer of each id (idNames[id - 1])
};

// The w x h region of `image` from (x0, y0), every plane of it (colour, steps, AOVs). The region must
// lie inside the image.
RenderedImage cropImage(const RenderedImage& image, uint32_t x0, uint32_t y0, uint32_t w, uint32_t h);

}  // namespace vkm
