#pragma once
// Runs the vkmarch executable as a user would, capturing its output and exit status.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace vkm::test {

struct CliRun {
  int status;
  std::string output;
};

// `env` is prepended to the command line (VAR=value ...); validation is fatal unless env says
// otherwise. `shell` runs in the same shell first (e.g. "ulimit -f 8;").
inline CliRun runCli(const std::string& args, const std::string& env = "", const std::string& shell = "") {
  std::string command = shell + " VKMARCH_VALIDATION=fatal " + env + " " + VKMARCH_EXE + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  std::array<char, 4096> buffer;
  while (size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) output.append(buffer.data(), n);
  int raw = pclose(pipe);
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw), output};
}

}  // namespace vkm::test
