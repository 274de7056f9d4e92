#include <cstdio>

#include "cli/commands.h"
#include "render/renderer.h"

namespace vkm::cli {

Command addDevicesCommand(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("devices", "list Vulkan devices with their drivers");
  (void)sub;
  return [] {
    for (const DeviceInfo& d : listDevices()) {
      std::printf("%u: %s (%s)\n   driver %s: %s, Vulkan %s, float64 %s\n", d.index, d.name.c_str(),
                  d.typeName().c_str(), d.driverName.c_str(), d.driverInfo.c_str(), d.apiVersionString().c_str(),
                  d.shaderFloat64 ? "yes" : "no");
      // What meshes can use: device addresses (meshes past maxStorageBufferRange) and ray queries.
      std::printf("   meshes: buffer device address %s, ray query %s (--mesh-backend auto: %s), "
                  "maxStorageBufferRange %llu MiB\n",
                  d.bufferDeviceAddress ? "yes" : "no", d.rayQuery ? "yes" : "no",
                  autoPrefersRayQuery(d) ? "rayquery" : "bvh",
                  static_cast<unsigned long long>(d.maxStorageBufferRange >> 20));
    }
    return 0;
  };
}

}  // namespace vkm::cli
