#pragma once
/// Ctrl-C and kill handling for a batch: SIGINT, SIGTERM and SIGHUP only set a flag; the
/// scheduler loop sees it, stops its runs, marks them interrupted and writes what it has.

namespace shoal::batch {

/// Installs the handlers (idempotent). Without SA_RESTART, so blocking waits return early.
void InstallInterruptHandlers();

/// The signal that asked the batch to stop, or 0 if none arrived.
int PendingInterrupt();

/// Exit code for a batch stopped by `signal` (128 + signal, as shells report it).
inline int InterruptExitCode(int signal) { return 128 + signal; }

}  // namespace shoal::batch
