#include "io/contact_sheet.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.h"
#include "io/float_image.h"
#include "io/image_library.h"
#include "io/image_reader.h"
#include "io/image_writer.h"

namespace vkm {

void writeContactSheet(const std::string& path, const std::vector<std::pair<std::string, std::string>>& images,
                       int thumbWidth) {
  if (images.empty()) fail(ErrorKind::Input, path + ": a contact sheet needs at least one image");
  checkOutputPath(path);
  const ImageLibrary& library = imageLibrary();
  // Thumbnails, linear RGB; the tallest sets the row height.
  std::vector<FloatImage> thumbs;
  int thumbHeight = 1;
  for (const auto& [file, label] : images) {
    RenderedImage rgb = readRgbImage(file);
    FloatImage full(int(rgb.width), int(rgb.height), 3);
    full.values = std::move(rgb.rgb);
    int h = std::max(1, int(std::lround(double(thumbWidth) * rgb.height / std::max(1u, rgb.width))));
    FloatImage small;
    if (std::string error = library.resize(full, thumbWidth, h, small); !error.empty())
      fail(ErrorKind::Input, file + ": cannot scale for the contact sheet: " + error);
    thumbs.push_back(std::move(small));
    thumbHeight = std::max(thumbHeight, h);
  }
  const int columns = int(std::ceil(std::sqrt(double(images.size()))));
  const int rows = int((images.size() + size_t(columns) - 1) / size_t(columns));
  const int gap = 4, labelHeight = 18;
  const int cellW = thumbWidth + gap, cellH = thumbHeight + labelHeight + gap;
  FloatImage sheet(columns * cellW + gap, rows * cellH + gap, 3, 0.02f);
  const std::array<float, 3> white{0.9f, 0.9f, 0.9f};
  for (size_t i = 0; i < thumbs.size(); ++i) {
    int x = gap + int(i % size_t(columns)) * cellW, y = gap + int(i / size_t(columns)) * cellH;
    pasteImage(sheet, x, y, thumbs[i]);
    std::string label = images[i].second.size() > 40 ? "..." + images[i].second.substr(images[i].second.size() - 37)
                                                       : images[i].second;
    library.drawText(sheet, x, y + thumbHeight + labelHeight - 4, label, 13, white);
  }
  RenderedImage out;
  out.width = uint32_t(sheet.width);
  out.height = uint32_t(sheet.height);
  out.rgb = std::move(sheet.values);
  writeImage(path, out);
}

}  // namespace vkm
