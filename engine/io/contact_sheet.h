#pragma once
// A contact sheet: many images as labelled thumbnails on one grid (`batch --contact-sheet`).
#include <string>
#include <utility>
#include <vector>

namespace vkm {

// Reads each (file, label), scales it to `thumbWidth` pixels wide (height by its aspect), and
// writes them row by row, ceil(sqrt(n)) to a row, each with its label under it, to `path` (any
// format writeImage takes; written whole or not at all). Throws Error(Input) for an unreadable
// image.
void writeContactSheet(const std::string& path, const std::vector<std::pair<std::string, std::string>>& images,
                       int thumbWidth = 256);

}  // namespace vkm
