// The speed/accuracy tools and the caches through the CLI, as users run them: compare's metrics,
// heat map and exit status; a sweep's files; a --max-error pick checked against an independent
// reference; caches shared by concurrent processes, corrupt entries rebuilt; a knob change that
// compiles nothing; cold set-up kept out of frame times.
#include <gtest/gtest.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "support/cli_run.h"

namespace vkm::test {
namespace {

namespace fs = std::filesystem;

class AccuracyCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("vkmarch-accuracy-" + std::to_string(getpid()) + "-" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
    // One Mesa shader cache for these tests' processes, so each cold JIT is paid once; the tests
    // that measure a cold JIT unset it (then --cache-dir puts Mesa's cache in a fresh folder).
    setenv("MESA_SHADER_CACHE_DIR", (fs::temp_directory_path() / "vkmarch-cli-test-mesa-cache").c_str(), 1);
  }
  void TearDown() override {
    fs::remove_all(dir);
    unsetenv("MESA_SHADER_CACHE_DIR");
  }
  std::string path(const std::string& name) const { return (dir / name).string(); }
  std::string scene(const std::string& text) const {
    std::ofstream(dir / "scene.json") << text;
    return path("scene.json");
  }
  std::string cache() const { return " --cache-dir " + path("cache"); }
  static nlohmann::json readJson(const std::string& file) { return nlohmann::json::parse(std::ifstream(file)); }
  std::string scenes = std::string(VKMARCH_TEST_SOURCE_DIR) + "/../scenes/";
  fs::path dir;
};

TEST_F(AccuracyCliTest, CompareReportsMetricsHeatMapAndBound) {
  std::string small = " --width 64 --height 36";
  ASSERT_EQ(runCli("render " + scenes + "spheres.json" + small + " -o " + path("a.exr")).status, 0);
  ASSERT_EQ(runCli("render " + scenes + "spheres.json" + small + " --spp 16 -o " + path("b.exr")).status, 0);
  CliRun loose = runCli("compare " + path("a.exr") + " " + path("b.exr") + " --json " + path("m.json") + " --heatmap " +
                        path("heat.png") + " --max-error 1");
  ASSERT_EQ(loose.status, 0) << loose.output;
  nlohmann::json j = readJson(path("m.json"));
  double rmse = j["metrics"]["rmse"];
  EXPECT_GT(rmse, 0.0);
  EXPECT_TRUE(j["bound"]["holds"].get<bool>());
  auto heat = OIIO::ImageInput::open(path("heat.png"));
  ASSERT_TRUE(heat);
  EXPECT_GT(heat->spec().width, 64);  // the image and its colour bar
  EXPECT_EQ(heat->spec().height, 36);
  CliRun tight = runCli("compare " + path("a.exr") + " " + path("b.exr") + " --max-error " + std::to_string(rmse / 2));
  EXPECT_EQ(tight.status, 2) << tight.output;
  EXPECT_NE(tight.output.find("EXCEEDS"), std::string::npos);
  CliRun same = runCli("compare " + path("a.exr") + " " + path("a.exr") + " --max-error 0 --metric max");
  EXPECT_EQ(same.status, 0) << same.output;
  CliRun missing = runCli("compare " + path("a.exr") + " " + path("none.exr"));
  EXPECT_EQ(missing.status, 1) << missing.output;
}

TEST_F(AccuracyCliTest, TradeWritesTableJsonPlotAndReport) {
  CliRun r = runCli("trade " + scenes + "whitted.json --size 48x27 --frames 1 --reference-spp 16 --knobs spp,warn-samples,max-depth --out " +
                    path("t") + cache());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* f : {"trade.csv", "trade.json", "pareto.png", "report.md", "reference.exr", "error.png", "worst_1.png"})
    EXPECT_TRUE(fs::exists(dir / "t" / f)) << f;
  nlohmann::json j = readJson(path("t/trade.json"));
  ASSERT_GT(j["points"].size(), 10u);
  int front = 0, scene = 0, combos = 0, presets = 0;
  for (const auto& p : j["points"]) {
    front += p["pareto"].get<bool>();
    scene += p["group"] == "scene";
    combos += p["group"] == "combination";
    presets += p["group"] == "preset";
    EXPECT_GT(p["dispatch_ms"].get<double>(), 0.0);
    EXPECT_GE(p["error"]["rmse"].get<double>(), 0.0);
  }
  EXPECT_EQ(scene, 1);
  EXPECT_EQ(presets, 2);
  EXPECT_GT(combos, 0);
  EXPECT_GT(front, 1);
  std::ifstream csv(path("t/trade.csv"));
  size_t lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, j["points"].size() + 1);
  std::ifstream md(path("t/report.md"));
  std::string report((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  EXPECT_NE(report.find("![Pareto plot](pareto.png)"), std::string::npos);
  EXPECT_NE(report.find("| setting |"), std::string::npos);
  // A second sweep takes the reference from the cache.
  CliRun again = runCli("trade " + scenes + "whitted.json --size 48x27 --frames 1 --reference-spp 16 --knobs spp --no-combinations --out " +
                        path("t2") + cache());
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_TRUE(readJson(path("t2/trade.json"))["reference"]["cached"].get<bool>());
}

// --max-error picks from the trade table; the pick's error, measured against an independent
// reference (another seed, twice the samples), holds the bound.
TEST_F(AccuracyCliTest, MaxErrorPickHoldsAgainstAnIndependentReference) {
  struct Case { const char* scene; const char* knobs; double bound; };
  for (Case c : {Case{"spheres.json", "spp", 0.006}, Case{"sdf.json", "spp,sdf-max-steps", 0.01}}) {
    std::string size = " --width 80 --height 45";
    CliRun t = runCli("trade " + scenes + c.scene + " --size 80x45 --frames 1 --knobs " + c.knobs + " --out " + path("t") + cache());
    ASSERT_EQ(t.status, 0) << t.output;
    CliRun pick = runCli("render " + scenes + c.scene + size + " --max-error " + std::to_string(c.bound) + " -o " +
                         path("pick.exr") + " --stats " + path("s.json") + cache());
    ASSERT_EQ(pick.status, 0) << pick.output;
    nlohmann::json choice = readJson(path("s.json"))["choice"];
    EXPECT_EQ(choice["table"], "cached") << c.scene;
    EXPECT_LE(choice["measured_error"].get<double>(), c.bound);
    ASSERT_EQ(runCli("render " + scenes + c.scene + size + " --quality reference --spp 512 --seed 4242 -o " + path("ref.exr")).status, 0);
    CliRun check = runCli("compare " + path("pick.exr") + " " + path("ref.exr") + " --max-error " + std::to_string(c.bound));
    EXPECT_EQ(check.status, 0) << c.scene << ": " << choice.dump() << "\n" << check.output;
    // A bound nothing meets is refused, naming the closest setting.
    CliRun impossible = runCli("render " + scenes + c.scene + size + " --max-error 1e-9 -o " + path("no.exr") + cache());
    EXPECT_EQ(impossible.status, 1) << impossible.output;
    EXPECT_NE(impossible.output.find("closest"), std::string::npos) << impossible.output;
    EXPECT_FALSE(fs::exists(path("no.exr")));
  }
}

// A batch takes --quality presets and --max-error picks per scene file, from its trade table.
TEST_F(AccuracyCliTest, BatchTakesPresetsAndPicks) {
  std::ofstream(path("job.json")) << R"({"renders": [{"scene": ")" + scenes + R"(spheres.json", "output": "a.exr", "width": 64, "height": 36}]})";
  CliRun t = runCli("trade " + scenes + "spheres.json --size 64x36 --frames 1 --knobs spp --no-combinations --out " + path("t") + cache());
  ASSERT_EQ(t.status, 0) << t.output;
  CliRun pick = runCli("batch " + path("job.json") + " --max-error 0.01" + cache());
  ASSERT_EQ(pick.status, 0) << pick.output;
  EXPECT_NE(pick.output.find("chose '"), std::string::npos) << pick.output;
  EXPECT_NE(pick.output.find("(trade table from the cache)"), std::string::npos) << pick.output;
  ASSERT_EQ(runCli("render " + scenes + "spheres.json --width 64 --height 36 --quality reference --seed 31 -o " + path("r.exr")).status, 0);
  EXPECT_EQ(runCli("compare " + path("a.exr") + " " + path("r.exr") + " --max-error 0.01").status, 0);
  CliRun draft = runCli("batch " + path("job.json") + " --quality draft" + cache());
  EXPECT_EQ(draft.status, 0) << draft.output;
}

// Four renders start at once on an empty cache folder: all succeed; the next one compiles nothing.
TEST_F(AccuracyCliTest, ConcurrentProcessesShareTheCache) {
  std::string render = std::string(VKMARCH_EXE) + " render " + scenes + "box.json --width 32 --height 18" + cache();
  std::string script;
  for (int i = 0; i < 4; ++i) script += render + " -o " + path("c" + std::to_string(i) + ".png") + " > /dev/null 2>&1 & ";
  script += "fail=0; for j in $(jobs -p); do wait $j || fail=1; done; exit $fail";
  EXPECT_EQ(std::system(("VKMARCH_VALIDATION=fatal bash -c '" + script + "'").c_str()), 0);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(fs::exists(path("c" + std::to_string(i) + ".png")));
  CliRun next = runCli("render " + scenes + "box.json --width 32 --height 18 -o " + path("d.png") + " --stats " +
                       path("s.json") + cache());
  ASSERT_EQ(next.status, 0) << next.output;
  nlohmann::json shader = readJson(path("s.json"))["shader"];
  EXPECT_EQ(shader["spirv"], "disk");
  EXPECT_EQ(shader["glslang_compiles"], 0);
}

// Every entry overwritten with garbage: the render still succeeds, recompiles, and rewrites them.
TEST_F(AccuracyCliTest, CorruptEntriesAreIgnoredAndRebuilt) {
  std::string render = "render " + scenes + "box.json --width 32 --height 18 -o " + path("o.png") + " --stats " +
                       path("s.json") + cache();
  ASSERT_EQ(runCli(render).status, 0);
  int corrupted = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir / "cache"))
    if (e.path().extension() == ".bin") {
      std::ofstream(e.path(), std::ios::binary | std::ios::trunc) << "garbage, not an entry";
      ++corrupted;
    }
  EXPECT_GE(corrupted, 2);  // SPIR-V and the pipeline cache
  CliRun r = runCli(render);
  ASSERT_EQ(r.status, 0) << r.output;
  nlohmann::json shader = readJson(path("s.json"))["shader"];
  EXPECT_EQ(shader["spirv"], "compiled");
  EXPECT_GE(shader["cache"]["rejected"].get<int>(), 1);
  ASSERT_EQ(runCli(render).status, 0);
  EXPECT_EQ(readJson(path("s.json"))["shader"]["spirv"], "disk");
}

