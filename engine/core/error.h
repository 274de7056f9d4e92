#pragma once
// Expected failures carry a reason the user can act on, and a category that picks the exit status.
#include <stdexcept>
#include <string>

namespace vkm {

enum class ErrorKind {
  Input = 1,     // bad scene, bad option, unreadable or unwritable file
  Device = 3,    // no usable Vulkan device, device limits exceeded
  Internal = 4,  // a Vulkan call that must not fail did, a shader that must compile did not
};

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
