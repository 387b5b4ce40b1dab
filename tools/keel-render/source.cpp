#include "tools/keel-render/source.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

namespace keel::render {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

double lerp_angle(double a, double b, double u) {
  const double d = std::remainder(b - a, 2.0 * kPi);
  return a + u * d;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

bool number(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end != nullptr && *end == '\0' && std::isfinite(out);
}

// The index in `header` of each wanted column (the last of equal names); false and
// "path:1: no column X (want a WHAT CSV)" when one is missing.
template <size_t N>
bool find_columns(const std::vector<std::string>& header, const char* const (&want)[N], size_t (&col)[N],
                  const std::string& path, const char* what, std::string& error) {
  for (size_t k = 0; k < N; ++k) {
    bool found = false;
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i] == want[k]) {
        col[k] = i;
        found = true;
      }
    }
    if (!found) {
      error = path + ":1: no column " + want[k] + " (want a " + what + " CSV)";
      return false;
    }
  }
  return true;
}

}  // namespace

Pose interpolate(const std::vector<TimedPose>& s, double t_s) {
  if (s.empty()) return {};
  if (t_s <= s.front().t_s) return s.front().pose;
  if (t_s >= s.back().t_s) return s.back().pose;
  size_t lo = 0, hi = s.size() - 1;
  while (hi - lo > 1) {
    const size_t mid = (lo + hi) / 2;
    (s[mid].t_s <= t_s ? lo : hi) = mid;
  }
  const TimedPose& a = s[lo];
  const TimedPose& b = s[hi];
  const double u = b.t_s > a.t_s ? (t_s - a.t_s) / (b.t_s - a.t_s) : 0.0;
  Pose p;
  p.north_m = a.pose.north_m + u * (b.pose.north_m - a.pose.north_m);
  p.east_m = a.pose.east_m + u * (b.pose.east_m - a.pose.east_m);
  p.depth_m = a.pose.depth_m + u * (b.pose.depth_m - a.pose.depth_m);
  p.roll_rad = lerp_angle(a.pose.roll_rad, b.pose.roll_rad, u);
  p.pitch_rad = lerp_angle(a.pose.pitch_rad, b.pose.pitch_rad, u);
  p.heading_rad = lerp_angle(a.pose.heading_rad, b.pose.heading_rad, u);
  return p;
}

std::optional<std::vector<TimedPose>> read_state_csv(const std::string& path, std::string& error) {
  std::ifstream f(path);
  if (!f) {
    error = path + ": cannot read";
    return std::nullopt;
  }
  std::string line;
  if (!std::getline(f, line)) {
    error = path + ":1: empty file (want a keel batch --out CSV)";
    return std::nullopt;
  }
  const char* const want[] = {"t_s", "north_m", "east_m", "depth_m", "roll_deg", "pitch_deg", "heading_deg"};
  size_t col[7] = {};
  if (!find_columns(split(line, ','), want, col, path, "keel batch --out", error)) return std::nullopt;
  std::vector<TimedPose> out;
  size_t lineno = 1;
  while (std::getline(f, line)) {
    ++lineno;
    if (line.empty()) continue;
    const auto cells = split(line, ',');
    double v[7] = {};
    for (size_t k = 0; k < 7; ++k) {
      if (col[k] >= cells.size() || !number(cells[col[k]], v[k])) {
        error = path + ":" + std::to_string(lineno) + ": " + want[k] + ": not a finite number";
        return std::nullopt;
      }
    }
    if (!out.empty() && v[0] < out.back().t_s) {
      error = path + ":" + std::to_string(lineno) + ": t_s: goes back in time";
      return std::nullopt;
    }
    TimedPose tp;
    tp.t_s = v[0];
    tp.pose = {v[1], v[2], v[3], v[4] * kDeg, v[5] * kDeg, v[6] * kDeg};
    out.push_back(tp);
  }
  if (out.empty()) {
    error = path + ": no rows";
    return std::nullopt;
  }
  return out;
}

