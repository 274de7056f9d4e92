#include "accuracy/trade_table.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cache/disk_cache.h"
#include "shader/compiler.h"

namespace vkm {

nlohmann::json metricsJson(const ImageMetrics& m) {
  return {{"pixels", m.pixels},
          {"rmse", m.rmse},
          {"psnr", std::isfinite(m.psnr) ? nlohmann::json(m.psnr) : nlohmann::json("inf")},
          {"relmse", m.relMse},
          {"mae", m.meanAbs},
          {"max", m.maxAbs},
          {"p999", m.p999},
          {"over_1e-3", m.over1e3},
          {"over_1e-2", m.over1e2},
          {"over_1e-1", m.over1e1},
          {"yee", m.yee}};
}

ImageMetrics metricsFromJson(const nlohmann::json& j) {
  ImageMetrics m;
  m.pixels = j.value("pixels", uint64_t(0));
  m.rmse = j.value("rmse", 0.0);
  m.psnr = j.at("psnr").is_number() ? j.at("psnr").get<double>() : std::numeric_limits<double>::infinity();
  m.relMse = j.value("relmse", 0.0);
  m.meanAbs = j.value("mae", 0.0);
  m.maxAbs = j.value("max", 0.0);
  m.p999 = j.value("p999", 0.0);
  m.over1e3 = j.value("over_1e-3", 0.0);
  m.over1e2 = j.value("over_1e-2", 0.0);
  m.over1e1 = j.value("over_1e-1", 0.0);
  m.yee = j.value("yee", 0.0);
  return m;
}

nlohmann::json tradeJson(const TradeResult& r) {
  nlohmann::json points = nlohmann::json::array();
  for (const TradePoint& p : r.points)
    points.push_back({{"group", p.group},
                      {"preset", p.preset},
                      {"knobs", p.knobs},
                      {"label", p.label},
                      {"dispatch_ms", p.dispatchMs},
                      {"frame_ms", p.frameMs},
                      {"setup_ms", p.setupMs},
                      {"rays", p.rays},
                      {"error", metricsJson(p.error)},
                      {"pareto", p.pareto}});
  return {{"scene", r.scene},
          {"device", r.device},
          {"width", r.width},
          {"height", r.height},
          {"metric", r.metric},
          {"reference", {{"precision", "double"}, {"spp", r.referenceSpp}, {"ms", r.referenceMs}, {"cached", r.referenceCached}}},
          {"seconds", r.seconds},
          {"points", points}};
}

std::vector<TradePoint> tradePointsFromJson(const nlohmann::json& j) {
  std::vector<TradePoint> points;
  for (const nlohmann::json& p : j.at("points")) {
    TradePoint t;
    t.group = p.at("group").get<std::string>();
    t.preset = p.at("preset").get<std::string>();
    t.knobs = p.at("knobs").get<KnobValues>();
    t.label = p.at("label").get<std::string>();
    t.dispatchMs = p.at("dispatch_ms").get<double>();
    t.frameMs = p.at("frame_ms").get<double>();
    t.setupMs = p.at("setup_ms").get<double>();
    t.rays = p.at("rays").get<uint64_t>();
    t.error = metricsFromJson(p.at("error"));
    t.pareto = p.at("pareto").get<bool>();
    points.push_back(std::move(t));
  }
  return points;
}

void defaultTradeSize(const SceneDesc& scene, uint32_t& width, uint32_t& height) {
  width = std::min(scene.width, 320u);
  height = std::max(1u, uint32_t(std::lround(double(scene.height) * width / scene.width)));
}

std::string tradeTableKey(const std::string& sceneText, uint32_t width, uint32_t height, const std::string& device,
                          const std::string& metric) {
  return "trade v1\n" + shaderCompilerIdentity() + "\n" + device + "\n" + std::to_string(width) + "x" +
         std::to_string(height) + " " + metric + "\n" + sceneText;
}

std::optional<std::vector<TradePoint>> loadTradeTable(const std::string& key) {
  auto bytes = processCache().load("trade", key);
  if (!bytes) return std::nullopt;
  try {
    std::string text(reinterpret_cast<const char*>(bytes->data()), bytes->size());
    return tradePointsFromJson(nlohmann::json::parse(text));
  } catch (const std::exception&) {
    return std::nullopt;  // an entry from another version: measure again
  }
}

void storeTradeTable(const std::string& key, const TradeResult& result) {
  std::string text = tradeJson(result).dump();
  processCache().store("trade", key, std::as_bytes(std::span<const char>(text.data(), text.size())));
}

}  // namespace vkm
