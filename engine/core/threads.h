#pragma once
// How many threads vkmarch uses: `--threads N` for the whole process, else LP_NUM_THREADS, else
// the machine's cores. The count also goes to lavapipe (LP_NUM_THREADS, which it reads when its
// device is created), so on a CPU device one flag bounds the renderer's threads and the host's
// (BVH builds, readback, image writers). A GPU is not affected.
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

}  // namespace vkm
