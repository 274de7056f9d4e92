// Batch rendering through the CLI: animation frames equal single renders with the interpolated
// camera, shards partition the frames, resume skips complete frames and redoes broken ones, the
// summary matches the files, the watchdog stops a runaway frame; and job errors name the path.
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "batch/batch_runner.h"
#include "batch/job.h"
#include "batch/keyframes.h"
#include "core/error.h"
#include "support/cli_run.h"

namespace vkm::test {
namespace {

namespace fs = std::filesystem;

class BatchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("vkmarch-batch-" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string file(const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
  std::string scenes = std::string(VKMARCH_TEST_SOURCE_DIR) + "/../scenes/";
  fs::path dir;
};

std::string animationJob(const std::string& scenes, int frames, const std::string& ext = "exr") {
  return R"({"animations": [{"scene": ")" + scenes + R"(spheres.json", "output": "frames/f_%03d.)" + ext + R"(",
    "frames": [0, )" + std::to_string(frames - 1) + R"(], "width": 48, "height": 32,
    "camera": [{"frame": 0, "position": [0, 2.2, 7.5], "fov": 40}, {"frame": )" + std::to_string(frames - 1) +
         R"(, "position": [4, 3, 5], "fov": 30}]}]})";
}

bool sameImage(const std::string& a, const std::string& b) {
  OIIO::ImageBuf x(a), y(b);
  auto r = OIIO::ImageBufAlgo::compare(x, y, 0.0f, 0.0f);
  return !x.has_error() && !y.has_error() && r.nfail == 0 && r.nwarn == 0 && x.spec().width == y.spec().width;
}

// With two keys the spline's tangents are the chord, so the camera moves linearly: frame f of a
// 10-frame animation must equal a single render with position and fov at f/9 of the way.
TEST_F(BatchTest, AnimationFramesFollowTheKeyframes) {
  std::string job = file("job.json", animationJob(scenes, 10));
  CliRun r = runCli("batch " + job);
  ASSERT_EQ(r.status, 0) << r.output;
  for (int f = 0; f < 10; ++f) {
    double s = f / 9.0;
    glm::dvec3 p = glm::dvec3(0, 2.2, 7.5) + s * (glm::dvec3(4, 3, 5) - glm::dvec3(0, 2.2, 7.5));
    double fov = 40 + s * (30 - 40);
    char name[32];
    std::snprintf(name, sizeof name, "f_%03d.exr", f);
    std::string single = (dir / ("single_" + std::string(name))).string();
    // The same frame as a one-off render of a scene file with that camera.
    std::ifstream in(scenes + "spheres.json");
    nlohmann::json scene = nlohmann::json::parse(in);
    scene["camera"]["position"] = {p.x, p.y, p.z};
    scene["camera"]["fov"] = fov;
    scene["image"]["width"] = 48;
    scene["image"]["height"] = 32;
    std::string sceneFile = file("frame.json", scene.dump());
    CliRun one = runCli("render " + sceneFile + " -o " + single);
    ASSERT_EQ(one.status, 0) << one.output;
    EXPECT_TRUE(sameImage((dir / "frames" / name).string(), single)) << "frame " << f;
  }
}

TEST_F(BatchTest, ShardsAreDisjointAndCoverTheJob) {
  std::string job = file("job.json", animationJob(scenes, 10, "png"));
  std::set<std::string> seen;
  for (int i = 0; i < 3; ++i) {
    fs::remove_all(dir / "frames");
    CliRun r = runCli("batch " + job + " --shard " + std::to_string(i) + "/3");
    ASSERT_EQ(r.status, 0) << r.output;
    for (const auto& e : fs::directory_iterator(dir / "frames")) {
      EXPECT_TRUE(seen.insert(e.path().filename().string()).second) << "rendered twice: " << e.path();
      int frame = std::stoi(e.path().stem().string().substr(2));
      EXPECT_EQ(frame % 3, i);
    }
  }
  EXPECT_EQ(seen.size(), 10u);
  // The schedulers' variables select the same shards.
  fs::remove_all(dir / "frames");
  ASSERT_EQ(runCli("batch " + job, "SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=3").status, 0);
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir / "frames")) n += std::stoi(e.path().stem().string().substr(2)) % 3 == 1;
  EXPECT_EQ(n, 3u);
  EXPECT_NE(runCli("batch " + job, "JOB_COMPLETION_INDEX=0").status, 0);  // needs VKMARCH_SHARD_COUNT
}

TEST_F(BatchTest, ResumeSkipsCompleteFramesAndRedoesBrokenOnes) {
  std::string job = file("job.json", animationJob(scenes, 6, "png"));
  ASSERT_EQ(runCli("batch " + job).status, 0);
  fs::path truncated = dir / "frames" / "f_002.png", missing = dir / "frames" / "f_004.png";
  fs::resize_file(truncated, fs::file_size(truncated) / 2);  // as if copied half-way
  fs::remove(missing);
  std::string summary = (dir / "summary.json").string();
  CliRun r = runCli("batch " + job + " --resume --summary " + summary);
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(summary);
  nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s["rendered"], 2);
  EXPECT_EQ(s["skipped"], 4);
  for (const auto& f : s["frames"]) {
    std::string out = f["output"];
    bool redone = out.ends_with("f_002.png") || out.ends_with("f_004.png");
    EXPECT_EQ(f["skipped"].get<bool>(), !redone) << out;
    // The summary matches the files on disk.
    EXPECT_EQ(f["checksum"].get<std::string>(), fileChecksum(out)) << out;
    EXPECT_TRUE(outputComplete(out, 48, 32)) << out;
    EXPECT_FALSE(outputComplete(out, 32, 48)) << "an image of another size is not the frame: " << out;
  }
}

TEST_F(BatchTest, ResumeRedoesAFrameOfAnotherSize) {
  std::string small = file("small.json", animationJob(scenes, 2, "png"));
  ASSERT_EQ(runCli("batch " + small).status, 0);
  std::string job = animationJob(scenes, 2, "png");
  job.replace(job.find("\"width\": 48"), std::string("\"width\": 48").size(), "\"width\": 40");
  CliRun r = runCli("batch " + file("job.json", job) + " --resume");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("2 frames rendered, 0 already complete"), std::string::npos) << r.output;
  OIIO::ImageBuf frame((dir / "frames" / "f_001.png").string());
  ASSERT_TRUE(frame.read());
  EXPECT_EQ(frame.spec().width, 40);
}

