#pragma once
/// Progress of a batch on stderr: on a terminal a bar redrawn in place with counts and ETA; in a
/// log (not a tty) one plain line per finished run.

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <string>

#include "tools/batch/run_record.h"

namespace shoal::batch {

/// Seconds as "42s", "3m07s", "2h05m".
std::string FormatDuration(double seconds);

/// Progress reporter.
class Progress {
 public:
  /// `total`: runs to do in this session; `skipped`: runs already finished earlier (resume).
  /// `bar`: draw a terminal bar (use isatty) rather than lines.
  Progress(size_t total, size_t skipped, bool bar, std::FILE* out = stderr);
  /// A run ended (any status).
  void RunFinished(const RunRecord& record);
  /// Redraws the bar (rate-limited); call from the scheduler loop.
  void Tick(size_t running);
  /// Final line.
  void Finish(const std::string& message);

 private:
  void Draw(size_t running, bool force);
  size_t total_, skipped_;
  bool bar_;
  std::FILE* out_;
  size_t done_ = 0, failed_ = 0;
  std::chrono::steady_clock::time_point start_, last_draw_;
  bool drawn_ = false;
};

}  // namespace shoal::batch
