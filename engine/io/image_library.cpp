#include "io/image_library.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <mutex>

#include "core/error.h"

namespace vkm {
namespace {

constexpr const char* kModuleFile = "libvkmarch_image_io.so";
constexpr const char* kEntryPoint = "vkmarch_image_library";
using EntryPoint = const ImageLibrary* (*)(int interfaceVersion);

struct Loaded {
  const ImageLibrary* library = nullptr;
  std::string error;
};

// Where the module is looked for, in the order imageLibrary's comment gives.
std::vector<std::string> imageLibraryCandidates() {
  if (const char* chosen = std::getenv("VKMARCH_IMAGE_LIBRARY"); chosen && *chosen) return {chosen};
  std::vector<std::string> paths;
  std::error_code ec;
  std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    paths.push_back((exe.parent_path() / kModuleFile).string());
#ifdef VKMARCH_IMAGE_LIBRARY_FROM_BINDIR
    paths.push_back((exe.parent_path() / VKMARCH_IMAGE_LIBRARY_FROM_BINDIR / kModuleFile).lexically_normal().string());
#endif
  }
#ifdef VKMARCH_IMAGE_LIBRARY_BUILD_PATH
  if (std::find(paths.begin(), paths.end(), VKMARCH_IMAGE_LIBRARY_BUILD_PATH) == paths.end())
    paths.push_back(VKMARCH_IMAGE_LIBRARY_BUILD_PATH);
#endif
  return paths;
}

// The first candidate that exists, loaded for the life of the process (never closed: OpenImageIO
// keeps threads and caches until exit).
Loaded load() {
  std::string looked;
  for (const std::string& path : imageLibraryCandidates()) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) {
      looked += (looked.empty() ? "" : ", ") + path;
      continue;
    }
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) return {nullptr, "cannot load the image library " + path + ": " + dlerror()};
    auto entry = reinterpret_cast<EntryPoint>(dlsym(handle, kEntryPoint));
    if (!entry) return {nullptr, "the image library " + path + " has no " + kEntryPoint + ": it is not vkmarch's"};
    if (const ImageLibrary* library = entry(kImageLibraryInterface)) return {library, ""};
    return {nullptr, "the image library " + path + " was built for another version of vkmarch (interface " +
                         std::to_string(kImageLibraryInterface) + " wanted)"};
  }
  return {nullptr, std::string("the image library ") + kModuleFile + " is not installed (looked for " + looked + ")"};
}

std::mutex gMutex;
std::shared_future<Loaded> gLoad;  // at exit, a load still running is waited for here

std::shared_future<Loaded> loading(std::launch how) {
  std::lock_guard lock(gMutex);
  if (!gLoad.valid()) gLoad = std::async(how, load).share();
  return gLoad;
}

}  // namespace

void startLoadingImageLibrary() { loading(std::launch::async); }

const ImageLibrary& imageLibrary() {
  const Loaded& loaded = loading(std::launch::deferred).get();
  if (!loaded.library) fail(ErrorKind::Internal, loaded.error);
  return *loaded.library;
}

}  // namespace vkm
