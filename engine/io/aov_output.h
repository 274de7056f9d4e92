#pragma once
// The auxiliary outputs a render writes (`--aov depth,normal,albedo,position,id,steps`): as named
// layers of the colour EXR (raw values), or, for other formats, one file each beside it:
// OUTPUT_<name>.<ext>, raw in .hdr/.pfm, drawn for viewing in .png/.jpg.
#include <string>
#include <vector>

#include "core/image.h"
#include "io/image_writer.h"

namespace vkm {

enum class AovKind { Depth, Normal, Albedo, Position, Id, Steps };

const std::vector<std::string>& aovNames();  // in AovKind order
AovKind aovKind(const std::string& name);     // one of aovNames()
const char* aovName(AovKind kind);

// EXR layers: depth.Z, normal.XYZ, albedo.RGB, position.XYZ, id.id (32-bit unsigned), steps.Y
// (sphere-tracing steps per sample).
std::vector<ImageLayer> aovLayers(const RenderedImage& image, const std::vector<AovKind>& kinds);

// OUTPUT_<name>.<ext> for the AOVs written beside a non-EXR output.
std::string aovImagePath(const std::string& output, AovKind kind);

// One AOV as its own image. Float formats get the raw values (depth and id as grey). PNG and JPEG
// get a picture: depth grey from white (nearest hit) to dark grey (farthest, log scale), position each axis
// over the hits' bounding box, normal 0.5 n + 0.5, albedo in sRGB, id a colour per object; pixels
// no ray hit are black. The mapping's range goes into the image's metadata (vkmarch:range).
void writeAovImage(const std::string& path, const RenderedImage& image, AovKind kind,
                   const ImageMetadata& metadata = {}, int bits = 8);

}  // namespace vkm
