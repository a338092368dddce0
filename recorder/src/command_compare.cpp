#include "wmr/recorder/command_compare.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <type_traits>

#include "wmr/recorder/messages.hpp"

namespace wmr::recorder {
namespace {

bool Compared(std::string_view field) {
  return field != "robot_id" && field != "seq" && field != "stamp_ns";
}

template <class V>
double AsDouble(const V& v) {
  if constexpr (std::is_enum_v<V>) {
    return static_cast<double>(static_cast<std::underlying_type_t<V>>(v));
  } else {
    return static_cast<double>(v);
  }
}

// A field's value as a double (for the differences) and its exact identity (for "identical").
struct FieldValue {
  double value;
  std::uint64_t bits;
};

std::vector<FieldValue> ComparedValues(const msg::Command& m) {
  std::vector<FieldValue> out;
  VisitFields(m, [&](std::string_view name, const auto& v) {
    if (!Compared(name)) return;
    using V = std::decay_t<decltype(v)>;
    if constexpr (std::is_same_v<V, double>) {
      out.push_back({v, std::bit_cast<std::uint64_t>(v)});
    } else {
      out.push_back({AsDouble(v), static_cast<std::uint64_t>(AsDouble(v))});
    }
  });
  return out;
}

std::vector<std::string> FieldNames() {
  std::vector<std::string> names;
  VisitFields(msg::Command{}, [&](std::string_view name, const auto&) {
    if (Compared(name)) names.emplace_back(name);
  });
  return names;
}

void NoteDivergence(std::optional<std::uint64_t>& first, std::uint64_t seq) {
  if (!first || seq < *first) first = seq;
}

}  // namespace

CommandComparison CompareCommands(const std::map<std::uint64_t, msg::Command>& recorded,
                                  const std::map<std::uint64_t, msg::Command>& live) {
  CommandComparison c;
  for (const auto& name : FieldNames()) {
    FieldDifference f;
    f.field = name;
    c.fields.push_back(f);
  }
  std::vector<double> sum_sq(c.fields.size(), 0.0);
  for (const auto& [seq, rec] : recorded) {
    const auto it = live.find(seq);
    if (it == live.end()) {
      ++c.missing_live;
      NoteDivergence(c.first_divergent_seq, seq);
      continue;
    }
    ++c.compared;
    const std::vector<FieldValue> a = ComparedValues(rec);
    const std::vector<FieldValue> b = ComparedValues(it->second);
    for (std::size_t i = 0; i < c.fields.size(); ++i) {
      if (a[i].bits == b[i].bits) continue;
      FieldDifference& f = c.fields[i];
      ++f.differing;
      NoteDivergence(f.first_divergent_seq, seq);
      NoteDivergence(c.first_divergent_seq, seq);
      const double d = std::abs(b[i].value - a[i].value);
      const double ad = std::isnan(d) ? std::numeric_limits<double>::infinity() : d;
      f.max_abs = std::max(f.max_abs, ad);
      sum_sq[i] += ad * ad;
    }
  }
  for (const auto& [seq, cmd] : live) {
    if (!recorded.contains(seq)) ++c.missing_recorded;
  }
  for (std::size_t i = 0; i < c.fields.size(); ++i) {
    c.fields[i].rms = c.compared > 0 ? std::sqrt(sum_sq[i] / static_cast<double>(c.compared)) : 0;
  }
  return c;
}

nlohmann::json ToJson(const CommandComparison& c) {
  nlohmann::json fields = nlohmann::json::object();
  for (const auto& f : c.fields) {
    fields[f.field] = {
        {"max_abs_diff", f.max_abs},
        {"rms_diff", f.rms},
        {"differing_samples", f.differing},
        {"first_divergent_seq",
         f.first_divergent_seq ? nlohmann::json(*f.first_divergent_seq) : nlohmann::json(nullptr)}};
  }
  return {{"identical", c.identical()},
          {"compared", c.compared},
          {"missing_live", c.missing_live},
          {"missing_recorded", c.missing_recorded},
          {"first_divergent_seq", c.first_divergent_seq ? nlohmann::json(*c.first_divergent_seq)
                                                        : nlohmann::json(nullptr)},
          {"fields", fields}};
}

}  // namespace wmr::recorder
