#include "app/scenario_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/csv_writer.hpp"

namespace keel::app {

namespace {

struct Csv {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;  // rows[i][c]
  int col(const std::string& name) const {
    const auto it = std::find(columns.begin(), columns.end(), name);
    return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
  }
};

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(line);
  while (std::getline(in, cur, sep)) out.push_back(cur);
  return out;
}

bool read_csv(const std::string& path, Csv& out, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = path + ": cannot read CSV";
    return false;
  }
  std::string line;
  if (!std::getline(in, line)) {
    error = path + ":1: empty CSV (a header row is needed)";
    return false;
  }
  out.columns = split(line, ',');
  if (out.columns.empty() || out.columns[0] != "t_s") {
    error = path + ":1: the first column must be t_s";
    return false;
  }
  uint32_t n = 1;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    const auto cells = split(line, ',');
    if (cells.size() != out.columns.size()) {
      error = path + ":" + std::to_string(n) + ": " + std::to_string(cells.size()) + " cells, the header has " +
              std::to_string(out.columns.size());
      return false;
    }
    std::vector<double> row(cells.size());
    for (size_t i = 0; i < cells.size(); ++i) {
      char* end = nullptr;
      row[i] = std::strtod(cells[i].c_str(), &end);
      if (end == cells[i].c_str() || *end != '\0') {
        error = path + ":" + std::to_string(n) + ": " + out.columns[i] + ": '" + cells[i] + "' is not a number";
        return false;
      }
    }
    out.rows.push_back(std::move(row));
  }
  return true;
}

bool is_angle(const std::string& field) {
  auto ends = [&](const char* s) {
    const std::string e(s);
    return field.size() >= e.size() && field.compare(field.size() - e.size(), e.size(), e) == 0;
  };
  return ends("heading_deg") || ends("course_deg");
}

double wrap180(double a) {
  a = std::fmod(a + 180.0, 360.0);
  if (a < 0) a += 360.0;
  return a - 180.0;
}

// got - expected, wrapped for angles.
double diff(const std::string& field, double got, double expected) {
  return is_angle(field) ? wrap180(got - expected) : got - expected;
}

// The value of column c at t_s (linear interpolation; angles along the short way).
double at_time(const Csv& csv, int c, double t_s, const std::string& field) {
  const auto& rows = csv.rows;
  if (t_s <= rows.front()[0]) return rows.front()[static_cast<size_t>(c)];
  if (t_s >= rows.back()[0]) return rows.back()[static_cast<size_t>(c)];
  const auto it = std::lower_bound(rows.begin(), rows.end(), t_s,
                                   [](const std::vector<double>& r, double t) { return r[0] < t; });
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double f = b[0] > a[0] ? (t_s - a[0]) / (b[0] - a[0]) : 0.0;
  const double va = a[static_cast<size_t>(c)], vb = b[static_cast<size_t>(c)];
  if (is_angle(field)) {
    double v = va + f * wrap180(vb - va);
    v = std::fmod(v, 360.0);
    return v < 0 ? v + 360.0 : v;
  }
  return va + f * (vb - va);
}

std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
std::string signed_num(double v) {
  if (v == 0) return "0";
  char b[64];
  std::snprintf(b, sizeof b, "%+.4g", v);
  return b;
}

// The expected text and the verdict for one value (a point, or one row of an interval).
struct Bounds {
  const config::ScenarioExpect& e;
  // Signed distance outside what is expected (0 when inside).
  double miss(const std::string& field, double got) const {
    double m = 0;
    if (e.value) {
      const double d = diff(field, got, *e.value);
      if (std::fabs(d) > *e.tolerance) m = d > 0 ? d - *e.tolerance : d + *e.tolerance;
    }
    if (e.min && got < *e.min && std::fabs(got - *e.min) > std::fabs(m)) m = got - *e.min;
    if (e.max && got > *e.max && std::fabs(got - *e.max) > std::fabs(m)) m = got - *e.max;
    return m;
  }
  std::string text() const {
    std::string s;
    if (e.text) s = "\"" + *e.text + "\"";
    if (e.value) s = num(*e.value) + " +- " + num(*e.tolerance);
    if (e.min || e.max) {
      if (!s.empty()) s += ", ";
      s += (e.min ? num(*e.min) : "-inf") + " .. " + (e.max ? num(*e.max) : "inf");
    }
    if (e.span_min || e.span_max) {
      if (!s.empty()) s += ", ";
      s += "span " + (e.span_min ? num(*e.span_min) : "0") + " .. " + (e.span_max ? num(*e.span_max) : "inf");
    }
    return s;
  }
};

