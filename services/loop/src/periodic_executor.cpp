#include "wmr/loop/periodic_executor.hpp"

#include "wmr/metrics/percentile.hpp"

#include <sys/prctl.h>

#include <algorithm>
#include <stdexcept>

namespace wmr::loop {

std::string Describe(const LoopWarning& w) {
  std::string s;
  if (w.kind == LoopWarningKind::kOverrun) {
    s = "cycle of slot " + std::to_string(w.slot) + " overran the next slot by " +
        std::to_string(w.overrun.count() / 1000) + " us";
  } else {
    s = "skipped " + std::to_string(w.skipped) + " missed cycle(s) before slot " +
        std::to_string(w.slot);
  }
  if (w.suppressed > 0) s += " (" + std::to_string(w.suppressed) + " similar warnings suppressed)";
  return s;
}

PeriodicExecutor::PeriodicExecutor(Pacer& pacer, ExecutorOptions options)
    : pacer_(pacer), options_(std::move(options)) {
  if (options_.period <= Nanoseconds{0}) {
    throw std::invalid_argument("PeriodicExecutor: period must be > 0, got " +
                                std::to_string(options_.period.count()) + " ns");
  }
  if (options_.lateness_window == 0) {
    throw std::invalid_argument("PeriodicExecutor: lateness_window must be > 0");
  }
  window_.assign(options_.lateness_window, 0);
  scratch_.reserve(options_.lateness_window);
}

void PeriodicExecutor::Run(const std::function<CycleResult(const CycleInfo&)>& body,
                           std::uint64_t max_cycles) {
  if (options_.minimal_timer_slack) prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  const Nanoseconds period = options_.period;
  Nanoseconds next = pacer_.Now();  // slot 0
  std::uint64_t slot = 0;
  std::uint64_t run = 0;
  while (!stop_.load(std::memory_order_relaxed)) {
    pacer_.SleepUntil(next);
    const Nanoseconds woke = pacer_.Now();
    // Slots that passed entirely while we slept (or worked) are skipped, not run in a burst.
    std::uint64_t skipped = 0;
    if (woke - next >= period) {
      skipped = static_cast<std::uint64_t>((woke - next) / period);
      next += period * static_cast<std::int64_t>(skipped);
      slot += skipped;
      skipped_ += skipped;
      Warn({LoopWarningKind::kSkipped, slot, Nanoseconds{0}, skipped, 0}, woke);
    }
    const Nanoseconds lateness = std::max(woke - next, Nanoseconds{0});
    Record(lateness);

    const CycleInfo info{slot,
                         cycles_,
                         next,
                         woke,
                         lateness,
                         skipped,
                         period * static_cast<std::int64_t>(skipped + 1)};
    const CycleResult result = body(info);
    ++cycles_;
    ++run;

    next += period;
    ++slot;
    const Nanoseconds end = pacer_.Now();
    if (end > next) {
      ++overruns_;
      Warn({LoopWarningKind::kOverrun, info.slot, end - next, 0, 0}, end);
    }
    if (result == CycleResult::kStop || (max_cycles != 0 && run >= max_cycles)) break;
  }
  stop_.store(false);
}

void PeriodicExecutor::Record(Nanoseconds lateness) {
  const std::int64_t ns = lateness.count();
  window_[window_next_] = ns;
  window_next_ = (window_next_ + 1) % window_.size();
  window_size_ = std::min(window_size_ + 1, window_.size());
  lateness_max_total_ = std::max(lateness_max_total_, ns);
}

void PeriodicExecutor::Warn(const LoopWarning& warning, Nanoseconds now) {
  if (warned_ && now - last_warning_ < options_.warning_interval) {
    ++suppressed_;
    ++suppressed_total_;
    return;
  }
  warned_ = true;
  last_warning_ = now;
  LoopWarning w = warning;
  w.suppressed = suppressed_;
  suppressed_ = 0;
  if (options_.on_warning) options_.on_warning(w);
}

ExecutorStats PeriodicExecutor::stats() const {
  ExecutorStats s;
  s.cycles = cycles_;
  s.overruns = overruns_;
  s.skipped = skipped_;
  s.warnings_suppressed = suppressed_total_;
  s.lateness.samples = window_size_;
  s.lateness.max_total = Nanoseconds{lateness_max_total_};
  if (window_size_ == 0) return s;
  scratch_.assign(window_.begin(), window_.begin() + static_cast<std::ptrdiff_t>(window_size_));
  // Nearest-rank percentiles (metrics/percentile.hpp), by partial sort: no allocation.
  auto rank = [&](double p) {
    const std::size_t idx = metrics::NearestRankIndex(window_size_, p);
    std::nth_element(scratch_.begin(), scratch_.begin() + static_cast<std::ptrdiff_t>(idx),
                     scratch_.end());
    return Nanoseconds{scratch_[idx]};
  };
  s.lateness.p50 = rank(0.50);
  s.lateness.p99 = rank(0.99);
  s.lateness.max = Nanoseconds{*std::max_element(scratch_.begin(), scratch_.end())};
  return s;
}

}  // namespace wmr::loop
