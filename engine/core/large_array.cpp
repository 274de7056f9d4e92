#include "core/large_array.h"

#include <cstdlib>
#include <map>
#include <mutex>
#include <new>

namespace vkm {
namespace {

constexpr size_t kAlignment = size_t(2) << 20;

size_t rounded(size_t bytes) { return (bytes + kAlignment - 1) / kAlignment * kAlignment; }

// Freed blocks by size. Never destroyed (arrays in static objects may be freed after it would
// be); what it holds at exit is the process's to give back.
struct Pool {
  std::mutex mutex;
  std::multimap<size_t, void*> blocks;
  size_t bytes = 0;
};

Pool& pool() {
  static Pool* p = new Pool;
  return *p;
}

}  // namespace

void* allocateLargeArray(size_t bytes) {
  if (bytes < kLargeArrayMinBytes) {
    void* p = std::malloc(bytes ? bytes : 1);
    if (!p) throw std::bad_alloc();
    return p;
  }
  const size_t size = rounded(bytes);
  {
    Pool& kept = pool();
    std::lock_guard lock(kept.mutex);
    if (auto it = kept.blocks.find(size); it != kept.blocks.end()) {
      void* p = it->second;
      kept.blocks.erase(it);
      kept.bytes -= size;
      return p;
    }
  }
  void* p = std::aligned_alloc(kAlignment, size);
  if (!p) throw std::bad_alloc();
  return p;
}

void freeLargeArray(void* p, size_t bytes) noexcept {
  if (!p) return;
  if (bytes >= kLargeArrayMinBytes) {
    const size_t size = rounded(bytes);
    Pool& kept = pool();
    std::lock_guard lock(kept.mutex);
    if (kept.bytes + size <= kLargeArrayPoolBytes) {
      try {
        kept.blocks.emplace(size, p);
        kept.bytes += size;
        return;
      } catch (...) {  // no room for the entry: give the block back
      }
    }
  }
  std::free(p);
}

size_t largeArrayPoolBytes() {
  Pool& kept = pool();
  std::lock_guard lock(kept.mutex);
  return kept.bytes;
}

}  // namespace vkm
