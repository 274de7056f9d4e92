// What a render writes besides its colour, through the CLI: the AOVs (`--aov`), checked at every
// pixel against the closed-form hits of a sphere over a plane; the alpha channel; and the storage
// options (--exposure, --half, --bits 16, PFM), each checked by reading the file back with OIIO.
#include <gtest/gtest.h>
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <glm/glm.hpp>

#include <cmath>
#include <filesystem>
#include <map>
#include <optional>

#include "support/cli_fixture.h"

namespace {

namespace fs = std::filesystem;
using vkm::test::CliRun;
using vkm::test::runCli;
using ImageOutputsTest = vkm::test::CliFixture;

constexpr int kWidth = 48, kHeight = 32;

// A red unit sphere at (0, 1, 0) over the plane y = 0 (grey), seen level from (0, 1, 5) with a
// 60 degree vertical field of view; the sky above the horizon is empty.
std::string sphereOverPlane(int samples) {
  return R"({"image": {"width": 48, "height": 32, "samples": )" + std::to_string(samples) + R"(},
    "quality": {"sampler": "regular"},
    "background": [0.2, 0.3, 0.4],
    "camera": {"position": [0, 1, 5], "look_at": [0, 1, 0], "fov": 60},
    "materials": {"grey": {"color": 0.5}, "red": {"color": [0.8, 0.2, 0.1]}},
    "objects": [{"type": "plane", "material": "grey"},
                {"type": "sphere", "center": [0, 1, 0], "radius": 1, "material": "red"}],
    "lights": [{"type": "point", "position": [3, 4, 3]}]})";
}

// The closed-form first hit of the camera ray through a pixel's centre.
struct Expected {
  bool hit = false, ambiguous = false;  // ambiguous: within 1e-3 of the sphere's silhouette
  double depth = 0;
  glm::dvec3 position{0}, normal{0}, albedo{0};
  unsigned id = 0;
};

Expected expectedAt(int x, int y) {
  const double tanHalf = std::tan(glm::radians(30.0)), aspect = double(kWidth) / kHeight;
  glm::dvec3 o(0, 1, 5);
  double nx = 2.0 * (x + 0.5) / kWidth - 1.0, ny = 1.0 - 2.0 * (y + 0.5) / kHeight;
  glm::dvec3 d = glm::normalize(glm::dvec3(nx * tanHalf * aspect, ny * tanHalf, -1));
  Expected e;
  glm::dvec3 oc = o - glm::dvec3(0, 1, 0);
  double b = glm::dot(oc, d), c = glm::dot(oc, oc) - 1.0, disc = b * b - c;
  double closest = std::sqrt(std::max(0.0, glm::dot(oc, oc) - b * b));  // the ray's distance from the centre
  e.ambiguous = std::abs(closest - 1.0) < 1e-3;
  if (disc > 0) {
    e.hit = true;
    e.depth = -b - std::sqrt(disc);
    e.position = o + e.depth * d;
    e.normal = e.position - glm::dvec3(0, 1, 0);
    e.albedo = {0.8, 0.2, 0.1};
    e.id = 2;  // /objects/1
  } else if (d.y < 0) {
    e.hit = true;
    e.depth = -o.y / d.y;
    e.position = o + e.depth * d;
    e.normal = {0, 1, 0};
    e.albedo = {0.5, 0.5, 0.5};
    e.id = 1;  // /objects/0
  }
  return e;
}

// The channels of an image file by name, as floats.
struct Channels {
  int width = 0, height = 0;
  std::map<std::string, std::vector<float>> planes;
  OIIO::ImageSpec spec;
  float at(const std::string& name, int x, int y) const { return planes.at(name)[size_t(y) * size_t(width) + size_t(x)]; }
};

