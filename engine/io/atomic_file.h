#pragma once
#include <string>

namespace vkm {

// Writes text to path whole or not at all (temporary file in the same folder, then rename).
void writeFileAtomically(const std::string& path, const std::string& text);
// A hidden temporary name beside `path`, keeping its extension (writers pick formats by it).
std::string temporaryPathFor(const std::string& path);
// Renames the finished temporary file onto `path`; removes it and throws on failure.
void commitTemporary(const std::string& temp, const std::string& path);
// The file `path` names, however it is spelled (relative or absolute, through symlinks, `..`):
// for telling whether two outputs, or an output and an input, are the same file.
std::string fileIdentity(const std::string& path);
// Removes a temporary that will not be committed.
void discardTemporary(const std::string& temp);
// SIGINT, SIGTERM and SIGHUP remove every temporary being written, then end the process as that
// signal would (status 128 + signal), after one line on stderr.
void removeTemporariesOnSignals();
// Held from naming a temporary (temporaryPathFor) until its file exists, where a writer controls
// both: a signal's cleanup waits for it, so no temporary appears after the cleanup removed the
// others. Once a signal has come, it blocks until the process ends.
class TemporaryCreation {
 public:
  TemporaryCreation();
  ~TemporaryCreation();
  TemporaryCreation(const TemporaryCreation&) = delete;
  TemporaryCreation& operator=(const TemporaryCreation&) = delete;
};
// Throws Error(Input) when the file's folder does not exist or is not writable, or its name is
// longer than a file name can be.
void checkWritablePath(const std::string& path);

}  // namespace vkm
