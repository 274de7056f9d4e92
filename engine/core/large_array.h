#pragma once
// Memory for big arrays that are written whole before they are read (BVH references, nodes,
// wide nodes): past 4 MB it is 2 MB aligned and advised onto transparent huge pages, and a
// resize leaves the new elements unconstructed. A page fault costs about 3 us on the 2-core
// machines vkmarch is measured on, so a fresh 16 MB array of 4 KB pages took 12 ms to fault in,
// against 2-3 ms on huge pages. Where the system offers no huge pages, the advice does nothing.
#include <cstddef>
#include <memory>
#include <type_traits>
#include <utility>
#include <vector>

namespace vkm {

// From this size on, allocateLargeArray's memory is 2 MB aligned and advised onto huge pages;
// below it, it is malloc's.
inline constexpr size_t kLargeArrayMinBytes = size_t(4) << 20;

void* allocateLargeArray(size_t bytes);
void freeLargeArray(void* p) noexcept;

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
  void deallocate(T* p, size_t) noexcept { freeLargeArray(p); }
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
