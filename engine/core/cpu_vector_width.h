#pragma once
// lavapipe's SIMD width (LP_NATIVE_VECTOR_WIDTH): llvmpipe compiles every shader for vectors of
// that many bits, 8 float lanes at 256 (its native width on AVX2), 4 at 128. At 128 bits its LLVM
// JIT takes half the time and frames take 0.8-2.1x as long (2-core AVX2 machine, shipped scenes;
// the pixels are the same bit for bit), so a small one-frame cold render is faster narrow and
// anything that renders more is faster native.
//
// Mesa's shader cache does not tell the widths apart: its keys hold the shader, not the width, so
// a native-width process runs the 128-bit code a narrow one left there (and frames stay slow). A
// width set here therefore gets a Mesa cache folder of its own. A GPU is not affected.
#include <cstdint>
#include <filesystem>

namespace vkm {

// The narrow width, the one vkmarch sets (auto or --cpu-vector-width 128).
inline constexpr uint32_t kNarrowVectorBits = 128;
// A one-frame render of up to this many pixel samples (width x height x spp) is JIT-ed narrow when
// its width is auto: the JIT saved (0.1-4.3 s on the shipped scenes) outweighs the slower frame
// up to 7M pixel samples on the worst of them (whitted.json), so about half that.
inline constexpr uint64_t kNarrowJitMaxPixelSamples = 4'000'000;

// Whether lavapipe's native width here is wider than kNarrowVectorBits (an x86 CPU with AVX), so
// narrowing changes anything.
bool narrowerThanNative();

// Whether the machine shows a GPU to Vulkan drivers (/dev/dri/renderD*, /dev/nvidia0, WSL's
// /dev/dxg), so that a device left to auto may be one: then auto keeps the native width, Mesa's
// GPU drivers, which share MESA_SHADER_CACHE_DIR, keep their one cache, and the loader opens every
// driver (vulkan/driver_filter.h).
bool gpuDeviceNodesPresent();

// Sets LP_NATIVE_VECTOR_WIDTH to `bits` for this process (0: leaves the environment as it is)
// and points Mesa's shader cache at a folder of that width: MESA_SHADER_CACHE_DIR/vkmarch-wBITS
// where that is set, else `cacheFolder`/mesa-wBITS (vkmarch's cache folder; nothing when empty).
// Call once, before any Vulkan context exists.
void setCpuVectorWidth(uint32_t bits, const std::filesystem::path& cacheFolder);

// The width set for this process (0: native, lavapipe's own or the environment's).
uint32_t cpuVectorWidth();

}  // namespace vkm