TEST_F(BatchTest, WatchdogStopsARunawayFrame) {
  std::string job = file("job.json", R"({"renders": [{"scene": ")" + scenes +
                                         R"(whitted.json", "output": "slow.exr", "width": 4096, "height": 4096, "samples": 4096}]})");
  CliRun r = runCli("batch " + job + " --frame-timeout 0.5");
  EXPECT_EQ(r.status, 6) << r.output;
  EXPECT_NE(r.output.find("ran past --frame-timeout 0.5 s"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "slow.exr"));
}

TEST_F(BatchTest, HugeShardCountsAreNotCutTo32Bits) {
  std::string job = file("job.json", animationJob(scenes, 3, "png"));
  CliRun r = runCli("batch " + job + " --shard 0/4294967296");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("shard 0/4294967296, 1 frames rendered"), std::string::npos) << r.output;
  CliRun slurm = runCli("batch " + job, "SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=4294967297");
  ASSERT_EQ(slurm.status, 0) << slurm.output;
  EXPECT_NE(slurm.output.find("shard 1/4294967297, 1 frames rendered"), std::string::npos) << slurm.output;
  for (std::string bad : {"0/99999999999999999999", "0/0", "x/4", "-1/4"}) {
    CliRun b = runCli("batch " + job + " --shard " + bad);
    EXPECT_EQ(b.status, 1) << bad << ": " << b.output;
    EXPECT_EQ(std::count(b.output.begin(), b.output.end(), '\n'), 1) << b.output;
  }
  CliRun env = runCli("batch " + job, "SLURM_ARRAY_TASK_ID=99999999999999999999 SLURM_ARRAY_TASK_COUNT=4");
  EXPECT_EQ(env.status, 1) << env.output;
  EXPECT_NE(env.output.find("expected an integer (64 bits)"), std::string::npos) << env.output;
}

