#include "compiler/cli/output_folder.h"

#include <cerrno>
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <cctype>
#include <cstdint>
#include <new>
#include <optional>
#include <random>
#include <set>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include "compiler/cli/signal_cleanup.h"

namespace qlcc::cli {

namespace fs = std::filesystem;

namespace {

std::string Errno() { return std::strerror(errno); }

// "out/maglev/" and "out/maglev" name the same folder; so do "out/./maglev".
fs::path Normalize(const fs::path& dir) {
  fs::path p = dir.lexically_normal();
  if (p.filename().empty() && p.has_parent_path()) p = p.parent_path();
  return p;
}

fs::path ParentOf(const fs::path& dir) {
  const fs::path parent = dir.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

// out/maglev -> out/maglev<suffix>; maglev -> maglev<suffix> (no "./").
fs::path Sibling(const fs::path& dir, const std::string& suffix) {
  return dir.parent_path() / (dir.filename().string() + suffix);
}

bool FsyncPath(const fs::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

bool FsyncFolder(const fs::path& dir) { return FsyncPath(dir, O_RDONLY | O_DIRECTORY); }

// The whole content, then fsync, so that the rename publishes data that is
// on disk (ext4 and others may otherwise reorder the rename before the data).
bool WriteFileDurably(const fs::path& path, const std::string& content, std::string* error) {
  const std::unique_lock<std::mutex> lock = LockAgainstSignalCleanup();
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) {
    *error = fmt::format("cannot create {}: {}", path.string(), Errno());
    return false;
  }
  const char* data = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      *error = fmt::format("cannot write {}: {}", path.string(), Errno());
      ::close(fd);
      return false;
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    *error = fmt::format("cannot flush {} to disk: {}", path.string(), Errno());
    ::close(fd);
    return false;
  }
  if (::close(fd) != 0) {
    *error = fmt::format("cannot close {}: {}", path.string(), Errno());
    return false;
  }
  return true;
}

bool ExchangeNames(const fs::path& a, const fs::path& b, bool* unsupported) {
  *unsupported = false;
#if defined(__linux__) && defined(RENAME_EXCHANGE)
  if (::renameat2(AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), RENAME_EXCHANGE) == 0) return true;
  *unsupported = errno == EINVAL || errno == ENOSYS || errno == ENOTSUP;
  return false;
#else
  (void)a;
  (void)b;
  *unsupported = true;
  return false;
#endif
}

// Removes a folder qlcc wrote: its files first and the manifest last, so
// that a removal cut short leaves a folder that is still owned (and that the
// next run may still clean).
void RemoveQuietly(const fs::path& p) {
  std::error_code ec;
  std::vector<fs::path> entries;
  for (fs::directory_iterator it(p, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->path().filename() != kManifestName) entries.push_back(it->path());
  }
  for (const fs::path& e : entries) fs::remove_all(e, ec);
  fs::remove_all(p, ec);
}

bool ProcessAlive(long pid) {
  if (pid <= 0) return false;
  if (::kill(static_cast<pid_t>(pid), 0) == 0) return true;
  return errno == EPERM;  // alive, owned by someone else
}

constexpr const char* kManifestFormat = "qlcc output folder 1";
constexpr const char* kTmpMarker = ".qlcc-tmp-";
constexpr const char* kOldMarker = ".qlcc-old-";

std::string ManifestText(const OutputFiles& files) {
  std::set<std::string> names{kManifestName};
  for (const auto& [name, content] : files) names.insert(name);
  std::string text = std::string(kManifestFormat) + "\n";
  for (const std::string& n : names) text += n + "\n";
  return text;
}

// The names a manifest lists, or nullopt when `dir` has no readable,
// well-formed manifest (a regular file, not a link, its first line the
// format, at most 1 MiB).
std::optional<std::set<std::string>> ReadManifest(const fs::path& dir) {
  std::error_code ec;
  const fs::path path = dir / kManifestName;
  const fs::file_status st = fs::symlink_status(path, ec);
  if (ec || !fs::is_regular_file(st)) return std::nullopt;
  // Opened without blocking and checked again on the descriptor: a FIFO put
  // there after the check above must not hang the compile.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
  if (fd < 0) return std::nullopt;
  struct stat fst {};
  if (::fstat(fd, &fst) != 0 || !S_ISREG(fst.st_mode) || fst.st_size > (1 << 20)) {
    ::close(fd);
    return std::nullopt;
  }
  const std::size_t size = static_cast<std::size_t>(fst.st_size);
  std::string text(size, '\0');
  const ssize_t n = ::read(fd, text.data(), text.size());
  ::close(fd);
  if (n != static_cast<ssize_t>(size)) return std::nullopt;
  std::set<std::string> names;
  std::size_t start = 0;
  bool first = true;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) return std::nullopt;  // every line ends
    const std::string line = text.substr(start, end - start);
    if (first) {
      if (line != kManifestFormat) return std::nullopt;
      first = false;
    } else if (!line.empty()) {
      names.insert(line);
    }
    start = end + 1;
  }
  if (first || !names.count(kManifestName)) return std::nullopt;
  return names;
}

