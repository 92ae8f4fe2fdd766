#pragma once
// What a signal leaves behind: nothing. SIGINT, SIGTERM and SIGHUP are
// blocked in every thread and taken by one thread that waits for them
// (sigwait); it removes every path registered below (the output folder's
// temporary, the scratch folder of the Cortex-M4 size measurement), then
// ends the process by the same signal, so that its parent sees why.
// SIGXFSZ (a write past `ulimit -f`) is ignored: the write then fails with
// EFBIG, and the checked write reports it like a full disk.
//
// The registry's lock is held by the output folder while it writes a file
// or renames a folder, so the clean-up never races a rename: it sees a
// temporary before or after the step, never in the middle.
#include <filesystem>
#include <mutex>

namespace qlcc::cli {

// Call first in main(), before any thread exists (threads inherit the
// blocked mask). Without it (unit tests), registration still works and
// signals keep their default action.
void InstallSignalCleanup();

// The lock the clean-up takes before it removes anything.
std::unique_lock<std::mutex> LockAgainstSignalCleanup();

// A path removed (recursively) if a signal arrives while it is registered.
// Register and Forget need the lock held (LockAgainstSignalCleanup), so that
// the path's creation or rename and its registration are one step.
// Process groups (a spawned tool and its children) killed, and reaped,
// before the paths are removed: a compiler still writing into the scratch
// folder would otherwise outlive qlcc and keep the folder from going.
void KillOnSignal(long process_group);
void ForgetProcessGroup(long process_group);

class RemovedOnSignal {
 public:
  RemovedOnSignal() = default;
  ~RemovedOnSignal();
  RemovedOnSignal(const RemovedOnSignal&) = delete;
  RemovedOnSignal& operator=(const RemovedOnSignal&) = delete;
  void Register(const std::filesystem::path& path, const std::unique_lock<std::mutex>& held);
  void Forget(const std::unique_lock<std::mutex>& held);

 private:
  int slot_ = -1;
};

}  // namespace qlcc::cli