// A new spp, depth and Warn budget reuse the compiled shader: nothing compiled, and the driver's
// JIT comes from its cache (a fraction of the first run's).
TEST_F(AccuracyCliTest, KnobChangesCompileNothing) {
  unsetenv("MESA_SHADER_CACHE_DIR");
  std::string base = "render " + scenes + "whitted.json --width 32 --height 18 -o " + path("w.png") + " --stats " + path("s.json") + cache();
  ASSERT_EQ(runCli(base + " --spp 1 --max-depth 2").status, 0);
  nlohmann::json first = readJson(path("s.json"));
  EXPECT_EQ(first["shader"]["spirv"], "compiled");
  ASSERT_EQ(runCli(base + " --spp 7 --max-depth 5 --warn-samples 3 --sdf-max-steps 99 --light-cutoff 0.001").status, 0);
  nlohmann::json second = readJson(path("s.json"));
  EXPECT_EQ(second["shader"]["spirv"], "disk");
  EXPECT_EQ(second["shader"]["glslang_compiles"], 0);
  EXPECT_LT(second["times_ms"]["jit"].get<double>(), first["times_ms"]["jit"].get<double>() / 3);
}

// A one-frame render traces meshes in packets only once their shader is cached (its cold JIT
// costs more than packets save on one frame); --mesh-packets on takes them anyway, and caches
// them for the next render. At lavapipe's native width: packets need 8-lane subgroups.
TEST_F(AccuracyCliTest, OneFrameRendersTakePacketsOnlyWhenTheirShaderIsCached) {
  std::string knot = scene(R"({"image": {"width": 48, "height": 32},
    "camera": {"position": [0, 0.5, 4], "look_at": [0, 0, 0]},
    "objects": [{"type": "mesh", "generator": {"type": "torus_knot", "triangles": 2000}}],
    "lights": [{"type": "directional", "direction": [-0.3, -1, -0.5]}]})");
  auto render = [&](const std::string& packets) {
    CliRun r = runCli("render " + knot + " -o " + path("k.png") + " --stats " + path("s.json") + cache() +
                      " --cpu-vector-width native" + packets);
    EXPECT_EQ(r.status, 0) << r.output;
    return readJson(path("s.json"))["mesh"];
  };
  nlohmann::json cold = render("");
  EXPECT_FALSE(cold["packets"].get<bool>());
  EXPECT_TRUE(cold["packets_skipped_cold"].get<bool>());
  nlohmann::json forced = render(" --mesh-packets on");
  if (!forced["packets"].get<bool>()) GTEST_SKIP() << "the device traces no packets (no 8-lane subgroups)";
  nlohmann::json cached = render("");
  EXPECT_TRUE(cached["packets"].get<bool>());
  EXPECT_FALSE(cached["packets_skipped_cold"].get<bool>());
  EXPECT_FALSE(render(" --mesh-packets off")["packets"].get<bool>());
}

