#include "config/sensors_loader.hpp"

#include <charconv>
#include <cmath>
#include <regex>

namespace keel::config {

namespace {
using D = Dimension;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

// A speed/level table: `speed_key` (speeds, increasing) and `level_key` (same count).
void read_table(Table& t, const char* speed_key, const char* level_key, kernel::sensors::Table1D& out) {
  auto xs = t.quantities(speed_key, D::kSpeed, 1, kernel::sensors::kMaxTablePoints, 0.0, 100.0, true);
  auto ys = t.quantities(level_key, D::kDecibel, 1, kernel::sensors::kMaxTablePoints, -50.0, 300.0, true);
  if (xs.size() != ys.size()) {
    if (!xs.empty() && !ys.empty()) {
      t.error(level_key, "has " + std::to_string(ys.size()) + " values but " + speed_key + " has " +
                             std::to_string(xs.size()) + "; give one level per speed");
    }
    return;
  }
  for (size_t i = 1; i < xs.size(); ++i) {
    if (!(xs[i] > xs[i - 1])) {
      t.error(speed_key, "speeds must increase strictly (entry " + std::to_string(i) + ")");
      return;
    }
  }
  out.n = xs.size();
  for (size_t i = 0; i < xs.size(); ++i) {
    out.x[i] = xs[i];
    out.y[i] = ys[i];
  }
}

// "1.3.0.17" -> type and the number of fields given (1..6); false when malformed.
bool parse_entity_type(const std::string& s, kernel::sensors::ContactType& out, uint8_t& fields) {
  uint32_t v[6] = {0, 0, 0, 0, 0, 0};
  const uint32_t maxv[6] = {255, 255, 65535, 255, 255, 255};
  size_t n = 0;
  const char* p = s.data();
  const char* end = s.data() + s.size();
  while (p < end && n < 6) {
    auto [q, ec] = std::from_chars(p, end, v[n]);
    if (ec != std::errc{} || v[n] > maxv[n]) return false;
    ++n;
    p = q;
    if (p == end) break;
    if (*p != '.') return false;
    ++p;
    if (p == end) return false;
  }
  if (p != end || n == 0 || v[0] == 0) return false;
  out = {static_cast<uint8_t>(v[0]), static_cast<uint8_t>(v[1]), static_cast<uint16_t>(v[2]), static_cast<uint8_t>(v[3]),
         static_cast<uint8_t>(v[4]), static_cast<uint8_t>(v[5]), 0};
  fields = static_cast<uint8_t>(n);
  return true;
}
}  // namespace

void read_periscope(Table t, double hull_height_m, kernel::sensors::PeriscopeConfig& out) {
  auto& p = out;
  p.present = true;
  p.travel_time_s = t.quantity("travel_time", D::kTime, 0.5, 120.0, true);
  p.head_height_m = t.quantity("head_height", D::kLength, 1.0, 60.0, true);
  const double half_h = hull_height_m > 0 ? hull_height_m / 2.0 : 0.0;
  p.keel_below_axis_m = t.has("keel_below_axis") ? t.quantity("keel_below_axis", D::kLength, 0.0, 30.0, true) : half_h;
  p.periscope_depth_m = t.quantity("periscope_depth", D::kLength, 0.0, 60.0, true);
  p.fov_low_rad = t.quantity("fov_low", D::kAngle, 0.1 * kDeg, 90.0 * kDeg, true);
  p.fov_high_rad = t.quantity("fov_high", D::kAngle, 0.1 * kDeg, 90.0 * kDeg, true);
  p.magnification_low = t.quantity("magnification_low", D::kNone, 0.5, 50.0, true);
  p.magnification_high = t.quantity("magnification_high", D::kNone, 0.5, 50.0, true);
  p.max_speed_raised_mps = t.quantity("max_speed_raised", D::kSpeed, 0.0, 20.0, true);
  p.bearing_sigma_1x_rad = t.quantity("bearing_sigma_1x", D::kAngle, 0.0, 5.0 * kDeg, true);
  p.stadimeter_sigma_1x_rad = t.quantity("stadimeter_sigma_1x", D::kAngle, 0.0, 0.01, true);
  if (p.fov_high_rad > 0 && p.fov_low_rad > 0 && !(p.fov_high_rad < p.fov_low_rad)) {
    t.error("fov_high", "the high power's field of view must be narrower than the low power's (fov_low)");
  }
  if (p.magnification_high > 0 && !(p.magnification_high > p.magnification_low)) {
    t.error("magnification_high", "must be greater than magnification_low");
  }
  if (p.head_height_m > 0 && p.head_height_m - (p.periscope_depth_m + p.keel_below_axis_m) <= 0) {
    t.error("periscope_depth", "the head (head_height above the keel) must clear the sea at periscope depth: " +
                                   std::to_string(p.head_height_m) + " m <= periscope_depth + keel_below_axis = " +
                                   std::to_string(p.periscope_depth_m + p.keel_below_axis_m) + " m");
  }
  t.finish();
}

bool looks_like_sensors(const std::string& text) {
  static const std::regex re("(^|\n)[ \t]*\\[sonar\\]");
  return std::regex_search(text, re);
}

bool load_sensors_file(const std::string& text, const std::string& file, Diagnostics& diag,
                       kernel::sensors::SensorsConfig& out) {
  const size_t before = diag.lines().size();
  auto doc = Document::parse_text(text, file, diag);
  if (!doc) return false;
  Table root = doc->root();
  if (auto s = root.table("sonar")) {
    auto& so = out.sonar;
    so.present = true;
    so.absorption_db_per_m = s->quantity("absorption", D::kAttenuation, 0.0, 1.0, true);
    so.directivity_index_db = s->quantity("directivity_index", D::kDecibel, 0.0, 60.0, true);
    so.detection_threshold_db = s->quantity("detection_threshold", D::kDecibel, -30.0, 60.0, true);
    so.bearing_sigma_rad = s->quantity("bearing_sigma", D::kAngle, 1e-4 * kDeg, 30.0 * kDeg, true);
    so.bearing_sigma_min_rad = s->quantity("bearing_sigma_min", D::kAngle, 1e-4 * kDeg, 30.0 * kDeg, true);
    so.bearing_interval_s = s->quantity("bearing_interval", D::kTime, 0.01, 600.0, true);
    so.max_range_m = s->quantity("max_range", D::kLength, 100.0, 1e6, true);
    so.waterfall_interval_s = s->quantity("waterfall_interval", D::kTime, 0.01, 600.0, true);
    so.beamwidth_rad = s->quantity("beamwidth", D::kAngle, 0.1 * kDeg, 90.0 * kDeg, true);
    auto amb = s->quantities("ambient_noise", D::kDecibel, kernel::sensors::kMaxSeaState + 1,
                             kernel::sensors::kMaxSeaState + 1, 0.0, 200.0, true);
    for (size_t i = 0; i < amb.size() && i < so.ambient_db.size(); ++i) so.ambient_db[i] = amb[i];
    read_table(*s, "self_noise_speed", "self_noise", so.self_noise_db);
    if (so.bearing_sigma_min_rad > so.bearing_sigma_rad) {
      s->error("bearing_sigma_min", "must not exceed bearing_sigma (the error at the threshold)");
    }
    s->finish();
  }
  out.type_count = 0;
  for (auto& c : root.tables("contact_types")) {
    if (out.type_count >= kernel::sensors::kMaxContactTypes) {
      c.error("name", "more than " + std::to_string(kernel::sensors::kMaxContactTypes) + " contact types");
      c.accept("name");
      c.accept("entity_type");
      c.accept("masthead_height");
      c.accept("source_level_speed");
      c.accept("source_level");
      c.finish();
      continue;
    }
    auto& ti = out.types[out.type_count];
    const std::string name = c.string("name");
    if (name.empty() || name.size() >= ti.name.size()) {
      c.error("name", "must be 1.." + std::to_string(ti.name.size() - 1) + " characters");
    }
    for (size_t i = 0; i < name.size() && i + 1 < ti.name.size(); ++i) ti.name[i] = name[i];
    const std::string et = c.string("entity_type");
    if (!parse_entity_type(et, ti.match, ti.match_fields)) {
      c.error("entity_type", "'" + et + "' is not kind.domain.country.category[.subcategory[.specific]] "
                                         "(numbers, kind 1..255, country 0..65535, others 0..255)");
    }
    ti.masthead_height_m = c.quantity("masthead_height", D::kLength, 0.0, 100.0, true);
    read_table(c, "source_level_speed", "source_level", ti.source_level_db);
    c.finish();
    ++out.type_count;
  }
  root.finish();
  return diag.lines().size() == before;
}

}  // namespace keel::config
