// The functional core's speed: one controller update, one 10 ms plant step, and the paper's
// 140 s scenario in-process (reported as a multiple of real time).

#include <benchmark/benchmark.h>

#include <sstream>

#include "wmr/metrics/summary.hpp"
#include "wmr/scenario/scenario.hpp"
#include "wmr/scoring/rows.hpp"
#include "wmr/sim/run.hpp"

namespace {

const std::string kScenario =
    std::string(WMR_SOURCE_DIR) + "/scenarios/paper-controllable-sat.yaml";

void BM_ControllerUpdate(benchmark::State& state) {
  const wmr::scenario::Scenario s = wmr::scenario::LoadScenario(kScenario);
  const wmr::plant::PlantSimulator plant(s.plant);
  const wmr::control::SlidingModeController controller(s.controller, plant.model().robot());
  wmr::control::ControllerMemory memory;
  wmr::model::Measurement m = plant.Measure();
  for (auto _ : state) {
    benchmark::DoNotOptimize(m);
    benchmark::DoNotOptimize(controller.Update(m, memory));
  }
}
BENCHMARK(BM_ControllerUpdate);

void BM_PlantStep10ms(benchmark::State& state) {
  const wmr::scenario::Scenario s = wmr::scenario::LoadScenario(kScenario);
  const wmr::plant::PlantModel model(s.plant.plant);
  wmr::plant::PlantState x = wmr::plant::PlantSimulator(s.plant).state();
  wmr::plant::PlantCommand c;
  c.tau_nm = {0.01, 0.012};
  const wmr::model::Vec2 f{0.1, -0.1};
  for (auto _ : state) {
    benchmark::DoNotOptimize(x = wmr::plant::Step(x, c, f, model, 0.01));
  }
}
BENCHMARK(BM_PlantStep10ms);

void BM_PaperScenario140s(benchmark::State& state) {
  const wmr::scenario::Scenario s = wmr::scenario::LoadScenario(kScenario);
  for (auto _ : state) {
    benchmark::DoNotOptimize(wmr::sim::Run(s));
  }
  // Robot seconds per wall-clock second (140 s of robot time per iteration).
  state.counters["x_real_time"] = benchmark::Counter(
      s.duration_s * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PaperScenario140s)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();

// What wmr-sim does around the loop: reading the scenario file, the summary, samples.csv.
void BM_LoadScenario(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(wmr::scenario::LoadScenario(kScenario));
}
BENCHMARK(BM_LoadScenario)->Unit(benchmark::kMillisecond);

void BM_Summarize140s(benchmark::State& state) {
  const wmr::scenario::Scenario s = wmr::scenario::LoadScenario(kScenario);
  const wmr::sim::RunResult r = wmr::sim::Run(s);
  const wmr::metrics::SummaryOptions o = wmr::scoring::SummaryOptionsFor(s.plant);
  for (auto _ : state) benchmark::DoNotOptimize(wmr::metrics::Summarize(r.rows, o));
}
BENCHMARK(BM_Summarize140s)->Unit(benchmark::kMillisecond);

void BM_WriteSamplesCsv140s(benchmark::State& state) {
  const wmr::scenario::Scenario s = wmr::scenario::LoadScenario(kScenario);
  const wmr::sim::RunResult r = wmr::sim::Run(s);
  for (auto _ : state) {
    std::ostringstream out;
    wmr::metrics::WriteCsv(out, r.rows);
    benchmark::DoNotOptimize(out.str().size());
  }
}
BENCHMARK(BM_WriteSamplesCsv140s)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
