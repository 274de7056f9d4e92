#include "io/step_heat_map.h"

#include <algorithm>

#include "core/error.h"
#include "io/image_writer.h"

namespace vkm {

HeatMap stepHeatMap(const RenderedImage& rendered) {
  if (rendered.sdfSteps.size() != size_t(rendered.width) * rendered.height)
    fail(ErrorKind::Internal, "stepHeatMap: the render counted no steps");
  float top = niceCeiling(*std::max_element(rendered.sdfSteps.begin(), rendered.sdfSteps.end()));
  return drawHeatMap(rendered.sdfSteps, rendered.width, rendered.height, {0.0f, top, false, "steps"});
}

float writeStepImage(const std::string& path, const RenderedImage& rendered, bool* labelled) {
  if (checkOutputPath(path) == ImageEncoding::LinearFloat) {
    RenderedImage raw;
    raw.width = rendered.width;
    raw.height = rendered.height;
    raw.rgb.reserve(rendered.sdfSteps.size() * 3);
    for (float s : rendered.sdfSteps) raw.rgb.insert(raw.rgb.end(), {s, s, s});
    writeImage(path, raw);
    if (labelled) *labelled = false;
    return 0;
  }
  HeatMap map = stepHeatMap(rendered);
  writeImage(path, map.image);
  if (labelled) *labelled = map.labelled;
  return niceCeiling(*std::max_element(rendered.sdfSteps.begin(), rendered.sdfSteps.end()));
}

}  // namespace vkm
