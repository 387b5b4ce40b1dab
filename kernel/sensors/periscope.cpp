#include "kernel/sensors/periscope.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace keel::kernel::sensors {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
}  // namespace

double wrap_2pi(double a) noexcept {
  double w = std::fmod(a, 2.0 * kPi);
  if (w < 0) w += 2.0 * kPi;
  if (w >= 2.0 * kPi) w -= 2.0 * kPi;
  return w;
}
double wrap_pi(double a) noexcept {
  double w = wrap_2pi(a);
  if (w > kPi) w -= 2.0 * kPi;
  return w;
}

double optical_horizon_m(double h1_m, double h2_m) noexcept {
  if (!(h1_m > 0) || !(h2_m > 0)) return 0.0;
  return 3570.0 * (std::sqrt(h1_m) + std::sqrt(h2_m));
}

const ContactTypeInfo* find_type(const SensorsConfig& cfg, const ContactType& t) noexcept {
  const ContactTypeInfo* best = nullptr;
  uint8_t best_n = 0;
  for (size_t i = 0; i < cfg.type_count; ++i) {
    const ContactTypeInfo& r = cfg.types[i];
    const ContactType& m = r.match;
    const uint32_t fields[6] = {m.kind, m.domain, m.country, m.category, m.subcategory, m.specific};
    const uint32_t have[6] = {t.kind, t.domain, t.country, t.category, t.subcategory, t.specific};
    bool ok = true;
    for (uint8_t k = 0; k < r.match_fields && k < 6; ++k) {
      if (fields[k] != have[k] && !(k > 0 && fields[k] == 0)) {
        ok = false;
        break;
      }
    }
    if (ok && (best == nullptr || r.match_fields > best_n)) {
      best = &r;
      best_n = r.match_fields;
    }
  }
  return best;
}

void Periscope::step(const ControlState& controls, const OwnShip& own, double dt_s, double t_s) noexcept {
  t_s_ = t_s;
  const bool order_raise = controls.get(Field::kPeriscope) != 0;
  const double rate = p_.travel_time_s > 0 ? dt_s / p_.travel_time_s : 1.0;
  if (order_raise) {
    position_ = std::min(1.0, position_ + rate);
    mast_ = position_ >= 1.0 ? Mast::kRaised : Mast::kRaising;
  } else {
    position_ = std::max(0.0, position_ - rate);
    mast_ = position_ <= 0.0 ? Mast::kLowered : Mast::kLowering;
  }
  zoom_high_ = controls.get(Field::kPeriscopeZoom) != 0;
  azimuth_rel_rad_ = wrap_2pi(controls.get(Field::kPeriscopeAzimuthDeg) * kDeg);
  azimuth_true_rad_ = wrap_2pi(own.heading_rad + azimuth_rel_rad_);
  elevation_rad_ = controls.get(Field::kPeriscopeElevationDeg) * kDeg;
  const double eta = waves_.calm() ? 0.0 : waves_.height_m(own.pos_ned_m[0], own.pos_ned_m[1], t_s);
  head_above_sea_m_ = position_ * p_.head_height_m - (own.pos_ned_m[2] + p_.keel_below_axis_m) - eta;
  alarms_ = 0;
  if (position_ > 0 && own.speed_mps > p_.max_speed_raised_mps) alarms_ |= kAlarmMastTooFast;
  if (mast_ == Mast::kRaised && head_above_sea_m_ <= 0) alarms_ |= kAlarmHeadUnder;
}

double Periscope::masthead_of(const Contact& c) const noexcept {
  const ContactTypeInfo* t = find_type(cfg_, type_of(c));
  return t != nullptr ? t->masthead_height_m : cfg_.default_masthead_height_m;
}

