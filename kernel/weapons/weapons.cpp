#include "kernel/weapons/weapons.hpp"

#include <algorithm>
#include <cmath>

#include "kernel/crew/arbiter.hpp"
#include "kernel/sensors/sensors.hpp"

namespace keel::kernel::weapons {

namespace {
constexpr double kRadToDeg = 180.0 / kPi;
constexpr double kDegToRad = kPi / 180.0;
constexpr double kKnToMps = 1852.0 / 3600.0;
constexpr double kEarthRadiusM = 6371000.0;
int64_t to_ns(double s) noexcept { return static_cast<int64_t>(std::llround(s * 1e9)); }

// A contact's height above the local sea surface: the NED plane is flat, the sea curves
// away below it (d^2 / 2R: 2 m at 5 km, 70 m at 30 km).
double contact_up_m(const Contact& c) noexcept {
  const double n = c.pos_ned_m[0], e = c.pos_ned_m[1];
  return -(c.pos_ned_m[2] - (n * n + e * e) / (2.0 * kEarthRadiusM));
}

// Closest approach of the segment a -> b to point p (3D); `f` the fraction along it.
double segment_distance(const double a[3], const double b[3], const double p[3],
                        double& f) noexcept {
  double d[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  double w[3] = {p[0] - a[0], p[1] - a[1], p[2] - a[2]};
  const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  f = dd > 0 ? std::clamp((w[0] * d[0] + w[1] * d[1] + w[2] * d[2]) / dd, 0.0, 1.0) : 0.0;
  const double x = a[0] + f * d[0] - p[0], y = a[1] + f * d[1] - p[1], z = a[2] + f * d[2] - p[2];
  return std::sqrt(x * x + y * y + z * z);
}

double turn_toward(double heading, double wanted, double max_step) noexcept {
  const double err = wrap_pi(wanted - heading);
  return wrap_2pi(heading + std::clamp(err, -max_step, max_step));
}
double approach(double v, double wanted, double max_step) noexcept {
  return v + std::clamp(wanted - v, -max_step, max_step);
}
// The course to intercept a target at (dn, de) moving at (vn, ve) at speed v (the collision
// triangle); the bearing to it when there is none.
double intercept_course(double dn, double de, double vn, double ve, double v) noexcept {
  const double a = vn * vn + ve * ve - v * v, b = 2.0 * (dn * vn + de * ve), c = dn * dn + de * de;
  double t = -1;
  if (std::fabs(a) < 1e-12) {
    if (b < 0) t = -c / b;
  } else {
    const double disc = b * b - 4 * a * c;
    if (disc >= 0) {
      const double r = std::sqrt(disc);
      const double t1 = (-b - r) / (2 * a), t2 = (-b + r) / (2 * a);
      const double lo = std::fmin(t1, t2), hi = std::fmax(t1, t2);
      t = lo > 0 ? lo : (hi > 0 ? hi : -1);
    }
  }
  if (t > 0) return wrap_2pi(std::atan2(de + ve * t, dn + vn * t));
  return wrap_2pi(std::atan2(de, dn));
}
const MissileSpec& missile_spec(const WeaponsConfig& c, WeaponKind k) noexcept {
  return k == WeaponKind::kTomahawk ? c.tomahawk : c.harpoon;
}
bool same(const NetEntity& a, const Contact& c) noexcept {
  return a.site == c.site && a.application == c.application && a.entity == c.entity;
}
}  // namespace

void Weapon::hash(StateHasher& h) const noexcept {
  h.boolean(active);
  if (!active) return;
  h.u64(static_cast<uint64_t>(kind));
  h.u64(static_cast<uint64_t>(phase));
  h.u64(tube);
  h.boolean(wire);
  h.boolean(has_target);
  h.u64(mission);
  h.u64(next_wp);
  h.u64(id.entity);
  h.u64(target.site);
  h.u64(target.application);
  h.u64(target.entity);
  h.u64(event);
  h.f64(north_m);
  h.f64(east_m);
  h.f64(up_m);
  h.f64(heading_rad);
  h.f64(speed_mps);
  h.f64(vel_up_mps);
  h.f64(ordered_course_rad);
  h.f64(ordered_depth_m);
  h.f64(base_course_rad);
  h.f64(run_m);
  h.i64(t_phase_ns);
  h.i64(next_es_ns);
  h.f64(wire_course_ctl);
  h.f64(wire_depth_ctl);
  h.f64(wp_best_m);
  h.f64(last_tgt_north_m);
  h.f64(last_tgt_east_m);
}

WeaponsComponent::WeaponsComponent(const WeaponsConfig& cfg, const ControlState& controls,
                                   const OwnShip& own, const ContactList* contacts,
                                   ContactDamage* damage, WeaponsNet* net,
                                   const sensors::SensorsComponent* sensors,
                                   const crew::Arbiter* crew, Rejections& rejections)
    : cfg_(cfg),
      controls_(controls),
      own_(own),
      contacts_(contacts),
      damage_(damage),
      net_(net),
      sensors_(sensors),
      crew_(crew),
      rej_(rejections) {
  for (size_t i = 1; i < kRefusalCount; ++i) reason_[i] = rej_.reason(kRefusalReasons[i]);
  stowed_ = cfg_.load.stowed;
  for (size_t i = 0; i < cfg_.load.tubes && i < kMaxTubes; ++i) {
    if (cfg_.load.preloaded[i] != WeaponKind::kNone) {
      tubes_[i].state = TubeState::kLoaded;
      tubes_[i].weapon = cfg_.load.preloaded[i];
    }
  }
  for (const auto& fi : kFields) last_ctl_[static_cast<size_t>(fi.field)] = fi.initial;
  if (net_ != nullptr) next_entity_ = 0;
  fill_readout(0);
}

void WeaponsComponent::refuse(Refusal r, uint8_t tube, uint64_t tick,
                              std::string_view detail) noexcept {
  const auto i = static_cast<size_t>(r);
  ++refused_[i];
  last_refusal_ = r;
  rej_.count(reason_[i], tick, tube, detail);
}

double WeaponsComponent::torpedo_speed(double ordered_mps, double* range_m) const noexcept {
  // The nearest speed setting to the ordered speed.
  const TorpedoSpec& t = cfg_.torpedo;
  size_t best = 0;
  for (size_t i = 1; i < t.speed_count; ++i) {
    if (std::fabs(t.speeds[i].speed_mps - ordered_mps) <
        std::fabs(t.speeds[best].speed_mps - ordered_mps))
      best = i;
  }
  if (range_m != nullptr) *range_m = t.speed_count > 0 ? t.speeds[best].range_m : 0.0;
  return t.speed_count > 0 ? t.speeds[best].speed_mps : 0.0;
}

NetEntity WeaponsComponent::nearest_contact_to(double north_m, double east_m,
                                               double within_m) const noexcept {
  NetEntity best{};
  if (contacts_ == nullptr) return best;
  double best_d = within_m;
  Contact c;
  for (size_t i = 0; i < contacts_->contact_count(); ++i) {
    if (!contacts_->contact(i, c) || c.destroyed) continue;
    const double d = std::hypot(c.pos_ned_m[0] - north_m, c.pos_ned_m[1] - east_m);
    if (d <= best_d) {
      best_d = d;
      best = {c.site, c.application, c.entity};
    }
  }
  return best;
}

void WeaponsComponent::tube_timers(int64_t t_ns) noexcept {
  for (size_t i = 0; i < cfg_.load.tubes; ++i) {
    Tube& t = tubes_[i];
    if (t_ns < t.until_ns) continue;
    switch (t.state) {
      case TubeState::kReloading:
        t.state = TubeState::kLoaded;
        break;
      case TubeState::kFlooding:
        t.state = TubeState::kFlooded;
        break;
      case TubeState::kDoorOpening:
        t.state = TubeState::kDoorOpen;
        break;
      case TubeState::kDoorShutting:
        // A fired tube is drained once its door is shut; a loaded one stays flooded.
        t.state = t.weapon == WeaponKind::kNone ? TubeState::kEmpty : TubeState::kFlooded;
        break;
      default:
        break;
    }
  }
}

void WeaponsComponent::tube_orders(const TickContext& ctx, int64_t t_ns) noexcept {
  auto edge = [&](Field f) {
    return controls_.get(f) != 0 && last_ctl_[static_cast<size_t>(f)] == 0;
  };
  const auto sel = static_cast<size_t>(std::clamp(controls_.get(Field::kTube), 1.0, 4.0));
  const auto tube_no = static_cast<uint8_t>(sel);
  if (sel > cfg_.load.tubes) {
    if (edge(Field::kTubeLoad) || edge(Field::kTubeFlood) || edge(Field::kTubeDoorOpen) ||
        edge(Field::kTubeDoorShut)) {
      refuse(Refusal::kTubeEmpty, tube_no, ctx.tick, "no such tube on this boat");
    }
    return;
  }
  Tube& t = tubes_[sel - 1];
  if (edge(Field::kTubeLoad)) {
    const auto kind =
        static_cast<WeaponKind>(static_cast<uint8_t>(controls_.get(Field::kLoadWeapon)) + 1);
    if (t.state != TubeState::kEmpty) {
      refuse(Refusal::kTubeBusy, tube_no, ctx.tick, "load: the tube is not empty and drained");
    } else if (stowed_[static_cast<size_t>(kind)] == 0) {
      refuse(Refusal::kLoadExhausted, tube_no, ctx.tick, "load: none of that weapon left");
    } else {
      --stowed_[static_cast<size_t>(kind)];
      t.weapon = kind;
      t.state = TubeState::kReloading;
      t.until_ns = t_ns + to_ns(cfg_.load.reload_s);
    }
  }
  if (edge(Field::kTubeFlood)) {
    if (t.state == TubeState::kEmpty || t.state == TubeState::kReloading) {
      refuse(Refusal::kTubeEmpty, tube_no, ctx.tick, "flood: nothing loaded in the tube");
    } else if (t.state != TubeState::kLoaded) {
      refuse(Refusal::kTubeBusy, tube_no, ctx.tick, "flood: the tube is already flooded");
    } else {
      t.state = TubeState::kFlooding;
      t.until_ns = t_ns + to_ns(cfg_.load.flood_s);
    }
  }
  if (edge(Field::kTubeDoorOpen)) {
    if (t.state == TubeState::kEmpty || t.state == TubeState::kReloading) {
      refuse(Refusal::kTubeEmpty, tube_no, ctx.tick, "open door: nothing loaded in the tube");
    } else if (t.state == TubeState::kLoaded || t.state == TubeState::kFlooding) {
      refuse(Refusal::kNotFlooded, tube_no, ctx.tick,
             "open door: the tube is not flooded (equalised)");
    } else if (t.state != TubeState::kFlooded) {
      refuse(Refusal::kTubeBusy, tube_no, ctx.tick, "open door: the door is open or moving");
    } else {
      t.state = TubeState::kDoorOpening;
      t.until_ns = t_ns + to_ns(cfg_.load.door_s);
    }
  }
  if (edge(Field::kTubeDoorShut)) {
    if (t.state == TubeState::kDoorOpen || t.state == TubeState::kFired) {
      t.state = TubeState::kDoorShutting;
      t.until_ns = t_ns + to_ns(cfg_.load.door_s);
    } else {
      refuse(Refusal::kTubeBusy, tube_no, ctx.tick, "shut door: the door is not open");
    }
  }
}

void WeaponsComponent::take_solutions(const TickContext& ctx, int64_t t_ns) noexcept {
  (void)ctx;
  const auto edge =
      controls_.get(Field::kTdcEnter) != 0 && last_ctl_[static_cast<size_t>(Field::kTdcEnter)] == 0;
  if (edge) {
    // A solution by order: bearing and range from the attack centre now.
    solution_.valid = true;
    solution_.source = SolutionSource::kOrder;
    solution_.t_ns = t_ns;
    solution_.ref_north_m = own_.pos_ned_m[0];
    solution_.ref_east_m = own_.pos_ned_m[1];
    solution_.bearing_rad = controls_.get(Field::kTdcBearingDeg) * kDegToRad;
    solution_.range_m = controls_.get(Field::kTdcRangeM);
    solution_.course_rad = controls_.get(Field::kTdcCourseDeg) * kDegToRad;
    solution_.speed_mps = controls_.get(Field::kTdcSpeedKn) * kKnToMps;
  }
  if (sensors_ != nullptr && sensors_->sent_count() != sensors_sent_seen_) {
    sensors_sent_seen_ = sensors_->sent_count();
    const auto& s = sensors_->sent_solution();
    if (s.valid) {
      solution_.valid = true;
      solution_.source = SolutionSource::kSensors;
      solution_.t_ns = s.t_ns;
      solution_.bearing_rad = s.bearing_rad;
      solution_.range_m = s.range_m;
      solution_.ref_north_m = s.north_m - s.range_m * std::cos(s.bearing_rad);
      solution_.ref_east_m = s.east_m - s.range_m * std::sin(s.bearing_rad);
      solution_.course_rad = s.course_rad;
      solution_.speed_mps = s.speed_mps;
    }
  }
  double range_m = 0;
  const double v = torpedo_speed(controls_.get(Field::kTorpedoSpeedKn) * kKnToMps, &range_m);
  fc_ = compute_fire_control(solution_, t_ns, own_.pos_ned_m[0], own_.pos_ned_m[1],
                             own_.heading_rad, cfg_.load.tube_parallax_m, v, range_m);
}

bool WeaponsComponent::check_launch(WeaponKind kind, uint8_t tube, uint64_t tick) noexcept {
  if (crew_ != nullptr && crew_->holder(crew::Role::kWeapons) == crew::kNoStation) {
    refuse(Refusal::kRoleNotHeld, tube, tick, "launch: nobody holds the Weapons Officer's role");
    return false;
  }
  if (tube == 0 || tube > cfg_.load.tubes) {
    refuse(Refusal::kTubeEmpty, tube, tick, "launch: no such tube on this boat");
    return false;
  }
  const Tube& t = tubes_[tube - 1];
  switch (t.state) {
    case TubeState::kEmpty:
    case TubeState::kReloading:
    case TubeState::kFired:
      refuse(Refusal::kTubeEmpty, tube, tick, "launch: the tube is empty");
      return false;
    default:
      break;
  }
  if (t.weapon != kind) {
    refuse(Refusal::kWrongWeapon, tube, tick, "launch: the tube holds another weapon");
    return false;
  }
  if (t.state == TubeState::kLoaded || t.state == TubeState::kFlooding) {
    refuse(Refusal::kNotFlooded, tube, tick, "launch: the tube is not flooded");
    return false;
  }
  if (t.state != TubeState::kDoorOpen) {
    refuse(Refusal::kDoorShut, tube, tick, "launch: the muzzle door is not open");
    return false;
  }
  double max_depth = 0, min_depth = -1e9, max_speed = 0;
  if (kind == WeaponKind::kTorpedo) {
    max_depth = cfg_.torpedo.launch_max_depth_m;
    max_speed = cfg_.torpedo.launch_max_speed_mps;
  } else {
    const MissileSpec& m = missile_spec(cfg_, kind);
    max_depth = m.launch_max_depth_m;
    min_depth = m.launch_min_depth_m;
    max_speed = m.launch_max_speed_mps;
  }
  const double depth = own_.pos_ned_m[2];
  if (depth > max_depth || depth < min_depth) {
    refuse(Refusal::kTooDeep, tube, tick, "launch: own depth outside the weapon's launch envelope");
    return false;
  }
  if (own_.speed_mps > max_speed) {
    refuse(Refusal::kTooFast, tube, tick, "launch: own speed above the weapon's launch limit");
    return false;
  }
  if (in_flight_ >= kPoolSize) {
    refuse(Refusal::kPoolFull, tube, tick, "launch: every in-flight slot is taken");
    return false;
  }
  return true;
}

void WeaponsComponent::fire_orders(const TickContext& ctx, int64_t t_ns) noexcept {
  auto edge = [&](Field f) {
    return controls_.get(f) != 0 && last_ctl_[static_cast<size_t>(f)] == 0;
  };
  const auto tube = static_cast<uint8_t>(std::clamp(controls_.get(Field::kTube), 1.0, 4.0));
  if (edge(Field::kTorpedoFire) && check_launch(WeaponKind::kTorpedo, tube, ctx.tick)) {
    const bool tdc = controls_.get(Field::kTorpedoAim) != 0;
    double course = controls_.get(Field::kTorpedoCourseDeg) * kDegToRad;
    bool ok = true;
    if (tdc) {
      if (!fc_.valid) {
        refuse(Refusal::kNoSolution, tube, ctx.tick, "fire on the TDC: no valid target solution");
        ok = false;
      } else if (!fc_.in_range) {
        refuse(Refusal::kOutOfRange, tube, ctx.tick,
               "fire on the TDC: the intercept is beyond the run");
        ok = false;
      }
      course = fc_.course_rad;
    }
    if (ok) {
      (void)launch(WeaponKind::kTorpedo, tube, course, controls_.get(Field::kTorpedoDepthM),
                   controls_.get(Field::kTorpedoSpeedKn) * kKnToMps, 0, t_ns);
    }
  }
  if (edge(Field::kHarpoonLaunch) && check_launch(WeaponKind::kHarpoon, tube, ctx.tick)) {
    (void)launch(WeaponKind::kHarpoon, tube, controls_.get(Field::kHarpoonBearingDeg) * kDegToRad,
                 0, 0, 0, t_ns);
  }
  if (edge(Field::kTomahawkLaunch)) {
    const auto m = static_cast<size_t>(controls_.get(Field::kTomahawkMission));
    bool known = false;
    for (size_t i = 0; i < cfg_.mission_count; ++i) known = known || cfg_.missions[i].number == m;
    if (m == 0 || !known) {
      refuse(Refusal::kNoMission, tube, ctx.tick,
             "Tomahawk launch: no mission loaded by that number");
    } else if (check_launch(WeaponKind::kTomahawk, tube, ctx.tick)) {
      (void)launch(WeaponKind::kTomahawk, tube, own_.heading_rad, 0, 0, static_cast<uint8_t>(m),
                   t_ns);
    }
  }
}

bool WeaponsComponent::launch_free(WeaponKind kind, double course_rad, double depth_m,
                                   double speed_mps, uint8_t mission,
                                   const TickContext& ctx) noexcept {
  return launch(kind, 0, course_rad, depth_m, speed_mps, mission, ctx.sim_time_ns + ctx.dt_ns);
}

bool WeaponsComponent::launch(WeaponKind kind, uint8_t tube, double course_rad, double depth_m,
                              double speed_mps, uint8_t mission, int64_t t_ns) noexcept {
  Weapon* w = nullptr;
  for (auto& p : pool_) {
    if (!p.active) {
      w = &p;
      break;
    }
  }
  if (w == nullptr) return false;
  *w = Weapon{};
  w->active = true;
  w->kind = kind;
  w->tube = tube;
  const NetEntity me = net_ != nullptr ? net_->own_id() : NetEntity{1, 1, 1};
  // Weapon entity numbers 1000..60999 in turn, skipping the own ship's (same site and
  // application: a weapon with the boat's id would make every receiver merge the two).
  if (static_cast<uint16_t>(1000 + next_entity_) == me.entity)
    next_entity_ = static_cast<uint16_t>((next_entity_ + 1) % 60000);
  w->id = {me.site, me.application, static_cast<uint16_t>(1000 + next_entity_)};
  next_entity_ = static_cast<uint16_t>((next_entity_ + 1) % 60000);
  const double h = own_.heading_rad;
  w->north_m = own_.pos_ned_m[0] + cfg_.load.tube_parallax_m * std::cos(h);
  w->east_m = own_.pos_ned_m[1] + cfg_.load.tube_parallax_m * std::sin(h);
  w->up_m = -own_.pos_ned_m[2];
  w->start_north_m = w->north_m;
  w->start_east_m = w->east_m;
  w->heading_rad = h;
  w->t_launch_ns = t_ns;
  w->next_es_ns = t_ns;
  w->ordered_course_rad = wrap_2pi(course_rad);
  w->base_course_rad = w->ordered_course_rad;
  w->mission = mission;
  if (kind == WeaponKind::kTorpedo) {
    w->speed_mps = torpedo_speed(speed_mps, &w->range_m);
    w->ordered_depth_m = std::clamp(depth_m, cfg_.torpedo.min_depth_m, cfg_.torpedo.max_depth_m);
    w->wire = cfg_.torpedo.wire_length_m > 0 && tube != 0;
    w->wire_course_ctl = controls_.get(Field::kTorpedoCourseDeg);
    w->wire_depth_ctl = controls_.get(Field::kTorpedoDepthM);
    // The fire-control target (if any) near the solution's intercept names the Fire PDU's target.
    if (solution_.valid)
      w->target = nearest_contact_to(fc_.target_north_m, fc_.target_east_m, 1000.0);
  } else {
    w->speed_mps = 0;
    w->range_m = missile_spec(cfg_, kind).range_m;
  }
  if (tube != 0) {
    tubes_[tube - 1].state = TubeState::kFired;
    tubes_[tube - 1].weapon = WeaponKind::kNone;
  }
  ++in_flight_;
  ++launched_;
  if (launch_count_ < kLogCapacity) {
    LaunchRecord& r = launches_[launch_count_];
    r = LaunchRecord{};
    r.t_ns = t_ns;
    r.kind = kind;
    r.tube = tube;
    r.mission = mission;
    r.id = w->id;
    r.course_deg = w->ordered_course_rad * kRadToDeg;
    r.phase_t_ns.fill(-1);
    r.wp_miss_m.fill(-1);
    w->launch_index = static_cast<uint16_t>(launch_count_);
    ++launch_count_;
  } else {
    w->launch_index = 0xFFFF;
  }
  enter_phase(*w, kind == WeaponKind::kTorpedo ? Phase::kRunOut : Phase::kEject, t_ns);
  const MunitionType& mt =
      kind == WeaponKind::kTorpedo ? cfg_.torpedo.munition : missile_spec(cfg_, kind).munition;
  if (net_ != nullptr) w->event = net_->fire(mt, w->id, w->target, pose(*w), w->range_m, t_ns);
  if (w->launch_index != 0xFFFF) launches_[w->launch_index].event = w->event;
  return true;
}

void WeaponsComponent::enter_phase(Weapon& w, Phase p, int64_t t_ns) noexcept {
  w.phase = p;
  w.t_phase_ns = t_ns;
  if (w.launch_index != 0xFFFF) {
    auto& pt = launches_[w.launch_index].phase_t_ns[static_cast<size_t>(p)];
    if (pt < 0) pt = t_ns;
  }
}

WeaponPose WeaponsComponent::pose(const Weapon& w) const noexcept {
  WeaponPose p;
  p.north_m = w.north_m;
  p.east_m = w.east_m;
  p.up_m = w.up_m;
  p.heading_rad = w.heading_rad;
  p.vel_north_mps = w.speed_mps * std::cos(w.heading_rad);
  p.vel_east_mps = w.speed_mps * std::sin(w.heading_rad);
  p.vel_up_mps = w.vel_up_mps;
  const double horiz = w.speed_mps;
  p.pitch_rad = horiz > 0 || w.vel_up_mps != 0 ? std::atan2(w.vel_up_mps, horiz) : 0.0;
  return p;
}

bool WeaponsComponent::fuse(Weapon& w, double prev_n, double prev_e, double prev_up,
                            double radius_m, int64_t t_ns) noexcept {
  if (contacts_ == nullptr) return false;
  const double a[3] = {prev_n, prev_e, prev_up};
  const double b[3] = {w.north_m, w.east_m, w.up_m};
  Contact c, best{};
  double best_d = radius_m;
  bool found = false;
  for (size_t i = 0; i < contacts_->contact_count(); ++i) {
    if (!contacts_->contact(i, c) || c.destroyed) continue;
    const double p[3] = {c.pos_ned_m[0], c.pos_ned_m[1], contact_up_m(c)};
    double f = 0;
    const double d = segment_distance(a, b, p, f);
    if (d <= best_d) {
      best_d = d;
      best = c;
      found = true;
    }
  }
  if (!found) return false;
  end_weapon(w, DetonationResult::kEntityImpact, &best, best_d, t_ns);
  return true;
}

void WeaponsComponent::end_weapon(Weapon& w, DetonationResult r, const Contact* hit, double miss_m,
                                  int64_t t_ns) noexcept {
  const MunitionType& mt =
      w.kind == WeaponKind::kTorpedo ? cfg_.torpedo.munition : missile_spec(cfg_, w.kind).munition;
  NetEntity target = w.target;
  if (hit != nullptr) target = {hit->site, hit->application, hit->entity};
  if (net_ != nullptr) {
    WeaponPose p = pose(w);
    net_->detonation(mt, w.id, target, w.event, p, r, t_ns);
    net_->weapon_state(mt, w.id, p, true, t_ns);
  }
  if (hit != nullptr && damage_ != nullptr)
    damage_->destroyed(hit->site, hit->application, hit->entity, t_ns);
  if (r == DetonationResult::kEntityImpact ||
      (r == DetonationResult::kDetonation && miss_m <= 10.0))
    ++hits_;
  ++dets_total_;
  if (det_count_ < kLogCapacity) {
    DetonationRecord& d = dets_[det_count_++];
    d = DetonationRecord{};
    d.t_ns = t_ns;
    d.kind = w.kind;
    d.result = r;
    d.tube = w.tube;
    d.target = target;
    if (hit != nullptr) d.marking = hit->marking;
    d.miss_m = miss_m;
    d.north_m = w.north_m;
    d.east_m = w.east_m;
    d.up_m = w.up_m;
    d.launch_index = w.launch_index;
  }
  if (w.launch_index != 0xFFFF) launches_[w.launch_index].ended = true;
  w.active = false;
  --in_flight_;
}

void WeaponsComponent::step_torpedo(Weapon& w, double dt_s, int64_t t_ns) noexcept {
  const TorpedoSpec& s = cfg_.torpedo;
  // The wire: parts beyond its length, or when the own ship turns or runs too fast.
  if (w.wire) {
    const double d = std::hypot(w.north_m - own_.pos_ned_m[0], w.east_m - own_.pos_ned_m[1]);
    if (d > s.wire_length_m || std::fabs(own_turn_rps_) > s.wire_own_turn_rate_rps ||
        own_.speed_mps > s.wire_own_speed_mps) {
      w.wire = false;
      ++wires_cut_;
      wire_alarm_until_ns_ = t_ns + 10'000'000'000;
    } else if (static_cast<uint8_t>(controls_.get(Field::kTube)) == w.tube) {
      const double c = controls_.get(Field::kTorpedoCourseDeg),
                   dep = controls_.get(Field::kTorpedoDepthM);
      if (c != w.wire_course_ctl) {
        w.wire_course_ctl = c;
        w.ordered_course_rad = c * kDegToRad;
        w.base_course_rad = w.ordered_course_rad;
        if (w.phase == Phase::kHome) {
          w.has_target = false;
          enter_phase(w, Phase::kSearch, t_ns);
        }
      }
      if (dep != w.wire_depth_ctl) {
        w.wire_depth_ctl = dep;
        w.ordered_depth_m = std::clamp(dep, s.min_depth_m, s.max_depth_m);
      }
    }
  }
  // Seeker (enabled): the nearest live contact in the cone within acquisition range.
  if (w.phase == Phase::kSearch || w.phase == Phase::kHome) {
    Contact c, best{};
    double best_d = s.acquisition_m;
    bool found = false, tracked_seen = false;
    for (size_t i = 0; contacts_ != nullptr && i < contacts_->contact_count(); ++i) {
      if (!contacts_->contact(i, c) || c.destroyed) continue;
      const double dn = c.pos_ned_m[0] - w.north_m, de = c.pos_ned_m[1] - w.east_m;
      const double dz = contact_up_m(c) - w.up_m;
      const double d = std::sqrt(dn * dn + de * de + dz * dz);
      const double off = std::fabs(wrap_pi(std::atan2(de, dn) - w.heading_rad));
      const bool tracked = w.has_target && same(w.target, c);
      // A contact held keeps being tracked a little outside the acquisition cone.
      const double cone = tracked ? 1.5 * s.seeker_half_angle_rad : s.seeker_half_angle_rad;
      const double range = tracked ? 1.2 * s.acquisition_m : s.acquisition_m;
      if (off > cone || d > range) continue;
      if (tracked) {
        tracked_seen = true;
        best = c;
        found = true;
        break;
      }
      if (d <= best_d) {
        best_d = d;
        best = c;
        found = true;
      }
    }
    if (found && (tracked_seen || !w.has_target)) {
      w.target = {best.site, best.application, best.entity};
      w.has_target = true;
      if (w.phase != Phase::kHome) enter_phase(w, Phase::kHome, t_ns);
      // Lead pursuit: the collision course on the contact's own motion (pure pursuit when
      // the torpedo cannot close); remember where it was for a re-attack if it is lost.
      w.ordered_course_rad =
          intercept_course(best.pos_ned_m[0] - w.north_m, best.pos_ned_m[1] - w.east_m,
                           best.vel_ned_mps[0], best.vel_ned_mps[1], w.speed_mps);
      w.last_tgt_north_m = best.pos_ned_m[0];
      w.last_tgt_east_m = best.pos_ned_m[1];
      w.ordered_depth_m = std::clamp(-contact_up_m(best), s.min_depth_m, s.max_depth_m);
    } else if (w.phase == Phase::kHome) {
      // Lost (overran it, or it left the cone): re-attack, searching back toward where it was.
      w.has_target = false;
      w.base_course_rad =
          wrap_2pi(std::atan2(w.last_tgt_east_m - w.east_m, w.last_tgt_north_m - w.north_m));
      enter_phase(w, Phase::kSearch, t_ns);
    }
    if (w.phase == Phase::kSearch && s.search_period_s > 0) {
      const double ts = static_cast<double>(t_ns - w.t_phase_ns) * 1e-9;
      w.ordered_course_rad =
          wrap_2pi(w.base_course_rad +
                   s.search_half_angle_rad * std::sin(2.0 * kPi * ts / s.search_period_s));
    }
  }
  const double prev_n = w.north_m, prev_e = w.east_m, prev_up = w.up_m;
  w.heading_rad = turn_toward(w.heading_rad, w.ordered_course_rad, s.turn_rate_rps * dt_s);
  const double up_before = w.up_m;
  w.up_m = approach(w.up_m, -w.ordered_depth_m, s.depth_rate_mps * dt_s);
  w.vel_up_mps = (w.up_m - up_before) / dt_s;
  w.north_m += w.speed_mps * std::cos(w.heading_rad) * dt_s;
  w.east_m += w.speed_mps * std::sin(w.heading_rad) * dt_s;
  w.run_m += w.speed_mps * dt_s;
  if (w.phase == Phase::kRunOut && w.run_m >= s.enable_m) {
    w.base_course_rad = w.ordered_course_rad;
    enter_phase(w, Phase::kSearch, t_ns);
  }
  // The warhead arms at enable; within the lethal radius of a contact it detonates.
  if (w.phase != Phase::kRunOut && fuse(w, prev_n, prev_e, prev_up, s.lethal_radius_m, t_ns))
    return;
  if (w.run_m >= w.range_m) end_weapon(w, DetonationResult::kDud, nullptr, 0, t_ns);
}

void WeaponsComponent::step_missile(Weapon& w, double dt_s, int64_t t_ns) noexcept {
  const MissileSpec& s = missile_spec(cfg_, w.kind);
  const double in_phase_s = static_cast<double>(t_ns - w.t_phase_ns) * 1e-9;
  const double prev_n = w.north_m, prev_e = w.east_m, prev_up = w.up_m;
  double want_heading = w.heading_rad, want_up = w.up_m, want_speed = w.speed_mps;
  double climb = s.climb_rate_mps;
  const Mission* mission = nullptr;
  if (w.kind == WeaponKind::kTomahawk) {
    for (size_t i = 0; i < cfg_.mission_count; ++i) {
      if (cfg_.missions[i].number == w.mission) mission = &cfg_.missions[i];
    }
  }
  // Where the missile steers once it flies: the Harpoon's bearing, the Tomahawk's next point.
  auto steer_point = [&](double& n, double& e, double& up) {
    if (mission != nullptr && w.next_wp < mission->waypoint_count) {
      n = mission->waypoints[w.next_wp].north_m;
      e = mission->waypoints[w.next_wp].east_m;
      up = mission->waypoints[w.next_wp].alt_m;
    } else if (mission != nullptr) {
      n = mission->target.north_m;
      e = mission->target.east_m;
      up = mission->target.alt_m;
    }
  };
  switch (w.phase) {
    case Phase::kEject:
      w.speed_mps = 0;
      w.vel_up_mps = s.capsule_rise_mps;
      w.up_m = std::min(0.0, w.up_m + s.capsule_rise_mps * dt_s);
      if (w.up_m >= 0.0) enter_phase(w, Phase::kBroach, t_ns);
      return;
    case Phase::kBroach:
      w.vel_up_mps = 0;
      if (in_phase_s >= s.broach_s) enter_phase(w, Phase::kBooster, t_ns);
      return;
    case Phase::kBooster: {
      const double f = s.booster_s > 0 ? std::min(1.0, (in_phase_s + dt_s) / s.booster_s) : 1.0;
      want_speed = f * s.booster_speed_mps;
      w.speed_mps = want_speed;
      w.vel_up_mps = s.booster_climb_mps;
      w.up_m += s.booster_climb_mps * dt_s;
      if (w.kind == WeaponKind::kHarpoon) {
        want_heading = w.base_course_rad;
      } else {
        double n = 0, e = 0, up = 0;
        steer_point(n, e, up);
        want_heading = std::atan2(e - w.east_m, n - w.north_m);
      }
      w.heading_rad = turn_toward(w.heading_rad, want_heading, s.turn_rate_rps * dt_s);
      w.north_m += w.speed_mps * std::cos(w.heading_rad) * dt_s;
      w.east_m += w.speed_mps * std::sin(w.heading_rad) * dt_s;
      w.run_m += w.speed_mps * dt_s;
      if (in_phase_s + dt_s >= s.booster_s) enter_phase(w, Phase::kTransition, t_ns);
      return;
    }
    default:
      break;
  }
  // Transition, cruise, terminal: fly.
  if (w.phase == Phase::kTransition) {
    const double f = s.transition_s > 0 ? std::min(1.0, in_phase_s / s.transition_s) : 1.0;
    want_speed = s.booster_speed_mps + f * (s.cruise_speed_mps - s.booster_speed_mps);
    want_up = s.cruise_alt_m;
    if (in_phase_s >= s.transition_s) enter_phase(w, Phase::kCruise, t_ns);
  } else {
    want_speed = s.cruise_speed_mps;
    want_up = w.phase == Phase::kTerminal && w.kind == WeaponKind::kHarpoon ? s.terminal_alt_m
                                                                            : s.cruise_alt_m;
  }
  bool dive = false;
  double tgt_n = 0, tgt_e = 0, tgt_up = 0;
  if (w.kind == WeaponKind::kHarpoon) {
    want_heading = w.base_course_rad;
    const double from_launch = std::hypot(w.north_m - w.start_north_m, w.east_m - w.start_east_m);
    if (from_launch >= s.seeker_enable_m && contacts_ != nullptr) {
      Contact c, best{};
      bool found = false, kept = false;
      double best_d = s.seeker_range_m;
      for (size_t i = 0; i < contacts_->contact_count(); ++i) {
        if (!contacts_->contact(i, c) || c.destroyed || !c.surface()) continue;
        const double dn = c.pos_ned_m[0] - w.north_m, de = c.pos_ned_m[1] - w.east_m;
        const double d = std::hypot(dn, de);
        const double off = std::fabs(wrap_pi(std::atan2(de, dn) - w.heading_rad));
        if (off > s.seeker_half_angle_rad || d > s.seeker_range_m) continue;
        if (w.has_target && same(w.target, c)) {
          best = c;
          found = kept = true;
          break;
        }
        if (d <= best_d) {
          best_d = d;
          best = c;
          found = true;
        }
      }
      if (found && (kept || !w.has_target)) {
        w.target = {best.site, best.application, best.entity};
        w.has_target = true;
        if (w.phase != Phase::kTerminal) enter_phase(w, Phase::kTerminal, t_ns);
        want_heading = std::atan2(best.pos_ned_m[1] - w.east_m, best.pos_ned_m[0] - w.north_m);
        want_up = s.terminal_alt_m;
      }
    }
  } else if (mission != nullptr) {
    steer_point(tgt_n, tgt_e, tgt_up);
    want_heading = std::atan2(tgt_e - w.east_m, tgt_n - w.north_m);
    if (w.phase != Phase::kTransition) want_up = tgt_up;
    if (w.next_wp >= mission->waypoint_count) {
      const double dh = std::hypot(tgt_n - w.north_m, tgt_e - w.east_m);
      if (w.phase == Phase::kCruise && dh <= s.terminal_m) enter_phase(w, Phase::kTerminal, t_ns);
      dive = w.phase == Phase::kTerminal;
    }
  }
  w.speed_mps = approach(w.speed_mps, want_speed, 30.0 * dt_s);
  w.heading_rad = turn_toward(w.heading_rad, want_heading, s.turn_rate_rps * dt_s);
  const double up_before = w.up_m;
  double horiz = w.speed_mps;
  if (dive) {
    // Terminal: straight at the target point (pitch free, heading rate-limited).
    const double dh = std::hypot(tgt_n - w.north_m, tgt_e - w.east_m);
    const double gamma = std::atan2(tgt_up - w.up_m, dh);
    horiz = w.speed_mps * std::cos(gamma);
    w.up_m += w.speed_mps * std::sin(gamma) * dt_s;
  } else {
    w.up_m = approach(w.up_m, want_up, climb * dt_s);
  }
  w.vel_up_mps = (w.up_m - up_before) / dt_s;
  w.north_m += horiz * std::cos(w.heading_rad) * dt_s;
  w.east_m += horiz * std::sin(w.heading_rad) * dt_s;
  w.run_m += w.speed_mps * dt_s;

  // Tomahawk: closest approach to the waypoint flown to; passed once it falls behind.
  if (mission != nullptr && w.next_wp < mission->waypoint_count) {
    const Waypoint& wp = mission->waypoints[w.next_wp];
    const double a[3] = {prev_n, prev_e, prev_up}, b[3] = {w.north_m, w.east_m, w.up_m};
    const double p[3] = {wp.north_m, wp.east_m, wp.alt_m};
    double f = 0;
    const double d = segment_distance(a, b, p, f);
    w.wp_best_m = std::min(w.wp_best_m, d);
    const double ahead = (wp.north_m - w.north_m) * std::cos(w.heading_rad) +
                         (wp.east_m - w.east_m) * std::sin(w.heading_rad);
    if (ahead < 0 && w.wp_best_m < 5000.0) {
      if (w.launch_index != 0xFFFF) {
        LaunchRecord& r = launches_[w.launch_index];
        r.wp_miss_m[w.next_wp] = w.wp_best_m;
        r.wp_reached = static_cast<uint8_t>(w.next_wp + 1);
      }
      ++w.next_wp;
      w.wp_best_m = 1e300;
    }
  }
  if (w.kind == WeaponKind::kTomahawk && mission != nullptr &&
      w.next_wp >= mission->waypoint_count) {
    const double a[3] = {prev_n, prev_e, prev_up}, b[3] = {w.north_m, w.east_m, w.up_m};
    const double p[3] = {mission->target.north_m, mission->target.east_m, mission->target.alt_m};
    double f = 0;
    const double d = segment_distance(a, b, p, f);
    const bool passing = f < 1.0;  // the closest point lies inside this tick's segment
    if (d <= s.lethal_radius_m || (w.phase == Phase::kTerminal && passing) ||
        w.up_m <= mission->target.alt_m - 1.0) {
      w.north_m = a[0] + f * (b[0] - a[0]);
      w.east_m = a[1] + f * (b[1] - a[1]);
      w.up_m = a[2] + f * (b[2] - a[2]);
      end_weapon(
          w,
          d <= s.lethal_radius_m ? DetonationResult::kDetonation : DetonationResult::kWaterImpact,
          nullptr, d, t_ns);
      return;
    }
  }
  if (w.kind == WeaponKind::kHarpoon && w.phase != Phase::kTransition &&
      fuse(w, prev_n, prev_e, prev_up, s.lethal_radius_m, t_ns)) {
    return;
  }
  if (w.run_m >= w.range_m) end_weapon(w, DetonationResult::kWaterImpact, nullptr, 0, t_ns);
}

void WeaponsComponent::step_weapon(Weapon& w, double dt_s, int64_t t_ns) noexcept {
  if (w.kind == WeaponKind::kTorpedo)
    step_torpedo(w, dt_s, t_ns);
  else
    step_missile(w, dt_s, t_ns);
  if (w.active && net_ != nullptr && t_ns >= w.next_es_ns) {
    const double iv = w.kind == WeaponKind::kTorpedo ? cfg_.torpedo.es_interval_s
                                                     : missile_spec(cfg_, w.kind).es_interval_s;
    w.next_es_ns = t_ns + to_ns(iv);
    const MunitionType& mt = w.kind == WeaponKind::kTorpedo ? cfg_.torpedo.munition
                                                            : missile_spec(cfg_, w.kind).munition;
    net_->weapon_state(mt, w.id, pose(w), false, t_ns);
  }
}

void WeaponsComponent::remote_detonations_in(int64_t t_ns, uint64_t tick) noexcept {
  (void)t_ns;
  (void)tick;
  if (net_ == nullptr) return;
  RemoteDetonation d;
  const NetEntity me = net_->own_id();
  for (size_t i = 0; i < net_->remote_detonation_count(); ++i) {
    if (!net_->remote_detonation(i, d)) continue;
    if (d.firing.site == me.site && d.firing.application == me.application) continue;  // our own
    ++remote_dets_;
    const double dn = d.north_m - own_.pos_ned_m[0], de = d.east_m - own_.pos_ned_m[1];
    const double dz = d.up_m + own_.pos_ned_m[2];
    const double r = std::sqrt(dn * dn + de * de + dz * dz);
    if (r <= cfg_.own_lethal_m) {
      ++own_hits_;
      // Within half the lethal range: destroyed; else moderate damage (DIS appearance damage).
      const uint8_t level = r <= 0.5 * cfg_.own_lethal_m ? 3 : 2;
      if (level > own_damage_) {
        own_damage_ = level;
        net_->own_damage(own_damage_);
      }
    }
  }
}

void WeaponsComponent::step(const TickContext& ctx) noexcept {
  const int64_t t_ns = ctx.sim_time_ns + ctx.dt_ns;
  if (have_prev_heading_) own_turn_rps_ = wrap_pi(own_.heading_rad - own_heading_prev_) / ctx.dt_s;
  own_heading_prev_ = own_.heading_rad;
  have_prev_heading_ = true;
  tube_timers(t_ns);
  tube_orders(ctx, t_ns);
  take_solutions(ctx, t_ns);
  fire_orders(ctx, t_ns);
  for (auto& w : pool_) {
    if (w.active) step_weapon(w, ctx.dt_s, t_ns);
  }
  remote_detonations_in(t_ns, ctx.tick);
  for (size_t i = 0; i < kFieldCount; ++i) last_ctl_[i] = controls_.value[i];
  fill_readout(t_ns);
}

void WeaponsComponent::fill_readout(int64_t t_ns) noexcept {
  WeaponsReadout& r = readout_;
  r.tube_count = static_cast<uint8_t>(cfg_.load.tubes);
  r.last_refusal = static_cast<uint8_t>(last_refusal_);
  r.solution_valid = solution_.valid ? 1 : 0;
  r.solution_source = static_cast<uint8_t>(solution_.source);
  r.fc_valid = fc_.valid ? 1 : 0;
  r.fc_in_range = fc_.in_range ? 1 : 0;
  r.damage = own_damage_;
  r.alarms =
      (own_hits_ > 0 ? kAlarmOwnShipHit : 0u) | (t_ns < wire_alarm_until_ns_ ? kAlarmWireCut : 0u);
  r.stowed = stowed_;
  r.launched = static_cast<uint32_t>(launched_);
  r.in_flight = static_cast<uint32_t>(in_flight_);
  r.detonations = static_cast<uint32_t>(dets_total_);
  r.hits = static_cast<uint32_t>(hits_);
  uint64_t total = 0;
  for (size_t i = 1; i < kRefusalCount; ++i) total += refused_[i];
  r.refusals = static_cast<uint32_t>(total);
  r.own_hits = static_cast<uint32_t>(own_hits_);
  for (size_t i = 0; i < kMaxTubes; ++i) {
    const Tube& t = tubes_[i];
    TubeReadout& o = r.tubes[i];
    o.state = static_cast<uint8_t>(t.state);
    o.weapon = static_cast<uint8_t>(t.weapon);
    o.remaining_s = t.until_ns > t_ns
                        ? static_cast<float>(static_cast<double>(t.until_ns - t_ns) * 1e-9)
                        : 0.0f;
  }
  r.solution_bearing_deg = solution_.bearing_rad * kRadToDeg;
  r.solution_range_m = solution_.range_m;
  r.solution_course_deg = solution_.course_rad * kRadToDeg;
  r.solution_speed_kn = solution_.speed_mps / kKnToMps;
  r.target_bearing_deg = fc_.bearing_rad * kRadToDeg;
  r.target_range_m = fc_.range_m;
  r.aob_deg = fc_.aob_rad * kRadToDeg;
  r.lead_deg = fc_.lead_rad * kRadToDeg;
  r.gyro_deg = fc_.gyro_rad * kRadToDeg;
  r.torpedo_course_deg = fc_.course_rad * kRadToDeg;
  r.run_time_s = fc_.run_time_s;
  size_t shown = 0;
  for (const Weapon& w : pool_) {
    if (!w.active || shown == kMaxShownFlights) continue;
    WeaponTrack& f = r.flights[shown++];
    f.site = w.id.site;
    f.application = w.id.application;
    f.entity = w.id.entity;
    f.kind = static_cast<uint8_t>(w.kind);
    f.tube = w.tube;
    f.north_m = w.north_m;
    f.east_m = w.east_m;
    f.up_m = w.up_m;
    f.heading_deg = w.heading_rad * kRadToDeg;
    f.speed_kn = w.speed_mps / kKnToMps;
  }
  for (size_t i = shown; i < kMaxShownFlights; ++i) r.flights[i] = WeaponTrack{};
  r.flights_shown = static_cast<uint8_t>(shown);
}

void WeaponsComponent::hash_state(StateHasher& h) const noexcept {
  for (size_t i = 0; i < kMaxTubes; ++i) {
    h.u64(static_cast<uint64_t>(tubes_[i].state));
    h.u64(static_cast<uint64_t>(tubes_[i].weapon));
    h.i64(tubes_[i].until_ns);
  }
  for (uint16_t s : stowed_) h.u64(s);
  for (const auto& w : pool_) w.hash(h);
  for (uint64_t r : refused_) h.u64(r);
  h.u64(static_cast<uint64_t>(last_refusal_));
  h.u64(in_flight_);
  h.u64(launched_);
  h.u64(hits_);
  h.u64(dets_total_);
  h.u64(next_entity_);
  h.u64(sensors_sent_seen_);
  solution_.hash(h);
  fc_.hash(h);
  h.u64(det_count_);
  h.u64(launch_count_);
  h.u64(own_hits_);
  h.u64(remote_dets_);
  h.u64(wires_cut_);
  h.u64(own_damage_);
  h.f64(own_turn_rps_);
  for (double v : last_ctl_) h.f64(v);
}

void WeaponsComponent::status(StatusFigures& out) const noexcept {
  if (launched_ > 0) out.add("wpn_fly", static_cast<double>(in_flight_), "%.0f");
}

}  // namespace keel::kernel::weapons
