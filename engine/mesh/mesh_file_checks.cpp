#include "mesh/mesh_file_checks.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/warning.h"
#include "core/text.h"

namespace vkm {
namespace {

[[noreturn]] void bad(const std::string& path, const std::string& reason) {
  fail(ErrorKind::Input, path + ": " + reason);
}

uint32_t le32(const unsigned char* p) { return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24; }

// Binary glTF: a 12-byte header (magic, version 2, total length), then chunks of (length, type,
// data); every length must fit in the file.
void checkGlb(const std::string& path, std::ifstream& in, uint64_t size) {
  unsigned char header[12];
  if (size < 12 || !in.read(reinterpret_cast<char*>(header), 12)) bad(path, "truncated binary glTF (no 12-byte header)");
  if (std::memcmp(header, "glTF", 4) != 0) bad(path, "not a binary glTF file (no 'glTF' magic)");
  if (le32(header + 4) != 2) bad(path, "binary glTF version " + std::to_string(le32(header + 4)) + " (only 2 is read)");
  if (le32(header + 8) != size)
    bad(path, "binary glTF header says " + std::to_string(le32(header + 8)) + " bytes, the file has " + std::to_string(size));
  uint64_t at = 12;
  while (at < size) {
    unsigned char chunk[8];
    if (size - at < 8 || !in.seekg(std::streamoff(at)) || !in.read(reinterpret_cast<char*>(chunk), 8))
      bad(path, "truncated binary glTF chunk header at byte " + std::to_string(at));
    uint64_t length = le32(chunk);
    if (length > size - at - 8)
      bad(path, "binary glTF chunk at byte " + std::to_string(at) + " claims " + std::to_string(length) +
                    " bytes, past the end of the file");
    at += 8 + length;
  }
}

size_t plyTypeSize(const std::string& type) {
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "float" || type == "int32" || type == "uint32" || type == "float32")
    return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

struct PlyElement {
  std::string name;
  uint64_t count = 0, minBytes = 0;
};

struct PlyHeader {
  std::vector<PlyElement> elements;
  std::string format;
  uint64_t bodyStart = 0;
  std::vector<size_t> foreign;  // where header lines that are no PLY keyword start
};

// One "format", "element" or "property" line of the header (after its keyword) into `h`.
void readPlyKeyword(const std::string& path, const std::string& keyword, std::istringstream& words, PlyHeader& h) {
  if (keyword == "property" && h.elements.empty()) bad(path, "PLY property before any element");
  if (keyword == "format") {
    words >> h.format;
  } else if (keyword == "element") {
    PlyElement e;
    std::string count;
    words >> e.name >> count;
    if (count.empty() || count.size() > 18 ||
        !std::all_of(count.begin(), count.end(), [](unsigned char c) { return std::isdigit(c); }))
      bad(path, "PLY element '" + e.name + "' has count '" + count + "' (expected a non-negative integer)");
    e.count = std::stoull(count);
    h.elements.push_back(e);
  } else {
    std::string type, itemType;
    words >> type;
    if (type == "list") {
      words >> type >> itemType;  // the list's count type is the least an entry takes
      if (plyTypeSize(itemType) == 0) bad(path, "PLY list item type '" + itemType + "' is not a PLY type");
    }
    size_t bytes = plyTypeSize(type);
    if (bytes == 0) bad(path, "PLY property type '" + type + "' is not a PLY type");
    h.elements.back().minBytes += bytes;
  }
}

// The header line by line, as the PLY grammar has it: "ply" alone on the first line, printable
// text, and "end_header" alone on the last (not merely somewhere in a comment), within `head`.
PlyHeader readPlyHeader(const std::string& path, const std::string& head) {
  PlyHeader h;
  size_t at = 0, lineNumber = 0;
  for (;;) {
    size_t newline = head.find('\n', at);
    if (newline == std::string::npos)
      bad(path, "PLY header has no 'end_header' line within its first MiB (truncated or corrupt)");
    std::string line = head.substr(at, newline - at);
    size_t lineStart = at;
    at = newline + 1;
    ++lineNumber;
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
    for (char c : line)
      if (static_cast<unsigned char>(c) < 0x20 && c != '\t')
        bad(path, "PLY header line " + std::to_string(lineNumber) + " holds a control character (corrupt header)");
    if (lineNumber == 1) {
      if (line != "ply") bad(path, "not a PLY file (the first line is not 'ply')");
      continue;
    }
    if (line == "end_header") {
      h.bodyStart = at;
      break;
    }
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword != "format" && keyword != "element" && keyword != "property") {
      // Some exporters write free text there (Blender 2.4: "Created by Blender3D 247 ..."): read
      // as a comment, which Assimp is then given it as (it misreads such lines otherwise).
      h.foreign.push_back(lineStart);
      warn(path + ": PLY header line " + std::to_string(lineNumber) + " ('" + line.substr(0, 40) +
           "') is no PLY keyword: read as a comment");
      continue;
    }
    readPlyKeyword(path, keyword, words, h);
  }
  for (const PlyElement& e : h.elements)
    if (e.minBytes == 0) bad(path, "PLY element '" + e.name + "' has no properties");
  if (h.format != "ascii" && h.format != "binary_little_endian" && h.format != "binary_big_endian")
    bad(path, "PLY format '" + h.format + "' (expected ascii, binary_little_endian or binary_big_endian)");
  return h;
}

// PLY: the header (text up to "end_header") must end within its first MiB, and the body must be
// large enough for every element the header declares: in a text file a line each, in a binary
// file each element's fixed properties and list counts (lists may be empty). A truncated body
// reaches Assimp's post-processing as faces without indices, where it aborts.
std::vector<size_t> checkPly(const std::string& path, std::ifstream& in, uint64_t size) {
  constexpr size_t kMaxHeader = 1 << 20;
  std::string head(std::min<uint64_t>(size, kMaxHeader), '\0');
  in.read(head.data(), std::streamsize(head.size()));
  head.resize(size_t(in.gcount()));
  PlyHeader h = readPlyHeader(path, head);
  bool ascii = h.format == "ascii";
  uint64_t needed = 0;  // lines (text) or bytes (binary)
  for (const PlyElement& e : h.elements) {
    uint64_t each = ascii ? 1 : e.minBytes;
    if (each != 0 && e.count > (uint64_t(1) << 62) / each) bad(path, "PLY element '" + e.name + "' count overflows");
    needed += e.count * each;
    if (needed > (uint64_t(1) << 62)) bad(path, "PLY element counts overflow");
  }
  uint64_t have = size - h.bodyStart;
  if (ascii) {
    have = 0;  // lines with something on them
    in.clear();
    in.seekg(std::streamoff(h.bodyStart));
    std::string l;
    while (have < needed && std::getline(in, l))
      if (l.find_first_not_of(" \t\r") != std::string::npos) ++have;
  }
  if (have < needed)
    bad(path, "PLY body truncated: the header declares " + std::to_string(needed) +
                  (ascii ? " lines" : " bytes at least") + ", the file has " + std::to_string(have));
  return h.foreign;
}

}  // namespace

