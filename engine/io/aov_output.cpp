#include "io/aov_output.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "core/error.h"
#include "core/text.h"

namespace vkm {
namespace {

// A colour per object id, far apart for neighbouring ids (golden-ratio hues), black for 0.
void idColour(uint32_t id, float* rgb) {
  if (id == 0) {
    rgb[0] = rgb[1] = rgb[2] = 0;
    return;
  }
  double h = std::fmod(double(id) * 0.6180339887498949, 1.0) * 6.0;
  double s = 0.65, v = id % 2 ? 0.95 : 0.75;
  double f = h - std::floor(h), p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r, g, b;
  switch (int(h)) {
    case 0: r = v, g = t, b = p; break;
    case 1: r = q, g = v, b = p; break;
    case 2: r = p, g = v, b = t; break;
    case 3: r = p, g = q, b = v; break;
    case 4: r = t, g = p, b = v; break;
    default: r = v, g = p, b = q; break;
  }
  rgb[0] = float(r), rgb[1] = float(g), rgb[2] = float(b);
}

const std::vector<float>& stepsOf(const RenderedImage& image) {
  if (image.sdfSteps.size() != size_t(image.width) * image.height)
    fail(ErrorKind::Internal, "aov steps: the render counted no steps");
  return image.sdfSteps;
}

void needAovs(const RenderedImage& image) {
  if (image.aovs.alpha.size() != size_t(image.width) * image.height)
    fail(ErrorKind::Internal, "aov: the render has no auxiliary outputs");
}

}  // namespace

const std::vector<std::string>& aovNames() {
  static const std::vector<std::string> names{"depth", "normal", "albedo", "position", "id", "steps"};
  return names;
}

const char* aovName(AovKind kind) { return aovNames()[size_t(kind)].c_str(); }

AovKind aovKind(const std::string& name) {
  const auto& names = aovNames();
  auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    fail(ErrorKind::Input, "unknown auxiliary output '" + name + "' (one of " + list + ")");
  }
  return AovKind(it - names.begin());
}

std::vector<ImageLayer> aovLayers(const RenderedImage& image, const std::vector<AovKind>& kinds) {
  std::vector<ImageLayer> layers;
  for (AovKind k : kinds) {
    if (k != AovKind::Steps) needAovs(image);
    const AovImage& a = image.aovs;
    switch (k) {
      case AovKind::Depth: layers.push_back({"depth", {"Z"}, a.depth}); break;
      case AovKind::Normal: layers.push_back({"normal", {"X", "Y", "Z"}, a.normal}); break;
      case AovKind::Albedo: layers.push_back({"albedo", {"R", "G", "B"}, a.albedo}); break;
      case AovKind::Position: layers.push_back({"position", {"X", "Y", "Z"}, a.position}); break;
      case AovKind::Id: {
        ImageLayer l{"id", {"id"}, std::vector<float>(a.id.size()), true};
        std::transform(a.id.begin(), a.id.end(), l.values.begin(), [](uint32_t v) { return float(v); });
        layers.push_back(std::move(l));
        break;
      }
      case AovKind::Steps: layers.push_back({"steps", {"Y"}, stepsOf(image)}); break;
    }
  }
  return layers;
}

std::string aovImagePath(const std::string& output, AovKind kind) {
  std::filesystem::path out(output);
  return (out.parent_path() / (out.stem().string() + "_" + aovName(kind) + out.extension().string())).string();
}

