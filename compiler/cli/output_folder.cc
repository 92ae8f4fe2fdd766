#include "compiler/cli/output_folder.h"

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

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

fs::path Sibling(const fs::path& dir, const std::string& suffix) {
  return ParentOf(dir) / (dir.filename().string() + suffix);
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

void RemoveQuietly(const fs::path& p) {
  std::error_code ec;
  fs::remove_all(p, ec);
}

bool ProcessAlive(long pid) {
  if (pid <= 0) return false;
  if (::kill(static_cast<pid_t>(pid), 0) == 0) return true;
  return errno == EPERM;  // alive, owned by someone else
}

// The pid of a sibling named <base><marker><digits>, or -1.
long PidSuffix(const std::string& name, const std::string& base, const std::string& marker) {
  const std::string prefix = base + marker;
  if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) return -1;
  const std::string digits = name.substr(prefix.size());
  if (digits.size() > 10) return -1;
  for (char c : digits)
    if (c < '0' || c > '9') return -1;
  return std::stol(digits);
}

}  // namespace

std::string CheckReplaceable(const fs::path& dir_in) {
  const fs::path dir = Normalize(dir_in);
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (ec || !fs::exists(st)) return "";
  if (fs::is_symlink(st)) return "it is a symbolic link (qlcc replaces the folder itself; give the real path)";
  if (!fs::is_directory(st)) return "it exists and is not a folder";
  if (fs::exists(dir / "report.json", ec)) return "";
  if (fs::is_empty(dir, ec) && !ec) return "";
  return "it is a folder that qlcc did not write (no report.json), and replacing it would delete its files";
}

FolderWrite ReplaceFolder(const fs::path& dir_in, const OutputFiles& files, const ReplaceFolderOptions& options) {
  FolderWrite w;
  const fs::path dir = Normalize(dir_in);
  if (dir.empty() || dir.filename() == "." || dir.filename() == "..") {
    w.error = fmt::format("'{}' cannot be the output folder", dir_in.string());
    w.hint = "give a folder name, e.g. -o out/maglev";
    return w;
  }
  if (const std::string why = CheckReplaceable(dir); !why.empty()) {
    w.error = fmt::format("will not replace {}: {}", dir.string(), why);
    w.hint = "choose another output folder, or remove that one";
    return w;
  }
  std::error_code ec;
  const fs::path parent = ParentOf(dir);
  fs::create_directories(parent, ec);
  if (ec) {
    w.error = fmt::format("cannot create the folder {}: {}", parent.string(), ec.message());
    w.hint = "check the path and the permissions of the output folder's parent";
    return w;
  }
  const std::string pid = std::to_string(static_cast<long>(::getpid()));
  const fs::path tmp = Sibling(dir, ".tmp-" + pid);
  RemoveQuietly(tmp);  // only this process could have made it
  if (::mkdir(tmp.c_str(), 0755) != 0) {
    w.error = fmt::format("cannot create the temporary folder {}: {}", tmp.string(), Errno());
    w.hint = "check that the output folder's parent is writable";
    return w;
  }
  auto fail = [&](std::string error) {
    RemoveQuietly(tmp);
    w.ok = false;
    w.error = std::move(error);
    if (w.hint.empty()) w.hint = "check the free space and the permissions of the output folder";
    return w;
  };
  // Step 1.
  for (const auto& [name, content] : files) {
    // Names come from the compiler, never from the spec; a path here is a bug.
    if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..") {
      return fail(fmt::format("internal: bad output file name '{}'", name));
    }
    std::string error;
    if (!WriteFileDurably(tmp / name, content, &error)) return fail(error);
  }
  if (!FsyncFolder(tmp)) return fail(fmt::format("cannot flush {} to disk: {}", tmp.string(), Errno()));

  // Step 2.
  if (!fs::exists(fs::symlink_status(dir, ec))) {
    if (::rename(tmp.c_str(), dir.c_str()) != 0) {
      return fail(fmt::format("cannot rename {} to {}: {}", tmp.string(), dir.string(), Errno()));
    }
    FsyncFolder(parent);
    w.ok = true;
    return w;
  }
  // Step 3a.
  bool unsupported = true;
  if (options.use_exchange && ExchangeNames(tmp, dir, &unsupported)) {
    FsyncFolder(parent);
    RemoveQuietly(tmp);  // the old output
    w.ok = true;
    w.exchanged = true;
    return w;
  }
  if (!unsupported) {
    return fail(fmt::format("cannot swap {} into place: {}", dir.string(), Errno()));
  }
  // Step 3b.
  const fs::path old = Sibling(dir, ".old-" + pid);
  RemoveQuietly(old);
  if (::rename(dir.c_str(), old.c_str()) != 0) {
    return fail(fmt::format("cannot move the old {} aside: {}", dir.string(), Errno()));
  }
  if (::rename(tmp.c_str(), dir.c_str()) != 0) {
    const std::string error = Errno();
    ::rename(old.c_str(), dir.c_str());  // put the old output back
    return fail(fmt::format("cannot rename {} to {}: {}", tmp.string(), dir.string(), error));
  }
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
  const long self = static_cast<long>(::getpid());
  std::error_code ec;
  fs::directory_iterator it(parent, ec);
  if (ec) return cleaned;
  std::vector<fs::path> stale_tmp, stale_old;
  const std::string base = dir.filename().string();
  for (const fs::directory_entry& e : it) {
    const std::string name = e.path().filename().string();
    for (const std::string& b : {base, base + ".failed"}) {
      const long tmp_pid = PidSuffix(name, b, ".tmp-");
      if (tmp_pid > 0 && tmp_pid != self && !ProcessAlive(tmp_pid)) stale_tmp.push_back(e.path());
      const long old_pid = PidSuffix(name, b, ".old-");
      if (old_pid > 0 && old_pid != self && !ProcessAlive(old_pid)) stale_old.push_back(e.path());
    }
  }
  for (const fs::path& p : stale_tmp) {
    RemoveQuietly(p);
    cleaned.push_back(p.string());
  }
  for (const fs::path& p : stale_old) {
    // <base>.old-<pid> or <base>.failed.old-<pid>: the folder it was moved from.
    const std::string name = p.filename().string();
    const fs::path home = parent / name.substr(0, name.rfind(".old-"));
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
