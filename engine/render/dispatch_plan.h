#pragma once
// How a frame is cut into dispatches: tiles of the image, times sample passes. A pass holds all
// samples unless the driver caps loop iterations per invocation (Mesa < 23 llvmpipe).
#include <cstdint>
#include <string>
#include <vector>

namespace vkm {

struct DispatchRegion {
  uint32_t x, y, width, height;
  uint32_t sampleBegin, sampleEnd;
  bool firstPass;
};

struct DispatchPlan {
  std::vector<DispatchRegion> dispatches;
  uint32_t samplesPerPass = 0;
  uint32_t passes = 0;
};

struct PlanInput {
  uint32_t width, height, samplesPerPixel, tileSize;
  uint64_t loopIterationsPerSample;   // upper bound of loop back-edges a sample costs
  uint64_t loopIterationBudget;       // 0: unlimited
  uint32_t maxSamplesPerPass = 0;     // 0: unlimited; 1: a dispatch a sample (VKM_ONE_SAMPLE_PASS)
};

DispatchPlan planDispatches(const PlanInput& in);

// The workgroup grid of one tile of 8 x 8 pixel blocks (DispatchParams blocksX, blockCount,
// rows): workgroup (x, y) of a columns x rows grid shades block x * rows + y. CPU drivers split a
// dispatch into one contiguous range of workgroups per thread (lavapipe: equal ranges, no
// stealing), so with rows a multiple of `threads` each thread shades every threads-th block of
// the whole tile rather than one band of it, and the threads finish together.
struct BlockGrid {
  uint32_t blocksX = 0, blockCount = 0, columns = 0, rows = 0;
};
BlockGrid blockGrid(uint32_t width, uint32_t height, uint32_t threads, uint32_t maxColumns = 65535);

// The threads of a CPU Vulkan driver: --threads, else LP_NUM_THREADS (lavapipe reads it), else the cores.
uint32_t cpuDriverThreads();

// The loop cap of this driver (65,535 total back-edges per invocation on Mesa < 23 llvmpipe), or 0.
uint64_t driverLoopIterationCap(uint32_t driverId, const std::string& driverInfo);

}  // namespace vkm
