#pragma once
// Everything `vkmarch trade` writes into its folder: trade.csv, trade.json, pareto.png, the
// reference (reference.exr), crops of the worst regions and report.md tying them together.
#include <string>
#include <vector>

#include "accuracy/trade.h"

namespace vkm {

struct TradeFiles {
  std::vector<std::string> written;  // paths, in the order written
};

TradeFiles writeTradeReport(const std::string& folder, const TradeResult& result);

// The table of the Pareto front, as Markdown (also printed by the CLI).
std::string paretoTable(const TradeResult& result);

// "fastest setting with METRIC <= level" for a few levels, as Markdown.
std::string errorLevelTable(const TradeResult& result);

}  // namespace vkm
