#include "io/atomic_file.h"

#include <unistd.h>

#include <array>
#include <atomic>
#include <csignal>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <mutex>

#include "core/error.h"

namespace vkm {

void checkWritablePath(const std::string& path) {
  std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (parent.empty()) parent = ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(parent, ec))
    fail(ErrorKind::Input, path + ": folder '" + parent.string() + "' does not exist");
  if (access(parent.c_str(), W_OK) != 0) fail(ErrorKind::Input, path + ": folder '" + parent.string() + "' is not writable");
  if (std::filesystem::path(path).filename().string().size() > 255)
    fail(ErrorKind::Input, path + ": file name longer than 255 bytes");
}

namespace {

// The temporaries being written, for the signal handler: fixed slots it can read without locks
// or allocation (a slot's `used` flag is set after its path and cleared before it is reused).
struct TemporarySlot {
  std::atomic<bool> used{false};
  char path[4096];
};
std::array<TemporarySlot, 64> gTemporaries;
std::mutex gTemporariesMutex;
// A signal's cleanup sets gStopping, then waits while gCreating counts writers between naming a
// temporary and its file existing: each of those either finishes creating it before the cleanup
// removes the temporaries, or sees gStopping and never creates it (sequentially consistent
// atomics, so one of the two sees the other's write).
std::atomic<bool> gStopping{false};
std::atomic<int> gCreating{0};

void track(const std::string& temp) {
  if (temp.size() >= sizeof(TemporarySlot::path)) return;
  std::lock_guard lock(gTemporariesMutex);
  for (TemporarySlot& slot : gTemporaries)
    if (!slot.used.load(std::memory_order_relaxed)) {
      std::memcpy(slot.path, temp.c_str(), temp.size() + 1);
      slot.used.store(true, std::memory_order_release);
      return;
    }
}

void untrack(const std::string& temp) {
  std::lock_guard lock(gTemporariesMutex);
  for (TemporarySlot& slot : gTemporaries)
    if (slot.used.load(std::memory_order_relaxed) && temp == slot.path) slot.used.store(false, std::memory_order_release);
}

extern "C" void removeTemporariesAndExit(int signal) {
  gStopping.store(true);
  // Bounded: a writer the signal interrupted on this very thread never leaves its creation.
  for (int waited = 0; gCreating.load() > 0 && waited < 500; ++waited) {
    timespec millisecond{0, 1000000};
    nanosleep(&millisecond, nullptr);
  }
  for (TemporarySlot& slot : gTemporaries)
    if (slot.used.load(std::memory_order_acquire)) unlink(slot.path);
  const char* what = signal == SIGINT ? "vkmarch: interrupted (SIGINT); unfinished output files removed\n"
                                      : "vkmarch: terminated (SIGTERM); unfinished output files removed\n";
  ssize_t ignored = write(STDERR_FILENO, what, std::strlen(what));
  (void)ignored;
  std::signal(signal, SIG_DFL);  // the conventional status: killed by this signal
  std::raise(signal);
}

}  // namespace

TemporaryCreation::TemporaryCreation() {
  gCreating.fetch_add(1);
  if (gStopping.load()) {
    gCreating.fetch_sub(1);
    for (;;) pause();  // the process is ending: create nothing the cleanup would miss
  }
}

TemporaryCreation::~TemporaryCreation() { gCreating.fetch_sub(1); }

void removeTemporariesOnSignals() {
  for (int s : {SIGINT, SIGTERM, SIGHUP}) std::signal(s, removeTemporariesAndExit);
}

std::string temporaryPathFor(const std::string& path) {
  // A counter keeps concurrent writers of one process apart; the stem is cut so the name fits
  // in NAME_MAX (255 bytes) whenever the final name does.
  static std::atomic<uint64_t> counter{0};
  std::filesystem::path target(path);
  std::string ext = target.extension().string(), stem = target.stem().string();
  std::string tag = ".tmp-" + std::to_string(getpid()) + "-" + std::to_string(counter++);
  size_t room = 255 - std::min<size_t>(255, 1 + tag.size() + ext.size());
  if (stem.size() > room) stem.resize(room);
  std::string temp = (target.parent_path() / ("." + stem + tag + ext)).string();
  track(temp);
  return temp;
}

std::string fileIdentity(const std::string& path) {
  std::error_code ec;
  std::filesystem::path p = std::filesystem::weakly_canonical(std::filesystem::absolute(path, ec), ec);
  return ec ? std::filesystem::path(path).lexically_normal().string() : p.string();
}

void discardTemporary(const std::string& temp) {
  std::error_code ec;
  std::filesystem::remove(temp, ec);
  untrack(temp);
}

void commitTemporary(const std::string& temp, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    discardTemporary(temp);
    fail(ErrorKind::Input, path + ": cannot move the finished file into place: " + ec.message());
  }
  untrack(temp);
}

void writeFileAtomically(const std::string& path, const std::string& text) {
  checkWritablePath(path);
  std::string temp;
  std::ofstream out;
  {
    TemporaryCreation creating;
    temp = temporaryPathFor(path);
    out.open(temp, std::ios::binary | std::ios::trunc);
  }
  {
    out << text;
    out.flush();
    if (!out) {
      discardTemporary(temp);
      fail(ErrorKind::Input, path + ": cannot write file");
    }
  }
  commitTemporary(temp, path);
}

}  // namespace vkm
