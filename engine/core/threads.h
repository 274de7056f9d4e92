#pragma once
// How many threads vkmarch uses: `--threads N` for the whole process, else LP_NUM_THREADS, else
// the machine's cores. The count also goes to lavapipe (LP_NUM_THREADS, which it reads when its
// device is created), so on a CPU device one flag bounds the renderer's threads and the host's
// (BVH builds, readback, image writers). A GPU is not affected.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cstddef>
#include <cstdint>
#include <functional>

namespace vkm {

// Sets the count for this process; call it before any Vulkan context exists. 0: the default.
void setThreadCount(uint32_t n);
// The count in effect (at least 1).
uint32_t threadCount();

// Runs `work` in the process's TBB arena of threadCount() threads (no more than the machine runs
// at once), so every parallel loop of the host (BVH builds, mesh packing, frame conversion) keeps
// to --threads. Made on first use: set the count before.
void inHostThreads(const std::function<void()>& work);

// Runs body(i) for i in [0, n) in parallel chunks of at least `grain`, in the host's threads.
template <typename Body>
void parallelFor(size_t n, Body&& body, size_t grain = 16384) {
  inHostThreads([&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n, grain), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t i = r.begin(); i < r.end(); ++i) body(i);
    });
  });
}

}  // namespace vkm
