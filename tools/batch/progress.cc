#include "tools/batch/progress.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace shoal::batch {

std::string FormatDuration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  if (s < 60) return fmt::format("{}s", s);
  if (s < 3600) return fmt::format("{}m{:02}s", s / 60, s % 60);
  return fmt::format("{}h{:02}m", s / 3600, (s % 3600) / 60);
}

Progress::Progress(size_t total, size_t skipped, bool bar, std::FILE* out)
    : total_(total),
      skipped_(skipped),
      bar_(bar),
      out_(out),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {
  fmt::print(out_, "batch: {} runs to do{}\n", total_,
             skipped_ ? fmt::format(", {} already finished (skipped)", skipped_) : "");
  std::fflush(out_);
}

void Progress::RunFinished(const RunRecord& record) {
  ++done_;
  const bool ok = record.status == RunStatus::kComplete;
  if (!ok) ++failed_;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta =
      done_ ? elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done_) : 0.0;
  if (bar_) {
    if (!ok) {
      const std::string first_line = record.error.substr(0, record.error.find('\n'));
      fmt::print(out_, "\r\033[K  run {} {}: {}\n", record.index, ToString(record.status),
                 first_line);
    }
    Draw(0, true);
    return;
  }
  fmt::print(out_, "batch: {}/{} run {} {} ({:.1f} s){}, ETA {}\n", done_, total_, record.index,
             ToString(record.status), record.wall_time,
             failed_ ? fmt::format(", {} not complete", failed_) : "", FormatDuration(eta));
  std::fflush(out_);
}

void Progress::Tick(size_t running) { Draw(running, false); }

void Progress::Draw(size_t running, bool force) {
  if (!bar_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && drawn_ && now - last_draw_ < std::chrono::milliseconds(200)) return;
  last_draw_ = now;
  drawn_ = true;
  constexpr int kWidth = 30;
  const double fraction = total_ ? static_cast<double>(done_) / static_cast<double>(total_) : 1.0;
  const int filled = static_cast<int>(fraction * kWidth);
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const std::string eta = done_ ? FormatDuration(elapsed / static_cast<double>(done_) *
                                                 static_cast<double>(total_ - done_))
                                : "?";
  fmt::print(out_, "\r\033[K[{}{}] {}/{} {:3.0f}%{}{} elapsed {} ETA {}", std::string(filled, '#'),
             std::string(kWidth - filled, '.'), done_, total_, 100.0 * fraction,
             running ? fmt::format(" running {}", running) : "",
             failed_ ? fmt::format(" not complete {}", failed_) : "", FormatDuration(elapsed), eta);
  std::fflush(out_);
}

void Progress::Finish(const std::string& message) {
  if (bar_ && drawn_) fmt::print(out_, "\n");
  fmt::print(out_, "batch: {}\n", message);
  std::fflush(out_);
}

}  // namespace shoal::batch