std::optional<Channels> readChannels(const fs::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) return std::nullopt;
  Channels c;
  c.spec = in->spec();
  c.width = c.spec.width;
  c.height = c.spec.height;
  std::vector<float> all(size_t(c.width) * size_t(c.height) * size_t(c.spec.nchannels));
  if (!in->read_image(0, 0, 0, c.spec.nchannels, OIIO::TypeDesc::FLOAT, all.data())) return std::nullopt;
  for (int ch = 0; ch < c.spec.nchannels; ++ch) {
    std::vector<float>& plane = c.planes[c.spec.channel_name(ch)];
    // Integer channels (ids) as their values: OIIO's conversion to float is normalised.
    if (c.spec.channelformat(ch) == OIIO::TypeDesc::UINT32) {
      std::vector<uint32_t> ids(size_t(c.width) * size_t(c.height));
      if (!in->read_image(0, 0, ch, ch + 1, OIIO::TypeDesc::UINT32, ids.data())) return std::nullopt;
      plane.assign(ids.begin(), ids.end());
      continue;
    }
    for (size_t p = 0; p < size_t(c.width) * size_t(c.height); ++p) plane.push_back(all[p * size_t(c.spec.nchannels) + size_t(ch)]);
  }
  return c;
}

TEST_F(ImageOutputsTest, AovsMatchTheClosedFormHitsAtEveryPixel) {
  std::string s = scene("a.json", sphereOverPlane(1));
  fs::path out = dir / "a.exr";
  CliRun r = runCli("render " + s + " --aov depth,normal,albedo,position,id -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  auto c = readChannels(out);
  ASSERT_TRUE(c);
  for (const char* name : {"R", "G", "B", "depth.Z", "normal.X", "normal.Y", "normal.Z", "albedo.R", "albedo.G",
                           "albedo.B", "position.X", "position.Y", "position.Z", "id.id"})
    ASSERT_TRUE(c->planes.count(name)) << "no channel " << name;
  EXPECT_EQ(c->spec.channelformat(c->spec.channelindex("id.id")), OIIO::TypeDesc::UINT32);
  EXPECT_EQ(c->spec.get_string_attribute("vkmarch:ids"), "1 /objects/0, 2 /objects/1");
  int sphere = 0, plane = 0, sky = 0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      Expected e = expectedAt(x, y);
      if (e.ambiguous) continue;
      SCOPED_TRACE(testing::Message() << "pixel " << x << ", " << y);
      ASSERT_EQ(unsigned(c->at("id.id", x, y)), e.id);
      (e.id == 2 ? sphere : e.id == 1 ? plane : sky)++;
      // float's ray against double's: relative 1e-5 of the distance.
      double tol = 1e-5 * std::max(1.0, e.depth);
      EXPECT_NEAR(c->at("depth.Z", x, y), e.depth, tol);
      for (int k = 0; k < 3; ++k) {
        const char* axis[] = {"X", "Y", "Z"};
        const char* rgb[] = {"R", "G", "B"};
        EXPECT_NEAR(c->at(std::string("position.") + axis[k], x, y), e.position[k], tol);
        EXPECT_NEAR(c->at(std::string("normal.") + axis[k], x, y), e.normal[k], 1e-5);
        EXPECT_NEAR(c->at(std::string("albedo.") + rgb[k], x, y), e.albedo[k], 1e-6);
      }
      if (!e.hit) EXPECT_NEAR(c->at("R", x, y), 0.2, 1e-6) << "the background where nothing is hit (no --alpha)";
    }
  EXPECT_GT(sphere, 60);
  EXPECT_GT(plane, 100);
  EXPECT_GT(sky, 100);
}

