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
};

DispatchPlan planDispatches(const PlanInput& in);

// The loop cap of this driver (65,535 total back-edges per invocation on Mesa < 23 llvmpipe), or 0.
uint64_t driverLoopIterationCap(uint32_t driverId, const std::string& driverInfo);

}  // namespace vkm
