#include "render/dispatch_plan.h"

#include <vulkan/vulkan.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <thread>

#include "core/error.h"
#include "core/threads.h"

namespace vkm {

BlockGrid blockGrid(uint32_t width, uint32_t height, uint32_t threads, uint32_t maxColumns) {
  BlockGrid g;
  g.blocksX = (width + 7) / 8;
  g.blockCount = g.blocksX * ((height + 7) / 8);
  uint32_t t = std::max(threads, 1u);
  g.rows = std::min(t, std::max(g.blockCount, 1u));
  // A tile too large for the grid's x limit takes more rows, still a multiple of the threads.
  if ((g.blockCount + g.rows - 1) / g.rows > maxColumns)
    g.rows = ((g.blockCount + maxColumns - 1) / maxColumns + t - 1) / t * t;
  g.columns = (g.blockCount + g.rows - 1) / g.rows;
  return g;
}

uint32_t cpuDriverThreads() { return threadCount(); }

uint64_t driverLoopIterationCap(uint32_t driverId, const std::string& driverInfo) {
  if (driverId != VK_DRIVER_ID_MESA_LLVMPIPE) return 0;
  int major = 0, minor = 0;
  if (std::sscanf(driverInfo.c_str(), "Mesa %d.%d", &major, &minor) < 1) return 0;
  return major < 23 ? 65535 : 0;
}

DispatchPlan planDispatches(const PlanInput& in) {
  DispatchPlan plan;
  uint64_t samplesPerPass = in.samplesPerPixel;
  if (in.loopIterationBudget) {
    // Leave headroom for the loops outside the sample loop.
    uint64_t budget = in.loopIterationBudget - in.loopIterationBudget / 8;
    if (in.loopIterationsPerSample > budget)
      fail(ErrorKind::Device, "one sample of this scene needs about " + std::to_string(in.loopIterationsPerSample) +
                                  " shader loop iterations, more than this driver's limit of " +
                                  std::to_string(in.loopIterationBudget) +
                                  " per invocation (Mesa < 23 llvmpipe); install Mesa 25 from bookworm-backports "
                                  "(cmake/setup.sh does)");
    samplesPerPass = std::min<uint64_t>(samplesPerPass, budget / std::max<uint64_t>(1, in.loopIterationsPerSample));
  }
  if (in.maxSamplesPerPass) samplesPerPass = std::min<uint64_t>(samplesPerPass, in.maxSamplesPerPass);
  plan.samplesPerPass = static_cast<uint32_t>(std::max<uint64_t>(1, samplesPerPass));
  plan.passes = (in.samplesPerPixel + plan.samplesPerPass - 1) / plan.samplesPerPass;
  // Within a pass the tiles go in a scattered order (a stride near 0.618 n, coprime to n), so any
  // run of consecutive dispatches samples the whole image: a submission's cost predicts the next
  // one's, and the progress bar's ETA does not run fast over the sky and slow over the scene.
  const uint32_t tilesX = (in.width + in.tileSize - 1) / in.tileSize, tilesY = (in.height + in.tileSize - 1) / in.tileSize;
  const uint32_t tiles = tilesX * tilesY;
  uint32_t stride = std::max(1u, static_cast<uint32_t>(tiles * 0.6180339887));
  while (std::gcd(stride, tiles) != 1) ++stride;
  for (uint32_t pass = 0; pass < plan.passes; ++pass) {
    uint32_t begin = pass * plan.samplesPerPass;
    uint32_t end = std::min(in.samplesPerPixel, begin + plan.samplesPerPass);
    for (uint32_t i = 0; i < tiles; ++i) {
      uint32_t t = static_cast<uint32_t>((uint64_t(i) * stride) % tiles);
      uint32_t x = (t % tilesX) * in.tileSize, y = (t / tilesX) * in.tileSize;
      plan.dispatches.push_back({x, y, std::min(in.tileSize, in.width - x), std::min(in.tileSize, in.height - y),
                                 begin, end, pass == 0});
    }
  }
  return plan;
}

}  // namespace vkm