TEST_F(BatchTest, FrameNumbersAndPatternsAreBounded) {
  auto job = [&](const std::string& frames, const std::string& output = "f_%03d.png") {
    return file("job.json", R"({"animations": [{"scene": ")" + scenes + R"(sphere.json", "output": ")" + output +
                                R"(", "frames": )" + frames + "}]}");
  };
  struct Case {
    std::string frames, output, message;
  };
  const Case cases[] = {
      {"[9223372036854775806, 9223372036854775807]", "f_%03d.png", "each within +-1000000000000000"},
      {"[-9223372036854775808, 0]", "f_%03d.png", "each within +-1000000000000000"},
      {"[0, 18446744073709551615]", "f_%03d.png", "each within +-1000000000000000"},
      {"[0, 2000000]", "f_%03d.png", "more than 1000000 frames in one animation"},
      {"[0, 3]", "f_%4294967297d.png", "an animation's output needs one frame number such as %04d"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.frames + " " + c.output);
    auto start = std::chrono::steady_clock::now();
    CliRun r = runCli("batch " + job(c.frames, c.output));
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 20.0);
  }
}

TEST_F(BatchTest, AnimatedCameraLookingAlongUpIsRefused) {
  std::string job = file("job.json", R"({"animations": [{"scene": ")" + scenes + R"(sphere.json",
    "output": "f_%d.png", "frames": [0, 2], "camera": [{"frame": 0, "position": [0, 5, 0.001], "look_at": [0, 0, 0]},
    {"frame": 2, "position": [0, 5, 0], "look_at": [0, 0, 0]}]}]})");
  CliRun r = runCli("batch " + job);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("at frame 2 the camera looks along its up direction"), std::string::npos) << r.output;
}

TEST_F(BatchTest, OneFileReachedTwoWaysIsOneOutput) {
  fs::create_directories(dir / "out");
  fs::create_directory_symlink(dir / "out", dir / "link");
  std::string job = file("job.json", R"({"renders": [{"scene": ")" + scenes + R"(sphere.json", "output": "out/a.png"},
    {"scene": ")" + scenes + R"(sphere.json", "output": ")" + (dir / "link" / "a.png").string() + R"("}]})");
  CliRun r = runCli("batch " + job);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("/renders/1: writes"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("which /renders/0 writes too"), std::string::npos) << r.output;
}

TEST_F(BatchTest, NoFolderIsMadeForAJobThatFailsItsChecks) {
  std::string job = file("job.json", R"({"renders": [{"scene": ")" + scenes + R"(sphere.json", "output": "new/deep/a.png"},
    {"scene": ")" + scenes + R"(sphere.json", "output": "b.bmpx"}]})");
  CliRun r = runCli("batch " + job);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("unsupported output format '.bmpx'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "new"));
}

TEST_F(BatchTest, AFailedWriteEndsTheBatchWithAnErrorNotAnAbort) {
  // The output folder is replaced by a file 0.4 s after the batch made and checked it, so every
  // write fails; a frame (over a second here) takes long enough for that to happen first.
  std::string job = file("job.json", R"({"animations": [{"scene": ")" + scenes + R"(whitted.json",
    "output": "frames/f_%d.png", "frames": [0, 2], "width": 640, "height": 360, "samples": 4}]})");
  std::string frames = (dir / "frames").string();
  std::string saboteur =
      "(while [ ! -d " + frames + " ]; do sleep 0.02; done; sleep 0.4; rm -rf " + frames + "; touch " + frames + ") &";
  CliRun r = runCli("batch " + job, "", saboteur);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("vkmarch: error: " + frames + "/f_0.png: folder '" + frames + "' does not exist"),
            std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("terminate"), std::string::npos) << r.output;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << "left behind: " << e.path();
}

TEST_F(BatchTest, SignalsRemoveTheTemporariesInFlight) {
  // Many small frames: the writer threads are writing most of the time.
  std::string job = file("job.json", animationJob(scenes, 5000, "exr"));
  for (int trial = 0; trial < 3; ++trial) {
    SCOPED_TRACE(trial);
    fs::remove_all(dir / "frames");
    // SIGTERM once 20 frames are written (about 1 ms each), long before the 5000th.
    std::string folder = (dir / "frames").string();
    std::string command = std::string("VKMARCH_VALIDATION=fatal ") + VKMARCH_EXE + " batch " + job +
                          " 2>&1 & pid=$!; while [ $(ls " + folder + " 2>/dev/null | wc -l) -lt 20 ]; do sleep 0.02; done;" +
                          " kill -TERM $pid; wait $pid; echo status=$?";
    FILE* pipe = popen(command.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    CliRun r{0, ""};
    char buffer[4096];
    while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) r.output.append(buffer, n);
    pclose(pipe);
    EXPECT_NE(r.output.find("vkmarch: terminated (SIGTERM); unfinished output files removed"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("status=143"), std::string::npos) << r.output;
    size_t frames = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << "left behind: " << e.path();
      frames += e.path().extension() == ".exr";
    }
    EXPECT_GT(frames, 0u) << "the batch was stopped while it was writing";
  }
}

