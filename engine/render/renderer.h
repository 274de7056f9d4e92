#pragma once
// Renders a scene on a Context: specialises and compiles the shader for the scene's features,
// uploads the scene, then renders frames tile by tile and reads them back.
#include <memory>
#include <span>
#include <vector>

#include "render/render_types.h"
#include "scene/scene_desc.h"

namespace vkm {

class Context;
struct DeviceInfo;

// What --mesh-backend auto picks on a device: ray queries on GPUs that have them, the project's
// BVH on CPU devices (on lavapipe the BVH, in packets, measured 9x faster than its ray queries).
bool autoPrefersRayQuery(const DeviceInfo& device);

// The seed of adaptive antialiasing's refinement pass for a scene seed: never the first pass's.
uint32_t refinementSeed(uint32_t seed);

class Renderer {
 public:
  Renderer(const Context& ctx, const SceneDesc& scene, const RenderSettings& settings);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  RenderedImage render(FrameStats* stats = nullptr);
  // Hands a frame's pixel memory back for the next frame to reuse: a loop of frames of one size
  // then neither allocates, faults in nor clears 25 MB a 1080p frame (15 ms on lavapipe's
  // host), only converts into memory already there.
  void recycle(RenderedImage&& image);

  // Progressive rendering: adds samples [begin, end) of the frame's samples to those already
  // accumulated (begin = 0 starts afresh) and returns the mean of samples [0, end). After the last
  // samples the image equals render()'s: the same stratified samples in the same places.
  RenderedImage renderSamples(uint32_t begin, uint32_t end, FrameStats* stats = nullptr);

  // Takes a new version of the scene for the next frames when it has the same shape (features,
  // counts, size, samples, textures): only changed buffers are uploaded, the pipeline is kept.
  // Returns false, changing nothing, when it needs a new Renderer.
  bool update(const SceneDesc& scene);

  // Multi-view renderers (RenderSettings::views > 1): one frame of up to `views` cameras, returned
  // as one image each. Views share the scene, size and samples.
  std::vector<RenderedImage> renderViews(std::span<const CameraDesc> cameras, FrameStats* stats = nullptr);
  size_t lastUploadBytes() const;

  const SetupStats& setupStats() const;
  uint32_t width() const;
  uint32_t height() const;
  uint32_t samplesPerPixel() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vkm