// "" when every entry of the existing folder `dir` is a regular file its
// manifest lists (an empty folder too), else why not.
std::string OwnershipProblem(const fs::path& dir) {
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  // Out of memory is the machine's failure, not the folder's (exit 3, as any
  // allocation failure).
  if (ec == std::errc::not_enough_memory) throw std::bad_alloc();
  if (ec) return fmt::format("it cannot be listed ({})", ec.message());
  std::vector<std::string> entries;
  for (const fs::directory_entry& e : it) entries.push_back(e.path().filename().string());
  if (entries.empty()) return "";
  const std::optional<std::set<std::string>> listed = ReadManifest(dir);
  if (!listed) {
    return fmt::format(
        "it is a folder that qlcc did not write (it has no {} manifest), and replacing it "
        "would delete its files",
        kManifestName);
  }
  std::vector<std::string> foreign;
  for (const std::string& name : entries) {
    const fs::file_status st = fs::symlink_status(dir / name, ec);
    if (ec || !fs::is_regular_file(st) || !listed->count(name)) foreign.push_back(name);
  }
  if (foreign.empty()) return "";
  std::sort(foreign.begin(), foreign.end());
  std::string shown;
  for (std::size_t i = 0; i < foreign.size() && i < 3; ++i) shown += (i ? ", " : "") + foreign[i];
  if (foreign.size() > 3) shown += fmt::format(" and {} more", foreign.size() - 3);
  return fmt::format("it holds {} that qlcc did not write ({}), and replacing it would delete {}",
                     foreign.size() == 1 ? "an entry" : "entries", shown, foreign.size() == 1 ? "it" : "them");
}

// A killed run's temporary whose manifest was cut short: nothing in it but
// a manifest that may not parse.
bool OnlyAManifest(const fs::path& dir) {
  std::error_code ec;
  int entries = 0;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const fs::file_status st = fs::symlink_status(it->path(), ec);
    if (ec || it->path().filename() != kManifestName || !fs::is_regular_file(st)) return false;
    ++entries;
  }
  return !ec && entries == 1;
}

// A user's path problem (exit 2) rather than the system's (exit 3).
bool IsPathErrno(int e) {
  return e == EACCES || e == EPERM || e == EROFS || e == ENOTDIR || e == ENOENT || e == ENAMETOOLONG || e == ELOOP ||
         e == EEXIST || e == EISDIR;
}

}  // namespace

std::string TemporarySuffix() {
  std::random_device device;
  const std::uint64_t random = (static_cast<std::uint64_t>(device()) << 32) ^ device();
  return fmt::format("{}-{:016x}", static_cast<long>(::getpid()), random);
}