// A light's shape follows its light through an animation: position and, as its emission, intensity.
TEST_F(BatchTest, LightShapesFollowTheirLights) {
  file("lamp.json", R"({"objects": [{"type": "plane"}],
    "lights": [{"type": "point", "position": [0, 1, 0], "intensity": 1, "shape": {"type": "sphere", "radius": 0.2}}]})");
  JobDesc job = parseJob(R"({"animations": [{"scene": "lamp.json", "output": "f_%d.png", "frames": [0, 2],
    "lights": [{"light": 0, "keys": [{"frame": 0, "position": [0, 1, 0], "intensity": 1},
                                     {"frame": 2, "position": [2, 1, 0], "intensity": 0.5}]}]}]})",
                         (dir / "job.json").string());
  ASSERT_EQ(job.frames.size(), 3u);
  const SceneDesc& last = job.frames[2].scene;
  const PrimitiveDesc& shape = last.primitives[last.lights[0].shape.primitive];
  EXPECT_EQ(shape.center, glm::dvec3(2, 1, 0));
  EXPECT_EQ(last.materials[shape.material].emission, glm::dvec3(0.5));
  EXPECT_EQ(shape.shapeOfLight, 0u);
}

TEST(JobParsing, ErrorsNameTheJsonPath) {
  auto errorOf = [](const std::string& text) {
    try {
      parseJob(text, "job.json");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  std::string scene = std::string(VKMARCH_TEST_SOURCE_DIR) + "/../scenes/sphere.json";
  EXPECT_EQ(errorOf(R"({"renders": [{"scene": ")" + scene + R"(", "outptu": "a.png"}]})"),
            "job.json: /renders/0/outptu: unknown field; did you mean 'output'?");
  EXPECT_EQ(errorOf(R"({"animations": [{"scene": ")" + scene + R"(", "output": "a.png", "frames": [0, 3]}]})"),
            "job.json: /animations/0/output: an animation's output needs one frame number such as %04d, got 'a.png'");
  EXPECT_EQ(errorOf(R"({"animations": [{"scene": ")" + scene + R"(", "output": "a%d.png", "frames": [0, 3],
                        "camera": [{"frame": 2, "fov": 30}, {"frame": 1, "fov": 40}]}]})"),
            "job.json: /animations/0/camera/1/frame: keyframes must be in increasing frame order");
  EXPECT_EQ(errorOf(R"({"renders": [{"scene": ")" + scene + R"(", "output": "a.png", "width": 0}]})"),
            "job.json: /renders/0/width: must be in [1, 32768], got 0");
  EXPECT_NE(errorOf(R"({"renders": [{"scene": "nope.json", "output": "a.png"}]})").find("nope.json: cannot read file"),
            std::string::npos);
  EXPECT_EQ(errorOf("{}"), "job.json: /: a job needs renders or animations");
}

TEST(Keyframes, SplinePassesThroughKeysAndIsSmooth) {
  std::vector<Key<double>> keys = {{0, 0.0}, {10, 5.0}, {30, -5.0}};
  EXPECT_DOUBLE_EQ(interpolate(keys, 0), 0.0);
  EXPECT_DOUBLE_EQ(interpolate(keys, 10), 5.0);
  EXPECT_DOUBLE_EQ(interpolate(keys, 30), -5.0);
  EXPECT_DOUBLE_EQ(interpolate(keys, -5), 0.0);
  EXPECT_DOUBLE_EQ(interpolate(keys, 40), -5.0);
  // C1 at the middle key: one-sided slopes agree.
  double h = 1e-5;
  double left = (interpolate(keys, 10) - interpolate(keys, 10 - h)) / h;
  double right = (interpolate(keys, 10 + h) - interpolate(keys, 10)) / h;
  EXPECT_NEAR(left, right, 1e-3);
  EXPECT_NEAR(left, (-5.0 - 0.0) / 30.0, 1e-3);  // the Catmull-Rom tangent
}

}  // namespace
}  // namespace vkm::test

