// Command-line options that change what is rendered and how, through the CLI: `--set
// /json/pointer=value` (an edited field renders exactly as the same value written in the file, and
// every malformed or dangling edit is one line naming it, exit 1), `--threads`, and the metadata
// written images carry (`--reproducible`).
#include <gtest/gtest.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/cli_fixture.h"

namespace {

namespace fs = std::filesystem;
using vkm::test::CliRun;
using vkm::test::runCli;
using SceneOverridesTest = vkm::test::CliFixture;

std::string sceneText(const std::string& fov, const std::string& radius, const std::string& material,
                      const std::string& intensity, const std::string& extraObject) {
  return R"({"image": {"width": 40, "height": 24, "samples": 1},
    "camera": {"position": [0, 1, 5], "look_at": [0, 0.5, 0], "fov": )" + fov + R"(},
    "materials": {"white": {"color": 0.9}, "red": {"color": [0.9, 0.1, 0.1], "ks": 0.5}},
    "objects": [{"type": "sphere", "center": [0, 0.6, 0], "radius": )" + radius + R"(, "material": ")" + material + R"("},
                {"type": "plane", "material": "white"})" + extraObject + R"(],
    "lights": [{"type": "point", "position": [3, 4, 3], "intensity": )" + intensity + R"(}]})";
}

bool sameImage(const fs::path& a, const fs::path& b) {
  OIIO::ImageBuf x(a.string()), y(b.string());
  auto r = OIIO::ImageBufAlgo::compare(x, y, 0.0f, 0.0f);
  return !x.has_error() && !y.has_error() && x.spec().width == y.spec().width && r.nfail == 0 && r.nwarn == 0;
}

TEST_F(SceneOverridesTest, EditedFieldsRenderAsTheSameValuesInTheFile) {
  std::string base = scene("base.json", sceneText("40", "0.6", "white", "1", ""));
  const char* sphere = R"({"type": "sphere", "center": [1.2, 0.3, 0.5], "radius": 0.3, "material": "red"})";
  std::string edited = scene("edited.json", sceneText("25", "0.7", "red", "[1, 0.5, 0.25]", std::string(", ") + sphere));
  CliRun a = runCli("render " + base + " --set /camera/fov=25 --set /objects/0/radius=0.7 --set /objects/0/material=red" +
                    " --set '/lights/0/intensity=[1, 0.5, 0.25]' --set '/objects/-=" + sphere + "' -o " +
                    (dir / "a.exr").string());
  ASSERT_EQ(a.status, 0) << a.output;
  CliRun b = runCli("render " + edited + " -o " + (dir / "b.exr").string());
  ASSERT_EQ(b.status, 0) << b.output;
  EXPECT_TRUE(sameImage(dir / "a.exr", dir / "b.exr"));
  // And the edits did something: the unedited scene differs.
  CliRun c = runCli("render " + base + " -o " + (dir / "c.exr").string());
  ASSERT_EQ(c.status, 0) << c.output;
  EXPECT_FALSE(sameImage(dir / "a.exr", dir / "c.exr"));
  // An index edits that element: the appended sphere is /objects/2.
  CliRun d = runCli("render " + edited + " --set /objects/2/radius=0.3 -o " + (dir / "d.exr").string());
  ASSERT_EQ(d.status, 0) << d.output;
  EXPECT_TRUE(sameImage(dir / "b.exr", dir / "d.exr"));
}

TEST_F(SceneOverridesTest, BadEditsAreOneLineNamingTheEdit) {
  std::string s = scene("a.json", sceneText("40", "0.6", "white", "1", ""));
  expectFailure("render " + s + " --set camera/fov=20", "--set 'camera/fov=20': the pointer must start with '/'");
  expectFailure("render " + s + " --set /camera/fov", "--set '/camera/fov': expected /json/pointer=value");
  expectFailure("render " + s + " --set /camera/fov=", "--set '/camera/fov=': no value after '='");
  expectFailure("render " + s + " --set /camera/fov=1e999", "number out of range (numbers must be finite)");
  // Edits are validated as the file is: a misspelt field gets the nearest name, a wrong type says so.
  expectFailure("render " + s + " --set /camera/fvo=20", "a.json: /camera/fvo: unknown field; did you mean 'fov'?");
  expectFailure("render " + s + " --set /camera/fov=wide", "a.json: /camera/fov: expected a number, got a string");
  expectFailure("render " + s + " --set /camra/fov=20", "a.json: /camra/fov: scene edit: /camra is not in the scene");
  expectFailure("render " + s + " --set /objects/5/radius=1", "a.json: /objects/5/radius: scene edit: /objects/5 is not in the scene");
  expectFailure("render " + s + " --set /objects/9=1", "a.json: /objects/9: scene edit: index 9 is past the end of /objects (2 elements");
  expectFailure("render " + s + " --set /objects/x=1", "a.json: /objects/x: scene edit: 'x' is not an index of the array /objects");
  expectFailure("render " + s + " --set /camera/fov/x=1", "a.json: /camera/fov/x: scene edit: /camera/fov is a number, not an object or array");
  // The built-in default scene takes edits too.
  expectFailure("render --set /camera/fvo=20", "<built-in default scene>: /camera/fvo: unknown field");
}

