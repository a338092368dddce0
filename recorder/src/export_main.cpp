// wmr-export: a recording's topic as CSV, its sample table and summary as the session launcher
// writes them (samples.csv, summary.json), or whether it holds the same messages as another
// recording (--compare). See recorder/README.md.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "wmr/app/exit_code.hpp"
#include "wmr/metrics/samples.hpp"
#include "wmr/metrics/summary.hpp"
#include "wmr/recorder/recording.hpp"
#include "wmr/recorder/recording_compare.hpp"
#include "wmr/recorder/topic_filter.hpp"
#include "wmr/scenario/scenario.hpp"
#include "wmr/scoring/rows.hpp"

namespace {

// The shared table (wmr/app/exit_code.hpp). --compare's "another error" was 3, which every other
// process uses for "a peer never appeared": it is 1 now, as any other error.
constexpr int kExitOk = wmr::app::ToInt(wmr::app::ExitCode::kOk);
constexpr int kExitError = wmr::app::ToInt(wmr::app::ExitCode::kError);
constexpr int kExitBadInput = wmr::app::ToInt(wmr::app::ExitCode::kBadInput);
constexpr int kExitDifferent = wmr::app::ToInt(wmr::app::ExitCode::kError);  // --compare only

// --compare: prints a table per topic, writes the JSON to `out` if given. 0 same, 1 different.
int Compare(const wmr::recorder::LoadedRecording& a, const wmr::recorder::LoadedRecording& b,
            const wmr::recorder::TopicFilter& filter, const std::string& out) {
  const wmr::recorder::RecordingComparison c =
      wmr::recorder::CompareRecordings(a.recording, b.recording, filter);
  std::printf("compare %s (A) with %s (B): %s\n", a.file.string().c_str(), b.file.string().c_str(),
              c.same() ? "SAME" : "DIFFERENT");
  std::printf("  %-22s %10s %10s %10s %10s %8s %8s %10s\n", "topic", "A", "B", "identical",
              "differing", "only A", "only B", "first seq");
  for (const auto& t : c.topics) {
    std::string name = t.topic;
    if (!t.in_a) name += " (not in A)";
    if (!t.in_b) name += " (not in B)";
    std::printf(
        "  %-22s %10llu %10llu %10llu %10llu %8llu %8llu %10s\n", name.c_str(),
        static_cast<unsigned long long>(t.messages_a),
        static_cast<unsigned long long>(t.messages_b), static_cast<unsigned long long>(t.identical),
        static_cast<unsigned long long>(t.differing), static_cast<unsigned long long>(t.only_a),
        static_cast<unsigned long long>(t.only_b),
        t.first_divergent_sequence ? std::to_string(*t.first_divergent_sequence).c_str() : "-");
  }
  for (const auto& t : c.excluded) std::printf("  %-22s excluded\n", t.c_str());
  if (!out.empty()) {
    std::ofstream json(out);
    json << wmr::recorder::ToJson(c).dump(2) << "\n";
    if (!json) throw std::runtime_error("cannot write " + out);
  }
  return c.same() ? kExitOk : kExitDifferent;
}

const char kDescription[] =
    "wmr-export: read a wmr-record MCAP file back.\n"
    "  wmr-export FILE.mcap --topic wmr/ground_truth --out FILE.csv   one topic as CSV\n"
    "  wmr-export FILE.mcap --summary --out DIR [--scenario S]       samples.csv, summary.json\n"
    "  wmr-export A.mcap --compare B.mcap [--exclude wmr/health] [--out R.json]\n"
    "                                              same messages (topic, count, seq -> bytes)?\n"
    "Exit codes: 0 done, 1 error, 2 unreadable, truncated or corrupted input (or bad "
    "arguments). --compare: 0 same, 1 different (or another error: the message says which), 2 "
    "unreadable input.";

struct ExportOptions {
  std::string file;
  std::string topic;
  std::string out;
  std::string scenario_path;
  std::string compare_file;
  std::vector<std::string> compare_topics;
  std::vector<std::string> compare_exclude;
  std::vector<std::string> overrides;
  bool summary = false;
  bool allow_incomplete = false;
  std::uint16_t robot_id = 1;
  bool each_robot = false;
};

void AddOptions(CLI::App& app, ExportOptions& o) {
  app.add_option("FILE", o.file, "the MCAP recording")->required();
  auto* topic_opt = app.add_option("--topic", o.topic, "export this topic as CSV");
  auto* summary_opt =
      app.add_flag("--summary", o.summary, "write DIR/samples.csv and DIR/summary.json");
  auto* compare_opt = app.add_option(
      "--compare", o.compare_file,
      "compare with this recording: per topic the message count and the payload bytes per seq");
  topic_opt->excludes(summary_opt);
  compare_opt->excludes(topic_opt)->excludes(summary_opt);
  app.add_option("--topics", o.compare_topics, "--compare: topics to compare (patterns with *)")
      ->delimiter(',');
  app.add_option("--exclude", o.compare_exclude, "--compare: topics not to compare")
      ->delimiter(',');
  app.add_option("--out", o.out,
                 "CSV file (--topic; default stdout), folder (--summary) or JSON report "
                 "(--compare)");
  app.add_option("--scenario", o.scenario_path,
                 "--summary: the scenario of the run, for the path's joints (SummaryOptionsFor)");
  app.add_option("--set", o.overrides, "--summary: scenario overrides, as the run had them")
      ->take_all();
  auto* robot_opt =
      app.add_option("--robot-id", o.robot_id, "--summary: the robot whose samples to join");
  app.add_flag("--each-robot", o.each_robot,
               "--summary: every robot of the recording (a fleet), each in DIR/robot-<id>/")
      ->excludes(robot_opt);
  app.add_flag("--allow-incomplete", o.allow_incomplete,
               "accept a file without footer (recorder killed): use its complete chunks");
}

// What CLI11 cannot check itself; throws a CLI::ParseError.
void CheckOptions(const ExportOptions& o) {
  if (!o.summary && o.topic.empty() && o.compare_file.empty()) {
    throw CLI::RequiredError("--topic, --summary or --compare");
  }
  if (o.compare_file.empty() && (!o.compare_topics.empty() || !o.compare_exclude.empty())) {
    throw CLI::ValidationError("--topics/--exclude", "apply to --compare only");
  }
  if (o.summary && o.out.empty()) throw CLI::RequiredError("--out (with --summary)");
  if (o.each_robot && !o.summary) throw CLI::ValidationError("--each-robot", "needs --summary");
}

// --compare: loads the other recording and compares.
int CompareWith(const wmr::recorder::LoadedRecording& rec, const ExportOptions& o) {
  try {
    const wmr::recorder::LoadedRecording other =
        wmr::recorder::LoadRecording(o.compare_file, o.allow_incomplete);
    return Compare(rec, other, wmr::recorder::TopicFilter(o.compare_topics, o.compare_exclude),
                   o.out);
  } catch (const wmr::recorder::RecordingError& e) {
    std::cerr << "wmr-export: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "wmr-export: " << e.what() << "\n";
    return kExitError;
  }
}

// --topic: one topic as CSV, to --out or stdout.
int ExportTopicCsv(const wmr::recorder::LoadedRecording& rec, const ExportOptions& o) {
  if (o.out.empty()) {
    wmr::recorder::WriteTopicCsv(rec, o.topic, std::cout);
  } else {
    std::ofstream csv(o.out);
    if (!csv) throw std::runtime_error("cannot write " + o.out);
    const std::size_t rows = wmr::recorder::WriteTopicCsv(rec, o.topic, csv);
    if (!csv) throw std::runtime_error("cannot write " + o.out);
    std::cerr << "wmr-export: " << rows << " rows of " << o.topic << " -> " << o.out << "\n";
  }
  return kExitOk;
}

// --summary: DIR/samples.csv and DIR/summary.json, as the session launcher writes them.
int ExportSummary(const wmr::recorder::LoadedRecording& rec, const ExportOptions& o);

// --summary --each-robot: the same for every robot of the recording, in DIR/robot-<id>/.
int ExportEachRobot(const wmr::recorder::LoadedRecording& rec, const ExportOptions& o) {
  const std::vector<std::uint16_t> robots = wmr::recorder::RecordedRobots(rec);
  if (robots.empty()) {
    std::cerr << "wmr-export: " << o.file << ": no wmr/ground_truth sample of any robot\n";
    return kExitBadInput;
  }
  for (const std::uint16_t id : robots) {
    ExportOptions one = o;
    one.each_robot = false;
    one.robot_id = id;
    one.out = (std::filesystem::path(o.out) / ("robot-" + std::to_string(id))).string();
    if (const int rc = ExportSummary(rec, one); rc != kExitOk) return rc;
  }
  return kExitOk;
}

int ExportSummary(const wmr::recorder::LoadedRecording& rec, const ExportOptions& o) {
  wmr::metrics::SummaryOptions options;
  nlohmann::json scenario_json = nullptr;
  if (!o.scenario_path.empty()) {
    const wmr::scenario::Scenario s = wmr::scenario::LoadScenario(o.scenario_path, o.overrides);
    options = wmr::scoring::SummaryOptionsFor(s.plant);
    scenario_json = {{"name", s.name}, {"file", o.scenario_path}, {"overrides", o.overrides}};
  }
  const wmr::scoring::JoinResult join = wmr::recorder::JoinRecordedSamples(rec, o.robot_id);
  nlohmann::json j = wmr::metrics::ToJson(wmr::metrics::Summarize(join.rows, options), options);
  j["scenario"] = scenario_json;
  j["runner"] = {
      {"kind", "recording"}, {"file", o.file}, {"complete", rec.recording.report.complete}};
  j["dds"] = wmr::recorder::JoinCountsJson(join);
  j["robot_id"] = o.robot_id;
  const std::filesystem::path dir(o.out);
  std::filesystem::create_directories(dir);
  std::ofstream csv(dir / "samples.csv");
  wmr::metrics::WriteCsv(csv, join.rows);
  std::ofstream json(dir / "summary.json");
  json << j.dump(2) << "\n";
  if (!csv || !json) throw std::runtime_error("cannot write into " + o.out);
  std::cerr << "wmr-export: " << join.rows.size() << " samples -> " << (dir / "samples.csv") << ", "
            << (dir / "summary.json");
  if (join.ground_truth_missing > 0 || join.controller_state_missing > 0) {
    std::cerr << " (" << join.ground_truth_missing << " ground-truth and "
              << join.controller_state_missing << " controller-state samples missing)";
  }
  std::cerr << "\n";
  // The live parameter changes (issue 15) beside the samples, when the recording has any.
  const auto applied = wmr::recorder::AppliedParameterChanges(rec, o.robot_id);
  if (!applied.empty()) {
    std::ofstream changes(dir / "parameter_changes.csv");
    wmr::recorder::WriteParameterChangesCsv(applied, changes);
    if (!changes) throw std::runtime_error("cannot write into " + o.out);
    std::cerr << "wmr-export: " << applied.size() << " applied parameter changes -> "
              << (dir / "parameter_changes.csv") << "\n";
  }
  return kExitOk;
}

int Main(int argc, char** argv) {
  CLI::App app{kDescription};
  ExportOptions o;
  AddOptions(app, o);
  try {
    app.parse(argc, argv);
    CheckOptions(o);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitBadInput;
  }

  wmr::recorder::LoadedRecording rec;
  try {
    rec = wmr::recorder::LoadRecording(o.file, o.allow_incomplete);
  } catch (const wmr::recorder::RecordingError& e) {
    std::cerr << "wmr-export: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (!rec.recording.report.complete) {
    std::cerr << "wmr-export: warning: " << o.file << " is incomplete ("
              << rec.recording.report.problem << "); using its "
              << rec.recording.report.complete_chunks << " complete chunks\n";
  }
  if (!o.compare_file.empty()) return CompareWith(rec, o);
  try {
    return o.summary ? (o.each_robot ? ExportEachRobot(rec, o) : ExportSummary(rec, o))
                     : ExportTopicCsv(rec, o);
  } catch (const wmr::recorder::RecordingError& e) {
    std::cerr << "wmr-export: " << e.what() << "\n";
    return kExitBadInput;
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "wmr-export: " << e.what() << "\n";
    return kExitError;
  }
}
