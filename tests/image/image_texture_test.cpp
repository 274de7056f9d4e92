// Image textures: lookups at known UVs from an sRGB PNG (decoded to linear) and a linear EXR,
// wrap versus clamp, and trilinear filtering converging to the mip average far away.
#include <OpenImageIO/imagebuf.h>

#include <cmath>
#include <filesystem>

#include "scene/scene_loader.h"
#include "support/gpu_test.h"

namespace vkm::test {
namespace {

namespace fs = std::filesystem;

class ImageTextureTest : public ValidationGuard {
 protected:
  void SetUp() override {
    ValidationGuard::SetUp();
    dir = fs::temp_directory_path() / ("vkmarch-texture-" + std::to_string(getpid()));
    fs::create_directories(dir);
  }
  void TearDown() override {
    fs::remove_all(dir);
    ValidationGuard::TearDown();
  }
  // A w x h single-channel image file with the given values (8-bit files store them as v/255).
  std::string write(const std::string& name, int w, int h, const std::vector<float>& values) {
    std::string path = (dir / name).string();
    OIIO::ImageSpec spec(w, h, 1, OIIO::TypeDesc::FLOAT);
    OIIO::ImageBuf buf(spec, const_cast<float*>(values.data()));
    bool eightBit = fs::path(name).extension() == ".png";
    buf.set_write_format(eightBit ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::FLOAT);
    EXPECT_TRUE(buf.write(path)) << buf.geterror();
    return path;
  }
  // A floor textured with `file` (one repeat per world unit, u = x, v = z) seen from above.
  SceneDesc floorScene(const std::string& file, const std::string& extra, double height = 3, int size = 64) {
    return parseScene(R"({
      "image": {"width": )" + std::to_string(size) + R"(, "height": )" + std::to_string(size) + R"(},
      "camera": {"position": [0.5, )" + std::to_string(height) + R"(, 0.5001], "look_at": [0.5, 0, 0.5], "fov": 40},
      "ambient": 1,
      "materials": {"m": {"color": 1, "ka": 1, "kd": 0,
                          "texture": {"type": "image", "file": ")" + file + R"(", )" + extra + R"(}}},
      "objects": [{"type": "plane", "material": "m"}]
    })", "<test>");
  }
  fs::path dir;
};

double srgbToLinear(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }

glm::dvec3 floorPoint(const SceneDesc& scene, uint32_t x, uint32_t y) {
  Ray3 r = cameraRay(scene, x, y);
  return r.origin + (-r.origin.y / r.direction.y) * r.direction;
}

TEST_F(ImageTextureTest, NearestLookupsFromPngAndExr) {
  // 4 x 2 texels, each exactly k / 255 so the 8-bit file stores it without rounding.
  std::vector<float> values;
  for (int k : {20, 60, 100, 140, 180, 220, 240, 255}) values.push_back(float(k) / 255.0f);
  for (std::string name : {"t.png", "t.exr"}) {
    std::string file = write(name, 4, 2, values);
    SceneDesc scene = floorScene(file, R"("filter": "nearest")");
    RenderedImage image = renderScene(scene);
    int checked = 0;
    for (uint32_t y = 1; y < 64; y += 2)
      for (uint32_t x = 1; x < 64; x += 2) {
        glm::dvec3 p = floorPoint(scene, x, y);
        double u = (p.x - std::floor(p.x)) * 4, v = (p.z - std::floor(p.z)) * 2;
        if (std::abs(u - std::round(u)) < 0.05 || std::abs(v - std::round(v)) < 0.05) continue;  // texel edges
        double stored = double(values[size_t(int(v) * 4 + int(u))]);
        // 8-bit PNG: sRGB-encoded v/255, decoded to linear; EXR: linear as is (half float on the device).
        double want = name == "t.png" ? srgbToLinear(stored) : stored;
        EXPECT_NEAR(pixel(image, x, y).x, want, 2e-3 * std::max(want, 0.05)) << name << " " << x << "," << y;
        ++checked;
      }
    EXPECT_GT(checked, 400) << name;
  }
}

TEST_F(ImageTextureTest, ClampHoldsTheEdgeTexel) {
  std::string file = write("edge.exr", 2, 1, {0.25f, 0.75f});
  SceneDesc scene = floorScene(file, R"("filter": "nearest", "wrap": "clamp")");
  RenderedImage image = renderScene(scene);
  for (uint32_t y = 1; y < 64; y += 5)
    for (uint32_t x = 1; x < 64; x += 5) {
      glm::dvec3 p = floorPoint(scene, x, y);
      if (std::abs(p.x - 0.5) < 0.05 || std::abs(p.x) < 0.02 || std::abs(p.x - 1) < 0.02) continue;
      double want = p.x < 0.5 ? 0.25 : 0.75;  // left of u = 0.5 the first texel, right of it the second, beyond: the edge
      EXPECT_NEAR(pixel(image, x, y).x, want, 1e-3) << x << "," << y << " x " << p.x;
    }
}

// A fine black and white checker seen from far away: trilinear filtering picks coarse mip levels
// whose texels average to 0.5; sampling level 0 (bilinear) keeps aliasing between 0 and 1.
TEST_F(ImageTextureTest, TrilinearFarAwayConvergesToTheAverage) {
  std::vector<float> checker(64 * 64);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) checker[size_t(y * 64 + x)] = float((x + y) & 1);
  std::string file = write("checker.exr", 64, 64, checker);
  auto spread = [&](const std::string& filter) {
    SceneDesc scene = floorScene(file, R"("filter": ")" + filter + R"(", "scale": 8)", 60.0, 32);
    RenderedImage image = renderScene(scene);
    double worst = 0;
    for (uint32_t y = 0; y < 32; ++y)
      for (uint32_t x = 0; x < 32; ++x) worst = std::max(worst, std::abs(pixel(image, x, y).x - 0.5));
    return worst;
  };
  EXPECT_LT(spread("trilinear"), 0.02);
  EXPECT_GT(spread("bilinear"), 0.2);
}

TEST_F(ImageTextureTest, MissingFileNamesThePath) {
  try {
    parseScene(R"({"materials": {"m": {"texture": {"type": "image", "file": "/nonexistent/x.png"}}}})", "s.json");
    ADD_FAILURE() << "no error";
  } catch (const std::exception& e) {
    EXPECT_EQ(std::string(e.what()), "s.json: /materials/m/texture/file: cannot read image '/nonexistent/x.png'");
  }
}

}  // namespace
}  // namespace vkm::test
