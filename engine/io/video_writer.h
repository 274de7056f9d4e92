#pragma once
// A video of rendered frames (`batch --video`), encoded by the ffmpeg program where it is installed.
#include <string>
#include <vector>

namespace vkm {

// Throws Error(Input) unless `path` names a container vkmarch encodes (.mp4, .mov, .mkv: H.264,
// yuv420p), its folder is writable, and an ffmpeg program is on PATH.
void checkVideoOutput(const std::string& path);

// Reads the image files in order (any format readRgbImage reads, sRGB-encoded for the video),
// scales each to fit the largest frame's size (letterboxed, dimensions rounded down to even) and
// encodes them at `fps` frames a second into `path`, whole or not at all. Throws Error(Input) for
// an unreadable frame or when ffmpeg fails (its own message is on stderr).
void writeVideo(const std::string& path, const std::vector<std::string>& frames, double fps);

}  // namespace vkm