std::optional<TrackSet> TrackSet::read(const std::string& path, std::string& error) {
  std::ifstream f(path);
  if (!f) {
    error = path + ": cannot read";
    return std::nullopt;
  }
  std::string line;
  if (!std::getline(f, line)) {
    error = path + ":1: empty file (want a keel batch --tracks CSV)";
    return std::nullopt;
  }
  const char* const want[] = {"t_s", "id", "kind", "north_m", "east_m", "depth_m", "heading_deg", "destroyed"};
  constexpr size_t kCols = sizeof want / sizeof want[0];
  size_t col[kCols] = {};
  if (!find_columns(split(line, ','), want, col, path, "keel batch --tracks", error)) return std::nullopt;
  TrackSet ts;
  std::map<std::string, size_t> index;
  size_t lineno = 1;
  double prev_t = -1, step = 0;
  while (std::getline(f, line)) {
    ++lineno;
    if (line.empty()) continue;
    const auto cells = split(line, ',');
    auto at = [&](size_t k) -> const std::string& {
      static const std::string kNone;
      return col[k] < cells.size() ? cells[col[k]] : kNone;
    };
    double v[kCols] = {};
    for (size_t k : {size_t{0}, size_t{3}, size_t{4}, size_t{5}, size_t{6}, size_t{7}}) {
      if (!number(at(k), v[k])) {
        error = path + ":" + std::to_string(lineno) + ": " + want[k] + ": not a finite number";
        return std::nullopt;
      }
    }
    const std::string& id = at(1);
    const std::string& kind = at(2);
    if (id.empty()) {
      error = path + ":" + std::to_string(lineno) + ": id: empty";
      return std::nullopt;
    }
    if (kind != "torpedo" && kind != "harpoon" && kind != "tomahawk" && kind != "contact") {
      error = path + ":" + std::to_string(lineno) + ": kind: '" + kind + "' (torpedo, harpoon, tomahawk or contact)";
      return std::nullopt;
    }
    if (v[0] < prev_t) {
      error = path + ":" + std::to_string(lineno) + ": t_s: goes back in time";
      return std::nullopt;
    }
    if (v[0] > prev_t && prev_t >= 0 && (step == 0 || v[0] - prev_t < step)) step = v[0] - prev_t;
    prev_t = v[0];
    auto [it, fresh] = index.try_emplace(id, ts.entities_.size());
    if (fresh) ts.entities_.push_back({id, kind, {}, -1});
    Entity& e = ts.entities_[it->second];
    if (e.destroyed_t >= 0) continue;  // after the row that marked it destroyed
    e.rows.push_back({v[0], Pose{v[3], v[4], v[5], 0, 0, v[6] * kDeg}});
    if (v[7] != 0) e.destroyed_t = v[0];
  }
  if (step > 0) ts.interval_s_ = step;
  return ts;
}

std::vector<Contact> TrackSet::at(double t_s) const {
  std::vector<Contact> out;
  for (const Entity& e : entities_) {
    if (e.rows.empty() || e.rows.front().t_s > t_s) continue;
    Contact c;
    if (e.kind == "torpedo") {
      c.type = ContactType::kTorpedo;
      c.weapon = OwnWeapon::kTorpedo;
    } else if (e.kind == "harpoon" || e.kind == "tomahawk") {
      c.type = ContactType::kMissile;
      c.weapon = e.kind == "harpoon" ? OwnWeapon::kHarpoon : OwnWeapon::kTomahawk;
    } else {
      // The CSV has no DIS type: a contact near the surface is drawn as a ship.
      c.type = e.rows.back().pose.depth_m < 10.0 ? ContactType::kShip : ContactType::kSubmarine;
    }
    c.pose = interpolate(e.rows, t_s);
    c.ended = (e.destroyed_t >= 0 && t_s >= e.destroyed_t) || t_s > e.rows.back().t_s + 2.0 * interval_s_;
    for (const TimedPose& r : e.rows) {
      if (r.t_s > t_s) break;
      c.track.push_back({r.pose.north_m, r.pose.east_m});
    }
    c.track.push_back({c.pose.north_m, c.pose.east_m});
    out.push_back(std::move(c));
  }
  return out;
}

Contact ScriptedContact::at(double t_s) const {
  Contact c;
  c.type = type;
  c.pose = start;
  const double d = speed_mps * t_s;
  c.pose.north_m += d * std::cos(start.heading_rad);
  c.pose.east_m += d * std::sin(start.heading_rad);
  const int n = 32;
  for (int i = 0; i <= n; ++i) {
    const double di = d * i / n;
    c.track.push_back({start.north_m + di * std::cos(start.heading_rad), start.east_m + di * std::sin(start.heading_rad)});
  }
  return c;
}

std::optional<ScriptedContact> parse_contact(const std::string& spec, std::string& error) {
  const auto f = split(spec, ',');
  if (f.size() < 5 || f.size() > 6) {
    error = "--contact wants TYPE,NORTH_M,EAST_M,DEPTH_M,HEADING_DEG[,SPEED_MPS]";
    return std::nullopt;
  }
  ScriptedContact c;
  if (f[0] == "submarine") c.type = ContactType::kSubmarine;
  else if (f[0] == "ship") c.type = ContactType::kShip;
  else if (f[0] == "torpedo") c.type = ContactType::kTorpedo;
  else if (f[0] == "missile") c.type = ContactType::kMissile;
  else {
    error = "--contact: type must be submarine, ship, torpedo or missile";
    return std::nullopt;
  }
  double v[5] = {0, 0, 0, 0, 0};
  for (size_t i = 1; i < f.size(); ++i) {
    if (!number(f[i], v[i - 1])) {
      error = "--contact: field " + std::to_string(i + 1) + " is not a finite number";
      return std::nullopt;
    }
  }
  c.start.north_m = v[0];
  c.start.east_m = v[1];
  c.start.depth_m = v[2];
  c.start.heading_rad = v[3] * kDeg;
  c.speed_mps = v[4];
  return c;
}

ContactType contact_type(uint8_t kind, uint8_t domain) {
  if (kind == 2) return domain == 3 ? ContactType::kTorpedo : ContactType::kMissile;  // munition
  return domain == 3 ? ContactType::kSubmarine : ContactType::kShip;
}

}  // namespace keel::render
