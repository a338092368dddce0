#include "stats.hpp"

#include "wmr/metrics/percentile.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>

namespace wmr::latency {

double NearestRank(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) throw std::invalid_argument("NearestRank: no samples");
  if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("NearestRank: p outside [0, 1]");
  return metrics::NearestRank(sorted, p);  // the project's one definition
}

RttSummary Summarize(const std::vector<std::int64_t>& rtt_ns) {
  RttSummary s;
  if (rtt_ns.empty()) return s;
  std::vector<double> us;
  us.reserve(rtt_ns.size());
  for (const std::int64_t v : rtt_ns) us.push_back(static_cast<double>(v) / 1e3);
  std::sort(us.begin(), us.end());
  s.samples = us.size();
  s.min_us = us.front();
  s.max_us = us.back();
  s.p50_us = NearestRank(us, 0.50);
  s.p90_us = NearestRank(us, 0.90);
  s.p99_us = NearestRank(us, 0.99);
  s.p999_us = NearestRank(us, 0.999);
  double sum = 0;
  for (const double v : us) sum += v;
  s.mean_us = sum / static_cast<double>(us.size());
  if (us.size() > 1) {
    double sq = 0;
    for (const double v : us) sq += (v - s.mean_us) * (v - s.mean_us);
    s.stddev_us = std::sqrt(sq / static_cast<double>(us.size() - 1));
  }
  return s;
}

RttSummary Halve(const RttSummary& rtt) {
  RttSummary s = rtt;
  for (double* v : {&s.min_us, &s.p50_us, &s.p90_us, &s.p99_us, &s.p999_us, &s.max_us, &s.mean_us,
                    &s.stddev_us}) {
    *v /= 2.0;
  }
  return s;
}

nlohmann::json ToJson(const RttSummary& s) {
  return {{"samples", s.samples}, {"min", s.min_us},   {"p50", s.p50_us},
          {"p90", s.p90_us},      {"p99", s.p99_us},   {"p99_9", s.p999_us},
          {"max", s.max_us},      {"mean", s.mean_us}, {"stddev", s.stddev_us}};
}

}  // namespace wmr::latency

namespace wmr::latency {

std::vector<DdsperfWindow> ParseDdsperfPing(const std::string& text) {
  std::vector<DdsperfWindow> out;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    // "[31815] 2.000  vm:31814 size 12 mean 22.901us min 13.520us 50% 20.067us 90% 27.817us
    //  99% 73.654us max 1381.298us cnt 21672"
    DdsperfWindow w;
    std::istringstream f(line);
    std::string pid;
    if (!(f >> pid >> w.t_s) || pid.empty() || pid.front() != '[') continue;
    std::string key;
    std::string value;
    std::map<std::string, std::string> kv;
    while (f >> key) {
      if (key == "size" || key == "mean" || key == "min" || key == "50%" || key == "90%" ||
          key == "99%" || key == "max" || key == "cnt") {
        if (!(f >> value)) break;
        kv[key] = value;
      }
    }
    if (kv.size() != 8) continue;
    try {
      auto us = [&](const char* k) {
        std::string v = kv[k];
        if (v.size() < 3 || v.substr(v.size() - 2) != "us") throw std::invalid_argument(v);
        return std::stod(v.substr(0, v.size() - 2));
      };
      w.size_bytes = static_cast<std::uint32_t>(std::stoul(kv["size"]));
      w.mean_us = us("mean");
      w.min_us = us("min");
      w.p50_us = us("50%");
      w.p90_us = us("90%");
      w.p99_us = us("99%");
      w.max_us = us("max");
      w.count = std::stoull(kv["cnt"]);
    } catch (const std::exception&) {
      continue;
    }
    out.push_back(w);
  }
  return out;
}

}  // namespace wmr::latency
