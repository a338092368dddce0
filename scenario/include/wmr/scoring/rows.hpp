#pragma once
// Scoring: how a run becomes the rows of samples.csv and the options of its summary. The one
// place a row is built: wmr-sim builds it from the plant's truth in-process, the launcher and the
// recorder's recompute from the wmr/ground_truth samples (scoring/sample_join.hpp converts them
// with plant::TruthFromMsg and calls MakeRow here). No DDS, no I/O.

#include "wmr/metrics/samples.hpp"
#include "wmr/metrics/summary.hpp"
#include "wmr/plant/plant_simulator.hpp"

namespace wmr::scoring {

/// Joint times and segment kinds of the scenario's path, for the summary.
metrics::SummaryOptions SummaryOptionsFor(const plant::PlantSetup& plant);

/// One row of the sample table: cycle k's truth (state at t_k), the sliding variables the
/// controller computed from sample k, and what was applied over [t_k, t_k + period).
metrics::SampleRow MakeRow(const plant::GroundTruth& truth, double s1, double s2,
                           const plant::StepReport& applied);

}  // namespace wmr::scoring