namespace {

// Depth or SDF steps, one channel: as stored, or for a picture mapped into [0, 1] (depth on a log
// scale, white to dark grey, since a floor to the horizon spans decades; steps linearly), the range
// recorded in the metadata.
std::vector<float> scalarPicture(const RenderedImage& image, AovKind kind, bool picture, ImageMetadata& m) {
  const size_t pixels = size_t(image.width) * image.height;
  const AovImage& a = image.aovs;
  const std::vector<float>& v = kind == AovKind::Depth ? a.depth : stepsOf(image);
  std::vector<float> values = v;
  if (!picture) return values;
  auto hit = [&](size_t p) { return a.alpha[p] > 0; };
  float lo = std::numeric_limits<float>::max(), hi = 0;
  for (size_t p = 0; p < pixels; ++p)
    if (kind == AovKind::Steps || hit(p)) lo = std::min(lo, v[p]), hi = std::max(hi, v[p]);
  if (lo > hi) lo = hi = 0;
  bool logScale = kind == AovKind::Depth && lo > 0 && hi > lo;
  double span = logScale ? std::log(double(hi) / double(lo)) : hi > lo ? double(hi - lo) : 1.0;
  for (size_t p = 0; p < pixels; ++p) {
    double t = logScale ? std::log(double(v[p]) / double(lo)) / span : double(v[p] - lo) / span;
    values[p] = kind == AovKind::Steps ? float(t) : hit(p) ? float(1.0 - 0.9 * t) : 0.0f;
  }
  m.text.push_back({"vkmarch:range", formatNumber(double(lo)) + " " + formatNumber(double(hi)) +
                                         (kind == AovKind::Depth ? " (white to dark grey, log scale)" : " (black to white)")});
  return values;
}

// Positions: as stored, or for a picture each axis mapped over the hit pixels' range into [0, 1],
// the ranges recorded in the metadata.
std::vector<float> positionPicture(const RenderedImage& image, bool picture, ImageMetadata& m) {
  const size_t pixels = size_t(image.width) * image.height;
  const AovImage& a = image.aovs;
  std::vector<float> values = a.position;
  if (!picture) return values;
  auto hit = [&](size_t p) { return a.alpha[p] > 0; };
  float lo[3], hi[3];
  for (int c = 0; c < 3; ++c) lo[c] = std::numeric_limits<float>::max(), hi[c] = -lo[c];
  for (size_t p = 0; p < pixels; ++p)
    if (hit(p))
      for (int c = 0; c < 3; ++c) lo[c] = std::min(lo[c], values[3 * p + size_t(c)]), hi[c] = std::max(hi[c], values[3 * p + size_t(c)]);
  std::string range;
  for (int c = 0; c < 3; ++c) {
    if (lo[c] > hi[c]) lo[c] = hi[c] = 0;
    range += std::string(range.empty() ? "" : ", ") + "xyz"[c] + " " + formatNumber(double(lo[c])) + " to " +
             formatNumber(double(hi[c]));
  }
  for (size_t p = 0; p < pixels; ++p)
    for (int c = 0; c < 3; ++c) {
      float span = hi[c] > lo[c] ? hi[c] - lo[c] : 1.0f;
      float& v = values[3 * p + size_t(c)];
      v = hit(p) ? (v - lo[c]) / span : 0.0f;
    }
  m.text.push_back({"vkmarch:range", range});
  return values;
}

}  // namespace

void writeAovImage(const std::string& path, const RenderedImage& image, AovKind kind, const ImageMetadata& metadata,
                   int bits) {
  const size_t pixels = size_t(image.width) * image.height;
  bool picture = checkOutputPath(path) == ImageEncoding::Srgb8;
  if (kind != AovKind::Steps) needAovs(image);
  const AovImage& a = image.aovs;
  ImageMetadata m = metadata;
  int channels = 3;
  std::vector<float> values;
  switch (kind) {
    case AovKind::Depth:
    case AovKind::Steps:
      channels = 1;
      values = scalarPicture(image, kind, picture, m);
      break;
    case AovKind::Normal:
      values = a.normal;
      if (picture)
        for (size_t p = 0; p < pixels; ++p)
          for (int c = 0; c < 3; ++c)
            values[3 * p + size_t(c)] = a.alpha[p] > 0 ? 0.5f * a.normal[3 * p + size_t(c)] + 0.5f : 0.0f;
      break;
    case AovKind::Albedo: {
      if (!picture) {
        values = a.albedo;
        break;
      }
      RenderedImage colour;
      colour.width = image.width;
      colour.height = image.height;
      colour.rgb = a.albedo;
      writeImage(path, colour, m, {.exposure = 0, .alpha = false, .half = false, .bits = bits});
      return;
    }
    case AovKind::Position: values = positionPicture(image, picture, m); break;
    case AovKind::Id:
      values.resize(pixels * 3);
      if (picture) {
        for (size_t p = 0; p < pixels; ++p) idColour(a.id[p], &values[3 * p]);
      } else {
        channels = 1;
        values.resize(pixels);
        std::transform(a.id.begin(), a.id.end(), values.begin(), [](uint32_t v) { return float(v); });
      }
      break;
  }
  writeDataImage(path, image.width, image.height, channels, values, m, bits);
}

}  // namespace vkm
