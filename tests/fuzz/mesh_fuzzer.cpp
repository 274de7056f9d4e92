// libFuzzer target: mesh files through the checks and Assimp, as `"type": "mesh"` loads them. The
// first byte picks the format (the extension Assimp goes by), the rest is the file. Every input
// loads or fails with vkm::Error; a crash, an abort inside Assimp, a hang or an allocation past
// libFuzzer's limit is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.h"
#include "mesh/mesh_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const char* const kExtensions[] = {".ply", ".obj", ".glb", ".gltf", ".stl", ".off"};
  std::string ext = kExtensions[data[0] % (sizeof kExtensions / sizeof kExtensions[0])];
  std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("vkmarch-mesh-fuzz-" + std::to_string(getpid()) + ext);
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), std::streamsize(size - 1));
  }
  try {
    vkm::TriangleMesh mesh = vkm::loadMesh(file.string());
    (void)mesh;
  } catch (const vkm::Error&) {
  }
  return 0;
}
