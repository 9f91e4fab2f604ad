#pragma once
// The CLI's rendering of kinerr::ProgressCallback reports on stderr (docs/resources.md):
// carriage-return updates of one line when stderr is a terminal, a few plain lines otherwise.
// stdout is never written.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "kinerr/app/resources.hpp"
#include "kinerr/core/progress.hpp"

namespace kinerr_cli {

enum class ProgressMode { automatic, always, never };

class ProgressBar {
 public:
  /// Tasks whose estimate (or elapsed time) exceeds this are shown in automatic mode.
  static constexpr double kLongSeconds = 2.0;

  ProgressBar(ProgressMode mode, kinerr::RunEstimate estimate)
      : mode_(mode), estimate_(std::move(estimate)), terminal_(isatty(STDERR_FILENO) == 1) {}
  ~ProgressBar() { close(); }

  kinerr::ProgressCallback callback() {
    if (mode_ == ProgressMode::never) return {};
    return [this](const kinerr::ProgressUpdate& u) { update(u); };
  }
  /// Ends an open terminal line (before an error message, say).
  void close() {
    if (open_) std::fputs("\n", stderr);
    open_ = false;
  }

 private:
  void update(const kinerr::ProgressUpdate& u) {
    const std::string task(u.task);
    if (task != task_) {  // a new task
      close();
      task_ = task;
      shown_ = mode_ == ProgressMode::always || estimate_.method_seconds(task) > kLongSeconds;
      printed_quarter_ = -1;
      last_draw_ = -1.0;
    }
    if (!shown_ && mode_ == ProgressMode::automatic && u.elapsed_seconds > kLongSeconds)
      shown_ = true;
    if (!shown_) return;
    const bool last = u.done >= u.total;
    if (terminal_) {
      if (!last && last_draw_ >= 0.0 && u.elapsed_seconds - last_draw_ < 0.1)
        return;  // 10 redraws a second
      last_draw_ = u.elapsed_seconds;
      std::fprintf(stderr, "\r%s", line(u).c_str());
      open_ = !last;
      if (last) std::fputs("\n", stderr);
    } else {
      const int quarter = static_cast<int>(std::floor(u.fraction() * 4.0));  // 0, 25, 50, 75, 100 %
      if (quarter <= printed_quarter_) return;
      printed_quarter_ = quarter;
      std::fprintf(stderr, "%s\n", line(u).c_str());
    }
    std::fflush(stderr);
  }

  static std::string line(const kinerr::ProgressUpdate& u) {
    constexpr int kWidth = 30;
    const double f = u.fraction();
    const int filled = static_cast<int>(f * kWidth);
    std::string bar = "[" + std::string(static_cast<std::size_t>(filled), '#') +
                      std::string(static_cast<std::size_t>(kWidth - filled), '.') + "]";
    char text[160];
    std::string eta = "ETA ?";
    if (u.done >= u.total)
      eta = "done";
    else if (u.done > 0)
      eta = "ETA " +
            kinerr::format_seconds(u.elapsed_seconds * static_cast<double>(u.total - u.done) /
                                   static_cast<double>(u.done));
    std::snprintf(text, sizeof text, "kinerr: %-20s %s %3d%%  %s elapsed, %s",
                  std::string(u.task).c_str(), bar.c_str(), static_cast<int>(f * 100.0),
                  kinerr::format_seconds(u.elapsed_seconds).c_str(), eta.c_str());
    return text;
  }

  ProgressMode mode_;
  kinerr::RunEstimate estimate_;
  bool terminal_;
  std::string task_;
  bool shown_ = false, open_ = false;
  int printed_quarter_ = -1;
  double last_draw_ = -1.0;
};

}  // namespace kinerr_cli
