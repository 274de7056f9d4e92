#pragma once
// Memory for big arrays that are written whole before they are read (BVH references, nodes,
// wide nodes, a CPU device's big buffers): past 4 MB it is 2 MB aligned (any alignment a driver's
// host-memory import asks) and a resize leaves the new elements unconstructed, so no page is
// touched before it is written.
//
// The pages are the system's default. On the 2-core VMs vkmarch is measured on, fresh memory
// costs 0.52-0.60 ms a MB to fault in on 4 KB pages; on huge pages (MADV_HUGEPAGE, asked for until
// 2026-12-25) 0.04 ms a MB when the last process freed its memory less than ~2 s before, and
// 1.2-2.4 ms a MB after that (the guest hands free 8 MB blocks back to the host,
// page_reporting_order=11, and huge pages come from those), which is the usual case for a render
// started by hand or by a job queue. Nor did frames gain from them where the device reads a mesh's
// 97 MB at random: bench_mesh.json at 960x540, fastest of 10 frames, 125.5-127.3 ms on huge pages
// against 126.0-130.1 on 4 KB ones (alternating runs).
//
// Freed blocks are kept for the next array of the same rounded size, up to kLargeArrayPoolBytes
// in all: a process that builds, uploads or renders again (a benchmark's runs, a batch's frames,
// a sweep's renders) writes into pages it has faulted in already instead of fresh ones.
#include <cstddef>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

namespace vkm {

// From this size on, allocateLargeArray's memory is 2 MB aligned; below it, it is malloc's.
inline constexpr size_t kLargeArrayMinBytes = size_t(4) << 20;

// What the pool of freed blocks may hold.
inline constexpr size_t kLargeArrayPoolBytes = size_t(512) << 20;

void* allocateLargeArray(size_t bytes);
// `bytes` as allocated.
void freeLargeArray(void* p, size_t bytes) noexcept;
// The bytes the pool holds now (tests).
size_t largeArrayPoolBytes();

// For element types whose objects the storage holds implicitly (trivially copyable, trivially
// destructible): a resize leaves them as the memory had them, and every element is written
// before it is read.
template <typename T>
struct LargeArrayAllocator {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);
  using value_type = T;
  LargeArrayAllocator() = default;
  template <typename U>
  LargeArrayAllocator(const LargeArrayAllocator<U>&) noexcept {}
  T* allocate(size_t n) { return static_cast<T*>(allocateLargeArray(n * sizeof(T))); }
  void deallocate(T* p, size_t n) noexcept { freeLargeArray(p, n * sizeof(T)); }
  // No arguments: left unconstructed (the storage holds the object implicitly); else in place.
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    if constexpr (sizeof...(Args) > 0) ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <typename U>
  bool operator==(const LargeArrayAllocator<U>&) const noexcept { return true; }
};

template <typename T>
using LargeArray = std::vector<T, LargeArrayAllocator<T>>;

}  // namespace vkm
