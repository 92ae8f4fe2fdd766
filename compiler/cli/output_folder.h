#pragma once
// Writing the output of `qlcc compile` so that nothing is lost on a failed or
// killed run: the folder DIR is replaced whole, or not at all, and only when
// qlcc provably wrote everything in it.
//
// Ownership. Every folder qlcc writes holds the manifest `.qlcc-output`: its
// first line "qlcc output folder 1" (the format), then the name of every
// file qlcc wrote there, the manifest's own included. An existing DIR is
// replaced or removed only when it is empty, or when it holds a manifest and
// nothing but regular files that the manifest lists; anything else (a
// folder of the user's with a report.json among their files, a subfolder, a
// symbolic link) is refused and left as it is.
//
// ReplaceFolder(DIR, files), in this order:
//   1. write the manifest and then every file into a fresh sibling
//      DIR.qlcc-tmp-<pid>-<random> (mode 0755; files 0644, created with
//      O_EXCL; every write, fsync and close checked), fsync the folder;
//   2. if DIR does not exist: rename the temporary to DIR, fsync the parent.
//      Atomic: DIR appears complete or not at all.
//   3. if DIR exists (and is owned, see above):
//      a. Linux: renameat2(RENAME_EXCHANGE) swaps the two names in one step
//         (DIR is the old folder, then the new one, never missing); fsync the
//         parent; remove the old folder, now under the temporary name.
//      b. where the file system does not support the exchange (EINVAL,
//         ENOSYS, ENOTSUP): rename DIR to DIR.qlcc-old-<pid>-<random>, the
//         temporary to DIR, fsync the parent, remove the old one. FAILURE
//         WINDOW: between the two renames DIR does not exist; a crash there
//         leaves the old output complete under the old name and the new one
//         under the temporary name. CleanStaleFolders() at the next run
//         renames the old one back to DIR (the earlier good output wins: the
//         new one was never confirmed) and removes the temporary.
//   A failure at any step removes the temporary and leaves DIR as it was.
//   On SIGINT, SIGTERM or SIGHUP the temporary is removed (signal_cleanup.h).
//
// Temporaries carry the pid and 16 random hex digits, a name no user
// chooses; a killed run's are removed by the next run only when the name has
// exactly that form, the process is gone, and the folder is owned.
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace qlcc::cli {

// File name (a plain name, no '/') -> content.
using OutputFiles = std::map<std::string, std::string>;

// The manifest's name; it is added to the files by ReplaceFolder.
inline constexpr const char* kManifestName = ".qlcc-output";

struct FolderWrite {
  bool ok = false;
  std::string error;  // what went wrong, one line, when !ok
  std::string hint;   // what to do next
  // The output folder's path cannot be made (permissions, a file in the
  // way): the user's to fix (exit 2). Otherwise a failed write is the
  // system's (a full disk, `ulimit -f`, an I/O error: exit 3).
  bool path_unusable = false;
  bool exchanged = false;  // step 3a was used (false: 2 or 3b)
};

// The output folder a user named, normalized ("out/maglev/" and
// "out/./maglev" are out/maglev), and its sibling DIR.failed; `error` when
// the name cannot be an output folder (".", "..", "/", empty).
struct OutputFolderPaths {
  std::filesystem::path dir, failed;
  std::string error;
};
OutputFolderPaths ResolveOutputFolder(const std::string& name);

// "" when `dir` may be replaced by ReplaceFolder (absent, empty, or owned as
// above), else why not.
std::string CheckReplaceable(const std::filesystem::path& dir);

// "" unless `input` (a file the command reads) is `dir` or inside it, where
// the replacement would delete it; then why.
std::string CheckOutsideOutput(const std::filesystem::path& input, const std::filesystem::path& dir);

struct ReplaceFolderOptions {
  // Try step 3a; false goes straight to the fallback 3b (for tests, and for
  // file systems known not to support the exchange).
  bool use_exchange = true;
  // Called after step 1, before the renames: lets a test change DIR in the
  // window between the ownership check and the exchange.
  std::function<void()> after_write;
};

// Steps 1-3 above. Never throws for file-system errors (they are returned);
// on any failure the temporary folder is removed and `dir` is unchanged.
FolderWrite ReplaceFolder(const std::filesystem::path& dir, const OutputFiles& files,
                          const ReplaceFolderOptions& options = {});

// Removes the temporaries (and restores or removes the old folders) of
// `dir` and of DIR.failed left by killed runs: only names of exactly the form
// above, whose process is gone, whose folder is owned. Returns what it
// removed or restored, for --verbose.
std::vector<std::string> CleanStaleFolders(const std::filesystem::path& dir);

// Removes `dir` if it is owned (CheckReplaceable passes and it exists);
// used to drop an outdated DIR.failed after a success. False if not removed.
bool RemoveOutputFolder(const std::filesystem::path& dir);

// A fresh name suffix "<pid>-<16 hex digits>" for a temporary.
std::string TemporarySuffix();

// True when `suffix` has the form TemporarySuffix() gives and its pid is
// not a live process (and not this one).
bool IsDeadProcessSuffix(const std::string& suffix);

}  // namespace qlcc::cli
