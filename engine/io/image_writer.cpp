#include "io/image_writer.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <system_error>
#include <vector>

#include "core/error.h"
#include "io/atomic_file.h"

namespace vkm {
namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

}  // namespace

ImageEncoding checkOutputFormat(const std::string& path) {
  std::string ext = lowerExtension(path);
  ImageEncoding encoding;
  if (ext == ".exr" || ext == ".hdr" || ext == ".pfm") encoding = ImageEncoding::LinearFloat;
  else if (ext == ".png" || ext == ".jpg" || ext == ".jpeg") encoding = ImageEncoding::Srgb8;
  else
    fail(ErrorKind::Input, path + ": unsupported output format '" + (ext.empty() ? std::string("(none)") : ext) +
                               "' (use .exr or .hdr for linear float, .png or .jpg for sRGB 8-bit)");
  // The format's writer must exist in this OpenImageIO build (Debian's has no PFM writer), known
  // now rather than after the render.
  if (!OIIO::ImageOutput::create(path))
    fail(ErrorKind::Input, path + ": this OpenImageIO build cannot write '" + ext + "' files (use .exr or .hdr for linear float)");
  return encoding;
}

ImageEncoding checkOutputPath(const std::string& path) {
  ImageEncoding encoding = checkOutputFormat(path);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(ErrorKind::Input, path + ": is a directory");
  checkWritablePath(path);
  return encoding;
}

void writeImage(const std::string& path, const RenderedImage& image, const ImageMetadata& metadata) {
  ImageEncoding encoding = checkOutputPath(path);
  OIIO::ImageSpec spec(static_cast<int>(image.width), static_cast<int>(image.height), 3, OIIO::TypeDesc::FLOAT);
  OIIO::ImageBuf linear(spec, const_cast<float*>(image.rgb.data()));
  OIIO::ImageBuf out;
  if (encoding == ImageEncoding::Srgb8) {
    if (!OIIO::ImageBufAlgo::colorconvert(out, linear, "linear", "sRGB"))
      fail(ErrorKind::Internal, path + ": sRGB conversion failed: " + out.geterror());
    out.specmod().attribute("oiio:ColorSpace", "sRGB");
  } else {
    out.copy(linear);
    out.specmod().attribute("oiio:ColorSpace", "linear");
  }
  OIIO::ImageSpec& s = out.specmod();
  for (const auto& [name, value] : metadata.text) s.attribute(name, value);
  if (metadata.worldToCamera) s.attribute("worldtocamera", OIIO::TypeMatrix44, &(*metadata.worldToCamera)[0][0]);
  if (metadata.worldToNdc) s.attribute("worldtoscreen", OIIO::TypeMatrix44, &(*metadata.worldToNdc)[0][0]);
  // OpenImageIO's EXR writer stamps the current time where no DateTime is given, so a reproducible
  // image gets a fixed one.
  if (metadata.date != DateStamp::Library) {
    std::time_t when = std::time(nullptr);
    std::tm parts{};
    if (metadata.date == DateStamp::Fixed) {
      const char* epoch = std::getenv("SOURCE_DATE_EPOCH");
      when = epoch && *epoch ? std::time_t(std::strtoll(epoch, nullptr, 10)) : std::time_t(0);
      gmtime_r(&when, &parts);
    } else {
      localtime_r(&when, &parts);
    }
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y:%m:%d %H:%M:%S", &parts);
    s.attribute("DateTime", stamp);
  }
  std::string temp = temporaryPathFor(path);
  OIIO::ImageSpec fileSpec = s;
  fileSpec.set_format(encoding == ImageEncoding::Srgb8 ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
  auto file = OIIO::ImageOutput::create(temp);
  std::vector<unsigned char> pixels(fileSpec.image_bytes());
  bool ok = file && file->open(temp, fileSpec) && out.get_pixels(out.roi(), fileSpec.format, pixels.data()) &&
       file->write_image(fileSpec.format, pixels.data()) && file->close();
  if (!ok) {
    std::string reason = file ? file->geterror() : OIIO::geterror();
    if (file) file->close();
    discardTemporary(temp);
    fail(ErrorKind::Input, path + ": cannot write image: " + (reason.empty() ? out.geterror() : reason));
  }
  commitTemporary(temp, path);
}

}  // namespace vkm
