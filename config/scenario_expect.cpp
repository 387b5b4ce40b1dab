#include "config/scenario_expect.hpp"

#include <limits>

namespace keel::config {

namespace {

constexpr double kBig = std::numeric_limits<double>::max();

std::optional<double> opt_number(Table& t, std::string_view key) {
  if (!t.has(key)) return std::nullopt;
  return t.number(key, -kBig, kBig);
}

std::string dir_of(const std::string& file) {
  const auto slash = file.rfind('/');
  return slash == std::string::npos ? std::string() : file.substr(0, slash + 1);
}

}  // namespace

void read_scenario_checks(Table& root, const std::string& file, double duration_s, ScenarioChecks& out) {
  for (auto& t : root.tables("expect")) {
    ScenarioExpect e;
    e.line = t.line();
    const bool has_field = t.has("field"), has_summary = t.has("summary");
    if (has_field == has_summary) {
      t.error(has_field ? "summary" : "field",
              "an expectation names one thing: field = \"CSV column\" or summary = \"path/in/summary\"");
    }
    if (has_field) e.field = t.string("field");
    if (has_summary) e.summary = t.string("summary");
    const bool at_end = t.has("at");
    if (at_end) (void)t.choice("at", {"end"});
    const bool at_t = t.has("t_s"), interval = t.has("from_s") || t.has("to_s");
    if (static_cast<int>(at_end) + static_cast<int>(at_t) + static_cast<int>(interval) != 1) {
      t.error(at_t ? "t_s" : "at", "say when, once: t_s = S, at = \"end\", or from_s = A with to_s = B");
    }
    if (at_t) {
      e.when = ScenarioExpect::When::kAt;
      e.t_s = t.number("t_s", 0.0, duration_s);
    } else if (interval) {
      e.when = ScenarioExpect::When::kInterval;
      e.from_s = t.number("from_s", 0.0, duration_s);
      e.to_s = t.number("to_s", 0.0, duration_s);
      if (e.to_s < e.from_s) t.error("to_s", "the interval ends before it starts (to_s < from_s)");
    }
    if (has_summary && e.when != ScenarioExpect::When::kEnd) {
      t.error("summary", "a summary value exists at the end only: at = \"end\"");
    }
    e.value = opt_number(t, "value");
    e.tolerance = opt_number(t, "tolerance");
    e.min = opt_number(t, "min");
    e.max = opt_number(t, "max");
    e.span_min = opt_number(t, "span_min");
    e.span_max = opt_number(t, "span_max");
    if (e.value.has_value() != e.tolerance.has_value()) {
      t.error(e.value ? "tolerance" : "value", "value and tolerance go together");
    }
    if (e.tolerance && *e.tolerance < 0) t.error("tolerance", "must be >= 0");
    if ((e.span_min || e.span_max) && e.when != ScenarioExpect::When::kInterval) {
      t.error(e.span_min ? "span_min" : "span_max", "a span is over an interval: from_s and to_s");
    }
    if (t.has("text")) {
      e.text = t.string("text");
      if (!has_summary) t.error("text", "a text value is a summary's (summary = \"...\")");
    }
    if (!e.value && !e.min && !e.max && !e.span_min && !e.span_max && !e.text) {
      t.error("value", "say what is right: value with tolerance, min, max, span_min, span_max (or text)");
    }
    e.why = t.string("why", std::string{});
    t.finish();
    out.expects.push_back(std::move(e));
  }
  for (auto& t : root.tables("reference")) {
    ScenarioReference r;
    r.line = t.line();
    r.file = t.string("file");
    r.path = !r.file.empty() && r.file[0] == '/' ? r.file : dir_of(file) + r.file;
    r.field = t.string("field");
    r.tolerance = t.number("tolerance", 0.0, kBig);
    t.finish();
    out.references.push_back(std::move(r));
  }
}

}  // namespace keel::config
