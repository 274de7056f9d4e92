#include "cache/disk_cache.h"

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

namespace vkm {
namespace {

// Entry layout: magic, key size, payload size, payload fingerprint (u64 each), key, payload.
constexpr char kMagic[8] = {'V', 'K', 'M', 'C', 'A', 'C', 'H', '2'};  // 2: XXH3 fingerprints
constexpr size_t kHeaderBytes = 8 + 3 * sizeof(uint64_t);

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

std::optional<LargeArray<std::byte>> DiskCache::load(std::string_view kind, std::string_view key) const {
  if (!enabled()) return std::nullopt;
  std::ifstream in(entryPath(kind, key), std::ios::binary | std::ios::ate);
  if (!in) {
    ++gMisses;
    return std::nullopt;
  }
  auto reject = [] {
    ++gRejected;
    return std::nullopt;
  };
  // Read in three blocks, the payload straight into its vector: entries run to tens of MB (BVHs).
  const auto fileBytes = static_cast<uint64_t>(in.tellg());
  char header[kHeaderBytes];
  in.seekg(0);
  if (fileBytes < kHeaderBytes || !in.read(header, kHeaderBytes) || std::memcmp(header, kMagic, 8) != 0) return reject();
  uint64_t keyBytes, payloadBytes, payloadPrint;
  std::memcpy(&keyBytes, header + 8, 8);
  std::memcpy(&payloadBytes, header + 16, 8);
  std::memcpy(&payloadPrint, header + 24, 8);
  if (keyBytes != key.size() || payloadBytes > fileBytes || fileBytes != kHeaderBytes + keyBytes + payloadBytes)
    return reject();
  // The whole key, not only its fingerprint: a colliding or foreign entry is never taken.
  std::string storedKey(keyBytes, '\0');
  if (!in.read(storedKey.data(), static_cast<std::streamsize>(keyBytes)) || storedKey != key) return reject();
  LargeArray<std::byte> out(payloadBytes);
  if (!in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(payloadBytes)) ||
      fingerprint(out.data(), payloadBytes) != payloadPrint)
    return reject();
  ++gHits;
  return out;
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
