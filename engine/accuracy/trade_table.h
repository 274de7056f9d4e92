#pragma once
// A sweep's results as JSON (trade.json) and as the persistent trade table that `render
// --max-error` and `--budget-ms` choose from (kind "trade" in the persistent cache, keyed by the
// scene's text, the sweep's size, the device and the shaders).
#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "accuracy/trade.h"

namespace vkm {

nlohmann::json metricsJson(const ImageMetrics& m);
ImageMetrics metricsFromJson(const nlohmann::json& j);

nlohmann::json tradeJson(const TradeResult& result);
// The points of a trade.json (its "points" array).
std::vector<TradePoint> tradePointsFromJson(const nlohmann::json& j);

// The size a sweep runs at unless told: the scene's aspect at most 320 pixels wide.
void defaultTradeSize(const SceneDesc& scene, uint32_t& width, uint32_t& height);

std::string tradeTableKey(const std::string& sceneText, uint32_t width, uint32_t height, const std::string& device,
                          const std::string& metric);
std::optional<std::vector<TradePoint>> loadTradeTable(const std::string& key);
void storeTradeTable(const std::string& key, const TradeResult& result);

}  // namespace vkm
