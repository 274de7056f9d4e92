#include "core/large_array.h"

#include <sys/mman.h>

#include <cstdlib>
#include <new>

namespace vkm {

void* allocateLargeArray(size_t bytes) {
  constexpr size_t kHugePage = size_t(2) << 20;
  if (bytes < kLargeArrayMinBytes) {
    void* p = std::malloc(bytes ? bytes : 1);
    if (!p) throw std::bad_alloc();
    return p;
  }
  size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* p = std::aligned_alloc(kHugePage, rounded);
  if (!p) throw std::bad_alloc();
  madvise(p, rounded, MADV_HUGEPAGE);  // advice: where it is refused, ordinary pages
  return p;
}

void freeLargeArray(void* p) noexcept { std::free(p); }

}  // namespace vkm
