#pragma once
// A temporary folder for CLI tests, and the check every bad input must pass: one clear message
// line, the expected exit status, no output file left behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include "support/cli_run.h"

namespace vkm::test {

class CliFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = std::filesystem::temp_directory_path() /
          ("vkmarch-" + std::string(t->test_suite_name()) + "-" + t->name() + "-" + std::to_string(getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }

  // Writes `text` to dir/name; returns the path.
  std::string scene(const std::string& name, const std::string& text) {
    std::filesystem::path p = dir / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

  // Runs a command that must fail with `message`, exit status `status`, and leave no file but
  // the inputs (.json and the extensions in `inputs`); `-o dir/output` is appended.
  void expectFailure(const std::string& args, const std::string& message, int status = 1, const std::string& env = "",
                     std::initializer_list<std::string> inputs = {}, const std::string& output = "out.png") {
    std::filesystem::path out = dir / output;
    CliRun r = runCli(args + " -o " + out.string(), env);
    EXPECT_EQ(r.status, status) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << "expected '" << message << "' in:\n" << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << "one line of message:\n" << r.output;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      std::string ext = e.path().extension().string();
      bool input = ext == ".json" || std::find(inputs.begin(), inputs.end(), ext) != inputs.end();
      EXPECT_TRUE(input) << "left behind: " << e.path();
    }
  }

  std::filesystem::path dir;
};

}  // namespace vkm::test