// --threads N is the process's count (lavapipe's through LP_NUM_THREADS, and the host's), as
// --stats reports; the image does not depend on it.
TEST_F(SceneOverridesTest, ThreadsSetTheCountAndKeepTheImage) {
  std::string s = scene("a.json", sceneText("40", "0.6", "white", "1", ""));
  for (int n : {1, 3}) {
    std::string tag = std::to_string(n);
    CliRun r = runCli("render " + s + " --threads " + tag + " --stats " + (dir / ("s" + tag + ".json")).string() +
                      " -o " + (dir / ("t" + tag + ".exr")).string());
    ASSERT_EQ(r.status, 0) << r.output;
    nlohmann::json stats = nlohmann::json::parse(std::ifstream(dir / ("s" + tag + ".json")));
    EXPECT_EQ(stats["threads"], n);
  }
  EXPECT_TRUE(sameImage(dir / "t1.exr", dir / "t3.exr"));
  // Without the flag, LP_NUM_THREADS is the count.
  CliRun r = runCli("render " + s + " --stats " + (dir / "s.json").string() + " -o " + (dir / "t.exr").string(),
                    "LP_NUM_THREADS=2");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(dir / "s.json"))["threads"], 2);
  expectFailure("render " + s + " --threads 0", "--threads: Value 0 not in range 1 to 1024", 1, "", {".exr"});
}

std::string fileBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// An image records its making: software, scene, edits, settings, device and the camera (EXR
// worldToCamera and worldToNDC); --reproducible fixes DateTime (SOURCE_DATE_EPOCH, else 1970) and
// leaves out the render time, so two renders are the same bytes.
TEST_F(SceneOverridesTest, ImagesRecordHowTheyWereMade) {
  std::string s = scene("a.json", sceneText("40", "0.6", "white", "1", ""));
  fs::path a = dir / "a.exr", b = dir / "b.exr", timed = dir / "t.exr", png = dir / "p.png";
  for (const fs::path& out : {a, b})
    ASSERT_EQ(runCli("render " + s + " --reproducible --set /camera/fov=35 -o " + out.string()).status, 0);
  EXPECT_EQ(fileBytes(a), fileBytes(b)) << "identical renders with --reproducible must be identical files";
  ASSERT_EQ(runCli("render " + s + " --set /camera/fov=35 -o " + timed.string()).status, 0);
  ASSERT_EQ(runCli("render " + s + " -o " + png.string()).status, 0);

  auto in = OIIO::ImageInput::open(a.string());
  ASSERT_TRUE(in);
  const OIIO::ImageSpec& spec = in->spec();
  auto text = [](const OIIO::ImageSpec& sp, const char* name) { return std::string(sp.get_string_attribute(name)); };
  EXPECT_EQ(text(spec, "Software").substr(0, 8), "vkmarch ") << text(spec, "Software");
  EXPECT_EQ(spec.get_string_attribute("vkmarch:scene"), s);
  EXPECT_EQ(spec.get_string_attribute("vkmarch:set"), "--set /camera/fov=35");
  EXPECT_EQ(text(spec, "vkmarch:settings").substr(0, 32), "float, 1 spp, 40x24, max depth 5") << text(spec, "vkmarch:settings");
  EXPECT_FALSE(spec.get_string_attribute("vkmarch:device").empty());
  EXPECT_EQ(text(spec, "DateTime"), "1970:01:01 00:00:00");
  EXPECT_EQ(spec.find_attribute("vkmarch:render_ms"), nullptr);
  // The camera: position (0, 1, 5) looking at (0, 0.5, 0), fov 35 (the edit), aspect 40/24.
  glm::mat4 view(glm::lookAt(glm::dvec3(0, 1, 5), glm::dvec3(0, 0.5, 0), glm::dvec3(0, 1, 0)));
  glm::mat4 ndc(glm::perspective(glm::radians(35.0), 40.0 / 24.0, 0.01, 1e4) * glm::dmat4(view));
  float m[16];
  ASSERT_TRUE(spec.getattribute("worldtocamera", OIIO::TypeMatrix44, m));
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(m[i], (&view[0][0])[i], 1e-6) << "worldToCamera[" << i << "]";
  ASSERT_TRUE(spec.getattribute("worldtoscreen", OIIO::TypeMatrix44, m));
  for (int i = 0; i < 16; ++i) EXPECT_NEAR(m[i], (&ndc[0][0])[i], 1e-5) << "worldToNDC[" << i << "]";
  in->close();

  auto t = OIIO::ImageInput::open(timed.string());
  ASSERT_TRUE(t);
  std::string stamp = text(t->spec(), "DateTime");
  EXPECT_EQ(stamp.size(), 19u) << stamp;  // YYYY:MM:DD HH:MM:SS, now
  EXPECT_NE(stamp, "1970:01:01 00:00:00");
  EXPECT_FALSE(t->spec().get_string_attribute("vkmarch:render_ms").empty());
  // SOURCE_DATE_EPOCH (seconds since 1970, UTC) sets the reproducible date.
  fs::path epoch = dir / "e.exr";
  ASSERT_EQ(runCli("render " + s + " --reproducible -o " + epoch.string(), "SOURCE_DATE_EPOCH=86400").status, 0);
  auto e = OIIO::ImageInput::open(epoch.string());
  ASSERT_TRUE(e);
  EXPECT_EQ(text(e->spec(), "DateTime"), "1970:01:02 00:00:00");
  auto p = OIIO::ImageInput::open(png.string());
  ASSERT_TRUE(p);
  EXPECT_EQ(text(p->spec(), "Software").substr(0, 8), "vkmarch ") << "PNG text chunk";
  EXPECT_EQ(p->spec().get_string_attribute("vkmarch:scene"), s);
}

}  // namespace
