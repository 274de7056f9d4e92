#include "io/contact_sheet.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "io/image_reader.h"
#include "io/image_writer.h"

namespace vkm {

void writeContactSheet(const std::string& path, const std::vector<std::pair<std::string, std::string>>& images,
                       int thumbWidth) {
  if (images.empty()) fail(ErrorKind::Input, path + ": a contact sheet needs at least one image");
  checkOutputPath(path);
  // Thumbnails, linear RGB; the tallest sets the row height.
  std::vector<OIIO::ImageBuf> thumbs;
  int thumbHeight = 1;
  for (const auto& [file, label] : images) {
    RenderedImage rgb = readRgbImage(file);
    OIIO::ImageSpec spec(int(rgb.width), int(rgb.height), 3, OIIO::TypeDesc::FLOAT);
    OIIO::ImageBuf full(spec, rgb.rgb.data());
    int h = std::max(1, int(std::lround(double(thumbWidth) * rgb.height / std::max(1u, rgb.width))));
    OIIO::ImageBuf small = OIIO::ImageBufAlgo::resize(full, "", 0.0f, OIIO::ROI(0, thumbWidth, 0, h, 0, 1, 0, 3));
    if (small.has_error()) fail(ErrorKind::Input, file + ": cannot scale for the contact sheet: " + small.geterror());
    thumbs.push_back(std::move(small));
    thumbHeight = std::max(thumbHeight, h);
  }
  const int columns = int(std::ceil(std::sqrt(double(images.size()))));
  const int rows = int((images.size() + size_t(columns) - 1) / size_t(columns));
  const int gap = 4, labelHeight = 18;
  const int cellW = thumbWidth + gap, cellH = thumbHeight + labelHeight + gap;
  OIIO::ImageSpec sheetSpec(columns * cellW + gap, rows * cellH + gap, 3, OIIO::TypeDesc::FLOAT);
  OIIO::ImageBuf sheet(sheetSpec);
  const float grey[3] = {0.02f, 0.02f, 0.02f}, white[3] = {0.9f, 0.9f, 0.9f};
  OIIO::ImageBufAlgo::fill(sheet, grey);
  for (size_t i = 0; i < thumbs.size(); ++i) {
    int x = gap + int(i % size_t(columns)) * cellW, y = gap + int(i / size_t(columns)) * cellH;
    OIIO::ImageBufAlgo::paste(sheet, x, y, 0, 0, thumbs[i]);
    std::string label = images[i].second.size() > 40 ? "..." + images[i].second.substr(images[i].second.size() - 37)
                                                       : images[i].second;
    OIIO::ImageBufAlgo::render_text(sheet, x, y + thumbHeight + labelHeight - 4, label, 13, "DejaVuSans", white);
  }
  RenderedImage out;
  out.width = uint32_t(sheetSpec.width);
  out.height = uint32_t(sheetSpec.height);
  out.rgb.resize(size_t(out.width) * out.height * 3);
  sheet.get_pixels(sheet.roi(), OIIO::TypeDesc::FLOAT, out.rgb.data());
  writeImage(path, out);
}

}  // namespace vkm
