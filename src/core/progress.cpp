#include "kinerr/core/progress.hpp"

#include <algorithm>

namespace kinerr {

namespace {
constexpr std::uint64_t kReports = 1000;  // at most one report per 1/1000 of the total
}

ProgressTracker::ProgressTracker(ProgressCallback callback, std::string task, std::uint64_t total)
    : callback_(std::move(callback)),
      task_(std::move(task)),
      total_(total),
      step_(std::max<std::uint64_t>(1, total / kReports)),
      next_report_(step_),
      start_(std::chrono::steady_clock::now()) {
  if (!callback_) return;
  std::lock_guard lock(mutex_);
  report(0);
}

void ProgressTracker::advance(std::uint64_t units) noexcept {
  if (!callback_) return;
  const std::uint64_t done = done_.fetch_add(units, std::memory_order_relaxed) + units;
  if (done < next_report_.load(std::memory_order_relaxed)) return;
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || finished_) return;
  const std::uint64_t now = std::min(done_.load(std::memory_order_relaxed), total_);
  next_report_.store(now + step_, std::memory_order_relaxed);
  if (now > reported_) report(now);
}

void ProgressTracker::finish() noexcept {
  if (!callback_) return;
  std::lock_guard lock(mutex_);
  if (finished_) return;
  report(total_);
  finished_ = true;
}

void ProgressTracker::report(std::uint64_t done) noexcept {
  reported_ = std::max(reported_, done);
  ProgressUpdate update;
  update.task = task_;
  update.done = reported_;
  update.total = total_;
  update.elapsed_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  try {
    callback_(update);
  } catch (...) {
    finished_ = true;  // a failing callback gets no further reports
  }
}

}  // namespace kinerr
