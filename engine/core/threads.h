#pragma once
// How many threads vkmarch uses: `--threads N` for the whole process, else LP_NUM_THREADS, else
// the machine's cores. The count also goes to lavapipe (LP_NUM_THREADS, which it reads when its
// device is created), so on a CPU device one flag bounds the renderer's threads and the host's
// (BVH builds, readback, image writers). A GPU is not affected.
#include <cstdint>

namespace vkm {

// Sets the count for this process; call it before any Vulkan context exists. 0: the default.
void setThreadCount(uint32_t n);
// The count in effect (at least 1).
uint32_t threadCount();

}  // namespace vkm