// A small one-frame render on lavapipe runs it at 128 bits (half the JIT) with a Mesa shader cache of
// its own, a bigger frame or --cpu-vector-width native at lavapipe's width, and LP_NATIVE_VECTOR_WIDTH
// set by the user wins over auto. The pixels are the same at both widths.
TEST_F(AccuracyCliTest, SmallOneFrameRendersJitNarrowInACacheOfTheirOwn) {
  unsetenv("MESA_SHADER_CACHE_DIR");  // --cache-dir puts Mesa's caches in it
  auto render = [&](const std::string& options, const std::string& image, const std::string& env = "") {
    CliRun r = runCli("render " + scenes + "spheres.json --device cpu -o " + path(image) + " --stats " + path("s.json") +
                          cache() + options, env);
    EXPECT_EQ(r.status, 0) << r.output;
    return readJson(path("s.json"));
  };
  nlohmann::json small = render(" --width 64 --height 36", "narrow.exr");
  if (small["device"]["type"] != "CPU" || small["cpu_vector_width"] == "native")
    GTEST_SKIP() << "not lavapipe on a CPU with vectors wider than 128 bits: " << small["device"]["name"];
  EXPECT_EQ(small["cpu_vector_width"], 128);
  EXPECT_NE(small["device"]["name"].get<std::string>().find("128 bits"), std::string::npos) << small["device"];
  EXPECT_FALSE(fs::is_empty(dir / "cache" / "mesa-w128")) << "the narrow code is cached apart";

  nlohmann::json native = render(" --width 64 --height 36 --cpu-vector-width native", "native.exr");
  EXPECT_EQ(native["cpu_vector_width"], "native");
  EXPECT_EQ(native["device"]["name"].get<std::string>().find("128 bits"), std::string::npos) << native["device"];
  EXPECT_TRUE(fs::exists(dir / "cache" / "mesa")) << "native code goes to Mesa's folder for --cache-dir";
  CliRun same = runCli("compare " + path("narrow.exr") + " " + path("native.exr") + " --metric max --max-error 0");
  EXPECT_EQ(same.status, 0) << same.output;

  // 2001 x 1000 x 2 samples: just over auto's 4M.
  EXPECT_EQ(render(" --width 2001 --height 1000 --spp 2", "big.exr")["cpu_vector_width"], "native");
  EXPECT_EQ(render(" --width 64 --height 36", "env.exr", "LP_NATIVE_VECTOR_WIDTH=256")["cpu_vector_width"], "native");
}

// A cold bench pays compile and JIT in set-up, reported apart; the first frame is an ordinary frame.
TEST_F(AccuracyCliTest, ColdSetUpStaysOutOfFrameTimes) {
  CliRun r = runCli("bench " + scenes + "spheres.json --cold --width 64 --height 36 --frames 3 --warmup 1 --json " + path("b.json"));
  ASSERT_EQ(r.status, 0) << r.output;
  nlohmann::json s = readJson(path("b.json"))["scenes"][0];
  EXPECT_TRUE(s["cold"].get<bool>());
  EXPECT_EQ(s["spirv"], "compiled");
  double jit = s["jit_ms"], first = s["first_frame_ms"], frame = s["frame_ms"]["median"];
  EXPECT_GT(jit, first) << "the JIT of a cold pipeline costs more than a 64x36 frame";
  EXPECT_LT(first, 5 * frame + 50) << "the first frame still pays set-up";
}

}  // namespace
}  // namespace vkm::test
