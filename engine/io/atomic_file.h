#pragma once
#include <string>

namespace vkm {

// Writes text to path whole or not at all (temporary file in the same folder, then rename).
void writeFileAtomically(const std::string& path, const std::string& text);
// A hidden temporary name beside `path`, keeping its extension (writers pick formats by it).
std::string temporaryPathFor(const std::string& path);
// Renames the finished temporary file onto `path`; removes it and throws on failure.
void commitTemporary(const std::string& temp, const std::string& path);
// Throws Error(Input) when the file's folder does not exist or is not writable.
void checkWritablePath(const std::string& path);

}  // namespace vkm
