// Scenario expectations (`keel batch --check`): a scenario doubles as a regression test, as
// JSBSim's check cases do. Each [[expect]] names what to look at, when, and what is right:
//
//   [[expect]]
//   field = "depth_m"       # a column of the batch CSV (app/csv_writer.hpp), or instead
//   # summary = "crew/holders/helmsman"   # a value of the JSON summary ("/"-separated path)
//   t_s = 600               # at a time (linear interpolation between CSV rows), or
//   # at = "end"            # the last row / the summary at the end (summary: always), or
//   # from_s = 100          # over an interval [from_s, to_s] (every row in it)
//   # to_s = 600
//   value = 100.0           # and tolerance: |got - value| <= tolerance (over an interval:
//   tolerance = 1.0         #   the worst row), and/or
//   # min = 99.0            # bounds: min <= got <= max (over an interval: every row), and/or
//   # max = 101.0
//   # span_min = 219.0      # over an interval only: max - min of the field within bounds
//   # span_max = 878.0      #   (a turning circle's diameter, an oscillation's height)
//   # text = "autohelm"     # summary only: the value is this string (a holder, a bell name)
//   why = "..."             # optional: the reasoning (a comment does as well)
//
//   [[reference]]           # a reference CSV (header row, t_s column first), beside the file
//   file = "reference/turning-circle.csv"
//   field = "heading_deg"   # compared at every reference row's t_s (interpolated run value)
//   tolerance = 0.5
//
// Fields whose name ends in heading_deg (and course_deg) are angles: differences wrap to
// +-180 deg. Errors name file:line: key. Parsing only; the run and the comparison live in
// app/scenario_check.hpp.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "config/toml_reader.hpp"

namespace keel::config {

struct ScenarioExpect {
  enum class When : uint8_t { kAt, kEnd, kInterval };
  uint32_t line = 0;
  std::string field;    // CSV column ("" when summary is set)
  std::string summary;  // summary path ("" when field is set)
  When when = When::kEnd;
  double t_s = 0, from_s = 0, to_s = 0;
  std::optional<double> value, tolerance, min, max, span_min, span_max;
  std::optional<std::string> text;  // summary: an exact string
  std::string why;
};

struct ScenarioReference {
  uint32_t line = 0;
  std::string file;  // as written (relative to the scenario file's directory)
  std::string path;  // resolved
  std::string field;
  double tolerance = 0;
};

struct ScenarioChecks {
  std::vector<ScenarioExpect> expects;
  std::vector<ScenarioReference> references;
  [[nodiscard]] bool empty() const noexcept { return expects.empty() && references.empty(); }
};

// Reads every [[expect]] and [[reference]] of a scenario's root table (configure time).
// `file` is the scenario file's path (references resolve beside it); `duration_s` bounds times.
void read_scenario_checks(Table& root, const std::string& file, double duration_s, ScenarioChecks& out);

}  // namespace keel::config
