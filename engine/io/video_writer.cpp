#include "io/video_writer.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <exception>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "core/error.h"
#include "core/text.h"
#include "io/atomic_file.h"
#include "io/float_image.h"
#include "io/image_library.h"
#include "io/image_reader.h"

extern char** environ;

namespace vkm {
namespace {

// The ffmpeg on PATH, or "" when there is none.
std::string findFfmpeg() {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= dirs.size()) {
    size_t end = dirs.find(':', start);
    if (end == std::string::npos) end = dirs.size();
    std::filesystem::path candidate = std::filesystem::path(dirs.substr(start, end - start)) / "ffmpeg";
    if (end > start && ::access(candidate.c_str(), X_OK) == 0) return candidate.string();
    start = end + 1;
  }
  return "";
}

// One frame as 8-bit sRGB RGB, letterboxed into width x height.
std::vector<unsigned char> encodeFrame(const std::string& file, int width, int height) {
  const ImageLibrary& library = imageLibrary();
  RenderedImage rgb = readRgbImage(file);
  FloatImage linear(int(rgb.width), int(rgb.height), 3);
  linear.values = std::move(rgb.rgb);
  if (linear.width != width || linear.height != height) {
    double scale = std::min(double(width) / linear.width, double(height) / linear.height);
    int w = std::max(1, int(linear.width * scale)), h = std::max(1, int(linear.height * scale));
    FloatImage small, boxed(width, height, 3);
    if (!library.resize(linear, w, h, small).empty()) fail(ErrorKind::Input, file + ": cannot scale the frame for the video");
    pasteImage(boxed, (width - w) / 2, (height - h) / 2, small);
    linear = std::move(boxed);
  }
  for (float& v : linear.values) v = std::clamp(v, 0.0f, 1.0f);
  if (std::string error = library.linearToSrgb(linear, -1); !error.empty()) fail(ErrorKind::Internal, file + ": " + error);
  std::vector<unsigned char> bytes(linear.values.size());
  for (size_t i = 0; i < bytes.size(); ++i)
    bytes[i] = static_cast<unsigned char>(std::clamp(linear.values[i], 0.0f, 1.0f) * 255.0f + 0.5f);
  return bytes;
}

bool writeAll(int fd, const unsigned char* data, size_t size) {
  while (size > 0) {
    ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= size_t(n);
  }
  return true;
}

// The frame with the most pixels sets the video's size, rounded down to even (H.264 4:2:0; headers
// only: the pixels are read one frame at a time).
std::pair<int, int> videoSize(const std::vector<std::string>& frames) {
  int width = 0, height = 0;
  for (const std::string& f : frames) {
    int w = 0, h = 0;
    if (std::string error = imageLibrary().readSize(f, w, h); !error.empty())
      fail(ErrorKind::Input, "cannot read image '" + f + "': " + error);
    if (int64_t(w) * h > int64_t(width) * height) width = w, height = h;
  }
  return {std::max(2, width & ~1), std::max(2, height & ~1)};
}

// ffmpeg (args[0]) running with a pipe as its standard input.
struct Encoder {
  pid_t pid;
  int input;  // the pipe's end to write frames into
};

Encoder startEncoder(std::vector<std::string> args, const std::string& path, const std::string& temp) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  int pipeFds[2];
  if (::pipe(pipeFds) != 0) fail(ErrorKind::Internal, path + ": pipe() failed: " + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipeFds[0], STDIN_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipeFds[1]);
  pid_t child = 0;
  int spawned = posix_spawn(&child, args[0].c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipeFds[0]);
  if (spawned != 0) {
    ::close(pipeFds[1]);
    discardTemporary(temp);
    fail(ErrorKind::Input, path + ": cannot run " + args[0] + ": " + std::strerror(spawned));
  }
  return {child, pipeFds[1]};
}

}  // namespace

void checkVideoOutput(const std::string& path) {
  std::string ext = lowerExtension(path);
  if (ext != ".mp4" && ext != ".mov" && ext != ".mkv")
    fail(ErrorKind::Input, path + ": a video is written as .mp4, .mov or .mkv (H.264), not '" + ext + "'");
  checkWritablePath(path);
  if (findFfmpeg().empty())
    fail(ErrorKind::Input, path + ": writing video needs the ffmpeg program on PATH (Debian: apt install ffmpeg)");
}

void writeVideo(const std::string& path, const std::vector<std::string>& frames, double fps) {
  checkVideoOutput(path);
  if (frames.empty()) fail(ErrorKind::Input, path + ": a video needs at least one frame");
  auto [width, height] = videoSize(frames);
  const std::string temp = temporaryPathFor(path);
  const std::string size = std::to_string(width) + "x" + std::to_string(height), rate = formatNumber(fps);
  const std::string ffmpeg = findFfmpeg();
  // -nostdin: ffmpeg leaves the terminal alone; the frames reach it on a pipe, its "pipe:0" input.
  std::vector<std::string> args = {ffmpeg, "-nostdin", "-hide_banner", "-loglevel", "error", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", size, "-r", rate, "-i", "pipe:0",
                                   "-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf", "18", "-movflags", "+faststart",
                                   temp};
  Encoder encoder = startEncoder(args, path, temp);
  pid_t child = encoder.pid;
  // A dead encoder makes write() fail with EPIPE instead of killing vkmarch with SIGPIPE.
  auto previous = std::signal(SIGPIPE, SIG_IGN);
  bool fed = true;
  std::exception_ptr error;
  try {
    for (size_t i = 0; i < frames.size() && fed; ++i) {
      std::vector<unsigned char> bytes = encodeFrame(frames[i], width, height);
      fed = writeAll(encoder.input, bytes.data(), bytes.size());
    }
  } catch (...) {
    error = std::current_exception();
  }
  ::close(encoder.input);
  std::signal(SIGPIPE, previous);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (error) {
    discardTemporary(temp);
    std::rethrow_exception(error);
  }
  if (!fed || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    discardTemporary(temp);
    fail(ErrorKind::Input, path + ": ffmpeg failed (" +
                               (WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                                  : std::string("killed")) +
                               "); its message is above");
  }
  commitTemporary(temp, path);
}

}  // namespace vkm
