#include "compiler/cli/spec_loading.h"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include "compiler/spec/parse_spec.h"

namespace qlcc::cli {

namespace {

// The file's bytes, or nullopt with a diagnostic. Read once, into memory:
// what is parsed is what is hashed into the emitted banner, even if the file
// is replaced during the compile. A regular file, or a pipe read to its end
// (`qlcc check /dev/stdin < spec.json`); anything else (a device such as
// /dev/zero, a socket, a folder) is refused before a byte is read. The open
// does not block: a named pipe with no writer reads as empty.
std::optional<std::string> ReadSpecFile(const std::string& path, Diagnostics& diagnostics) {
  const char* example = "give the path of a JSON spec, e.g. examples/maglev/maglev.json";
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    const int error = errno;
    if (error == ENOENT || error == ENOTDIR) {
      diagnostics.Error("", "file", "cannot read the spec: no such file", example);
    } else if (error == EISDIR) {
      diagnostics.Error("", "file", "cannot read the spec: it is a directory, not a file", example);
    } else {
      diagnostics.Error("", "file", std::string("cannot read the spec: ") + std::strerror(error));
    }
    return std::nullopt;
  }
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    diagnostics.Error("", "file", std::string("cannot read the spec: ") + std::strerror(errno));
    return std::nullopt;
  }
  if (S_ISDIR(st.st_mode)) {
    diagnostics.Error("", "file", "cannot read the spec: it is a directory, not a file", example);
    return std::nullopt;
  }
  if (!S_ISREG(st.st_mode) && !S_ISFIFO(st.st_mode)) {
    diagnostics.Error("", "file",
                      fmt::format("cannot read the spec: it is a {}, not a regular file or a pipe",
                                  S_ISCHR(st.st_mode)    ? "character device"
                                  : S_ISBLK(st.st_mode)  ? "block device"
                                  : S_ISSOCK(st.st_mode) ? "socket"
                                                         : "special file"),
                      example);
    return std::nullopt;
  }
  const std::string too_big = fmt::format(
      "cannot read the spec: it is larger than {} bytes (16 MiB), the "
      "largest spec qlcc reads",
      kMaxSpecFileBytes);
  const char* too_big_hint = "a spec is a small JSON object; check that SPEC is the right file";
  // Refused before reading: a spec is a few kilobytes, and a 100 MB file took
  // seconds to parse before any diagnostic.
  if (S_ISREG(st.st_mode) && static_cast<std::uintmax_t>(st.st_size) > kMaxSpecFileBytes) {
    diagnostics.Error("", "file",
                      fmt::format("cannot read the spec: it is {} bytes, the largest spec qlcc reads is "
                                  "{} bytes (16 MiB)",
                                  st.st_size, kMaxSpecFileBytes),
                      too_big_hint);
    return std::nullopt;
  }
  // From here on, reads block (a pipe's writer may be slow).
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0) {
      if (errno == EINTR) continue;
      diagnostics.Error("", "file", std::string("cannot read the spec: ") + std::strerror(errno));
      return std::nullopt;
    }
    if (n == 0) break;
    if (text.size() + static_cast<std::size_t>(n) > kMaxSpecFileBytes) {
      diagnostics.Error("", "file", too_big, too_big_hint);
      return std::nullopt;
    }
    text.append(buffer, static_cast<std::size_t>(n));
  }
  if (text.empty() && S_ISFIFO(st.st_mode)) {
    diagnostics.Error(
        "", "file", "cannot read the spec: the pipe gave no bytes (it has no writer, or its input is empty)", example);
    return std::nullopt;
  }
  return text;
}

}  // namespace

LoadedProblem LoadProblem(const std::string& path) {
  LoadedProblem loaded;
  loaded.exit_code = kExitInvalid;
  std::optional<std::string> text = ReadSpecFile(path, loaded.diagnostics);
  if (!text) return loaded;
  loaded.text = *text;
  ParseResult parsed = ParseSpec(*text);
  loaded.diagnostics.Append(parsed.diagnostics);
  if (!parsed.spec) return loaded;
  LowerResult lowered = Lower(*parsed.spec);
  loaded.diagnostics.Append(lowered.diagnostics);
  if (!lowered.problem) return loaded;
  loaded.problem = std::move(lowered.problem);
  loaded.exit_code = kExitOk;
  return loaded;
}

void PrintDiagnostics(const std::string& path, const Diagnostics& diagnostics, std::ostream& err) {
  err << Render(path, diagnostics);
}

}  // namespace qlcc::cli
