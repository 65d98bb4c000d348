#include "tools/batch/interrupt.h"

#include <csignal>
#include <initializer_list>

namespace shoal::batch {
namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void OnInterrupt(int signal) {
  if (g_signal == 0) g_signal = signal;
}

}  // namespace

void InstallInterruptHandlers() {
  struct sigaction action {};
  action.sa_handler = OnInterrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  for (int s : {SIGINT, SIGTERM, SIGHUP}) sigaction(s, &action, nullptr);
}

int PendingInterrupt() { return g_signal; }

}  // namespace shoal::batch
