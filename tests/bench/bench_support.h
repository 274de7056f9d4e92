#pragma once
// Helpers the hand-run benchmarks share: medians, float4 packing for their minimal shaders, and a
// dispatch timed by GPU timestamps.
#include <algorithm>
#include <vector>

#include <glm/glm.hpp>

#include "vulkan/compute_program.h"
#include "vulkan/context.h"
#include "vulkan/resources.h"

namespace vkm::bench {

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// The fastest of a set of timings (0 for none): on a shared machine, the least disturbed run.
inline double minimum(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end());
}

inline void set4(float* out, glm::dvec3 v, double w = 0) {
  out[0] = float(v.x), out[1] = float(v.y), out[2] = float(v.z), out[3] = float(w);
}

// One dispatch of `program` over a width x height image in 8x8 groups, then a barrier for the
// host; returns its GPU milliseconds.
inline double timedDispatch(const Context& ctx, const ComputeProgram& program, TimestampPool& timestamps,
                            uint32_t width, uint32_t height) {
  ctx.submitAndWait([&](VkCommandBuffer cmd) {
    vkCmdResetQueryPool(cmd, timestamps.handle(), 0, 2);
    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, timestamps.handle(), 0);
    program.bind(cmd);
    vkCmdDispatch(cmd, (width + 7) / 8, (height + 7) / 8, 1);
    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, timestamps.handle(), 1);
    VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    barrier.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &barrier, 0,
                         nullptr, 0, nullptr);
  });
  return timestamps.elapsedNs(0, 1) * 1e-6;
}

}  // namespace vkm::bench