bool IsDeadProcessSuffix(const std::string& suffix) {
  // A pid as getpid() prints it: 1 to 7 digits (Linux's pid_max is at most
  // 4194304), no leading zero.
  const std::size_t dash = suffix.find('-');
  if (dash == std::string::npos || dash == 0 || dash > 7 || suffix[0] == '0') return false;
  if (suffix.size() != dash + 1 + 16) return false;
  for (std::size_t i = 0; i < dash; ++i)
    if (suffix[i] < '0' || suffix[i] > '9') return false;
  for (std::size_t i = dash + 1; i < suffix.size(); ++i)
    if (!std::isxdigit(static_cast<unsigned char>(suffix[i])) || std::isupper(static_cast<unsigned char>(suffix[i])))
      return false;
  const long pid = std::stol(suffix.substr(0, dash));
  return pid > 0 && pid != static_cast<long>(::getpid()) && !ProcessAlive(pid);
}

OutputFolderPaths ResolveOutputFolder(const std::string& name) {
  OutputFolderPaths paths;
  paths.dir = Normalize(name);
  const std::string last = paths.dir.filename().string();
  if (name.empty() || paths.dir.empty() || last.empty() || last == "." || last == "..") {
    paths.error = fmt::format("'{}' cannot be the output folder: qlcc replaces the folder as a whole", name);
    return paths;
  }
  paths.failed = Sibling(paths.dir, ".failed");
  return paths;
}

std::string CheckReplaceable(const fs::path& dir_in) {
  const fs::path dir = Normalize(dir_in);
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (ec || !fs::exists(st)) return "";
  if (fs::is_symlink(st)) return "it is a symbolic link (qlcc replaces the folder itself; give the real path)";
  if (!fs::is_directory(st)) return "it exists and is not a folder";
  return OwnershipProblem(dir);
}

std::string CheckOutsideOutput(const fs::path& input, const fs::path& dir) {
  // Only a regular file can be in an output folder; a pipe (/dev/stdin) or a
  // missing file (reported by the spec's reader) cannot.
  std::error_code ec;
  const fs::file_status st = fs::status(input, ec);
  if (ec || !fs::is_regular_file(st)) return "";
  // Both resolved through the file system (links, "..") as far as they exist.
  const fs::path in = fs::weakly_canonical(fs::absolute(input, ec), ec);
  const fs::path out = ec ? fs::path() : fs::weakly_canonical(fs::absolute(Normalize(dir), ec), ec);
  if (ec) {
    return fmt::format("qlcc cannot tell whether it is inside the output folder {} ({})", dir.string(), ec.message());
  }
  const fs::path relative = in.lexically_relative(out);
  if (relative.empty() || *relative.begin() == "..") return "";
  return fmt::format("it is inside the output folder {}, which qlcc replaces as a whole", dir.string());
}

