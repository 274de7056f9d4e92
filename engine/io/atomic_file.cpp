#include "io/atomic_file.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace vkm {

void checkWritablePath(const std::string& path) {
  std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) parent = ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(parent, ec))
    fail(ErrorKind::Input, path + ": folder '" + parent.string() + "' does not exist");
  if (access(parent.c_str(), W_OK) != 0) fail(ErrorKind::Input, path + ": folder '" + parent.string() + "' is not writable");
}

std::string temporaryPathFor(const std::string& path) {
  std::filesystem::path target(path);
  return (target.parent_path() /
          ("." + target.stem().string() + ".tmp-" + std::to_string(getpid()) + target.extension().string()))
      .string();
}

void commitTemporary(const std::string& temp, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    std::filesystem::remove(temp, ec);
    fail(ErrorKind::Input, path + ": cannot move the finished file into place: " + ec.message());
  }
}

void writeFileAtomically(const std::string& path, const std::string& text) {
  checkWritablePath(path);
  std::string temp = temporaryPathFor(path);
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(temp, ec);
      fail(ErrorKind::Input, path + ": cannot write file");
    }
  }
  commitTemporary(temp, path);
}

}  // namespace vkm