namespace vkm::test {
namespace {

// Small camera-only frames go many views to a frame; the images are the same as one by one.
TEST_F(BatchTest, ManyViewsInOneFrameEqualOneByOne) {
  std::string job = file("job.json", animationJob(scenes, 20, "exr"));
  CliRun batched = runCli("batch " + job + " --view-batching on");
  ASSERT_EQ(batched.status, 0) << batched.output;
  EXPECT_NE(batched.output.find("1 multi-view frame(s)"), std::string::npos) << batched.output;
  fs::rename(dir / "frames", dir / "batched");
  CliRun single = runCli("batch " + job + " --view-batching off");
  ASSERT_EQ(single.status, 0) << single.output;
  EXPECT_NE(single.output.find("0 multi-view frame(s)"), std::string::npos) << single.output;
  for (const auto& e : fs::directory_iterator(dir / "frames"))
    EXPECT_TRUE(sameImage(e.path().string(), (dir / "batched" / e.path().filename()).string())) << e.path();
}

}  // namespace
}  // namespace vkm::test

namespace vkm::test {
namespace {

// A job's frames carry their own settings: scene edits (`set`), quality presets, precision, AOVs
// and alpha, per render, per variant and per animation; each frame equals the render command
// with the same settings.
TEST_F(BatchTest, FramesCarryEditsQualityPrecisionAndAovs) {
  std::string spheres = scenes + "spheres.json";
  std::string job = file("job.json", R"({"renders": [{"scene": ")" + spheres + R"(", "output": "v_{variant}.exr",
      "width": 48, "height": 32, "aov": ["depth"], "alpha": true, "set": {"/materials/red/color": [0.1, 0.2, 0.9]},
      "variants": [{"name": "draft", "quality": "draft"},
                   {"name": "ref", "precision": "double", "set": {"/image/samples": 2}, "aov": ["normal", "id"]}]}],
    "animations": [{"scene": ")" + spheres + R"(", "output": "a_%d.png", "frames": [0, 2], "width": 48, "height": 32,
      "materials": [{"material": "red", "keys": [{"frame": 0, "color": [1, 0, 0]}, {"frame": 2, "color": [0, 0, 1]}]}],
      "camera": [{"frame": 0, "up": [0, 1, 0]}, {"frame": 2, "up": [0.5, 1, 0]}],
      "aov": ["albedo"]}]})");
  CliRun r = runCli("batch " + job);
  ASSERT_EQ(r.status, 0) << r.output;
  // Each variant equals `render` with the same edits and settings.
  // (A variant's `aov` replaces the render's, as its other fields do.)
  const std::string common = " --width 48 --height 32 --alpha --set '/materials/red/color=[0.1,0.2,0.9]'";
  CliRun a = runCli("render " + spheres + common + " --aov depth --quality draft -o " + (dir / "draft.exr").string());
  CliRun b = runCli("render " + spheres + common + " --aov normal,id --precision double --set /image/samples=2 -o " +
                    (dir / "ref.exr").string());
  ASSERT_EQ(a.status, 0) << a.output;
  ASSERT_EQ(b.status, 0) << b.output;
  EXPECT_TRUE(sameImage((dir / "v_draft.exr").string(), (dir / "draft.exr").string()));
  EXPECT_TRUE(sameImage((dir / "v_ref.exr").string(), (dir / "ref.exr").string()));
  OIIO::ImageBuf ref((dir / "v_ref.exr").string());
  ASSERT_TRUE(ref.init_spec(ref.name(), 0, 0));
  const OIIO::ImageSpec& spec = ref.spec();
  for (const char* ch : {"A", "normal.X", "id.id"}) EXPECT_GE(spec.channelindex(ch), 0) << ch;
  EXPECT_LT(spec.channelindex("depth.Z"), 0);
  EXPECT_EQ(spec.get_string_attribute("vkmarch:frame"), "/renders/0 variant ref");
  EXPECT_EQ(spec.get_string_attribute("vkmarch:settings").substr(0, 13), "double, 2 spp");
  // The animation: PNG frames with their albedo beside them; the keyed material turns from red to blue.
  for (int f = 0; f < 3; ++f) EXPECT_TRUE(fs::exists(dir / ("a_" + std::to_string(f) + "_albedo.png"))) << f;
  OIIO::ImageBuf first((dir / "a_0_albedo.png").string()), last((dir / "a_2_albedo.png").string());
  OIIO::ImageBufAlgo::PixelStats s0 = OIIO::ImageBufAlgo::computePixelStats(first), s2 = OIIO::ImageBufAlgo::computePixelStats(last);
  EXPECT_GT(s0.max[0], 0.99f) << "pure red somewhere at frame 0";
  EXPECT_GT(s2.max[2], 0.99f) << "pure blue somewhere at frame 2";
  EXPECT_FALSE(sameImage((dir / "a_0.png").string(), (dir / "a_1.png").string()));
  // Bad settings name their JSON path.
  std::string bad = file("bad.json", R"({"renders": [{"scene": ")" + spheres + R"(", "output": "x.png",
      "variants": [{"name": "a"}]}]})");
  CliRun e = runCli("batch " + bad);
  EXPECT_EQ(e.status, 1);
  EXPECT_NE(e.output.find("bad.json: /renders/0/output: a render with variants needs {variant} in its output"), std::string::npos) << e.output;
  std::string bad2 = file("bad2.json", R"({"renders": [{"scene": ")" + spheres + R"(", "output": "x.jpg", "alpha": true,
      "aov": ["depth", "colour"]}]})");
  e = runCli("batch " + bad2);
  EXPECT_NE(e.output.find("bad2.json: /renders/0/aov/1: expected one of depth, normal"), std::string::npos) << e.output;
  std::string bad3 = file("bad3.json", R"({"renders": [{"scene": ")" + spheres + R"(", "output": "x.jpg", "alpha": true}]})");
  e = runCli("batch " + bad3);
  EXPECT_NE(e.output.find("bad3.json: /renders/0/alpha: " + (dir / "x.jpg").string() + ": '.jpg' files have no alpha channel"), std::string::npos) << e.output;
}

}  // namespace
}  // namespace vkm::test

