// The persistent caches: entries round-trip, anything not whole and ours is rejected and rebuilt,
// concurrent writers never leave a torn entry, a pipeline cache from another driver is refused;
// and knob values that are run-time never change what is compiled or specialised.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include "cache/disk_cache.h"
#include "render/scene_buffers.h"
#include "scene/features.h"
#include "scene/placement.h"
#include "scene/scene_loader.h"
#include "vulkan/pipeline_cache_store.h"

namespace vkm {
namespace {

namespace fs = std::filesystem;

std::vector<std::byte> bytesOf(const std::string& s) {
  std::vector<std::byte> b(s.size());
  std::memcpy(b.data(), s.data(), s.size());
  return b;
}

class DiskCacheTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("vkmarch-cache-" + std::to_string(getpid()) + "-" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path dir;
};

TEST_F(DiskCacheTest, StoredEntriesLoadBack) {
  DiskCache cache(dir);
  EXPECT_FALSE(cache.load("spirv", "key one"));
  cache.store("spirv", "key one", bytesOf("payload one"));
  auto loaded = cache.load("spirv", "key one");
  ASSERT_TRUE(loaded);
  EXPECT_TRUE(std::ranges::equal(*loaded, bytesOf("payload one")));
  EXPECT_FALSE(cache.load("spirv", "key two"));
  EXPECT_FALSE(cache.load("pipelines", "key one"));  // kinds are separate
}

// Payloads start 64-byte aligned whatever the key's length, so structs are read in place.
TEST_F(DiskCacheTest, PayloadsAreReadInPlaceAligned) {
  DiskCache cache(dir);
  for (size_t keyLength : {0, 1, 31, 32, 33, 63, 64, 100}) {
    const std::string key(keyLength, 'k'), payload = "payload of key " + std::to_string(keyLength);
    cache.store("spirv", key, bytesOf(payload));
    auto loaded = cache.load("spirv", key);
    ASSERT_TRUE(loaded) << keyLength;
    EXPECT_EQ(reinterpret_cast<uintptr_t>(loaded->data()) % 64, 0u) << keyLength;
    EXPECT_TRUE(std::ranges::equal(*loaded, bytesOf(payload))) << keyLength;
  }
}

TEST_F(DiskCacheTest, DisabledCacheStoresNothing) {
  DiskCache cache;
  cache.store("spirv", "k", bytesOf("v"));
  EXPECT_FALSE(cache.load("spirv", "k"));
  EXPECT_FALSE(fs::exists(dir));
}

// A flipped payload byte, a truncated file, garbage, and an entry written for another key under
// this key's name (a fingerprint collision, or a file copied from elsewhere): all rejected.
TEST_F(DiskCacheTest, CorruptTruncatedAndForeignEntriesAreRejected) {
  DiskCache cache(dir);
  std::string payload(1000, 'x');
  auto corrupt = [&](const std::function<void(std::string&)>& edit) {
    cache.store("spirv", "key", bytesOf(payload));
    fs::path p = cache.entryPath("spirv", "key");
    std::ifstream in(p, std::ios::binary);
    std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    in.close();
    edit(file);
    std::ofstream(p, std::ios::binary | std::ios::trunc) << file;
    uint64_t rejectedBefore = cache.counters().rejected;
    EXPECT_FALSE(cache.load("spirv", "key"));
    EXPECT_EQ(cache.counters().rejected, rejectedBefore + 1);
  };
  corrupt([](std::string& f) { f[f.size() - 10] ^= 0x40; });
  corrupt([](std::string& f) { f.resize(f.size() / 2); });
  corrupt([](std::string& f) { f = "not a cache entry at all"; });
  // Another key's entry under this key's name.
  DiskCache other(dir / "other");
  other.store("spirv", "another key", bytesOf(payload));
  std::ifstream in(other.entryPath("spirv", "another key"), std::ios::binary);
  std::string foreign((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  corrupt([&](std::string& f) { f = foreign; });
  // Rebuilt: a fresh store is trusted again.
  cache.store("spirv", "key", bytesOf(payload));
  EXPECT_TRUE(cache.load("spirv", "key"));
}

// Something other than a file under an entry's name (a folder, a FIFO that nobody writes) is
// refused at once, not read or waited on.
TEST_F(DiskCacheTest, AnEntryThatIsNoFileIsRefusedWithoutWaiting) {
  DiskCache cache(dir);
  cache.store("spirv", "fifo", bytesOf("x"));
  cache.store("spirv", "folder", bytesOf("x"));
  fs::remove(cache.entryPath("spirv", "fifo"));
  ASSERT_EQ(mkfifo(cache.entryPath("spirv", "fifo").c_str(), 0600), 0);
  fs::remove(cache.entryPath("spirv", "folder"));
  fs::create_directory(cache.entryPath("spirv", "folder"));
  const uint64_t rejectedBefore = cache.counters().rejected;
  EXPECT_FALSE(cache.load("spirv", "fifo"));
  EXPECT_FALSE(cache.load("spirv", "folder"));
  EXPECT_EQ(cache.counters().rejected, rejectedBefore + 2);
}

// Processes storing different payloads under one key while others read: every read is one of
// the payloads written, whole, or nothing; never a torn or mixed entry.
TEST_F(DiskCacheTest, ConcurrentWritersNeverTearAnEntry) {
  const int writers = 4, rounds = 200;
  std::vector<pid_t> children;
  for (int w = 0; w < writers; ++w) {
    pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      DiskCache cache(dir);
      for (int r = 0; r < rounds; ++r) cache.store("spirv", "shared", bytesOf(std::string(4096 + w * 512, char('a' + w))));
      _exit(0);
    }
    children.push_back(pid);
  }
  DiskCache reader(dir);
  int seen = 0;
  for (int r = 0; r < rounds * 2; ++r)
    if (auto got = reader.load("spirv", "shared")) {
      ++seen;
      ASSERT_GE(got->size(), 4096u);
      int w = int(got->size() - 4096) / 512;
      ASSERT_LT(w, writers);
      ASSERT_EQ(got->size(), size_t(4096 + w * 512));
      for (std::byte b : *got) ASSERT_EQ(char(b), char('a' + w));
    }
  for (pid_t pid : children) {
    int status = 0;
    waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  EXPECT_GT(seen, 0);
  EXPECT_TRUE(reader.load("spirv", "shared"));
  // No temporary left behind.
  for (const auto& e : fs::directory_iterator(dir / "spirv"))
    EXPECT_EQ(e.path().extension(), ".bin") << e.path();
}

VkPhysicalDeviceProperties deviceProperties(uint8_t uuidByte) {
  VkPhysicalDeviceProperties p{};
  p.vendorID = 0x10005;
  p.deviceID = 7;
  p.driverVersion = 1;
  std::memset(p.pipelineCacheUUID, uuidByte, VK_UUID_SIZE);
  std::strcpy(p.deviceName, "test device");
  return p;
}

std::vector<std::byte> cacheHeader(const VkPhysicalDeviceProperties& p) {
  VkPipelineCacheHeaderVersionOne h{};
  h.headerSize = sizeof h;
  h.headerVersion = VK_PIPELINE_CACHE_HEADER_VERSION_ONE;
  h.vendorID = p.vendorID;
  h.deviceID = p.deviceID;
  std::memcpy(h.pipelineCacheUUID, p.pipelineCacheUUID, VK_UUID_SIZE);
  std::vector<std::byte> bytes(sizeof h + 64);
  std::memcpy(bytes.data(), &h, sizeof h);
  return bytes;
}

// A driver update changes pipelineCacheUUID (and the driver version in the key): the old data is
// neither looked up nor handed to the new driver.
TEST(PipelineCacheStore, DataFromAnotherDriverIsRefused) {
  VkPhysicalDeviceProperties now = deviceProperties(1), before = deviceProperties(2);
  EXPECT_TRUE(pipelineCacheDataFits(cacheHeader(now), now));
  EXPECT_FALSE(pipelineCacheDataFits(cacheHeader(before), now));
  EXPECT_NE(pipelineCacheKey(now), pipelineCacheKey(before));
  before = now;
  before.driverVersion = 2;
  EXPECT_NE(pipelineCacheKey(now), pipelineCacheKey(before));
  EXPECT_FALSE(pipelineCacheDataFits({}, now));
  std::vector<std::byte> shortData = cacheHeader(now);
  shortData.resize(8);
  EXPECT_FALSE(pipelineCacheDataFits(shortData, now));
}

// Run-time knobs: samples, depth (above 0), SDF steps, thresholds, relaxation, Warn samples, light
// cut-off and seed change neither the shader's defines nor its specialization constants, so a new
// value reuses the compiled pipeline. With --constant-knobs they do.
TEST(RuntimeKnobs, ChangeNeitherDefinesNorSpecialization) {
  for (const char* file : {"whitted.json", "sdf_showcase.json", "spheres.json"}) {
    SceneDesc a = loadScene(std::string(VKMARCH_TEST_SOURCE_DIR) + "/../scenes/" + file), b = a;
    b.quality.maxDepth = a.quality.maxDepth + 3;
    b.quality.sdfMaxSteps = a.quality.sdfMaxSteps * 2;
    b.quality.sdfThreshold *= 3;
    b.quality.sdfRelaxation = 1.1;
    b.quality.minContribution = 0.2;
    b.quality.lightCutoff = 0.01;
    b.quality.seed = 99;
    for (LightDesc& l : b.lights) l.samples = 3;
    for (bool constant : {false, true}) {
      PlacedScene pa = placeScene(a), pb = placeScene(b);
      ShaderPlan fa = scenePlan(a, pa, Precision::Float), fb = scenePlan(b, pb, Precision::Float);
      fa.constantKnobs = fb.constantKnobs = constant;
      FrameSetup frameA{64, 32, 1}, frameB{64, 32, 7};
      EXPECT_EQ(fa.defines().size(), fb.defines().size());
      EXPECT_TRUE(fa == fb) << file;
      bool sameSpec = sceneSpecialization(a, pa, frameA, fa) == sceneSpecialization(b, pb, frameB, fb);
      EXPECT_EQ(sameSpec, !constant) << file << (constant ? ": constants must differ" : ": run-time knobs changed the pipeline");
    }
  }
}

}  // namespace
}  // namespace vkm