// A summary value by "/"-separated path; numbers and booleans as doubles.
bool summary_value(const nlohmann::json& j, const std::string& path, double& out, std::string& text) {
  const nlohmann::json* cur = &j;
  for (const auto& part : split(path, '/')) {
    // A list element by its index ("weapons/detonations/0/result").
    if (cur->is_array() && !part.empty() && part.find_first_not_of("0123456789") == std::string::npos &&
        part.size() < 6) {
      const size_t i = static_cast<size_t>(std::stoul(part));
      if (i >= cur->size()) return false;
      cur = &(*cur)[i];
      continue;
    }
    if (!cur->is_object() || !cur->contains(part)) {
      // A refusal reason never counted is absent from "rejected": it is 0.
      if (cur->is_object() && path.rfind("rejected/", 0) == 0) {
        out = 0;
        text = "0 (absent)";
        return true;
      }
      return false;
    }
    cur = &(*cur)[part];
  }
  if (cur->is_string()) {
    text = "\"" + cur->get<std::string>() + "\"";
    out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (cur->is_boolean()) out = cur->get<bool>() ? 1.0 : 0.0;
  else if (cur->is_number()) out = cur->get<double>();
  else return false;
  text = num(out);
  return true;
}

}  // namespace

std::vector<std::string> csv_columns() { return split(CsvWriter::kHeader, ','); }

