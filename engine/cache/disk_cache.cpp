#include "cache/disk_cache.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <xxhash.h>

#include <atomic>
#include <cctype>
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <thread>
#include <utility>

namespace vkm {
namespace {

// Entry layout: magic, key size, payload size, payload fingerprint (u64 each), key, zeros up to
// the next multiple of kPayloadAlignment, payload.
constexpr char kMagic[8] = {'V', 'K', 'M', 'C', 'A', 'C', 'H', '3'};  // 3: aligned payloads
constexpr size_t kHeaderBytes = 8 + 3 * sizeof(uint64_t);
constexpr size_t kPayloadAlignment = 64;

size_t payloadOffset(uint64_t keyBytes) {
  return (kHeaderBytes + keyBytes + kPayloadAlignment - 1) / kPayloadAlignment * kPayloadAlignment;
}

std::atomic<uint64_t> gHits{0}, gMisses{0}, gRejected{0}, gStores{0};
std::atomic<uint64_t> gTemporaries{0};

uint64_t fingerprint(const void* data, size_t bytes) {
  return XXH3_64bits(data, bytes);
}

// Kinds name sub-folders; keep them to letters, digits and '-'.
std::string safeKind(std::string_view kind) {
  std::string s;
  for (char c : kind) s += (std::isalnum(static_cast<unsigned char>(c)) || c == '-') ? c : '-';
  return s.empty() ? "entries" : s;
}

}  // namespace

std::string fingerprintHex(std::string_view bytes) {
  char text[17];
  std::snprintf(text, sizeof text, "%016" PRIx64, fingerprint(bytes.data(), bytes.size()));
  return text;
}

DiskCache::DiskCache(std::filesystem::path folder) : folder_(std::move(folder)) {}

std::filesystem::path DiskCache::entryPath(std::string_view kind, std::string_view key) const {
  return folder_ / safeKind(kind) / (fingerprintHex(key) + ".bin");
}

CacheEntry::CacheEntry(void* mapping, size_t mappingBytes, size_t payloadOffset, size_t payloadBytes)
    : mapping_(mapping),
      mappingBytes_(mappingBytes),
      data_(static_cast<const std::byte*>(mapping) + payloadOffset),
      size_(payloadBytes) {}

CacheEntry::CacheEntry(CacheEntry&& o) noexcept
    : mapping_(std::exchange(o.mapping_, nullptr)),
      mappingBytes_(std::exchange(o.mappingBytes_, 0)),
      data_(std::exchange(o.data_, nullptr)),
      size_(std::exchange(o.size_, 0)) {}

CacheEntry& CacheEntry::operator=(CacheEntry&& o) noexcept {
  if (this != &o) {
    if (mapping_) munmap(mapping_, mappingBytes_);
    mapping_ = std::exchange(o.mapping_, nullptr);
    mappingBytes_ = std::exchange(o.mappingBytes_, 0);
    data_ = std::exchange(o.data_, nullptr);
    size_ = std::exchange(o.size_, 0);
  }
  return *this;
}

CacheEntry::~CacheEntry() {
  if (mapping_) munmap(mapping_, mappingBytes_);
}

std::optional<CacheEntry> DiskCache::load(std::string_view kind, std::string_view key) const {
  if (!enabled()) return std::nullopt;
  // O_NONBLOCK: something other than a file under the entry's name (a FIFO) is refused, not waited on.
  const int fd = open(entryPath(kind, key).c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    ++gMisses;
    return std::nullopt;
  }
  struct stat st {};
  const bool sized = fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size >= off_t(kHeaderBytes);
  // MAP_POPULATE: the pages are mapped in one call, not faulted in one by one.
  void* map = sized ? mmap(nullptr, size_t(st.st_size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0) : MAP_FAILED;
  close(fd);  // the mapping keeps the file
  if (map == MAP_FAILED) {
    ++gRejected;
    return std::nullopt;
  }
  const auto* file = static_cast<const std::byte*>(map);
  const uint64_t fileBytes = uint64_t(st.st_size);
  uint64_t keyBytes, payloadBytes, payloadPrint;
  std::memcpy(&keyBytes, file + 8, 8);
  std::memcpy(&payloadBytes, file + 16, 8);
  std::memcpy(&payloadPrint, file + 24, 8);
  // The whole key, not only its fingerprint: a colliding or foreign entry is never taken.
  const bool ours = std::memcmp(file, kMagic, 8) == 0 && keyBytes == key.size() && payloadBytes <= fileBytes &&
                    fileBytes == payloadOffset(keyBytes) + payloadBytes &&
                    (keyBytes == 0 || std::memcmp(file + kHeaderBytes, key.data(), keyBytes) == 0) &&
                    fingerprint(file + payloadOffset(keyBytes), payloadBytes) == payloadPrint;
  if (!ours) {
    munmap(map, fileBytes);
    ++gRejected;
    return std::nullopt;
  }
  ++gHits;
  return CacheEntry(map, fileBytes, payloadOffset(keyBytes), payloadBytes);
}

void DiskCache::store(std::string_view kind, std::string_view key, std::span<const std::byte> payload) const {
  if (!enabled()) return;
  std::filesystem::path path = entryPath(kind, key);
  std::error_code ec;
  std::filesystem::create_directories(path.parent_path(), ec);
  if (ec) return;
  // A name of its own per process and write, so concurrent writers never share a temporary.
  std::filesystem::path temp = path;
  temp += ".tmp-" + std::to_string(getpid()) + "-" + std::to_string(gTemporaries++);
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    uint64_t sizes[3] = {key.size(), payload.size(), fingerprint(payload.data(), payload.size())};
    out.write(kMagic, 8);
    out.write(reinterpret_cast<const char*>(sizes), sizeof sizes);
    out.write(key.data(), static_cast<std::streamsize>(key.size()));
    const char zeros[kPayloadAlignment] = {};
    out.write(zeros, static_cast<std::streamsize>(payloadOffset(key.size()) - kHeaderBytes - key.size()));
    out.write(reinterpret_cast<const char*>(payload.data()), static_cast<std::streamsize>(payload.size()));
    out.flush();
    if (!out) {
      std::filesystem::remove(temp, ec);
      return;
    }
  }
  std::filesystem::rename(temp, path, ec);  // atomic: readers see the old entry or the new one
  if (ec) std::filesystem::remove(temp, ec);
  else ++gStores;
}

DiskCacheCounters DiskCache::counters() const { return {gHits.load(), gMisses.load(), gRejected.load(), gStores.load()}; }

DiskCache& processCache() {
  static DiskCache cache;
  return cache;
}

void configureProcessCache(const std::filesystem::path& folder) { processCache() = DiskCache(folder); }

std::filesystem::path defaultCacheFolder() {
  auto env = [](const char* name) -> std::string {
    const char* v = std::getenv(name);
    return v && *v ? v : "";
  };
  if (std::string d = env("VKMARCH_CACHE_DIR"); !d.empty()) return d;
  if (std::string d = env("XDG_CACHE_HOME"); !d.empty()) return std::filesystem::path(d) / "vkmarch";
  if (std::string d = env("HOME"); !d.empty()) return std::filesystem::path(d) / ".cache" / "vkmarch";
  return {};
}

}  // namespace vkm