FolderWrite ReplaceFolder(const fs::path& dir_in, const OutputFiles& files, const ReplaceFolderOptions& options) {
  FolderWrite w;
  const fs::path dir = Normalize(dir_in);
  if (dir.empty() || dir.filename() == "." || dir.filename() == ".." || dir.filename().empty()) {
    w.error = fmt::format("'{}' cannot be the output folder", dir_in.string());
    w.hint = "give a folder name, e.g. -o out/maglev";
    w.path_unusable = true;
    return w;
  }
  if (const std::string why = CheckReplaceable(dir); !why.empty()) {
    w.error = fmt::format("will not replace {}: {}", dir.string(), why);
    w.hint = "choose another output folder, or remove that one";
    w.path_unusable = true;
    return w;
  }
  for (const auto& [name, content] : files) {
    // Names come from the compiler, never from the spec; a path here is a bug.
    if (name.empty() || name.find_first_of("/\n") != std::string::npos || name == "." || name == ".." ||
        name == kManifestName) {
      w.error = fmt::format("internal: bad output file name '{}'", name);
      return w;
    }
  }
  std::error_code ec;
  const fs::path parent = ParentOf(dir);
  fs::create_directories(parent, ec);
  if (ec) {
    w.error = fmt::format("cannot create the folder {}: {}", parent.string(), ec.message());
    w.hint = "check the path and the permissions of the output folder's parent";
    w.path_unusable = IsPathErrno(ec.value());
    return w;
  }
  // Both names first: nothing may throw between the mkdir and the clean-up.
  const fs::path tmp = Sibling(dir, kTmpMarker + TemporarySuffix());
  const fs::path old = Sibling(dir, kOldMarker + TemporarySuffix());
  RemovedOnSignal tmp_cleanup;
  {
    std::unique_lock<std::mutex> lock = LockAgainstSignalCleanup();
    if (::mkdir(tmp.c_str(), 0755) != 0) {
      const int error = errno;
      w.error = fmt::format("cannot create the temporary folder {}: {}", tmp.string(), std::strerror(error));
      w.hint = "check that the output folder's parent is writable";
      w.path_unusable = IsPathErrno(error);
      return w;
    }
    tmp_cleanup.Register(tmp, lock);
  }
  auto fail = [&](std::string error) {
    RemoveQuietly(tmp);
    w.ok = false;
    w.error = std::move(error);
    if (w.hint.empty()) w.hint = "check the free space and the permissions of the output folder; nothing was changed";
    return w;
  };
  // A rename refused for the path's sake (permissions, a mount point) is the
  // user's to fix (exit 2); any other failure is the system's (exit 3).
  auto rename_failed = [&](std::string error, int e) {
    w.path_unusable = IsPathErrno(e) || e == EBUSY;
    return fail(std::move(error));
  };
  // Step 1: the manifest first, so that a killed run's temporary is owned
  // (everything in it is listed) and can be cleaned by the next run.
  std::string error;
  if (!WriteFileDurably(tmp / kManifestName, ManifestText(files), &error)) return fail(error);
  for (const auto& [name, content] : files) {
    if (!WriteFileDurably(tmp / name, content, &error)) return fail(error);
  }
  if (!FsyncFolder(tmp)) return fail(fmt::format("cannot flush {} to disk: {}", tmp.string(), Errno()));
  if (options.after_write) options.after_write();

  // The renames below and the clean-up's registration are one step under
  // the lock: a signal sees the folders before or after, never between.
  std::unique_lock<std::mutex> lock = LockAgainstSignalCleanup();
  // Step 2.
  if (!fs::exists(fs::symlink_status(dir, ec))) {
    if (::rename(tmp.c_str(), dir.c_str()) != 0) {
      const int e = errno;
      lock.unlock();
      return rename_failed(fmt::format("cannot rename {} to {}: {}", tmp.string(), dir.string(), std::strerror(e)), e);
    }
    tmp_cleanup.Forget(lock);
    lock.unlock();
    FsyncFolder(parent);
    w.ok = true;
    return w;
  }
  // The folder moved aside is removed only if it is still owned: a file put
  // into DIR while the compile ran (an editor's save, a build folder) makes
  // it not, and then the old folder goes back where it was.
  auto still_owned = [&](const fs::path& moved) {
    const fs::file_status st = fs::symlink_status(moved, ec);
    if (ec || !fs::is_directory(st)) return std::string("it is no longer a folder");
    return OwnershipProblem(moved);
  };
  // Step 3a. The temporary name now holds the old output: still removed on
  // a signal, as it should be, once it is known to be owned.
  bool unsupported = true;
  if (options.use_exchange && ExchangeNames(tmp, dir, &unsupported)) {
    if (const std::string why = still_owned(tmp); !why.empty()) {
      bool back = true;
      if (!ExchangeNames(tmp, dir, &back)) {
        tmp_cleanup.Forget(lock);  // it holds the earlier DIR: never removed
        lock.unlock();
        w.error = fmt::format(
            "{} changed during the compile ({}), and could not be put back: the earlier {} is "
            "now {}, the new output is at {}",
            dir.string(), why, dir.string(), tmp.string(), dir.string());
        w.hint = fmt::format("move {} back by hand; nothing in it was deleted", tmp.string());
        w.path_unusable = true;
        return w;
      }
      lock.unlock();
      w.path_unusable = true;
      w.hint = "nothing was replaced; compile again, or into another folder";
      return fail(fmt::format("will not replace {}: it changed during the compile and {}", dir.string(), why));
    }
    lock.unlock();
    FsyncFolder(parent);
    RemoveQuietly(tmp);
    w.ok = true;
    w.exchanged = true;
    return w;
  }
  if (!unsupported) {
    const int e = errno;
    lock.unlock();
    return rename_failed(fmt::format("cannot swap {} into place: {}", dir.string(), std::strerror(e)), e);
  }
  // Step 3b.
  if (::rename(dir.c_str(), old.c_str()) != 0) {
    const int e = errno;
    lock.unlock();
    return rename_failed(fmt::format("cannot move the old {} aside: {}", dir.string(), std::strerror(e)), e);
  }
  if (const std::string why = still_owned(old); !why.empty()) {
    const bool back = ::rename(old.c_str(), dir.c_str()) == 0;
    lock.unlock();
    w.path_unusable = true;
    if (!back) {
      w.hint = fmt::format("the earlier {} is at {}: move it back by hand", dir.string(), old.string());
    } else {
      w.hint = "nothing was replaced; compile again, or into another folder";
    }
    return fail(fmt::format("will not replace {}: it changed during the compile and {}", dir.string(), why));
  }
  if (::rename(tmp.c_str(), dir.c_str()) != 0) {
    const int e = errno;
    const bool back = ::rename(old.c_str(), dir.c_str()) == 0;  // put the old output back
    lock.unlock();
    if (!back) {
      w.hint = fmt::format("the earlier output is at {}; the next qlcc compile into {} puts it back", old.string(),
                           dir.string());
    }
    return rename_failed(fmt::format("cannot rename {} to {}: {}", tmp.string(), dir.string(), std::strerror(e)), e);
  }
  tmp_cleanup.Register(old, lock);
  lock.unlock();
  FsyncFolder(parent);
  RemoveQuietly(old);
  w.ok = true;
  return w;
}