CheckResult check_scenario(const config::Scenario& sc, const std::string& csv_path, const std::string& summary_json) {
  CheckResult r;
  Csv csv;
  if (!read_csv(csv_path, csv, r.error)) return r;
  if (csv.rows.empty()) {
    r.error = csv_path + ": no rows";
    return r;
  }
  nlohmann::json summary;
  try {
    summary = nlohmann::json::parse(summary_json);
  } catch (const std::exception& ex) {
    r.error = std::string("summary: ") + ex.what();
    return r;
  }
  for (const auto& e : sc.checks.expects) {
    CheckRow row;
    row.line = e.line;
    row.what = e.field.empty() ? "summary " + e.summary : e.field;
    const Bounds b{e};
    row.expected = b.text();
    if (!e.summary.empty()) {
      row.when = "end";
      double v = 0;
      if (!summary_value(summary, e.summary, v, row.got)) {
        row.got = "(not in the summary)";
        row.difference = "-";
      } else if (e.text || std::isnan(v)) {
        row.ok = e.text && row.got == "\"" + *e.text + "\"";
        row.difference = row.ok ? "same" : "differs";
      } else {
        const double m = b.miss("", v);
        row.difference = signed_num(m);
        row.ok = m == 0;
      }
      r.rows.push_back(row);
      continue;
    }
    const int c = csv.col(e.field);
    if (c < 0) {
      row.when = "-";
      row.got = "(no such column)";
      row.difference = "-";
      r.rows.push_back(row);
      continue;
    }
    const auto cc = static_cast<size_t>(c);
    if (e.when == config::ScenarioExpect::When::kAt || e.when == config::ScenarioExpect::When::kEnd) {
      const bool end = e.when == config::ScenarioExpect::When::kEnd;
      const double v = end ? csv.rows.back()[cc] : at_time(csv, c, e.t_s, e.field);
      row.when = end ? "end (t=" + num(csv.rows.back()[0]) + " s)" : "t=" + num(e.t_s) + " s";
      row.got = num(v);
      const double m = b.miss(e.field, v);
      row.difference = signed_num(m);
      row.ok = m == 0;
    } else {
      row.when = num(e.from_s) + " .. " + num(e.to_s) + " s";
      double lo = std::numeric_limits<double>::infinity(), hi = -lo, worst = 0, worst_t = 0;
      size_t n = 0;
      for (const auto& rr : csv.rows) {
        if (rr[0] < e.from_s - 1e-9 || rr[0] > e.to_s + 1e-9) continue;
        ++n;
        lo = std::min(lo, rr[cc]);
        hi = std::max(hi, rr[cc]);
        const double m = b.miss(e.field, rr[cc]);
        if (std::fabs(m) > std::fabs(worst)) {
          worst = m;
          worst_t = rr[0];
        }
      }
      if (n == 0) {
        row.got = "(no rows in the interval)";
        row.difference = "-";
        r.rows.push_back(row);
        continue;
      }
      double span_miss = 0;
      const double span = hi - lo;
      if (e.span_min && span < *e.span_min) span_miss = span - *e.span_min;
      if (e.span_max && span > *e.span_max) span_miss = span - *e.span_max;
      row.got = num(lo) + " .. " + num(hi);
      if (e.span_min || e.span_max) row.got += " (span " + num(span) + ")";
      if (worst != 0) {
        row.difference = signed_num(worst) + " at t=" + num(worst_t) + " s";
      } else if (span_miss != 0) {
        row.difference = "span " + signed_num(span_miss);
      } else {
        row.difference = "0";
      }
      row.ok = worst == 0 && span_miss == 0;
    }
    r.rows.push_back(row);
  }
  for (const auto& ref : sc.checks.references) {
    CheckRow row;
    row.line = ref.line;
    row.what = ref.field;
    row.when = "rows of " + ref.file;
    row.expected = "reference +- " + num(ref.tolerance);
    Csv rc;
    std::string err;
    const int c = csv.col(ref.field);
    if (!read_csv(ref.path, rc, err)) {
      row.got = "(" + err + ")";
      row.difference = "-";
    } else if (rc.col(ref.field) < 0 || c < 0) {
      row.got = "(no column " + ref.field + (c < 0 ? " in the run)" : " in the reference)");
      row.difference = "-";
    } else {
      const auto rcol = static_cast<size_t>(rc.col(ref.field));
      double worst = 0, worst_t = 0;
      for (const auto& rr : rc.rows) {
        const double d = diff(ref.field, at_time(csv, c, rr[0], ref.field), rr[rcol]);
        if (std::fabs(d) > std::fabs(worst)) {
          worst = d;
          worst_t = rr[0];
        }
      }
      row.got = std::to_string(rc.rows.size()) + " rows, worst at t=" + num(worst_t) + " s";
      row.difference = signed_num(worst);
      row.ok = std::fabs(worst) <= ref.tolerance;
    }
    r.rows.push_back(row);
  }
  for (const auto& row : r.rows) r.failed += row.ok ? 0 : 1;
  return r;
}

std::string format_check_table(const config::Scenario& sc, const CheckResult& r) {
  std::ostringstream o;
  if (!r.error.empty()) {
    o << "keel batch --check " << sc.file << ": " << r.error << '\n';
    return o.str();
  }
  o << "keel batch --check " << sc.file << ": " << r.rows.size() << " checks, " << r.failed << " failed"
    << (r.failed ? "  FAIL" : "  ok") << '\n';
  const char* head[] = {"line", "what", "when", "expected", "got", "difference", ""};
  std::vector<std::array<std::string, 7>> cells;
  cells.push_back({head[0], head[1], head[2], head[3], head[4], head[5], head[6]});
  for (const auto& row : r.rows) {
    cells.push_back({std::to_string(row.line), row.what, row.when, row.expected, row.got,
                     row.difference, row.ok ? "ok" : "FAIL"});
  }
  std::array<size_t, 7> w{};
  for (const auto& c : cells) {
    for (size_t i = 0; i < c.size(); ++i) w[i] = std::max(w[i], c[i].size());
  }
  for (const auto& c : cells) {
    o << "  ";
    for (size_t i = 0; i < c.size(); ++i) {
      o << c[i];
      if (i + 1 < c.size()) o << std::string(w[i] - c[i].size() + 2, ' ');
    }
    o << '\n';
  }
  return o.str();
}

}  // namespace keel::app
