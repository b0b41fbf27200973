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
  for (int signal_number : {SIGINT, SIGTERM, SIGHUP}) ::sigaction(signal_number, &action, nullptr);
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
