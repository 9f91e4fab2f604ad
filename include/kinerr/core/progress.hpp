#pragma once
// Progress of long computations (Monte Carlo, brute force, whole runs). The library never prints:
// it calls a ProgressCallback, which the CLI renders as a progress bar on stderr
// (docs/resources.md). Reporting never changes a result: it only counts finished work.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>

namespace kinerr {

/// One report: `done` of `total` work units of `task` are finished, `elapsed_seconds` after the
/// task began. For one task, reports arrive one at a time (never concurrently), `done` never
/// decreases, the first report has done = 0 and the last done = total.
struct ProgressUpdate {
  std::string_view task;  ///< "fourier", "exact", "brute_force", "monte_carlo", ...
  std::uint64_t done = 0;
  std::uint64_t total = 0;
  double elapsed_seconds = 0.0;
  /// done / total (1 for total = 0).
  double fraction() const {
    return total == 0 ? 1.0 : static_cast<double>(done) / static_cast<double>(total);
  }
};

/// Called from whichever thread finished the work; calls are serialised by ProgressTracker, so
/// the callback needs no locking of its own. It should return quickly and must not throw (an
/// exception is swallowed and ends the reports of that task). Empty: no reports.
using ProgressCallback = std::function<void(const ProgressUpdate&)>;

/// Counts finished work units of one task from any number of threads and reports to a callback
/// at most once per 1/1000 of the total (plus the first and the last report). advance() is one
/// atomic addition when no report is due.
class ProgressTracker {
 public:
  /// Reports done = 0 at once (if the callback is not empty).
  ProgressTracker(ProgressCallback callback, std::string task, std::uint64_t total);
  ProgressTracker(const ProgressTracker&) = delete;
  ProgressTracker& operator=(const ProgressTracker&) = delete;
  /// A task that ends without finish() (it threw) never reports done = total.
  ~ProgressTracker() = default;

  /// Adds `units` finished units (thread-safe). Reports if the next 1/1000 step is reached and
  /// no other thread is reporting at that moment (a report skipped that way is covered by a later
  /// one or by finish()).
  void advance(std::uint64_t units) noexcept;
  /// Reports done = total once; later calls do nothing.
  void finish() noexcept;
  bool active() const noexcept { return static_cast<bool>(callback_); }

 private:
  void report(std::uint64_t done) noexcept;  // caller holds mutex_
  ProgressCallback callback_;
  std::string task_;
  std::uint64_t total_;
  std::uint64_t step_;  // units per report
  std::atomic<std::uint64_t> done_{0};
  std::atomic<std::uint64_t> next_report_;
  std::mutex mutex_;
  std::uint64_t reported_ = 0;  // largest done reported (under mutex_)
  bool finished_ = false;       // under mutex_
  std::chrono::steady_clock::time_point start_;
};

}  // namespace kinerr
