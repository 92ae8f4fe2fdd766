#include "compiler/cli/scratch_folder.h"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <system_error>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include "compiler/cli/output_folder.h"

namespace qlcc::cli {

namespace fs = std::filesystem;

namespace {

constexpr const char* kScratchPrefix = "qlcc-scratch-";
constexpr const char* kScratchMarker = ".qlcc-scratch";

// A killed compile's scratch folder: exactly the name ScratchFolder gives, a
// real folder with the marker, and its process gone.
void RemoveStaleScratchFolders(const fs::path& tmp) {
  std::error_code ec;
  fs::directory_iterator it(tmp, ec);
  if (ec) return;
  std::vector<fs::path> stale;
  const std::string prefix = kScratchPrefix;
  for (const fs::directory_entry& e : it) {
    const std::string name = e.path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    if (!IsDeadProcessSuffix(name.substr(prefix.size()))) continue;
    const fs::file_status st = fs::symlink_status(e.path(), ec);
    if (ec || !fs::is_directory(st)) continue;
    if (fs::is_regular_file(fs::symlink_status(e.path() / kScratchMarker, ec))) {
      stale.push_back(e.path());
    } else {
      ::rmdir(e.path().c_str());  // killed before its marker: removed only if empty
    }
  }
  for (const fs::path& p : stale) fs::remove_all(p, ec);
}

}  // namespace

fs::path SystemTemporaryDirectory() {
  const char* env = std::getenv("TMPDIR");
  return env != nullptr && *env != '\0' ? fs::path(env) : fs::path("/tmp");
}

ScratchFolder::ScratchFolder() {
  const fs::path tmp = SystemTemporaryDirectory();
  const bool from_env = std::getenv("TMPDIR") != nullptr && *std::getenv("TMPDIR") != '\0';
  const std::string named = from_env ? fmt::format("TMPDIR is {}", tmp.string()) : "the temporary directory /tmp";
  std::error_code ec;
  if (!fs::is_directory(tmp, ec)) {
    error_ = fmt::format("{}, which is not a folder", named);
    return;
  }
  RemoveStaleScratchFolders(tmp);
  const fs::path path = tmp / (kScratchPrefix + TemporarySuffix());
  {
    std::unique_lock<std::mutex> lock = LockAgainstSignalCleanup();
    if (::mkdir(path.c_str(), 0700) != 0) {
      error_ = fmt::format("{}, where qlcc cannot create a folder: {}", named, std::strerror(errno));
      return;
    }
    cleanup_.Register(path, lock);
  }
  const int fd = ::open((path / kScratchMarker).c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0 || ::close(fd) != 0) {
    error_ = fmt::format("{}, where qlcc cannot write a file: {}", named, std::strerror(errno));
    fs::remove_all(path, ec);
    return;
  }
  path_ = path;
}

ScratchFolder::~ScratchFolder() {
  if (path_.empty()) return;
  std::error_code ec;
  fs::remove_all(path_, ec);
}

}  // namespace qlcc::cli