namespace vkm::test {
namespace {

// The shipped example job is valid: 48 turntable frames and 3 variants of a still.
TEST_F(BatchTest, TheExampleJobParses) {
  JobDesc job = loadJob(scenes + "examples/turntable.json");
  ASSERT_EQ(job.frames.size(), 51u);
  const FrameTask& reference = job.frames[2];  // renders come first
  EXPECT_EQ(fs::path(reference.output).filename(), "still_reference.exr");
  EXPECT_EQ(reference.precision, Precision::Double);
  EXPECT_EQ(reference.scene.samplesPerPixel, 256u);  // the preset's
  EXPECT_EQ(reference.aovs.size(), 4u);
  EXPECT_EQ(fs::path(job.frames.back().output).filename(), "frame_047.png");
}

// --contact-sheet: every frame as a thumbnail on one image, a grid ceil(sqrt(n)) wide.
TEST_F(BatchTest, ContactSheetHoldsEveryFrame) {
  std::string job = file("job.json", animationJob(scenes, 5, "png"));
  fs::path sheet = dir / "sheet.png";
  CliRun r = runCli("batch " + job + " --contact-sheet " + sheet.string());
  ASSERT_EQ(r.status, 0) << r.output;
  OIIO::ImageBuf s(sheet.string());
  ASSERT_TRUE(s.read());
  // 5 frames of 48 x 32 scaled to 256 wide (171 high): 3 columns, 2 rows, 4-pixel gaps, 18-pixel labels.
  EXPECT_EQ(s.spec().width, 3 * (256 + 4) + 4);
  EXPECT_EQ(s.spec().height, 2 * (171 + 18 + 4) + 4);
  // The first thumbnail is the first frame, scaled.
  OIIO::ImageBuf frame((dir / "frames/f_000.png").string());
  OIIO::ImageBufAlgo::PixelStats a = OIIO::ImageBufAlgo::computePixelStats(frame);
  OIIO::ImageBuf cell = OIIO::ImageBufAlgo::cut(s, OIIO::ROI(4, 260, 4, 175));
  OIIO::ImageBufAlgo::PixelStats b = OIIO::ImageBufAlgo::computePixelStats(cell);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(b.avg[size_t(c)], a.avg[size_t(c)], 0.02) << c;
}

// --video: the frames in job order as H.264 at --fps, decoded back by ffmpeg; a container it
// does not write is refused before anything renders.
TEST_F(BatchTest, VideoHoldsEveryFrameInOrder) {
  if (std::system("command -v ffmpeg >/dev/null && command -v ffprobe >/dev/null") != 0)
    GTEST_SKIP() << "ffmpeg is not installed (cmake/setup.sh installs it)";
  std::string job = file("job.json", animationJob(scenes, 5, "png"));
  fs::path gif = dir / "v.gif";
  CliRun refused = runCli("batch " + job + " --video " + gif.string());
  EXPECT_EQ(refused.status, 1);
  EXPECT_NE(refused.output.find("v.gif: a video is written as .mp4, .mov or .mkv"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(dir / "frames"));
  fs::path video = dir / "v.mp4";
  CliRun r = runCli("batch " + job + " --video " + video.string() + " --fps 10");
  ASSERT_EQ(r.status, 0) << r.output;
  std::string probe = (dir / "probe.txt").string();
  ASSERT_EQ(std::system(("ffprobe -v error -select_streams v:0 -count_frames -show_entries "
                         "stream=width,height,nb_read_frames,r_frame_rate,codec_name -of csv=p=0 " +
                         video.string() + " > " + probe)
                            .c_str()),
            0);
  std::string streams;
  std::getline(std::ifstream(probe), streams);
  EXPECT_EQ(streams, "h264,48,32,10/1,5");
  // Frame 3 of the video is frame 3 of the job, up to H.264's loss (means within 2 %).
  fs::path decoded = dir / "decoded_3.png";
  ASSERT_EQ(std::system(("ffmpeg -v error -y -i " + video.string() + " -vf 'select=eq(n\\,3)' -frames:v 1 " +
                         decoded.string())
                            .c_str()),
            0);
  OIIO::ImageBuf want((dir / "frames/f_003.png").string()), got(decoded.string());
  OIIO::ImageBufAlgo::PixelStats a = OIIO::ImageBufAlgo::computePixelStats(want);
  OIIO::ImageBufAlgo::PixelStats b = OIIO::ImageBufAlgo::computePixelStats(got);
  ASSERT_EQ(got.spec().width, 48);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(b.avg[size_t(c)], a.avg[size_t(c)], 0.02) << c;
  OIIO::ImageBuf other((dir / "frames/f_000.png").string());
  OIIO::ImageBufAlgo::CompareResults same = OIIO::ImageBufAlgo::compare(got, want, 0.1f, 0.1f);
  OIIO::ImageBufAlgo::CompareResults first = OIIO::ImageBufAlgo::compare(got, other, 0.1f, 0.1f);
  EXPECT_LT(same.meanerror, first.meanerror);  // and not frame 0
}

}  // namespace
}  // namespace vkm::test

namespace vkm::test {
namespace {

// Object keys rotate and scale about the object's centre: frame 1 of a 0 -> 90 degree, 1 -> 2
// scale animation is the scene with the box rotated 45 degrees and scaled 1.5 by its transform.
TEST_F(BatchTest, ObjectKeysRotateAndScale) {
  auto sceneWith = [](const std::string& transform) {
    return R"({"image": {"width": 40, "height": 30, "samples": 1},
      "camera": {"position": [2, 2.5, 4], "look_at": [0, 0, 0], "fov": 45},
      "objects": [{"type": "plane", "point": [0, -1.5, 0]},
                  {"type": "box", "center": [0, 0, 0], "size": [1.6, 0.4, 0.8])" + transform + R"(}],
      "lights": [{"type": "point", "position": [2, 4, 3]}]})";
  };
  std::string animated = file("animated.json", sceneWith(""));
  std::string turned = file("turned.json", sceneWith(R"(, "transform": {"rotate": [0, 45, 0], "scale": 1.5})"));
  std::string job = file("job.json", R"({"animations": [{"scene": ")" + animated + R"(", "output": "f_%d.exr",
    "frames": [0, 2], "objects": [{"object": 1, "keys": [{"frame": 0, "rotate": [0, 0, 0], "scale": 1},
                                                        {"frame": 2, "rotate": [0, 90, 0], "scale": 2}]}]}]})");
  CliRun r = runCli("batch " + job);
  ASSERT_EQ(r.status, 0) << r.output;
  CliRun single = runCli("render " + turned + " -o " + (dir / "turned.exr").string());
  ASSERT_EQ(single.status, 0) << single.output;
  EXPECT_TRUE(sameImage((dir / "f_1.exr").string(), (dir / "turned.exr").string()));
  EXPECT_FALSE(sameImage((dir / "f_0.exr").string(), (dir / "f_1.exr").string()));
}

}  // namespace
}  // namespace vkm::test
