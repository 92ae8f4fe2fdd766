#pragma once
// Writing the output of `qlcc compile` so that nothing is lost on a failed or
// killed run: the folder DIR
// is replaced whole, or not at all.
//
// ReplaceFolder(DIR, files), in this order:
//   1. write every file into the sibling DIR.tmp-<pid> (created fresh, mode
//      0755; files 0644, created with O_EXCL), fsync each file and then the
//      temporary folder itself;
//   2. if DIR does not exist: rename(DIR.tmp-<pid>, DIR), fsync the parent.
//      Atomic: DIR appears complete or not at all.
//   3. if DIR exists (and is a qlcc output folder, see below):
//      a. Linux: renameat2(DIR.tmp-<pid>, DIR, RENAME_EXCHANGE) swaps the
//         two names in one step (DIR is the old folder, then the new one,
//         never missing); fsync the parent; remove the old folder, now at
//         DIR.tmp-<pid>.
//      b. where the file system does not support the exchange (EINVAL,
//         ENOSYS, ENOTSUP): rename(DIR, DIR.old-<pid>), rename(DIR.tmp-<pid>,
//         DIR), fsync the parent, remove DIR.old-<pid>. FAILURE WINDOW:
//         between the two renames DIR does not exist; a crash there leaves
//         the old output complete at DIR.old-<pid> and the new one at
//         DIR.tmp-<pid>. CleanStaleFolders() at the next run renames such an
//         orphaned DIR.old-<pid> back to DIR (the earlier good output wins:
//         the new one was never confirmed) and removes the temporary one.
//   A crash in step 1 leaves only DIR.tmp-<pid>, which CleanStaleFolders()
//   removes once its process is gone; DIR is untouched.
//
// Safety: an existing DIR is replaced only when it is a folder that is empty
// or holds a report.json (what qlcc writes); anything else is refused, so
// `-o .` or `-o ~` never deletes a user's files.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace qlcc::cli {

// File name (a plain name, no '/') -> content.
using OutputFiles = std::map<std::string, std::string>;

struct FolderWrite {
  bool ok = false;
  std::string error;  // what went wrong, one line, when !ok
  std::string hint;   // what to do next
  bool exchanged = false;  // step 3a was used (false: 2 or 3b)
};

// "" when `dir` may be replaced by ReplaceFolder (it is absent, or an empty
// folder, or a folder with report.json), else why not.
std::string CheckReplaceable(const std::filesystem::path& dir);

struct ReplaceFolderOptions {
  // Try step 3a; false goes straight to the fallback 3b (for tests, and for
  // file systems known not to support the exchange).
  bool use_exchange = true;
};

// Steps 1-3 above. Never throws for file-system errors (they are returned);
// on any failure the temporary folder is removed and `dir` is unchanged.
FolderWrite ReplaceFolder(const std::filesystem::path& dir, const OutputFiles& files,
                          const ReplaceFolderOptions& options = {});

// Removes DIR.tmp-<pid> (and restores or removes DIR.old-<pid>) siblings of
// `dir` whose process <pid> is no longer alive, left by a killed run.
// Returns the names of the folders it removed or restored, for --verbose.
std::vector<std::string> CleanStaleFolders(const std::filesystem::path& dir);

// Removes `dir` if it is a qlcc output folder (CheckReplaceable passes);
// used to drop an outdated DIR.failed after a success. False if not removed.
bool RemoveOutputFolder(const std::filesystem::path& dir);

}  // namespace qlcc::cli