std::vector<std::string> CleanStaleFolders(const fs::path& dir_in) {
  std::vector<std::string> cleaned;
  const fs::path dir = Normalize(dir_in);
  if (dir.empty()) return cleaned;
  const fs::path parent = ParentOf(dir);
  std::error_code ec;
  fs::directory_iterator it(parent, ec);
  if (ec) return cleaned;
  std::vector<fs::path> stale_tmp, stale_old;
  const std::string base = dir.filename().string();
  for (const fs::directory_entry& e : it) {
    const std::string name = e.path().filename().string();
    for (const std::string& b : {base, base + ".failed"}) {
      for (const char* marker : {kTmpMarker, kOldMarker}) {
        const std::string prefix = b + marker;
        if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
        if (!IsDeadProcessSuffix(name.substr(prefix.size()))) continue;
        const fs::file_status st = fs::symlink_status(e.path(), ec);
        if (ec || !fs::is_directory(st)) continue;
        if (!OwnershipProblem(e.path()).empty() && !OnlyAManifest(e.path())) continue;
        (marker == kTmpMarker ? stale_tmp : stale_old).push_back(e.path());
      }
    }
  }
  for (const fs::path& p : stale_tmp) {
    RemoveQuietly(p);
    cleaned.push_back(p.string());
  }
  for (const fs::path& p : stale_old) {
    // DIR.qlcc-old-... or DIR.failed.qlcc-old-...: the folder it was moved from.
    const std::string name = p.filename().string();
    const fs::path home = parent / name.substr(0, name.rfind(kOldMarker));
    if (!fs::exists(fs::symlink_status(home, ec)) && ::rename(p.c_str(), home.c_str()) == 0) {
      cleaned.push_back(p.string() + " (restored as " + home.string() + ")");
    } else {
      RemoveQuietly(p);
      cleaned.push_back(p.string());
    }
  }
  return cleaned;
}

bool RemoveOutputFolder(const fs::path& dir_in) {
  const fs::path dir = Normalize(dir_in);
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(dir, ec))) return false;
  if (!CheckReplaceable(dir).empty()) return false;
  fs::remove_all(dir, ec);
  return !ec;
}

}  // namespace qlcc::cli
