#pragma once
// Expected failures carry a reason the user can act on, and a category that picks the exit status.
#include <stdexcept>
#include <string>

namespace vkm {

// What went wrong, and the process's exit status for it (README.md lists them).
enum class ErrorKind {
  Input = 1,       // bad scene, bad option, unreadable or unwritable file
  BoundMissed = 2, // `compare --max-error`: the metric exceeds the bound
  Device = 3,      // no usable Vulkan device, device limits exceeded
  Internal = 4,    // a Vulkan call that must not fail did, a shader that must compile did not
  Validation = 5,  // validation messages under VKMARCH_VALIDATION=fatal
  Timeout = 6,     // a batch frame ran past --frame-timeout
};
inline int exitStatus(ErrorKind kind) { return static_cast<int>(kind); }

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const { return kind_; }
  int exitCode() const { return static_cast<int>(kind_); }

 private:
  ErrorKind kind_;
};

[[noreturn]] inline void fail(ErrorKind kind, const std::string& message) { throw Error(kind, message); }

}  // namespace vkm
