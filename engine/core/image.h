#pragma once
// The image every stage passes on: what a render reads back, what files are read into and
// written from.
#include <cstdint>
#include <vector>

namespace vkm {

// Linear RGB, row-major from the top-left, 3 floats a pixel.
struct RenderedImage {
  uint32_t width = 0, height = 0;
  std::vector<float> rgb;
  std::vector<float> sdfSteps;  // RenderSettings::sdfStats: sphere-tracing steps per pixel and sample
};

}  // namespace vkm
