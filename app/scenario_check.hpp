// `keel batch --check`: a scenario's [[expect]] and [[reference]] entries
// (config/scenario_expect.hpp) judged against the run's CSV and JSON summary, and the table
// of expected, got and difference that a failure prints (JSBSim check cases' report).
// After the run, on the main thread (allocates freely).
#pragma once

#include <string>
#include <vector>

#include "config/scenario.hpp"

namespace keel::app {

struct CheckRow {
  uint32_t line = 0;     // the [[expect]] / [[reference]] entry's line
  std::string what;      // the field or summary path
  std::string when;      // "t=600 s", "end", "100..600 s", "reference rows"
  std::string expected;  // "100 +- 1", "89 .. 91", "span 219 .. 878"
  std::string got;
  std::string difference;  // signed distance from what was expected (0 when inside)
  bool ok = false;
};

struct CheckResult {
  std::vector<CheckRow> rows;
  size_t failed = 0;
  std::string error;  // the CSV or a reference could not be read ("" = none)
};

// The CSV columns an expectation may name (app/csv_writer.hpp's header).
std::vector<std::string> csv_columns();
// `csv_path`: the run's CSV; `summary_json`: the run's summary object.
CheckResult check_scenario(const config::Scenario& sc, const std::string& csv_path, const std::string& summary_json);
// The table (one header line naming the scenario and the verdict, then one line a check).
std::string format_check_table(const config::Scenario& sc, const CheckResult& r);

}  // namespace keel::app
