#pragma once
// The CLI's subcommands. Each registers its options on a CLI11 app and runs when selected.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "accuracy/trade.h"
#include "render/render_types.h"
#include "scene/features.h"
#include "scene/scene_desc.h"
#include "cli/set_option.h"
#include "vulkan/context.h"

namespace vkm::cli {

// Where compiled shaders and the Vulkan pipeline cache persist between runs.
struct CacheOptions {
  std::string folder;    // --cache-dir (default: defaultCacheFolder())
  bool disabled = false; // --no-cache

  void add(CLI::App& app);
  // Configures the process's persistent cache, and Mesa's shader cache beside it when the folder
  // was chosen explicitly (unless MESA_SHADER_CACHE_DIR is set). Call before any Context exists.
  void apply() const;
  // The folder the caches persist in: --cache-dir, else the default; empty with --no-cache.
  std::filesystem::path resolvedFolder() const;
};

// --set /json/pointer=value (repeatable): edits of the scene's JSON before it is read.
void addSetOption(CLI::App& app, std::vector<std::string>& sets);
// --threads N: the process's threads (core/threads.h); apply with setThreadCount before a Context.
void addThreadsOption(CLI::App& app, uint32_t& threads);

// Options every rendering command shares.
struct CommonOptions {
  DeviceChoice device;
  std::string precision;  // float | double (unset: float, or the preset's)
  std::string quality;    // draft | preview | final | reference (unset: final, the scene's own)
  uint32_t width = 0, height = 0, spp = 0;
  uint32_t tile = 256;
  uint32_t warnGrid = 0;        // 0: each Warn light's own grid
  int warnSamples = -1;         // -1: each Warn light's own budget
  int maxDepth = -1;            // -1: the scene's
  double minContribution = -1;  // < 0: the scene's
  // SDF quality knobs (unset: the scene's quality block).
  std::optional<uint32_t> sdfMaxSteps;
  std::optional<double> sdfThreshold, sdfThresholdAbsolute, sdfMaxDistance, sdfRelaxation, penumbra;
  std::string sdfNormals, sdfBounds;
  std::string meshBackend = "auto";  // auto | bvh | rayquery
  std::string meshFetch = "auto";    // auto | texels | addresses
  std::string meshPackets = "auto";  // auto | on | off
  std::string bvhQuality;            // fast | balanced | high (unset: the scene's)
  std::optional<uint32_t> bvhWidth;  // 2 | 4 (unset: the scene's)
  std::optional<double> lightCutoff;     // light culling threshold (unset: the scene's)
  std::optional<uint32_t> seed;          // sample-sequence seed (unset: the scene's)
  std::string sampler;                   // stratified | regular | sobol (unset: the scene's)
  std::optional<double> aaThreshold;     // adaptive antialiasing (unset: the scene's)
  std::optional<uint32_t> aaSamples;
  bool constantKnobs = false;            // --constant-knobs: spp, depth, SDF steps as spec constants
  std::string shader = "specialized";    // specialized | uber
  std::string cpuVectorWidth = "auto";   // auto | native | 128: lavapipe's (core/cpu_vector_width.h)
  CacheOptions cache;
  std::vector<std::string> sets;  // --set POINTER=VALUE
  uint32_t threads = 0;           // --threads (0: LP_NUM_THREADS or the cores)
  bool quiet = false;             // --quiet: no progress bar or report lines, only errors and warnings
  bool frame = false;             // --frame: the camera moved to see the whole scene

  void add(CLI::App& app);

  SceneOverrides sceneOverrides() const { return overridesFromCommandLine(sets); }
  // Applies the cache, thread and vector-width options too: call it before creating the Context.
  // `oneFramePixelSamples`: the pixel samples of the one frame this process renders (0: it renders
  // more than one), which auto's vector width goes by.
  ContextOptions contextOptions(uint64_t oneFramePixelSamples = 0) const;
  RenderSettings renderSettings() const;
  // Applies the quality knobs that live in the scene (Warn grids, secondary-ray limits).
  void applyTo(SceneDesc& scene) const;
  Precision precisionValue() const;

 private:
  // add's groups of options.
  void addSamplingOptions(CLI::App& app);
  void addShaderOptions(CLI::App& app);
  void addImageOptions(CLI::App& app);
  void addSdfOptions(CLI::App& app);
  void addMeshOptions(CLI::App& app);
};

// Registers a subcommand; the returned function runs it and gives the exit status.
using Command = std::function<int()>;
Command addRenderCommand(CLI::App& app);
Command addBenchCommand(CLI::App& app);
Command addDevicesCommand(CLI::App& app);
Command addBatchCommand(CLI::App& app);
Command addPreviewCommand(CLI::App& app);
Command addCompareCommand(CLI::App& app);
Command addTradeCommand(CLI::App& app);

// --max-error / --budget-ms: picks the fastest measured setting within the error bound (or the
// most accurate within the budget) from the scene's trade table, measuring one first when there is
// none for this scene, size and device; applies it to scene and settings and says what it chose.
struct SettingChoice {
  std::string scenePath;  // empty: the built-in default scene
  SceneOverrides overrides;  // its --set edits (they are part of its identity)
  double maxError = -1, budgetMs = -1;
  std::string metric = "rmse";
};
nlohmann::json chooseSetting(const SettingChoice& choice, const Context& ctx, SceneDesc& scene, RenderSettings& settings,
                             TradePoint* picked = nullptr);

// --size WxH of a sweep (empty: defaultTradeSize).
void parseTradeSize(const std::string& text, const SceneDesc& scene, uint32_t& width, uint32_t& height);

// Non-zero when validation was fatal and saw messages (VKMARCH_VALIDATION=fatal).
int validationExitCode(const Context& ctx);
int validationExitCode(uint64_t messages);

}  // namespace vkm::cli
