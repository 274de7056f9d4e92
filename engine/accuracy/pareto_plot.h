#pragma once
// The speed/accuracy plot of a sweep: milliseconds against error on log axes, every setting a
// point (by group), the Pareto front as a line, its points and the presets labelled. Drawn with
// PLplot (pngcairo), written whole or not at all.
#include <string>
#include <vector>

#include "accuracy/trade.h"

namespace vkm {

void writeParetoPlot(const std::string& path, const TradeResult& result);

}  // namespace vkm
