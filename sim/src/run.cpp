#include "wmr/sim/run.hpp"

#include <chrono>

#include "wmr/loop/cycle.hpp"
#include "wmr/loop/pacer.hpp"
#include "wmr/loop/periodic_executor.hpp"
#include "wmr/scoring/rows.hpp"

namespace wmr::sim {
namespace {

// One cycle k (t = k * control_period_s) of the in-process run, in the cycle vocabulary of
// services/loop: Read the plant's truth and sensor sample, Update the controller, Write the
// command into the plant (integrated over the period, or previewed on the last sample) and the
// row. The same calls in the same order as a plain for-loop, so the rows are bit-exact.
class SimCycle final : public loop::CycleComponent {
 public:
  SimCycle(const scenario::Scenario& s, const std::vector<control::ParameterChange>& changes,
           RunResult& result, std::atomic<std::size_t>* rows_done)
      : s_(s),
        steps_(s.Steps()),
        plant_(s.plant),
        slice_(scenario::ControllerSliceOf(s)),
        controller_(slice_.params, slice_.nominal_robot),
        schedule_(slice_.params),
        result_(result),
        rows_done_(rows_done) {
    for (const control::ParameterChange& c : changes) schedule_.Submit(c, std::nullopt);
  }

  loop::CycleResult Read(const loop::CycleInfo&) override {
    truth_ = plant_.Truth();
    measurement_ = plant_.Measure(truth_);
    return loop::CycleResult::kContinue;
  }

  loop::CycleResult Update(const loop::CycleInfo&) override {
    // The cycle boundary, as in wmr-controller: due changes before this sample's update.
    if (schedule_.DueBefore(measurement_.seq, result_.applied_changes)) {
      controller_ = control::SlidingModeController(schedule_.params(), slice_.nominal_robot);
    }
    out_ = controller_.Update(measurement_, memory_);
    return loop::CycleResult::kContinue;
  }

  loop::CycleResult Write(const loop::CycleInfo& info) override {
    const std::uint64_t k = info.cycle;
    plant::StepReport applied;
    if (k < steps_) {
      applied = plant_.Advance(out_.command, s_.control_period_s);
      result_.rejected_commands += applied.command_rejected ? 1 : 0;
    } else {
      // The last row reports what would be applied next, without integrating past the end.
      applied = plant_.Preview(out_.command, s_.control_period_s);
    }
    result_.rows.push_back(scoring::MakeRow(truth_, out_.s1, out_.s2, applied));
    if (rows_done_) {
      const std::size_t n = result_.rows.size();
      rows_done_->store(n, std::memory_order_release);
      // A wake-up (a futex call) every 256 rows: the writer formats them in one go.
      if (n % 256 == 0 || k == steps_) rows_done_->notify_all();
    }
    return k < steps_ ? loop::CycleResult::kContinue : loop::CycleResult::kStop;
  }

  std::uint64_t invalid_measurements() const { return memory_.rejected; }

 private:
  const scenario::Scenario& s_;
  const std::uint64_t steps_;
  plant::PlantSimulator plant_;
  const scenario::ControllerSlice slice_;
  control::SlidingModeController controller_;
  control::ParameterSchedule schedule_;
  control::ControllerMemory memory_;
  RunResult& result_;
  std::atomic<std::size_t>* const rows_done_;
  plant::GroundTruth truth_;
  model::Measurement measurement_;
  control::ControllerOutput out_;
};

}  // namespace

RunResult Run(const scenario::Scenario& s, const std::vector<control::ParameterChange>& changes) {
  RunResult result;
  RunInto(s, result, nullptr, changes);
  return result;
}

void RunInto(const scenario::Scenario& s, RunResult& result, std::atomic<std::size_t>* rows_done,
             const std::vector<control::ParameterChange>& changes) {
  result.rows.reserve(s.Steps() + 1);
  SimCycle cycle(s, changes, result, rows_done);
  // As fast as possible: virtual time, one period per cycle, nothing skipped. The plant is
  // integrated with control_period_s itself; the executor's period only labels the slots.
  loop::AsFastAsPossiblePacer pacer;
  loop::ExecutorOptions eo;
  eo.period = std::chrono::duration_cast<loop::Nanoseconds>(
      std::chrono::duration<double>(s.control_period_s));
  eo.lateness_window = 1;  // always 0 here: no window worth keeping
  loop::PeriodicExecutor executor(pacer, eo);
  loop::RunCycles(executor, cycle);
  result.invalid_measurements = cycle.invalid_measurements();
}

}  // namespace wmr::sim
