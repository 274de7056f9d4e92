#include "cli/shard_option.h"

#include <cerrno>
#include <cstdlib>
#include <optional>

#include "core/error.h"

namespace vkm::cli {
namespace {

// A whole decimal integer, or nothing when it is not one or does not fit 64 bits.
std::optional<long long> parseInteger(const std::string& text) {
  if (text.empty()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  long long n = std::strtoll(text.c_str(), &end, 10);
  if (*end || errno == ERANGE) return std::nullopt;
  return n;
}

std::optional<long long> envNumber(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return std::nullopt;
  std::optional<long long> n = parseInteger(v);
  if (!n) fail(ErrorKind::Input, std::string(name) + "=" + v + ": expected an integer (64 bits)");
  return n;
}

Shard checkedShard(long long index, long long count, const std::string& source) {
  if (count < 1 || index < 0 || index >= count)
    fail(ErrorKind::Input, source + ": shard " + std::to_string(index) + " of " + std::to_string(count) +
                               " is out of range (need 0 <= i < N)");
  return {static_cast<uint64_t>(index), static_cast<uint64_t>(count)};
}

}  // namespace

Shard shardFromCommandLine(const std::string& flag) {
  if (!flag.empty()) {
    size_t slash = flag.find('/');
    std::optional<long long> i = slash == std::string::npos ? std::nullopt : parseInteger(flag.substr(0, slash));
    std::optional<long long> n = slash == std::string::npos ? std::nullopt : parseInteger(flag.substr(slash + 1));
    if (!i || !n) fail(ErrorKind::Input, "--shard " + flag + ": expected i/N (integers), e.g. 0/4");
    return checkedShard(*i, *n, "--shard " + flag);
  }
  if (auto id = envNumber("SLURM_ARRAY_TASK_ID")) {
    auto count = envNumber("SLURM_ARRAY_TASK_COUNT");
    if (!count) fail(ErrorKind::Input, "SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not");
    long long min = envNumber("SLURM_ARRAY_TASK_MIN").value_or(0), index = 0;
    if (__builtin_sub_overflow(*id, min, &index)) index = -1;  // out of range either way
    return checkedShard(index, *count, "SLURM_ARRAY_TASK_ID");
  }
  if (auto index = envNumber("JOB_COMPLETION_INDEX")) {
    auto count = envNumber("VKMARCH_SHARD_COUNT");
    if (!count)
      fail(ErrorKind::Input, "JOB_COMPLETION_INDEX is set: set VKMARCH_SHARD_COUNT to the Job's completions too");
    return checkedShard(*index, *count, "JOB_COMPLETION_INDEX");
  }
  return {};
}

}  // namespace vkm::cli
