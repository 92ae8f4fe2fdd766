#include "compiler/codegen/target_size.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <new>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <fmt/format.h>

extern char** environ;

namespace qlcc::codegen {
namespace {

namespace fs = std::filesystem;

// The executable `name` on PATH, "" when there is none.
std::string FindOnPath(const std::string& name) {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    std::size_t end = dirs.find(':', start);
    if (end == std::string::npos) end = dirs.size();
    const std::string dir = end > start ? dirs.substr(start, end - start) : ".";
    const std::string candidate = dir + "/" + name;
    struct stat st {};
    if (stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) && access(candidate.c_str(), X_OK) == 0)
      return candidate;
    start = end + 1;
  }
  return "";
}

// A fresh folder under the system's temporary directory, removed on exit
// from the measurement whatever happens.
class TempFolder {
 public:
  explicit TempFolder(const std::string& parent) {
    std::error_code ec;
    const fs::path base = parent.empty() ? fs::temp_directory_path(ec) : fs::path(parent);
    if (ec) return;
    std::string pattern = (base / "qlcc-size-XXXXXX").string();
    if (mkdtemp(pattern.data()) != nullptr) path_ = pattern;
  }
  ~TempFolder() {
    if (path_.empty()) return;
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

struct ToolRun {
  bool started = false, timed_out = false;
  int status = -1;  // exit status, -1 when killed by a signal
  std::string out;  // stdout and stderr
};

// Runs argv[0] (an absolute path) with argv, stdin from /dev/null, stdout and
// stderr into `log`, in the C locale with TMPDIR the folder of `log`, and
// kills it after `timeout` seconds.
ToolRun Spawn(const std::vector<std::string>& argv, const fs::path& log, const TargetSizeOptions& options) {
  const double timeout = options.timeout_seconds;
  ToolRun run;
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // TMPDIR is the measurement's own folder: the compiler's intermediate
  // files (cc1's .s) go where qlcc removes them, also when the tool is
  // killed (a timeout, or qlcc's clean-up on a signal) before its own.
  std::vector<std::string> env_strings{"LC_ALL=C", "TMPDIR=" + log.parent_path().string()};
  for (char** e = environ; e && *e; ++e)
    if (std::strncmp(*e, "LC_ALL=", 7) != 0 && std::strncmp(*e, "TMPDIR=", 7) != 0) env_strings.emplace_back(*e);
  std::vector<char*> env;
  for (std::string& e : env_strings) env.push_back(e.data());
  env.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  // Its own process group, so that a timeout also ends the compiler's
  // children (cc1, as).
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  // The tool starts with no signal blocked and the default actions (qlcc
  // blocks SIGINT, SIGTERM and SIGHUP for its clean-up thread and ignores
  // SIGXFSZ; a child would inherit both).
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGXFSZ}) sigaddset(&defaults, sig);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args[0], &actions, &attr, args.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  // Out of memory or processes is qlcc's own resource failure, not a missing
  // tool: it fails as any allocation does (nothing written), instead of
  // writing a report that measures less than the same spec gives otherwise.
  if (rc == ENOMEM || rc == EAGAIN) throw std::bad_alloc();
  if (rc != 0) return run;
  run.started = true;
  if (options.spawned) options.spawned(static_cast<long>(pid));
  // Told once the process (and its group, on a timeout) is reaped.
  struct Reaped {
    const TargetSizeOptions& options;
    long pid;
    ~Reaped() {
      if (options.reaped) options.reaped(pid);
    }
  } reaped{options, static_cast<long>(pid)};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  int status = 0;
  for (;;) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) return run;
    if (std::chrono::steady_clock::now() > deadline) {
      kill(-pid, SIGKILL);
      waitpid(pid, &status, 0);
      run.timed_out = true;
      return run;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(log, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  run.out = text.str();
  return run;
}

std::string Failure(const std::string& tool, const ToolRun& run, double timeout) {
  if (!run.started) return fmt::format("not measured: {} could not be started", tool);
  if (run.timed_out) return fmt::format("not measured: {} did not finish within {:g} s", tool, timeout);
  return fmt::format("not measured: {} failed (exit status {})", tool, run.status);
}

}  // namespace

