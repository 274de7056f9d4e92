// The loader opens only the CPU drivers where a CPU device is wanted: the filter names the CPU
// drivers' manifests where one is installed, leaves a user's own driver choice alone and sets
// nothing where no CPU driver is found.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

#include "vulkan/driver_filter.h"

namespace vkm {
namespace {

constexpr const char* kDriverVariables[] = {"VK_LOADER_DRIVERS_SELECT", "VK_DRIVER_FILES", "VK_ICD_FILENAMES",
                                            "VK_ADD_DRIVER_FILES"};

// Sets variables for one test and puts the previous values back after it.
class Environment {
 public:
  void set(const std::string& name, const char* value) {
    if (!saved_.count(name)) {
      const char* old = std::getenv(name.c_str());
      saved_[name] = old ? std::optional<std::string>(old) : std::nullopt;
    }
    if (value) setenv(name.c_str(), value, 1);
    else unsetenv(name.c_str());
  }
  ~Environment() {
    for (const auto& [name, value] : saved_) {
      if (value) setenv(name.c_str(), value->c_str(), 1);
      else unsetenv(name.c_str());
    }
  }

 private:
  std::map<std::string, std::optional<std::string>> saved_;
};

class DriverFilter : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = std::filesystem::temp_directory_path() / ("vkmarch_driver_filter_" + std::to_string(getpid()));
    std::filesystem::create_directories(root_ / "empty");
    // Only the test's folders: no home, no XDG folders of the machine. /etc/vulkan/icd.d, which
    // the loader always reads, is empty on the test machines (libvulkan1 makes it).
    env_.set("HOME", nullptr);
    env_.set("XDG_CONFIG_HOME", nullptr);
    env_.set("XDG_DATA_HOME", nullptr);
    env_.set("XDG_CONFIG_DIRS", (root_ / "empty").c_str());
    env_.set("XDG_DATA_DIRS", (root_ / "empty").c_str());
    for (const char* name : kDriverVariables) env_.set(name, nullptr);
  }
  void TearDown() override { std::filesystem::remove_all(root_); }
  // The test's data folder, now holding a manifest of that name too.
  std::filesystem::path dataFolderWith(const std::string& manifest) {
    std::filesystem::path data = root_ / "data";
    std::filesystem::create_directories(data / "vulkan" / "icd.d");
    std::ofstream(data / "vulkan" / "icd.d" / manifest) << "{}";
    return data;
  }
  std::filesystem::path root_;
  Environment env_;
};

TEST_F(DriverFilter, NamesTheCpuDriversWhereOneIsInstalled) {
  std::error_code ec;
  if (!std::filesystem::is_empty("/etc/vulkan/icd.d", ec) && !ec) GTEST_SKIP() << "/etc/vulkan/icd.d holds manifests here";
  EXPECT_TRUE(cpuDriverManifests().empty());
  EXPECT_FALSE(openOnlyCpuDrivers());
  EXPECT_EQ(std::getenv("VK_DRIVER_FILES"), nullptr);  // nothing found: every driver stays

  std::filesystem::path data = dataFolderWith("radeon_icd.json");
  env_.set("XDG_DATA_DIRS", ((root_ / "empty").string() + ":" + data.string()).c_str());
  EXPECT_TRUE(cpuDriverManifests().empty());  // a GPU driver alone
  dataFolderWith("lvp_icd.x86_64.json");
  dataFolderWith("vk_swiftshader_icd.json");
  std::filesystem::path folder = data / "vulkan" / "icd.d";
  std::vector<std::filesystem::path> expected = {folder / "lvp_icd.x86_64.json", folder / "vk_swiftshader_icd.json"};
  EXPECT_EQ(cpuDriverManifests(), expected);
  EXPECT_TRUE(openOnlyCpuDrivers());
  ASSERT_NE(std::getenv("VK_DRIVER_FILES"), nullptr);
  EXPECT_EQ(std::string(std::getenv("VK_DRIVER_FILES")), expected[0].string() + ":" + expected[1].string());
  env_.set("XDG_DATA_DIRS", (data.string() + ":" + data.string() + "/").c_str());
  EXPECT_EQ(cpuDriverManifests(), expected);  // a folder named twice: each manifest once
}

TEST_F(DriverFilter, LeavesTheUsersDriverChoiceAlone) {
  env_.set("XDG_DATA_DIRS", dataFolderWith("lvp_icd.json").c_str());
  for (const char* name : kDriverVariables) {
    env_.set(name, "/opt/mine/my_icd.json");
    EXPECT_FALSE(openOnlyCpuDrivers()) << name;
    const char* files = std::getenv("VK_DRIVER_FILES");
    if (std::string(name) == "VK_DRIVER_FILES") {
      ASSERT_NE(files, nullptr);
      EXPECT_STREQ(files, "/opt/mine/my_icd.json");
    } else {
      EXPECT_EQ(files, nullptr) << name;
    }
    env_.set(name, nullptr);
  }
}

}  // namespace
}  // namespace vkm
