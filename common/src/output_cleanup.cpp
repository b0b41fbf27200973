#include "steercal/common/output_cleanup.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <climits>
#include <cstring>

namespace steercal {
namespace {

// Enough for every file a command writes at once (a pipeline stage writes a handful).
constexpr int kSlots = 256;

static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler reads these flags");

// Outputs are opened and committed by the main thread only (the worker pools compute), so
// a slot is never reused while the handler may be reading it on another thread.
struct Slot {
  std::atomic<bool> used{false};   // claimed by a writer
  std::atomic<bool> ready{false};  // path complete: the handler may unlink it
  char path[PATH_MAX];
};

// The one piece of process-wide mutable state in the libraries, and why: a signal handler
// cannot be handed a context, so what it must undo has to be reachable without one.
Slot slots[kSlots];

extern "C" void removeTemporariesAndReraise(int signal_number) {
  for (Slot& slot : slots)
    if (slot.ready.load(std::memory_order_acquire)) ::unlink(slot.path);
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);
}

}  // namespace

void removeTemporariesOnSignals() {
  struct sigaction action {};
  action.sa_handler = removeTemporariesAndReraise;
  sigemptyset(&action.sa_mask);
  for (int signal_number : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction inherited {};
    ::sigaction(signal_number, nullptr, &inherited);
    // A signal the parent ignores stays ignored (nohup, a background job's SIGINT).
    if (inherited.sa_handler == SIG_IGN) continue;
    ::sigaction(signal_number, &action, nullptr);
  }
  // A FIFO whose reader went away: the write fails with EPIPE, which the output reports,
  // instead of the process dying with its temporaries on disk.
  ::signal(SIGPIPE, SIG_IGN);
}

int registerTemporary(const std::filesystem::path& path) {
  const std::string& text = path.native();
  if (text.size() >= PATH_MAX) return -1;
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (!slots[i].used.compare_exchange_strong(expected, true)) continue;
    std::memcpy(slots[i].path, text.c_str(), text.size() + 1);
    slots[i].ready.store(true, std::memory_order_release);
    return i;
  }
  return -1;
}

void unregisterTemporary(int slot) {
  if (slot < 0 || slot >= kSlots) return;
  slots[slot].ready.store(false, std::memory_order_release);
  slots[slot].used.store(false, std::memory_order_release);
}

}  // namespace steercal
