#pragma once
// Checks of a mesh file made before a mesh library reads it, against what is known to take a
// process down: files larger than any mesh we render, a .glb whose chunk lengths claim more
// than the file holds (Assimp allocates what they claim), a .ply whose header never ends (Assimp
// loops) or whose element counts exceed what the file can hold.
#include <cstdint>
#include <string>

namespace vkm {

inline constexpr uint64_t kMaxMeshFileBytes = uint64_t(2) << 30;  // 2 GiB

// Throws Error(Input) naming the file and what is wrong with it. Returns "" when the file can be
// read as it is, or the text to read in its place: a PLY whose header holds lines that are no PLY
// keyword (exporters' free text), with those lines made comments (and a warning).
std::string checkMeshFile(const std::string& path);

}  // namespace vkm
