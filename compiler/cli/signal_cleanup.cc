#include "compiler/cli/signal_cleanup.h"

#include <cassert>
#include <csignal>
#include <map>
#include <set>
#include <system_error>

#include <pthread.h>
#include <sys/wait.h>
#include <unistd.h>

namespace qlcc::cli {

namespace fs = std::filesystem;

namespace {

// Never destroyed: a signal may arrive while exit() runs the destructors of
// static objects, and the clean-up thread still needs both.
std::mutex& RegistryMutex() {
  static std::mutex* m = new std::mutex;
  return *m;
}

// Slot -> path; guarded by RegistryMutex().
std::map<int, fs::path>& Registry() {
  static std::map<int, fs::path>* paths = new std::map<int, fs::path>;
  return *paths;
}

// Process groups to kill; guarded by RegistryMutex().
std::set<long>& ProcessGroups() {
  static std::set<long>* groups = new std::set<long>;
  return *groups;
}

sigset_t CleanupSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  return set;
}

[[noreturn]] void CleanUpAndDie(int sig) {
  // Held until the process ends: the other threads may not write another
  // file, or report the write that the clean-up made fail.
  RegistryMutex().lock();
  for (long group : ProcessGroups()) {
    ::kill(static_cast<pid_t>(-group), SIGKILL);
    ::waitpid(static_cast<pid_t>(group), nullptr, 0);
  }
  for (const auto& [slot, path] : Registry()) {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  // The default action, from this thread: the process ends by `sig`.
  std::signal(sig, SIG_DFL);
  sigset_t only;
  sigemptyset(&only);
  sigaddset(&only, sig);
  pthread_sigmask(SIG_UNBLOCK, &only, nullptr);
  ::raise(sig);
  ::_exit(128 + sig);  // not reached
}

// The clean-up thread, once it runs (for ForwardToCleanup).
pthread_t g_cleanup_thread;

// A thread that does not block the signals (one a library started before
// main, e.g. a sanitizer's or a thread pool's) may be the one a
// process-directed signal is delivered to; without a handler its default
// action would end the process with the temporaries in place. The handler
// hands the signal to the clean-up thread, whose sigwait takes it
// (pthread_kill is async-signal-safe).
extern "C" void ForwardToCleanup(int sig) { pthread_kill(g_cleanup_thread, sig); }

void* WaitForSignals(void*) {
  const sigset_t set = CleanupSignals();
  for (;;) {
    int sig = 0;
    if (sigwait(&set, &sig) == 0) CleanUpAndDie(sig);
  }
}

}  // namespace

void InstallSignalCleanup() {
  std::signal(SIGXFSZ, SIG_IGN);
  const sigset_t set = CleanupSignals();
  if (pthread_sigmask(SIG_BLOCK, &set, nullptr) != 0) return;
  // A small stack: the thread only removes folders, and a compile run under
  // a tight address-space limit must still start.
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstacksize(&attr, 256 << 10);
  pthread_attr_setdetachstate(&attr, PTHREAD_CREATE_DETACHED);
  pthread_t thread;
  const int rc = pthread_create(&thread, &attr, &WaitForSignals, nullptr);
  pthread_attr_destroy(&attr);
  // No thread (no memory for it): the signals keep their default action.
  if (rc != 0) {
    pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
    return;
  }
  g_cleanup_thread = thread;
  struct sigaction forward = {};
  forward.sa_handler = &ForwardToCleanup;
  sigemptyset(&forward.sa_mask);
  forward.sa_flags = SA_RESTART;
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &forward, nullptr);
}

void KillOnSignal(long process_group) {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  ProcessGroups().insert(process_group);
}

void ForgetProcessGroup(long process_group) {
  std::lock_guard<std::mutex> lock(RegistryMutex());
  ProcessGroups().erase(process_group);
}

std::unique_lock<std::mutex> LockAgainstSignalCleanup() { return std::unique_lock<std::mutex>(RegistryMutex()); }

RemovedOnSignal::~RemovedOnSignal() {
  if (slot_ < 0) return;
  std::lock_guard<std::mutex> lock(RegistryMutex());
  Registry().erase(slot_);
}

void RemovedOnSignal::Register(const fs::path& path, const std::unique_lock<std::mutex>& held) {
  assert(held.owns_lock() && held.mutex() == &RegistryMutex());
  (void)held;
  static int next_slot = 0;
  if (slot_ < 0) slot_ = next_slot++;
  // Absolute: the clean-up must not depend on the working folder.
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  Registry()[slot_] = ec ? path : absolute;
}

void RemovedOnSignal::Forget(const std::unique_lock<std::mutex>& held) {
  assert(held.owns_lock() && held.mutex() == &RegistryMutex());
  (void)held;
  if (slot_ < 0) return;
  Registry().erase(slot_);
  slot_ = -1;
}

}  // namespace qlcc::cli
