#pragma once
// A persistent key -> bytes store in a folder, for compiled artefacts (SPIR-V, the Vulkan pipeline
// cache). Safe under concurrent processes: entries are written to a private temporary file and
// renamed into place, so a reader sees a whole entry or none. An entry is trusted only when its
// magic, its sizes, its full key and the checksum of its payload all match; anything else (a
// truncated, corrupt or foreign file) is ignored, counted and rebuilt by the caller.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/large_array.h"

namespace vkm {

struct DiskCacheCounters {
  uint64_t hits = 0, misses = 0, rejected = 0, stores = 0;
};

class DiskCache {
 public:
  DiskCache() = default;                             // disabled: loads miss, stores do nothing
  explicit DiskCache(std::filesystem::path folder);  // created on the first store

  bool enabled() const { return !folder_.empty(); }
  const std::filesystem::path& folder() const { return folder_; }

  // The payload stored under (kind, key), or nothing when absent or not trustworthy. A
  // LargeArray: read straight into unzeroed memory (a BVH entry is tens of MB).
  std::optional<LargeArray<std::byte>> load(std::string_view kind, std::string_view key) const;
  // Best effort: a cache that cannot be written is not an error (the render goes on).
  void store(std::string_view kind, std::string_view key, std::span<const std::byte> payload) const;
  // Where (kind, key) lives (tests corrupt it on purpose).
  std::filesystem::path entryPath(std::string_view kind, std::string_view key) const;

  DiskCacheCounters counters() const;

 private:
  std::filesystem::path folder_;
};

// The process's cache, used by the shader compiler and the Vulkan context. Disabled until
// configured: the library never writes outside what its caller chose (the CLI configures it).
DiskCache& processCache();
void configureProcessCache(const std::filesystem::path& folder);  // empty: disabled

// The default folder: $VKMARCH_CACHE_DIR, else $XDG_CACHE_HOME/vkmarch, else $HOME/.cache/vkmarch
// (empty when none of them is set).
std::filesystem::path defaultCacheFolder();

// 64-bit fingerprint of bytes (xxHash's XXH3), as 16 hex digits.
std::string fingerprintHex(std::string_view bytes);

}  // namespace vkm
