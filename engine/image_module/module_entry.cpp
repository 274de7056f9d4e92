// The module's one exported symbol: the library, for the engine's loader (io/image_library.cpp).
#include "image_module/oiio_image_library.h"

extern "C" __attribute__((visibility("default"))) const vkm::ImageLibrary* vkmarch_image_library(int interfaceVersion) {
  static const vkm::oiio::OiioImageLibrary library;
  return interfaceVersion == vkm::kImageLibraryInterface ? &library : nullptr;
}
