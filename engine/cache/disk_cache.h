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

namespace vkm {

struct DiskCacheCounters {
  uint64_t hits = 0, misses = 0, rejected = 0, stores = 0;
};

// A loaded entry's payload, mapped read-only from its file: the page cache's pages, so nothing is
// copied nor faulted in fresh (a 1M-triangle BVH entry is 37 MB; reading it into fresh memory
// cost 0.6 ms a MB of page faults on the 2-core VMs). Its bytes start 64-byte aligned, so a
// payload of structs is read in place. The mapping stays valid while the entry lives: entries
// are only ever replaced by renaming a new file over them, which leaves a mapped file as it was
// (a file truncated in place by something else would fault the reader).
class CacheEntry {
 public:
  CacheEntry() = default;
  CacheEntry(void* mapping, size_t mappingBytes, size_t payloadOffset, size_t payloadBytes);
  CacheEntry(CacheEntry&& o) noexcept;
  CacheEntry& operator=(CacheEntry&& o) noexcept;
  CacheEntry(const CacheEntry&) = delete;
  CacheEntry& operator=(const CacheEntry&) = delete;
  ~CacheEntry();

  const std::byte* data() const { return data_; }
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const std::byte* begin() const { return data_; }
  const std::byte* end() const { return data_ + size_; }
  operator std::span<const std::byte>() const { return {data_, size_}; }

 private:
  void* mapping_ = nullptr;
  size_t mappingBytes_ = 0;
  const std::byte* data_ = nullptr;
  size_t size_ = 0;
};

class DiskCache {
 public:
  DiskCache() = default;                             // disabled: loads miss, stores do nothing
  explicit DiskCache(std::filesystem::path folder);  // created on the first store

  bool enabled() const { return !folder_.empty(); }
  const std::filesystem::path& folder() const { return folder_; }

  // The payload stored under (kind, key), or nothing when absent or not trustworthy.
  std::optional<CacheEntry> load(std::string_view kind, std::string_view key) const;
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