TEST_F(ImageOutputsTest, AlphaIsCoverageAndLeavesTheBackgroundOut) {
  std::string s = scene("a.json", sphereOverPlane(4));
  fs::path exr = dir / "a.exr", png = dir / "a.png", plain = dir / "plain.exr";
  ASSERT_EQ(runCli("render " + s + " --alpha --aov depth -o " + exr.string()).status, 0);
  ASSERT_EQ(runCli("render " + s + " -o " + plain.string()).status, 0);
  CliRun r = runCli("render " + s + " --alpha --aov normal,id -o " + png.string());
  ASSERT_EQ(r.status, 0) << r.output;
  auto a = readChannels(exr), p = readChannels(plain);
  ASSERT_TRUE(a && p);
  ASSERT_TRUE(a->planes.count("A"));
  int partial = 0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) {
      SCOPED_TRACE(testing::Message() << "pixel " << x << ", " << y);
      float alpha = a->at("A", x, y);
      // 4 regular samples: coverage in quarters, 0 exactly where nothing was hit.
      EXPECT_FLOAT_EQ(alpha * 4, std::round(alpha * 4));
      if (alpha > 0 && alpha < 1) ++partial;
      if (alpha == 1) {  // covered pixels shade as without --alpha
        EXPECT_NEAR(a->at("R", x, y), p->at("R", x, y), 1e-6);
      } else if (alpha == 0) {
        EXPECT_EQ(a->at("R", x, y), 0.0f);
        EXPECT_EQ(a->at("depth.Z", x, y), 0.0f);
        EXPECT_NEAR(p->at("B", x, y), 0.4, 1e-6);
      } else {  // premultiplied: the missing share's background is gone
        EXPECT_NEAR(a->at("B", x, y), p->at("B", x, y) - (1 - alpha) * 0.4f, 1e-5);
      }
    }
  EXPECT_GT(partial, 10) << "the horizon and the sphere's silhouette are partly covered";
  // PNG: RGBA, and the AOVs as files beside it.
  auto q = readChannels(png);
  ASSERT_TRUE(q);
  EXPECT_EQ(q->spec.nchannels, 4);
  EXPECT_EQ(q->spec.alpha_channel, 3);
  for (const char* name : {"a_normal.png", "a_id.png"}) EXPECT_TRUE(fs::exists(dir / name)) << name;
  auto n = readChannels(dir / "a_normal.png");
  ASSERT_TRUE(n);
  // Inside the sphere, normals are drawn as 0.5 n + 0.5 (8 bits; the mean of 4 samples' normals).
  for (int x = kWidth / 2 - 4; x <= kWidth / 2 + 4; ++x) {
    Expected e = expectedAt(x, kHeight / 2);
    ASSERT_EQ(e.id, 2u);
    EXPECT_NEAR(n->at("R", x, kHeight / 2), 0.5 * e.normal.x + 0.5, 0.01) << x;
    EXPECT_NEAR(n->at("B", x, kHeight / 2), 0.5 * e.normal.z + 0.5, 0.01) << x;
  }
}

TEST_F(ImageOutputsTest, StorageOptionsAreWhatTheFileHolds) {
  std::string s = scene("a.json", sphereOverPlane(1));
  fs::path exr = dir / "a.exr", bright = dir / "b.exr", half = dir / "h.exr", pfm = dir / "a.pfm", png16 = dir / "a.png";
  ASSERT_EQ(runCli("render " + s + " -o " + exr.string()).status, 0);
  ASSERT_EQ(runCli("render " + s + " --exposure 1.5 -o " + bright.string()).status, 0);
  ASSERT_EQ(runCli("render " + s + " --half -o " + half.string()).status, 0);
  ASSERT_EQ(runCli("render " + s + " -o " + pfm.string()).status, 0);
  ASSERT_EQ(runCli("render " + s + " --bits 16 -o " + png16.string()).status, 0);
  auto a = readChannels(exr), b = readChannels(bright), h = readChannels(half), f = readChannels(pfm), p = readChannels(png16);
  ASSERT_TRUE(a && b && h && f && p);
  EXPECT_EQ(h->spec.format, OIIO::TypeDesc::HALF);
  EXPECT_EQ(p->spec.format, OIIO::TypeDesc::UINT16);
  EXPECT_EQ(b->spec.get_string_attribute("vkmarch:exposure"), "1.5 stops");
  for (const char* ch : {"R", "G", "B"})
    for (size_t i = 0; i < a->planes[ch].size(); ++i) {
      float v = a->planes[ch][i];
      ASSERT_NEAR(b->planes[ch][i], v * std::exp2(1.5f), 1e-6f * std::max(1.0f, v)) << ch << i;
      ASSERT_NEAR(h->planes[ch][i], v, v * 1e-3f + 1e-6f) << ch << i;  // half: 11 significant bits
      ASSERT_EQ(f->planes[ch][i], v) << "PFM holds the same floats";
    }
  // 16-bit PNG: the sRGB encoding of the float image to 1/65535.
  for (size_t i = 0; i < a->planes["R"].size(); ++i) {
    float v = std::clamp(a->planes["R"][i], 0.0f, 1.0f);
    float srgb = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1 / 2.4f) - 0.055f;
    ASSERT_NEAR(p->planes["R"][i], srgb, 2e-4f) << i;
  }
}

