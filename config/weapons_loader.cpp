#include "config/weapons_loader.hpp"

#include <charconv>
#include <cmath>

namespace keel::config {

namespace w = kernel::weapons;
using D = Dimension;

namespace {

// "2.7.225.1.10" (2 to 7 fields, the rest 0) -> munition type; false when malformed.
bool parse_munition(const std::string& s, w::MunitionType& out) {
  uint32_t v[7] = {0, 0, 0, 0, 0, 0, 0};
  const uint32_t maxv[7] = {255, 255, 65535, 255, 255, 255, 255};
  size_t n = 0;
  const char* p = s.data();
  const char* end = s.data() + s.size();
  while (p < end && n < 7) {
    auto [q, ec] = std::from_chars(p, end, v[n]);
    if (ec != std::errc{} || v[n] > maxv[n]) return false;
    ++n;
    p = q;
    if (p == end) break;
    if (*p != '.') return false;
    ++p;
    if (p == end) return false;
  }
  if (p != end || n < 2 || v[0] != 2) return false;  // kind 2: munition
  out.kind = static_cast<uint8_t>(v[0]);
  out.domain = static_cast<uint8_t>(v[1]);
  out.country = static_cast<uint16_t>(v[2]);
  out.category = static_cast<uint8_t>(v[3]);
  out.subcategory = static_cast<uint8_t>(v[4]);
  out.specific = static_cast<uint8_t>(v[5]);
  out.extra = static_cast<uint8_t>(v[6]);
  return true;
}

void read_munition(Table& root, w::MunitionType& out) {
  auto d = root.table("dis");
  if (!d) return;
  const std::string type = d->string("munition_type");
  if (!parse_munition(type, out)) {
    d->error(
        "munition_type",
        "'" + type +
            "' is not a DIS munition type: kind.domain.country.category[.sub[.specific[.extra]]] "
            "with kind 2 (SISO-REF-010)");
  }
  out.warhead = static_cast<uint16_t>(d->integer("warhead", 0, 65535, 1000));
  out.fuse = static_cast<uint16_t>(d->integer("fuse", 0, 65535, 1000));
  (void)d->string("source");
  d->finish();
}

}  // namespace

void ned_of(const dynamics::NedOrigin& origin, double lat_deg, double lon_deg, double& north_m,
            double& east_m) {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  const dynamics::Vec3 ecef = dynamics::geodetic_to_ecef({lat_deg * kDeg, lon_deg * kDeg, 0.0});
  const dynamics::Vec3 ned = origin.ned_from_ecef(ecef);
  north_m = ned.x();
  east_m = ned.y();
}

void read_weapons_table(Table& t, w::LoadOut& out, WeaponFiles& files) {
  out.tubes = static_cast<size_t>(t.integer("tubes", 1, 4, 4));
  if (auto s = t.table("stowed", false)) {
    out.stowed[static_cast<size_t>(w::WeaponKind::kTorpedo)] =
        static_cast<uint16_t>(s->integer("torpedo", 0, 100, 0));
    out.stowed[static_cast<size_t>(w::WeaponKind::kHarpoon)] =
        static_cast<uint16_t>(s->integer("harpoon", 0, 100, 0));
    out.stowed[static_cast<size_t>(w::WeaponKind::kTomahawk)] =
        static_cast<uint16_t>(s->integer("tomahawk", 0, 100, 0));
    s->finish();
  }
  if (t.has("preloaded")) {
    const auto pre = t.strings("preloaded");
    if (pre.size() > out.tubes) t.error("preloaded", "more entries than tubes");
    for (size_t i = 0; i < pre.size() && i < out.tubes; ++i) {
      if (pre[i] == "torpedo")
        out.preloaded[i] = w::WeaponKind::kTorpedo;
      else if (pre[i] == "harpoon")
        out.preloaded[i] = w::WeaponKind::kHarpoon;
      else if (pre[i] == "tomahawk")
        out.preloaded[i] = w::WeaponKind::kTomahawk;
      else if (pre[i] == "empty")
        out.preloaded[i] = w::WeaponKind::kNone;
      else
        t.error("preloaded", "'" + pre[i] + "': allowed torpedo, harpoon, tomahawk, empty");
    }
  }
  out.reload_s = t.quantity("reload_time", D::kTime, 0.0, 3600.0, true);
  out.flood_s = t.quantity("flood_time", D::kTime, 0.0, 600.0, true);
  out.door_s = t.quantity("door_time", D::kTime, 0.0, 600.0, true);
  out.tube_parallax_m = t.quantity("tube_parallax", D::kLength, -100.0, 100.0, true);
  files.torpedo = t.string("torpedo", files.torpedo);
  files.harpoon = t.string("harpoon", files.harpoon);
  files.tomahawk = t.string("tomahawk", files.tomahawk);
  t.finish();
}

bool load_torpedo_file(const std::string& text, const std::string& file, Diagnostics& diag,
                       w::TorpedoSpec& o) {
  const size_t before = diag.lines().size();
  auto doc = Document::parse_text(text, file, diag);
  if (!doc) return false;
  Table root = doc->root();
  (void)root.string("name");
  (void)root.string("source");
  if (auto t = root.table("torpedo")) {
    auto speeds = t->quantities("speeds", D::kSpeed, 1, w::kMaxSpeedSettings, 1.0, 50.0, true);
    auto ranges =
        t->quantities("ranges", D::kLength, 1, w::kMaxSpeedSettings, 100.0, 200000.0, true);
    if (speeds.size() != ranges.size()) t->error("ranges", "give one range per speed setting");
    o.speed_count = std::min(speeds.size(), ranges.size());
    for (size_t i = 0; i < o.speed_count; ++i) o.speeds[i] = {speeds[i], ranges[i]};
    o.max_depth_m = t->quantity("max_depth", D::kLength, 10.0, 2000.0, true);
    o.min_depth_m = t->quantity("min_depth", D::kLength, 0.0, 100.0, true);
    o.turn_rate_rps = t->quantity("turn_rate", D::kAngularRate, 0.01, 2.0, true);
    o.depth_rate_mps = t->quantity("depth_rate", D::kSpeed, 0.1, 50.0, true);
    o.enable_m = t->quantity("run_to_enable", D::kLength, 0.0, 50000.0, true);
    o.seeker_half_angle_rad = t->quantity("seeker_half_angle", D::kAngle, 0.01, 3.2, true);
    o.acquisition_m = t->quantity("acquisition_range", D::kLength, 10.0, 20000.0, true);
    o.search_half_angle_rad = t->quantity("search_half_angle", D::kAngle, 0.0, 1.6, true);
    o.search_period_s = t->quantity("search_period", D::kTime, 1.0, 600.0, true);
    o.wire_length_m = t->quantity("wire_length", D::kLength, 0.0, 100000.0, true);
    o.wire_own_turn_rate_rps = t->quantity("wire_own_turn_rate", D::kAngularRate, 0.0, 1.0, true);
    o.wire_own_speed_mps = t->quantity("wire_own_speed", D::kSpeed, 0.0, 30.0, true);
    o.lethal_radius_m = t->quantity("lethal_radius", D::kLength, 0.5, 200.0, true);
    o.launch_max_depth_m = t->quantity("launch_max_depth", D::kLength, 0.0, 1000.0, true);
    o.launch_max_speed_mps = t->quantity("launch_max_speed", D::kSpeed, 0.0, 30.0, true);
    o.es_interval_s = t->quantity("es_interval", D::kTime, 0.05, 30.0, false);
    t->finish();
  }
  read_munition(root, o.munition);
  root.finish();
  return diag.lines().size() == before;
}

bool load_missile_file(const std::string& text, const std::string& file, Diagnostics& diag,
                       w::MissileSpec& o, bool harpoon) {
  const size_t before = diag.lines().size();
  auto doc = Document::parse_text(text, file, diag);
  if (!doc) return false;
  Table root = doc->root();
  (void)root.string("name");
  (void)root.string("source");
  if (auto t = root.table("missile")) {
    o.launch_max_depth_m = t->quantity("launch_max_depth", D::kLength, 0.0, 1000.0, true);
    o.launch_min_depth_m = t->quantity("launch_min_depth", D::kLength, 0.0, 1000.0, true);
    o.launch_max_speed_mps = t->quantity("launch_max_speed", D::kSpeed, 0.0, 30.0, true);
    o.capsule_rise_mps = t->quantity("capsule_rise", D::kSpeed, 0.1, 50.0, true);
    o.broach_s = t->quantity("broach_time", D::kTime, 0.0, 60.0, true);
    o.booster_s = t->quantity("booster_time", D::kTime, 0.1, 60.0, true);
    o.booster_climb_mps = t->quantity("booster_climb", D::kSpeed, 0.0, 500.0, true);
    o.booster_speed_mps = t->quantity("booster_speed", D::kSpeed, 1.0, 1000.0, true);
    o.transition_s = t->quantity("transition_time", D::kTime, 0.0, 120.0, true);
    o.cruise_speed_mps = t->quantity("cruise_speed", D::kSpeed, 10.0, 1000.0, true);
    o.cruise_alt_m = t->quantity("cruise_altitude", D::kLength, 1.0, 20000.0, true);
    o.terminal_m = t->quantity("terminal_range", D::kLength, 0.0, 100000.0, true);
    o.terminal_alt_m = t->quantity("terminal_altitude", D::kLength, 0.0, 20000.0, true);
    o.turn_rate_rps = t->quantity("turn_rate", D::kAngularRate, 0.001, 2.0, true);
    o.climb_rate_mps = t->quantity("climb_rate", D::kSpeed, 0.1, 500.0, true);
    o.range_m = t->quantity("range", D::kLength, 1000.0, 3000000.0, true);
    if (harpoon) {
      o.seeker_enable_m = t->quantity("seeker_enable", D::kLength, 0.0, 300000.0, true);
      o.seeker_half_angle_rad = t->quantity("seeker_half_angle", D::kAngle, 0.01, 3.2, true);
      o.seeker_range_m = t->quantity("seeker_range", D::kLength, 100.0, 100000.0, true);
    }
    o.lethal_radius_m = t->quantity("lethal_radius", D::kLength, 0.5, 500.0, true);
    o.es_interval_s = t->quantity("es_interval", D::kTime, 0.05, 30.0, false);
    if (o.launch_min_depth_m > o.launch_max_depth_m)
      t->error("launch_min_depth", "deeper than launch_max_depth");
    t->finish();
  }
  read_munition(root, o.munition);
  root.finish();
  return diag.lines().size() == before;
}

bool load_mission_file(const std::string& text, const std::string& file, Diagnostics& diag,
                       const dynamics::NedOrigin& origin, w::Mission& o) {
  const size_t before = diag.lines().size();
  auto doc = Document::parse_text(text, file, diag);
  if (!doc) return false;
  Table root = doc->root();
  const std::string name = root.string("name");
  for (size_t i = 0; i + 1 < o.name.size() && i < name.size(); ++i) o.name[i] = name[i];
  (void)root.string("description", std::string{});
  auto read_point = [&](Table& t, w::Waypoint& p) {
    p.lat_deg = t.number("lat_deg", -89.0, 89.0);
    p.lon_deg = t.number("lon_deg", -180.0, 180.0);
    p.alt_m = t.number("alt_m", -100.0, 20000.0);
    ned_of(origin, p.lat_deg, p.lon_deg, p.north_m, p.east_m);
    t.finish();
  };
  auto wps = root.tables("waypoints");
  if (wps.size() < 8 || wps.size() > w::kMaxWaypoints) {
    root.error("waypoints", "a mission has 8.." + std::to_string(w::kMaxWaypoints) +
                                " [[waypoints]] (found " + std::to_string(wps.size()) + ")");
  }
  o.waypoint_count = 0;
  for (auto& t : wps) {
    if (o.waypoint_count >= w::kMaxWaypoints) break;
    read_point(t, o.waypoints[o.waypoint_count++]);
  }
  if (auto t = root.table("target")) read_point(*t, o.target);
  root.finish();
  return diag.lines().size() == before;
}

}  // namespace keel::config