std::string checkMeshFile(const std::string& path) {
  std::error_code ec;
  uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) bad(path, "cannot read the mesh: " + ec.message());
  if (size > kMaxMeshFileBytes)
    bad(path, "mesh file of " + std::to_string(size >> 20) + " MiB, more than the " + std::to_string(kMaxMeshFileBytes >> 20) +
                  " MiB limit");
  std::ifstream in(path, std::ios::binary);
  if (!in) bad(path, "cannot read the mesh: " + std::string(std::strerror(errno)));
  // By content, not by name: Assimp picks an importer by the file's signature too, so a PLY or a
  // binary glTF under another extension would reach it unchecked (the fuzzer's PLY named .gltf
  // crashed Assimp's PLY reader).
  char magic[4] = {0, 0, 0, 0};
  in.read(magic, 4);
  in.clear();
  in.seekg(0);
  auto lower = [](char c) { return char(std::tolower(static_cast<unsigned char>(c))); };
  const bool plyContent = lower(magic[0]) == 'p' && lower(magic[1]) == 'l' && lower(magic[2]) == 'y';
  const bool glbContent = std::memcmp(magic, "glTF", 4) == 0;
  std::string ext = lowerExtension(path);
  if (ext == ".glb" || glbContent) checkGlb(path, in, size);
  if (ext != ".ply" && !plyContent) return "";
  in.clear();
  in.seekg(0);
  std::vector<size_t> foreign = checkPly(path, in, size);
  if (foreign.empty()) return "";
  // The file with "comment " before each foreign header line.
  std::string text(size, '\0');
  in.clear();
  in.seekg(0);
  if (!in.read(text.data(), std::streamsize(size))) bad(path, "cannot read the mesh: " + std::string(std::strerror(errno)));
  for (auto it = foreign.rbegin(); it != foreign.rend(); ++it) text.insert(*it, "comment ");
  return text;
}

}  // namespace vkm