TEST_F(ImageOutputsTest, OptionsAFormatCannotHoldAreOneLineBeforeRendering) {
  std::string s = scene("a.json", sphereOverPlane(1));
  auto fails = [&](const std::string& args, const std::string& out, const std::string& message) {
    CliRun r = runCli("render " + s + " " + args + " -o " + (dir / out).string());
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << "expected '" << message << "' in:\n" << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(fs::exists(dir / out));
  };
  fails("--alpha", "a.jpg", "--alpha: '.jpg' files have no alpha channel (use .exr or .png)");
  fails("--alpha", "a.hdr", "--alpha: '.hdr' files have no alpha channel");
  fails("--half", "a.png", "--half: only .exr stores half floats");
  fails("--bits 16", "a.exr", "--bits 16: only .png stores 16-bit integers");
  fails("--bits 12", "a.png", "--bits: 12 not in {8,16}");
  fails("--aov depth,colour", "a.exr", "--aov: colour not in {depth,normal,albedo,position,id,steps}");
  fails("--aov steps", "a.exr", "--aov steps: the scene has no SDF objects");
  fails("--aov-output s.png", "a.exr", "--aov-output: names the steps image; add --aov steps");
}

// --crop renders a region whose pixels, AOVs included, are the whole render's, with adaptive
// antialiasing at its edges too; the EXR places it in the frame.
TEST_F(ImageOutputsTest, CropIsTheRegionOfTheWholeRender) {
  std::string s = scene("a.json", sphereOverPlane(4));
  fs::path whole = dir / "w.exr", part = dir / "c.exr";
  const std::string common = " --aov depth,id --alpha --aa-threshold 0.05 --aa-samples 4 -q";
  CliRun a = runCli("render " + s + common + " -o " + whole.string());
  ASSERT_EQ(a.status, 0) << a.output;
  EXPECT_EQ(a.output, "") << "--quiet prints nothing on success";
  // A region across the sphere's edge and the horizon, off the image's borders.
  const int x0 = 13, y0 = 9, x1 = 31, y1 = 22;
  ASSERT_EQ(runCli("render " + s + common + " --crop 13,9,31,22 -o " + part.string()).status, 0);
  auto w = readChannels(whole), c = readChannels(part);
  ASSERT_TRUE(w && c);
  ASSERT_EQ(c->width, x1 - x0);
  ASSERT_EQ(c->height, y1 - y0);
  EXPECT_EQ(c->spec.x, x0);
  EXPECT_EQ(c->spec.y, y0);
  EXPECT_EQ(c->spec.full_width, kWidth);
  EXPECT_EQ(c->spec.full_height, kHeight);
  for (const char* ch : {"R", "G", "B", "A", "depth.Z", "id.id"})
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x)
        ASSERT_EQ(c->at(ch, x - x0, y - y0), w->at(ch, x, y)) << ch << " at " << x << ", " << y;
  fs::remove(whole);
  fs::remove(part);
  expectFailure("render " + s + " --crop 0,0,49,10", "crop 0,0,49,10: must be x0,y0,x1,y1 with x0 < x1 <= 48");
  expectFailure("render " + s + " --crop 5,5,5,10", "crop 5,5,5,10: must be x0,y0,x1,y1");
  expectFailure("render " + s + " --crop 1,2,3", "--crop: At least 4 required but received 3");
}

TEST_F(ImageOutputsTest, MisspeltNamesGetTheNearestOne) {
  expectFailure("rendr", "rendr (did you mean 'render'?)");
  expectFailure("render --outptu x.png", "--outptu (did you mean '--output'?)");
  expectFailure("render --aov-ouput=x.png", "--aov-ouput=x.png (did you mean '--aov-output'?)");
  expectFailure("bench --frmes 3", "--frmes (did you mean '--frames'?)");
  expectFailure("render --qiet", "--qiet (did you mean '--quiet'?)");
  expectFailure("render --zzzzzzzz", "--zzzzzzzz (see --help)");  // nothing near: no guess
  // A negative number is a value, not a misspelt flag.
  expectFailure("render --exposure -1 --bits 12", "--bits: 12 not in {8,16} (see --help)");
}

}  // namespace