const std::vector<std::string>& CortexM4SizeFlags() {
  static const std::vector<std::string> flags = {"-std=c99",          "-Os",
                                                 "-mthumb",           "-mcpu=cortex-m4",
                                                 "-mfloat-abi=hard",  "-mfpu=fpv4-sp-d16",
                                                 "-ffunction-sections", "-c"};
  return flags;
}

nlohmann::json TargetSize::ToJson() const {
  if (!measured) return {{"measured", false}, {"target", target}, {"reason", reason}};
  return {{"measured", true},
          {"target", target},
          {"compiler", compiler_version},
          {"flags", flags},
          {"size_tool", "arm-none-eabi-size (Berkeley format: .text includes the static const tables)"},
          {"text_bytes", text},
          {"data_bytes", data},
          {"bss_bytes", bss}};
}

TargetSize MeasureCortexM4Size(const std::map<std::string, std::string>& files, const std::string& prefix,
                               const TargetSizeOptions& options) {
  TargetSize result;
  result.flags = CortexM4SizeFlags();
  const std::string gcc = FindOnPath(options.compiler);
  if (gcc.empty()) {
    result.reason = fmt::format("not measured: {} not found", options.compiler);
    return result;
  }
  const std::string size = FindOnPath(options.size_tool);
  if (size.empty()) {
    result.reason = fmt::format("not measured: {} not found", options.size_tool);
    return result;
  }
  const std::string source = prefix + ".c";
  if (!files.count(source)) {
    result.reason = "not measured: no " + source + " was emitted";
    return result;
  }
  TempFolder tmp(options.scratch_parent);
  if (tmp.path().empty()) {
    result.reason = "not measured: no temporary folder could be made";
    return result;
  }
  // The C and its headers (names the compiler made: <prefix>.c/.h, qlcc_fixed.h).
  for (const auto& [name, text] : files) {
    const bool c_file = name.size() > 2 && (name.ends_with(".c") || name.ends_with(".h"));
    if (!c_file || name.find('/') != std::string::npos) continue;
    std::ofstream(tmp.path() / name, std::ios::binary) << text;
  }
  const ToolRun version = Spawn({gcc, "--version"}, tmp.path() / "version.log", options);
  if (version.status != 0) {
    result.reason = Failure(options.compiler, version, options.timeout_seconds);
    return result;
  }
  result.compiler_version = version.out.substr(0, version.out.find('\n'));

  const fs::path object = tmp.path() / (prefix + ".o");
  std::vector<std::string> argv{gcc};
  argv.insert(argv.end(), result.flags.begin(), result.flags.end());
  argv.push_back((tmp.path() / source).string());
  argv.push_back("-o");
  argv.push_back(object.string());
  const ToolRun compile = Spawn(argv, tmp.path() / "compile.log", options);
  if (compile.status != 0) {
    result.reason = Failure(options.compiler, compile, options.timeout_seconds);
    return result;
  }
  const ToolRun sized = Spawn({size, object.string()}, tmp.path() / "size.log", options);
  if (sized.status != 0) {
    result.reason = Failure(options.size_tool, sized, options.timeout_seconds);
    return result;
  }
  // "   text    data     bss     dec     hex filename", then one line per object.
  const std::size_t eol = sized.out.find('\n');
  std::istringstream row(eol == std::string::npos ? std::string() : sized.out.substr(eol + 1));
  long text = -1, data = -1, bss = -1;
  if (!(row >> text >> data >> bss) || text < 0 || data < 0 || bss < 0) {
    result.reason = fmt::format("not measured: {} printed no Berkeley-format sizes", options.size_tool);
    return result;
  }
  result.measured = true;
  result.text = text;
  result.data = data;
  result.bss = bss;
  return result;
}

}  // namespace qlcc::codegen