Look Periscope::look(const Contact& c, const OwnShip& own) const noexcept {
  Look l;
  const double dn = c.pos_ned_m[0] - own.pos_ned_m[0];
  const double de = c.pos_ned_m[1] - own.pos_ned_m[1];
  l.range_m = std::hypot(dn, de);
  l.bearing_rad = wrap_2pi(std::atan2(de, dn));
  // The contact's masthead above the sea surface there (its altitude is -down).
  const double eta = waves_.calm() ? 0.0 : waves_.height_m(c.pos_ned_m[0], c.pos_ned_m[1], t_s_);
  l.masthead_m = masthead_of(c) - c.pos_ned_m[2] - eta;
  const double h1 = head_above_sea_m_;
  // Elevation of the masthead seen from the head, with the dip of the earth's curvature
  // (R / 2 Re, effective radius 4/3 of the earth's for refraction).
  constexpr double kEffectiveEarthRadius_m = 6'371'000.0 * 4.0 / 3.0;
  const double r = std::max(l.range_m, 1.0);
  l.elevation_rad = std::atan2(l.masthead_m - h1, r) - r / (2.0 * kEffectiveEarthRadius_m);
  const double d_az = wrap_pi(l.bearing_rad - azimuth_true_rad_);
  const double d_el = l.elevation_rad - elevation_rad_;
  l.offset_rad = std::hypot(d_az, d_el);
  if (mast_ != Mast::kRaised) {
    l.sight = Sight::kMastNotRaised;
  } else if (h1 <= 0) {
    l.sight = Sight::kHeadUnder;
  } else if (l.offset_rad > 0.5 * fov_rad()) {
    l.sight = Sight::kOutsideFov;
  } else if (l.masthead_m <= 0) {
    l.sight = Sight::kHiddenBySea;
  } else if (l.range_m > optical_horizon_m(h1, l.masthead_m)) {
    l.sight = Sight::kBeyondHorizon;
  } else if (l.range_m > cfg_.environment.visibility_m) {
    l.sight = Sight::kBeyondVisibility;
  } else {
    l.sight = Sight::kVisible;
  }
  return l;
}

MarkResult Periscope::mark(const kernel::ContactList& contacts, const OwnShip& own, double stadimeter_height_m,
                           int64_t t_ns, Rng& rng) const noexcept {
  MarkResult res;
  if (mast_ != Mast::kRaised) {
    res.sight = Sight::kMastNotRaised;
    return res;
  }
  if (head_above_sea_m_ <= 0) {
    res.sight = Sight::kHeadUnder;
    return res;
  }
  // Nearest the crosshair: the visible one if any, else the nearest in the field (its reason).
  bool have_visible = false, have_any = false;
  Look best{}, best_any{};
  Contact best_c{}, best_any_c{};
  const size_t n = contacts.contact_count();
  Contact c;
  for (size_t i = 0; i < n; ++i) {
    if (!contacts.contact(i, c)) continue;
    const Look l = look(c, own);
    if (l.sight == Sight::kOutsideFov) continue;
    if (!have_any || l.offset_rad < best_any.offset_rad ||
        (l.offset_rad == best_any.offset_rad && id_of(c) < id_of(best_any_c))) {
      best_any = l;
      best_any_c = c;
      have_any = true;
    }
    if (l.sight == Sight::kVisible &&
        (!have_visible || l.offset_rad < best.offset_rad || (l.offset_rad == best.offset_rad && id_of(c) < id_of(best_c)))) {
      best = l;
      best_c = c;
      have_visible = true;
    }
  }
  if (!have_visible) {
    res.sight = have_any ? best_any.sight : Sight::kOutsideFov;
    res.contact = have_any ? id_of(best_any_c) : 0;
    return res;
  }
  const double power = magnification();
  Observation& o = res.obs;
  o.t_ns = t_ns;
  o.source = Source::kPeriscope;
  o.contact = id_of(best_c);
  o.own_north_m = own.pos_ned_m[0];
  o.own_east_m = own.pos_ned_m[1];
  o.bearing_sigma_rad = p_.bearing_sigma_1x_rad / power;
  o.bearing_rad = wrap_2pi(best.bearing_rad + o.bearing_sigma_rad * rng.normal());
  // Stadimeter: the subtended angle of the masthead (waterline to masthead), read with error.
  const double h_true = masthead_of(best_c) - best_c.pos_ned_m[2];
  // The OOD's height, else the type table's (waterline to masthead: the waves move both).
  const double h_set = stadimeter_height_m > 0 ? stadimeter_height_m : masthead_of(best_c) - best_c.pos_ned_m[2];
  const double alpha = std::atan2(h_true, best.range_m);
  const double sigma_alpha = p_.stadimeter_sigma_1x_rad / power;
  const double alpha_read = alpha + sigma_alpha * rng.normal();
  if (alpha_read > 0 && h_set > 0) {
    o.range_m = h_set / std::tan(alpha_read);
    o.range_sigma_m = o.range_m * o.range_m * sigma_alpha / h_set;
  }
  res.sight = Sight::kVisible;
  res.contact = id_of(best_c);
  return res;
}

void Periscope::hash_state(StateHasher& h) const noexcept {
  h.value(mast_);
  h.f64(position_);
  h.boolean(zoom_high_);
  h.f64(azimuth_rel_rad_);
  h.f64(azimuth_true_rad_);
  h.f64(elevation_rad_);
  h.f64(head_above_sea_m_);
  h.u64(alarms_);
}

}  // namespace keel::kernel::sensors
