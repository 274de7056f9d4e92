#include "io/image_writer.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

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

void writeImage(const std::string& path, const RenderedImage& image) {
  ImageEncoding encoding = checkOutputPath(path);
  OIIO::ImageSpec spec(static_cast<int>(image.width), static_cast<int>(image.height), 3, OIIO::TypeDesc::FLOAT);
  OIIO::ImageBuf linear(spec, const_cast<float*>(image.rgb.data()));
  OIIO::ImageBuf out;
  if (encoding == ImageEncoding::Srgb8) {
    if (!OIIO::ImageBufAlgo::colorconvert(out, linear, "linear", "sRGB"))
      fail(ErrorKind::Internal, path + ": sRGB conversion failed: " + out.geterror());
    out.specmod().attribute("oiio:ColorSpace", "sRGB");
    out.set_write_format(OIIO::TypeDesc::UINT8);
  } else {
    out.copy(linear);
    out.specmod().attribute("oiio:ColorSpace", "linear");
    out.set_write_format(OIIO::TypeDesc::FLOAT);
  }
  std::string temp = temporaryPathFor(path);
  if (!out.write(temp)) {
    discardTemporary(temp);
    fail(ErrorKind::Input, path + ": cannot write image: " + out.geterror());
  }
  commitTemporary(temp, path);
}

}  // namespace vkm
