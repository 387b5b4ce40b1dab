#include "panels_can/console_emulator.hpp"

#include <cmath>

#include "panels_can/codec.hpp"
#include "panels_can/console_frames.hpp"
#include "panels_can/keel_consoles.hpp"

namespace keel::panels_can {

using kernel::Field;

namespace {

const SignalDef* field_signal(const MessageDef& m, Field f) noexcept {
  for (const SignalDef& s : m.signals) {
    if (s.kind == SignalKind::kField && s.field == static_cast<int16_t>(f)) return &s;
  }
  return nullptr;
}

double sig(const hal::CanFrame& f, const MessageDef& m, size_t i) noexcept {
  return physical(m.signals[i], get_raw(f.payload(), m.signals[i]));
}

}  // namespace

double normalise_axis(int32_t value, int32_t min, int32_t max, double dead_zone) noexcept {
  if (max <= min) return 0.0;
  const double mid = 0.5 * (static_cast<double>(min) + static_cast<double>(max));
  const double half = 0.5 * (static_cast<double>(max) - static_cast<double>(min));
  double v = (static_cast<double>(value) - mid) / half;
  if (v > 1) v = 1;
  if (v < -1) v = -1;
  if (std::fabs(v) < dead_zone) v = 0;
  return v;
}

ConsoleEmulator::ConsoleEmulator(const ConsoleOptions& opt, kernel::crew::Signer* signer) noexcept
    : opt_(opt), signer_(signer) {
  for (const auto& fi : kernel::kFields) value_[static_cast<size_t>(fi.field)] = fi.initial;
  release_at_ms_.fill(-1);
  for (const MessageDef& m : dbc::kMessages) {
    if (!m.station_in_id || m.role > kRoleWeapons || ((unsigned{opt_.roles} >> m.role) & 1u) == 0) continue;
    const bool joystick_msg = m.id == dbc::kJoystickAxesId;
    if (m.role == kRoleHelm && joystick_msg != opt_.joystick) continue;
    if (out_count_ < out_.size()) out_[out_count_++] = Outgoing{&m, m.role, -1, false};
  }
  for (const auto& fi : kernel::kFields) master_.controls[static_cast<size_t>(fi.field)] = fi.initial;
}

bool ConsoleEmulator::holds(uint8_t role) const noexcept {
  return role < master_.holder.size() && master_.holder[role] == opt_.station;
}

double ConsoleEmulator::clamp_to_dbc(Field f, double v) const noexcept {
  const kernel::FieldInfo& fi = kernel::info(f);
  double lo = fi.min, hi = fi.max;
  for (size_t i = 0; i < out_count_; ++i) {
    if (const SignalDef* s = field_signal(*out_[i].m, f)) {
      lo = s->min;
      hi = s->max;
      break;
    }
  }
  if (!std::isfinite(v)) return value(f);
  if (f == Field::kOrderedCourseDeg || f == Field::kPeriscopeAzimuthDeg || f == Field::kTorpedoCourseDeg ||
      f == Field::kHarpoonBearingDeg) {
    v = std::fmod(v, 360.0);  // dials wrap
    if (v < 0) v += 360.0;
  }
  return v < lo ? lo : v > hi ? hi : v;
}

void ConsoleEmulator::set(Field f, double v) noexcept {
  v = clamp_to_dbc(f, v);
  if (value_[static_cast<size_t>(f)] == v) return;
  value_[static_cast<size_t>(f)] = v;
  for (size_t i = 0; i < out_count_; ++i) {
    if (field_signal(*out_[i].m, f) != nullptr) out_[i].dirty = true;
  }
}

void ConsoleEmulator::press(Field f, int64_t now_ms) noexcept {
  set(f, 1);
  release_at_ms_[static_cast<size_t>(f)] = now_ms + opt_.press_ms;
}

void ConsoleEmulator::axes(double x, double y, double throttle) noexcept {
  set(Field::kRudderDeg, x * 30.0);
  set(Field::kSternPlanesDeg, y * 25.0);
  set(Field::kRpm, throttle * 200.0);
}

void ConsoleEmulator::queue_request(uint8_t role, uint8_t request) noexcept {
  if (request_count_ < requests_.size()) requests_[request_count_++] = {role, request};
}

bool ConsoleEmulator::build(const MessageDef& m, std::span<const std::pair<size_t, double>> values,
                            hal::CanFrame& out) noexcept {
  ConsoleFrameBuilder b(m, opt_.station);
  for (auto [i, v] : values) (void)b.set(i, v);
  if (signer_ != nullptr && m.auth == AuthKind::kClassic) {
    if (!sign_classic(b, *signer_, signer_->next_counter())) {
      ++sign_failures_;
      return false;
    }
  }
  out = b.frame();
  return true;
}

bool ConsoleEmulator::build_from_values(const MessageDef& m, hal::CanFrame& out) noexcept {
  std::array<std::pair<size_t, double>, 16> v{};
  size_t n = 0;
  for (size_t i = 0; i < m.signals.size() && n < v.size(); ++i) {
    if (m.signals[i].kind == SignalKind::kField) v[n++] = {i, value_[static_cast<size_t>(m.signals[i].field)]};
  }
  return build(m, {v.data(), n}, out);
}

size_t ConsoleEmulator::poll(int64_t now_ms, std::span<hal::CanFrame> out) noexcept {
  size_t n = 0;
  // Momentary controls that are due to spring back.
  for (size_t i = 0; i < kernel::kFieldCount; ++i) {
    if (release_at_ms_[i] >= 0 && now_ms >= release_at_ms_[i]) {
      release_at_ms_[i] = -1;
      set(static_cast<Field>(i), 0);
    }
  }
  if (last_heartbeat_ms_ < 0 || now_ms - last_heartbeat_ms_ >= static_cast<int64_t>(opt_.heartbeat_ms)) {
    uint8_t held = 0;
    for (uint8_t r = 0; r < 3; ++r) held = static_cast<uint8_t>(held | (holds(r) ? 1u << r : 0u));
    const std::array<std::pair<size_t, double>, 2> v{{{dbc::Heartbeat::console_kind, opt_.console_kind},
                                                      {dbc::Heartbeat::roles_held, held}}};
    if (n < out.size() && build(dbc::kMessages[dbc::kHeartbeat], v, out[n])) ++n;
    last_heartbeat_ms_ = now_ms;
  }
  for (size_t i = 0; i < request_count_ && n < out.size(); ++i) {
    const std::array<std::pair<size_t, double>, 2> v{{{dbc::RoleRequest::role, requests_[i].first},
                                                      {dbc::RoleRequest::request, requests_[i].second}}};
    if (build(dbc::kMessages[dbc::kRoleRequest], v, out[n])) ++n;
  }
  request_count_ = 0;
  for (size_t i = 0; i < out_count_ && n < out.size(); ++i) {
    Outgoing& o = out_[i];
    if (!holds(o.role)) {
      o.dirty = false;
      continue;
    }
    const bool due = o.last_ms < 0 || (o.m->cycle_ms > 0 && now_ms - o.last_ms >= static_cast<int64_t>(o.m->cycle_ms));
    if (!due && !o.dirty) continue;
    if (build_from_values(*o.m, out[n])) ++n;
    o.last_ms = now_ms;
    o.dirty = false;
  }
  sent_ += n;
  return n;
}

void ConsoleEmulator::on_frame(const hal::CanFrame& f, int64_t now_ms) noexcept {
  if (f.error() || f.id < kMasterIdFirst || f.id > kMasterIdLast) return;
  const MessageDef* m = find_message(dbc::kCatalogue, f.id, f.extended());
  if (m == nullptr || f.len != m->dlc) return;
  const auto idx = static_cast<size_t>(m - dbc::kMessages.data());
  MasterView& v = master_;
  auto& c = v.controls;
  auto setc = [&](Field fld, size_t s) { c[static_cast<size_t>(fld)] = sig(f, *m, s); };
  auto u8 = [&](size_t s) { return static_cast<uint8_t>(get_raw(f.payload(), m->signals[s])); };
  switch (idx) {
    case dbc::kMsHelm: {
      namespace s = dbc::MsHelm;
      setc(Field::kRudderDeg, s::rudder_deg);
      setc(Field::kSternPlanesDeg, s::stern_planes_deg);
      setc(Field::kFairwaterPlanesDeg, s::fairwater_planes_deg);
      setc(Field::kEot, s::eot);
      setc(Field::kRpm, s::rpm);
      v.holder[kRoleHelm] = u8(s::helm_holder);
      break;
    }
    case dbc::kMsHelmActual: {
      namespace s = dbc::MsHelmActual;
      v.actual_rudder_deg = sig(f, *m, s::actual_rudder_deg);
      v.actual_stern_planes_deg = sig(f, *m, s::actual_stern_planes_deg);
      v.actual_fairwater_planes_deg = sig(f, *m, s::actual_fairwater_planes_deg);
      v.actual_rpm = sig(f, *m, s::actual_rpm);
      v.pitch_deg = sig(f, *m, s::pitch_deg);
      break;
    }
    case dbc::kMsNav: {
      namespace s = dbc::MsNav;
      v.course_deg = sig(f, *m, s::course_deg);
      v.depth_m = sig(f, *m, s::depth_m);
      v.speed_kn = sig(f, *m, s::speed_kn);
      v.ordered_course_deg = sig(f, *m, s::ordered_course_deg);
      break;
    }
    case dbc::kMsOod: {
      namespace s = dbc::MsOod;
      setc(Field::kOrderedCourseDeg, s::ordered_course_deg);
      setc(Field::kOrderedDepthM, s::ordered_depth_m);
      setc(Field::kOrderedSpeedKn, s::ordered_speed_kn);
      setc(Field::kMbtVentFwd, s::mbt_vent_fwd);
      setc(Field::kMbtVentAft, s::mbt_vent_aft);
      setc(Field::kBlow, s::blow);
      setc(Field::kAutohelm, s::autohelm);
      v.holder[kRoleOod] = u8(s::ood_holder);
      break;
    }
    case dbc::kMsPeriscope: {
      namespace s = dbc::MsPeriscope;
      setc(Field::kPeriscope, s::periscope);
      setc(Field::kPeriscopeMark, s::periscope_mark);
      setc(Field::kPeriscopeAzimuthDeg, s::periscope_azimuth_deg);
      setc(Field::kPeriscopeElevationDeg, s::periscope_elevation_deg);
      v.true_bearing_deg = sig(f, *m, s::true_bearing_deg);
      v.mark_range_valid = u8(s::mark_range_valid) != 0;
      v.mark_range_m = sig(f, *m, s::mark_range_m);
      setc(Field::kPeriscopeZoom, s::periscope_zoom);
      setc(Field::kStadimeterHeightM, s::stadimeter_height_m);
      v.mast = u8(s::mast);
      break;
    }
    case dbc::kMsMark: {
      namespace s = dbc::MsMark;
      v.mark_bearing_deg = sig(f, *m, s::mark_bearing_deg);
      v.mark_bearing_sigma_deg = sig(f, *m, s::mark_bearing_sigma_deg);
      v.mark_range_sigma_m = sig(f, *m, s::mark_range_sigma_m);
      v.mark_tracker = u8(s::mark_tracker);
      v.mark_source = u8(s::mark_source);
      v.alarm_mast_too_fast = u8(s::alarm_mast_too_fast) != 0;
      v.alarm_head_under = u8(s::alarm_head_under) != 0;
      v.last_refusal = u8(s::last_refusal);
      v.in_view = u8(s::in_view);
      v.marks = static_cast<uint32_t>(get_raw(f.payload(), m->signals[s::marks]));
      break;
    }
    case dbc::kMsTracker: {
      namespace s = dbc::MsTracker;
      const uint8_t n = u8(s::tracker);
      if (n >= 1 && n <= v.trackers.size()) {
        auto& t = v.trackers[n - 1];
        t.seen = true;
        t.held = u8(s::held) != 0;
        t.from_periscope = u8(s::from_periscope) != 0;
        t.from_sonar = u8(s::from_sonar) != 0;
        t.bearing_deg = sig(f, *m, s::bearing_deg);
        t.signal_excess_db = sig(f, *m, s::signal_excess_db);
        t.observations = static_cast<uint32_t>(get_raw(f.payload(), m->signals[s::observations]));
        t.age_s = sig(f, *m, s::age_s);
      }
      break;
    }
    case dbc::kMsSolution: {
      namespace s = dbc::MsSolution;
      v.solution_tracker = u8(s::solution_tracker);
      v.solution_valid = u8(s::solution_valid) != 0;
      v.solution_converged = u8(s::solution_converged) != 0;
      v.solution_range_m = sig(f, *m, s::solution_range_m);
      v.solution_range_sigma_m = sig(f, *m, s::solution_range_sigma_m);
      v.solution_course_deg = sig(f, *m, s::solution_course_deg);
      v.solution_speed_kn = sig(f, *m, s::solution_speed_kn);
      v.solution_course_sigma_deg = sig(f, *m, s::solution_course_sigma_deg);
      break;
    }
    case dbc::kMsWeapons: {
      namespace s = dbc::MsWeapons;
      setc(Field::kTube, s::tube);
      setc(Field::kTorpedoFire, s::torpedo_fire);
      setc(Field::kTorpedoCourseDeg, s::torpedo_course_deg);
      setc(Field::kTorpedoDepthM, s::torpedo_depth_m);
      setc(Field::kTorpedoSpeedKn, s::torpedo_speed_kn);
      setc(Field::kTomahawkMission, s::tomahawk_mission);
      setc(Field::kTomahawkLaunch, s::tomahawk_launch);
      setc(Field::kHarpoonLaunch, s::harpoon_launch);
      setc(Field::kHarpoonBearingDeg, s::harpoon_bearing_deg);
      v.holder[kRoleWeapons] = u8(s::weapons_holder);
      break;
    }
    case dbc::kMsTubes: {
      namespace s = dbc::MsTubes;
      const size_t states[4] = {s::tube1_state, s::tube2_state, s::tube3_state, s::tube4_state};
      const size_t weapons[4] = {s::tube1_weapon, s::tube2_weapon, s::tube3_weapon, s::tube4_weapon};
      for (size_t i = 0; i < 4; ++i) {
        v.tube_state[i] = u8(states[i]);
        v.tube_weapon[i] = u8(weapons[i]);
      }
      v.stowed_torpedo = u8(s::stowed_torpedo);
      v.stowed_harpoon = u8(s::stowed_harpoon);
      v.stowed_tomahawk = u8(s::stowed_tomahawk);
      v.weapons_refusal = u8(s::last_refusal);
      v.in_flight = u8(s::in_flight);
      v.alarm_own_ship_hit = u8(s::alarm_own_ship_hit) != 0;
      v.alarm_wire_cut = u8(s::alarm_wire_cut) != 0;
      v.own_damage = u8(s::damage);
      setc(Field::kLoadWeapon, s::load_weapon);
      setc(Field::kTorpedoAim, s::torpedo_aim);
      setc(Field::kTubeLoad, s::tube_load);
      setc(Field::kTubeFlood, s::tube_flood);
      setc(Field::kTubeDoorOpen, s::tube_door_open);
      setc(Field::kTubeDoorShut, s::tube_door_shut);
      setc(Field::kTdcEnter, s::tdc_enter);
      break;
    }
    case dbc::kMsTdc: {
      namespace s = dbc::MsTdc;
      setc(Field::kTdcBearingDeg, s::tdc_bearing_deg);
      setc(Field::kTdcRangeM, s::tdc_range_m);
      setc(Field::kTdcCourseDeg, s::tdc_course_deg);
      setc(Field::kTdcSpeedKn, s::tdc_speed_kn);
      v.solution_entered = u8(s::solution_entered) != 0;
      v.solution_source = u8(s::solution_source);
      break;
    }
    case dbc::kMsFireControl: {
      namespace s = dbc::MsFireControl;
      v.fc_valid = u8(s::fc_valid) != 0;
      v.fc_in_range = u8(s::fc_in_range) != 0;
      v.gyro_deg = sig(f, *m, s::gyro_deg);
      v.lead_deg = sig(f, *m, s::lead_deg);
      v.run_time_s = sig(f, *m, s::run_time_s);
      v.fc_range_m = sig(f, *m, s::target_range_m);
      v.aob_deg = sig(f, *m, s::aob_deg);
      break;
    }
    case dbc::kMsCrew: {
      namespace s = dbc::MsCrew;
      v.holder[kRoleHelm] = u8(s::helm_holder);
      v.holder[kRoleOod] = u8(s::ood_holder);
      v.holder[kRoleWeapons] = u8(s::weapons_holder);
      v.alarm_console_lost = u8(s::alarm_console_lost) != 0;
      v.alarm_inputs_refused = u8(s::alarm_inputs_refused) != 0;
      v.alarm_autohelm = u8(s::alarm_autohelm) != 0;
      v.alarm_bench_mode = u8(s::alarm_bench_mode) != 0;
      v.alarm_no_keys = u8(s::alarm_no_keys) != 0;
      v.alarm_log_write_failed = u8(s::alarm_log_write_failed) != 0;
      v.alarm_dis_send_failed = u8(s::alarm_dis_send_failed) != 0;
      v.alarm_deadline_missed = u8(s::alarm_deadline_missed) != 0;
      v.bus_state = u8(s::bus_state);
      v.remote_bus_state = u8(s::remote_bus_state);
      v.remote_bus_reason = u8(s::remote_bus_reason);
      v.lost_station = u8(s::lost_station);
      v.refused_total = static_cast<uint32_t>(get_raw(f.payload(), m->signals[s::refused_total]));
      break;
    }
    case dbc::kMsStation: {
      namespace s = dbc::MsStation;
      const uint8_t id = u8(s::station);
      if (id < v.stations.size()) {
        auto& st = v.stations[id];
        st.seen = true;
        st.roles = u8(s::roles_held);
        st.alive = u8(s::alive) != 0;
        st.lost = u8(s::lost) != 0;
        st.last_claim_granted = u8(s::last_claim_granted) != 0;
        st.last_claim_role = u8(s::last_claim_role);
        st.last_claim_holder = u8(s::last_claim_holder);
      }
      break;
    }
    default:
      return;
  }
  v.have = static_cast<uint16_t>(v.have | (1u << (idx - dbc::kMsHelm)));
  ++v.frames;
  v.last_rx_ms = now_ms;
  // Roles this station does not hold: its settings follow the master state.
  for (const auto& fi : kernel::kFields) {
    bool owned_here = false;
    for (size_t i = 0; i < out_count_; ++i) {
      if (field_signal(*out_[i].m, fi.field) != nullptr && holds(out_[i].role)) owned_here = true;
    }
    const auto k = static_cast<size_t>(fi.field);
    if (!owned_here && release_at_ms_[k] < 0 && fi.kind != kernel::FieldKind::kEvent) value_[k] = c[k];
  }
}

}  // namespace keel::panels_can
