#include "panels_can/consoles.hpp"

#include <algorithm>
#include <cmath>

#include "panels_can/codec.hpp"
#include "panels_can/console_frames.hpp"
#include "panels_can/keel_consoles.hpp"

namespace keel::panels_can {

namespace crew = kernel::crew;
using kernel::Field;

namespace {

constexpr double kRadToDeg = 57.29577951308232;

// Saturates a display value into a signal's range and writes it (master-state frames).
void put(ConsoleFrameBuilder& b, size_t sig, double v) noexcept {
  const SignalDef& s = b.message().signals[sig];
  if (!std::isfinite(v)) v = 0.0;
  if (v < s.min) v = s.min;
  if (v > s.max) v = s.max;
  (void)b.set(sig, v);
}

double wrap360(double deg) noexcept {
  double w = std::fmod(deg, 360.0);
  if (w < 0) w += 360.0;
  if (w >= 360.0) w -= 360.0;
  return w;
}

RemoteBusReason reason_of(const hal::CanFrame& f) noexcept {
  if ((f.id & hal::kCanErrBusOff) != 0) return RemoteBusReason::kBusOff;
  if ((f.id & hal::kCanErrRestarted) != 0) return RemoteBusReason::kRestarted;
  if ((f.id & hal::kCanErrController) != 0) return RemoteBusReason::kController;
  if ((f.id & hal::kCanErrNoAck) != 0) return RemoteBusReason::kNoAck;
  if ((f.id & (hal::kCanErrBusError | hal::kCanErrProtocol)) != 0) return RemoteBusReason::kBusError;
  return RemoteBusReason::kOther;
}

}  // namespace

const char* remote_bus_reason_name(RemoteBusReason r) noexcept {
  switch (r) {
    case RemoteBusReason::kNone: return "none";
    case RemoteBusReason::kBusOff: return "bus_off";
    case RemoteBusReason::kController: return "controller";
    case RemoteBusReason::kRestarted: return "restarted";
    case RemoteBusReason::kNoAck: return "no_ack";
    case RemoteBusReason::kBusError: return "bus_error";
    case RemoteBusReason::kOther: return "other";
  }
  return "?";
}

CanConsoles::CanConsoles(const ConsolesConfig& cfg, crew::Arbiter& arbiter, kernel::Rejections& rejections)
    : cfg_(cfg), arbiter_(arbiter), rej_(rejections) {
  r_unknown_id_ = rej_.reason("can.unknown_id");
  r_bad_length_ = rej_.reason("can.bad_length");
  r_bad_station_ = rej_.reason("can.bad_station");
  r_out_of_range_ = rej_.reason("can.out_of_range");
  r_malformed_ = rej_.reason("can.malformed");
}

void CanConsoles::refuse(kernel::ReasonId r, uint32_t id, const kernel::TickContext& ctx,
                         std::string_view detail) noexcept {
  rej_.count(r, ctx.tick, id, detail);
  if (id >= kConsoleIdFirst && id <= kConsoleIdLast) ++stations_[id & kStationMask].refused;
}

void CanConsoles::on_error_frame(const hal::CanFrame& f, int64_t now_ns) noexcept {
  if (f.bridged()) {  // a remote bridge's report of its bus: advisory only
    ++remote_error_frames_;
    remote_reason_ = reason_of(f);
    const hal::BusState s = hal::next_bus_state(remote_bus_state_, f);
    if (s == hal::BusState::kBusOff) {
      last_remote_bus_off_ns_ = now_ns;
      if (remote_bus_state_ != hal::BusState::kBusOff) ++remote_bus_off_reports_;
    }
    remote_bus_state_ = s;
    return;
  }
  ++error_frames_;
  if ((f.id & hal::kCanErrBusOff) != 0) {
    last_bus_off_ns_ = now_ns;
    if (bus_state_ != hal::BusState::kBusOff) ++bus_off_events_;
    bus_state_ = hal::BusState::kBusOff;
  } else if ((f.id & hal::kCanErrRestarted) != 0) {
    bus_state_ = hal::BusState::kActive;
  } else if ((f.id & hal::kCanErrController) != 0) {
    const uint8_t c = f.data[1];
    if ((c & (hal::kCanCtrlRxPassive | hal::kCanCtrlTxPassive)) != 0) {
      bus_state_ = hal::BusState::kPassive;
    } else if ((c & (hal::kCanCtrlRxWarning | hal::kCanCtrlTxWarning)) != 0) {
      bus_state_ = hal::BusState::kWarning;
    } else if ((c & hal::kCanCtrlActive) != 0) {
      bus_state_ = hal::BusState::kActive;
    }
  }
}

void CanConsoles::on_input(const kernel::InputView& in, const kernel::TickContext& ctx) noexcept {
  if (in.header.kind != kernel::InputKind::kCanFrame) return;
  ++frames_in_;
  hal::CanFrame f;
  if (hal::from_wire(in.bytes, f) != hal::WireError::kOk) {
    refuse(r_malformed_, in.header.channel, ctx, "kCanFrame input is not a valid frame");
    return;
  }
  if (f.error()) {
    on_error_frame(f, ctx.sim_time_ns);
    return;
  }
  // A frame got through: a bus Keel saw go off is evidently back.
  if (bus_state_ == hal::BusState::kBusOff) bus_state_ = hal::BusState::kActive;
  if (remote_bus_state_ == hal::BusState::kBusOff) remote_bus_state_ = hal::BusState::kActive;
  if (f.id < kConsoleIdFirst || f.id > kConsoleIdLast) return;  // not console traffic
  if (f.extended() || f.remote()) {
    refuse(r_unknown_id_, f.id, ctx, f.remote() ? "remote frame in the console range" : "29-bit id in the console range");
    return;
  }
  const MessageDef* m = find_message(dbc::kCatalogue, f.id, false);
  if (m == nullptr || !m->station_in_id) {
    refuse(r_unknown_id_, f.id, ctx, "id in the console range not in keel_consoles.dbc");
    return;
  }
  if (f.len != m->dlc || f.fd() != m->fd) {
    refuse(r_bad_length_, f.id, ctx, f.fd() != m->fd ? "CAN FD/classic format differs from the DBC" : "length differs from the DBC");
    return;
  }
  const auto station = static_cast<crew::StationId>(f.id & kStationMask);
  if (station == crew::kScenarioStation) {
    refuse(r_bad_station_, f.id, ctx, "station 0 cannot send on CAN");
    return;
  }
  const std::span<const uint8_t> data = f.payload();

  // Authentication (SecOC classic): freshness and MAC from their DBC signals.
  crew::AuthResult auth = crew::AuthResult::kBadLayout;
  uint64_t counter = 0;
  if (m->auth == AuthKind::kClassic && m->freshness_index >= 0 && m->mac_index >= 0) {
    const SignalDef& fs = m->signals[static_cast<size_t>(m->freshness_index)];
    const SignalDef& ms = m->signals[static_cast<size_t>(m->mac_index)];
    crew::ClassicLayout layout;
    layout.fresh_bits = fs.length;
    layout.mac_bits = ms.length;
    // Narrow freshness: the configured window. Wide freshness (the heartbeat's 32 bits):
    // half its range, so any console counter that ran ahead is resynchronised (a forward
    // jump still needs a valid MAC; nothing at or below the last counter is accepted).
    layout.window = fs.length >= 16 ? (uint32_t{1} << (fs.length - 1)) - 1 : cfg_.freshness_window;
    const crew::ClassicVerdict v = arbiter_.authenticator().verify_classic(
        station, m->role, f.id, get_raw(data, fs), layout, data.first(m->auth_payload_bytes),
        data.subspan(ms.start_bit / 8, ms.length / 8));
    auth = v.result;
    counter = v.counter;
  }
  if (auth != crew::AuthResult::kOk) {
    ++stations_[station].refused;
    crew::CrewMessage none;
    none.station = station;
    arbiter_.submit(none, auth, f.id, ctx, m->name);
    return;
  }

  // Range: every signal the frame carries must lie in its DBC range; else nothing applies.
  for (const SignalDef& s : m->signals) {
    if (s.kind == SignalKind::kFreshness || s.kind == SignalKind::kMac) continue;
    if (!raw_in_range(s, get_raw(data, s))) {
      refuse(r_out_of_range_, f.id, ctx, s.name);
      return;
    }
  }

  crew::CrewMessage msg;
  msg.station = station;
  msg.counter = counter;
  msg.role = m->role;
  if (m->role != crew::kNoRole) {
    msg.type = crew::MessageType::kControl;
    for (const SignalDef& s : m->signals) {
      if (s.kind != SignalKind::kField || msg.count >= crew::CrewMessage::kMaxFields) continue;
      msg.fields[msg.count++] = {static_cast<Field>(s.field), physical(s, get_raw(data, s))};
    }
    ++frames_accepted_;
    ++stations_[station].frames;
    stage(msg, static_cast<size_t>(m - dbc::kMessages.data()), f.id, m->name, ctx);
    return;
  } else if (m->id == dbc::kRoleRequestId) {
    const auto role = static_cast<uint8_t>(get_raw(data, m->signals[dbc::RoleRequest::role]));
    const auto req = get_raw(data, m->signals[dbc::RoleRequest::request]);
    const auto r = crew::role_from_wire(role);
    if (!r) {
      refuse(r_out_of_range_, f.id, ctx, "role");
      return;
    }
    msg.role = crew::kNoRole;
    msg.roles.add(*r);
    msg.type = req == 0 ? crew::MessageType::kRelease : req == 1 ? crew::MessageType::kClaim : crew::MessageType::kAssign;
    msg.target = static_cast<crew::StationId>(get_raw(data, m->signals[dbc::RoleRequest::target_station]));
  } else if (m->id == dbc::kHeartbeatId) {
    msg.type = crew::MessageType::kHeartbeat;
    ConsoleStationStats& st = stations_[station];
    ++st.heartbeats;
    st.last_heartbeat_ns = ctx.sim_time_ns;
    st.console_kind = static_cast<uint8_t>(get_raw(data, m->signals[dbc::Heartbeat::console_kind]));
  } else {
    refuse(r_unknown_id_, f.id, ctx, "console message Keel does not apply");
    return;
  }
  ++frames_accepted_;
  ++stations_[station].frames;
  arbiter_.submit(msg, crew::AuthResult::kOk, f.id, ctx, m->name);
}

void CanConsoles::stage(const crew::CrewMessage& msg, size_t message_index, uint32_t can_id,
                        std::string_view name, const kernel::TickContext& ctx) noexcept {
  const size_t slot = static_cast<size_t>(msg.station & kStationMask) * kStagedMessages + message_index % kStagedMessages;
  Staged& st = staged_[slot];
  if (st.used) {
    // Same message from the same station earlier this tick. Replace it, unless a
    // momentary control differs (the arbiter acts on its edges): then hand it over first.
    bool event_differs = false;
    for (uint8_t i = 0; i < msg.count && i < st.msg.count; ++i) {
      if (kernel::info(msg.fields[i].field).kind == kernel::FieldKind::kEvent &&
          msg.fields[i].value != st.msg.fields[i].value) {
        event_differs = true;
      }
    }
    if (event_differs) {
      arbiter_.submit(st.msg, crew::AuthResult::kOk, st.can_id, ctx, st.name);
    } else {
      ++frames_coalesced_;
    }
    st.msg = msg;
    st.can_id = can_id;
    st.name = name;
    return;
  }
  st.used = true;
  st.msg = msg;
  st.can_id = can_id;
  st.name = name;
  staged_order_[staged_count_++] = static_cast<uint16_t>(slot);
}

void CanConsoles::arbitrate(const kernel::TickContext& ctx) noexcept {
  for (size_t i = 0; i < staged_count_; ++i) {
    Staged& st = staged_[staged_order_[i]];
    arbiter_.submit(st.msg, crew::AuthResult::kOk, st.can_id, ctx, st.name);
    st.used = false;
  }
  staged_count_ = 0;
}

size_t CanMasterOut::encode_master(const crew::MasterState& ms, std::span<hal::CanFrame> out) const noexcept {
  const hal::BusState bus = in_.shown_bus_state(ms.t_sample_ns);
  size_t n = 0;
  auto emit_frame = [&](const ConsoleFrameBuilder& b) {
    if (n < out.size()) out[n++] = b.frame();
  };
  const auto& c = ms.controls;
  auto ctl = [&](Field f) { return c[static_cast<size_t>(f)]; };
  auto holder = [&](crew::Role r) { return static_cast<double>(ms.holder[static_cast<size_t>(r)]); };
  const bool autohelm = (ms.alarms & crew::kAlarmAutohelmEngaged) != 0;
  {
    ConsoleFrameBuilder b(dbc::kMessages[dbc::kMsHelm], 0);
    namespace s = dbc::MsHelm;
    put(b, s::rudder_deg, ctl(Field::kRudderDeg));
    put(b, s::stern_planes_deg, ctl(Field::kSternPlanesDeg));
    put(b, s::fairwater_planes_deg, ctl(Field::kFairwaterPlanesDeg));
    put(b, s::eot, ctl(Field::kEot));
    put(b, s::rpm, ctl(Field::kRpm));
    put(b, s::autohelm, autohelm ? 1 : 0);
    put(b, s::helm_holder, holder(crew::Role::kHelmsman));
    emit_frame(b);
  }
  {
    ConsoleFrameBuilder b(dbc::kMessages[dbc::kMsHelmActual], 0);
    namespace s = dbc::MsHelmActual;
    put(b, s::actual_rudder_deg, own_.rudder_rad * kRadToDeg);
    put(b, s::actual_stern_planes_deg, own_.stern_planes_rad * kRadToDeg);
    put(b, s::actual_fairwater_planes_deg, own_.fairwater_planes_rad * kRadToDeg);
    put(b, s::actual_rpm, own_.rpm);
    put(b, s::pitch_deg, own_.pitch_rad * kRadToDeg);
    emit_frame(b);
  }
  {
    ConsoleFrameBuilder b(dbc::kMessages[dbc::kMsNav], 0);
    namespace s = dbc::MsNav;
    put(b, s::course_deg, wrap360(ms.course_deg));
    put(b, s::depth_m, ms.depth_m);
    put(b, s::speed_kn, ms.speed_kn);
    put(b, s::ordered_course_deg, ms.ordered_course_deg);
    emit_frame(b);
  }
  {
    ConsoleFrameBuilder b(dbc::kMessages[dbc::kMsOod], 0);
    namespace s = dbc::MsOod;
    put(b, s::ordered_course_deg, ctl(Field::kOrderedCourseDeg));
    put(b, s::ordered_depth_m, ctl(Field::kOrderedDepthM));
    put(b, s::ordered_speed_kn, ctl(Field::kOrderedSpeedKn));
    put(b, s::mbt_vent_fwd, ctl(Field::kMbtVentFwd));
    put(b, s::mbt_vent_aft, ctl(Field::kMbtVentAft));
    put(b, s::blow, ctl(Field::kBlow));
    put(b, s::autohelm, ctl(Field::kAutohelm));
    put(b, s::ood_holder, holder(crew::Role::kOod));
    emit_frame(b);
  }
  {
    ConsoleFrameBuilder b(dbc::kMessages[dbc::kMsPeriscope], 0);
    namespace s = dbc::MsPeriscope;
    put(b, s::periscope, ctl(Field::kPeriscope));
    put(b, s::periscope_mark, ctl(Field::kPeriscopeMark));
    put(b, s::periscope_azimuth_deg, ctl(Field::kPeriscopeAzimuthDeg));
    put(b, s::periscope_elevation_deg, ctl(Field::kPeriscopeElevationDeg));
    put(b, s::true_bearing_deg, wrap360(own_.heading_rad * kRadToDeg + ctl(Field::kPeriscopeAzimuthDeg)));
    const auto& mk = ms.sensors.last_mark;
    const bool range_ok = mk.valid != 0 && mk.range_valid != 0;
    put(b, s::mark_range_valid, range_ok ? 1 : 0);
    put(b, s::mark_range_m, range_ok ? std::clamp(mk.range_m, 0.0, 65535.0) : 0.0);
    put(b, s::periscope_zoom, ctl(Field::kPeriscopeZoom));
    put(b, s::mast, ms.sensors.mast);
    put(b, s::stadimeter_height_m, ctl(Field::kStadimeterHeightM));
    emit_frame(b);
  }
  {
    ConsoleFrameBuilder b(dbc::kMessages[dbc::kMsMark], 0);
    namespace s = dbc::MsMark;
    const auto& se = ms.sensors;
    const auto& mk = se.last_mark;
    put(b, s::mark_bearing_deg, mk.valid != 0 ? wrap360(mk.bearing_deg) : 0.0);
    put(b, s::mark_bearing_sigma_deg, std::clamp(mk.bearing_sigma_deg, 0.0, 2.55));
    put(b, s::mark_range_sigma_m, std::clamp(mk.range_sigma_m, 0.0, 4095.0));
    put(b, s::mark_tracker, mk.tracker);
    put(b, s::mark_source, mk.source);
    put(b, s::alarm_mast_too_fast, (se.alarms & 1u) != 0 ? 1 : 0);
    put(b, s::alarm_head_under, (se.alarms & 2u) != 0 ? 1 : 0);
    put(b, s::last_refusal, se.last_refusal);
    put(b, s::in_view, std::min<uint32_t>(se.in_view, 15));
    put(b, s::marks, std::min<uint32_t>(se.marks, 65535));
    emit_frame(b);
  }
  {
    ConsoleFrameBuilder b(dbc::kMessages[dbc::kMsSolution], 0);
    namespace s = dbc::MsSolution;
    const auto& so = ms.sensors.solution;
    const bool ok = so.valid != 0;
    put(b, s::solution_tracker, so.tracker);
    put(b, s::solution_valid, ok ? 1 : 0);
    put(b, s::solution_converged, so.converged);
    put(b, s::solution_range_m, ok ? std::clamp(so.range_m, 0.0, 131070.0) : 0.0);
    put(b, s::solution_range_sigma_m, ok ? std::clamp(so.range_sigma_m, 0.0, 20475.0) : 0.0);
    put(b, s::solution_course_deg, ok ? wrap360(so.course_deg) : 0.0);
    put(b, s::solution_speed_kn, ok ? std::clamp(so.speed_kn, 0.0, 51.1) : 0.0);
    put(b, s::solution_course_sigma_deg, ok ? std::clamp(so.course_sigma_deg, 0.0, 127.0) : 0.0);
    emit_frame(b);
  }
  for (const auto& tr : ms.sensors.trackers) {
    if (tr.number == 0) continue;
    ConsoleFrameBuilder b(dbc::kMessages[dbc::kMsTracker], 0);
    namespace s = dbc::MsTracker;
    put(b, s::tracker, tr.number);
    put(b, s::held, tr.held);
    put(b, s::from_periscope, (tr.sources & 2u) != 0 ? 1 : 0);
    put(b, s::from_sonar, (tr.sources & 4u) != 0 ? 1 : 0);
    put(b, s::bearing_deg, wrap360(tr.bearing_deg));
    put(b, s::signal_excess_db, std::clamp(tr.signal_excess_db, -51.2, 51.1));
    put(b, s::observations, static_cast<double>(std::min<uint32_t>(tr.observations, 65535)));
    put(b, s::age_s, std::clamp(static_cast<double>(ms.t_sample_ns - tr.last_t_ns) * 1e-9, 0.0, 6553.5));
    emit_frame(b);
  }
  {
    ConsoleFrameBuilder b(dbc::kMessages[dbc::kMsWeapons], 0);
    namespace s = dbc::MsWeapons;
    put(b, s::tube, ctl(Field::kTube));
    put(b, s::torpedo_fire, ctl(Field::kTorpedoFire));
    put(b, s::torpedo_course_deg, ctl(Field::kTorpedoCourseDeg));
    put(b, s::torpedo_depth_m, ctl(Field::kTorpedoDepthM));
    put(b, s::torpedo_speed_kn, ctl(Field::kTorpedoSpeedKn));
    put(b, s::tomahawk_mission, ctl(Field::kTomahawkMission));
    put(b, s::tomahawk_launch, ctl(Field::kTomahawkLaunch));
    put(b, s::harpoon_launch, ctl(Field::kHarpoonLaunch));
    put(b, s::harpoon_bearing_deg, ctl(Field::kHarpoonBearingDeg));
    put(b, s::weapons_holder, holder(crew::Role::kWeapons));
    emit_frame(b);
  }
  {
    const auto& w = ms.weapons;
    ConsoleFrameBuilder b(dbc::kMessages[dbc::kMsTubes], 0);
    namespace s = dbc::MsTubes;
    const size_t states[4] = {s::tube1_state, s::tube2_state, s::tube3_state, s::tube4_state};
    const size_t weapons[4] = {s::tube1_weapon, s::tube2_weapon, s::tube3_weapon, s::tube4_weapon};
    for (size_t i = 0; i < 4; ++i) {
      put(b, states[i], w.tubes[i].state);
      put(b, weapons[i], w.tubes[i].weapon);
    }
    put(b, s::stowed_torpedo, w.stowed[1]);
    put(b, s::stowed_harpoon, w.stowed[2]);
    put(b, s::stowed_tomahawk, w.stowed[3]);
    put(b, s::last_refusal, w.last_refusal);
    put(b, s::in_flight, static_cast<double>(w.in_flight));
    put(b, s::alarm_own_ship_hit, (w.alarms & kernel::weapons::kAlarmOwnShipHit) ? 1 : 0);
    put(b, s::alarm_wire_cut, (w.alarms & kernel::weapons::kAlarmWireCut) ? 1 : 0);
    put(b, s::damage, w.damage);
    put(b, s::load_weapon, ctl(Field::kLoadWeapon));
    put(b, s::torpedo_aim, ctl(Field::kTorpedoAim));
    put(b, s::tube_load, ctl(Field::kTubeLoad));
    put(b, s::tube_flood, ctl(Field::kTubeFlood));
    put(b, s::tube_door_open, ctl(Field::kTubeDoorOpen));
    put(b, s::tube_door_shut, ctl(Field::kTubeDoorShut));
    put(b, s::tdc_enter, ctl(Field::kTdcEnter));
    emit_frame(b);
  }
  {
    const auto& w = ms.weapons;
    ConsoleFrameBuilder b(dbc::kMessages[dbc::kMsTdc], 0);
    namespace s = dbc::MsTdc;
    // The control positions (what the Weapons Officer is setting) and whether one was entered.
    put(b, s::tdc_bearing_deg, ctl(Field::kTdcBearingDeg));
    put(b, s::tdc_range_m, ctl(Field::kTdcRangeM));
    put(b, s::tdc_course_deg, ctl(Field::kTdcCourseDeg));
    put(b, s::tdc_speed_kn, ctl(Field::kTdcSpeedKn));
    put(b, s::solution_entered, w.solution_valid);
    put(b, s::solution_source, w.solution_source);
    emit_frame(b);
  }
  {
    const auto& w = ms.weapons;
    ConsoleFrameBuilder b(dbc::kMessages[dbc::kMsFireControl], 0);
    namespace s = dbc::MsFireControl;
    put(b, s::fc_valid, w.fc_valid);
    put(b, s::fc_in_range, w.fc_in_range);
    put(b, s::gyro_deg, std::clamp(w.gyro_deg, -180.0, 180.0));
    put(b, s::lead_deg, std::clamp(w.lead_deg, -51.2, 51.1));
    put(b, s::run_time_s, std::clamp(w.run_time_s, 0.0, 4095.0));
    put(b, s::target_range_m, std::clamp(w.target_range_m, 0.0, 65535.0));
    put(b, s::aob_deg, std::clamp(w.aob_deg, -180.0, 180.0));
    emit_frame(b);
  }
  {
    ConsoleFrameBuilder b(dbc::kMessages[dbc::kMsCrew], 0);
    namespace s = dbc::MsCrew;
    put(b, s::helm_holder, holder(crew::Role::kHelmsman));
    put(b, s::ood_holder, holder(crew::Role::kOod));
    put(b, s::weapons_holder, holder(crew::Role::kWeapons));
    put(b, s::alarm_console_lost, (ms.alarms & crew::kAlarmConsoleLost) ? 1 : 0);
    put(b, s::alarm_inputs_refused, (ms.alarms & crew::kAlarmInputsRefused) ? 1 : 0);
    put(b, s::alarm_autohelm, autohelm ? 1 : 0);
    put(b, s::alarm_bench_mode, (ms.alarms & crew::kAlarmBenchMode) ? 1 : 0);
    put(b, s::alarm_no_keys, (ms.alarms & crew::kAlarmNoKeys) ? 1 : 0);
    put(b, s::alarm_log_write_failed, (ms.alarms & crew::kAlarmLogWriteFailed) ? 1 : 0);
    put(b, s::alarm_dis_send_failed, (ms.alarms & crew::kAlarmDisSendFailed) ? 1 : 0);
    put(b, s::alarm_deadline_missed, (ms.alarms & crew::kAlarmDeadlineMissed) ? 1 : 0);
    put(b, s::bus_state, static_cast<double>(bus));
    put(b, s::remote_bus_state, static_cast<double>(in_.shown_remote_bus_state(ms.t_sample_ns)));
    put(b, s::remote_bus_reason, static_cast<double>(in_.remote_bus_reason()));
    put(b, s::lost_station, ms.lost_station);
    put(b, s::refused_total, static_cast<double>(ms.refused_total));
    emit_frame(b);
  }
  for (size_t i = 0; i < ms.station_count && i < ms.stations.size(); ++i) {
    const crew::StationStatus& st = ms.stations[i];
    if (st.id == crew::kScenarioStation || st.id == crew::kNoStation) continue;
    ConsoleFrameBuilder b(dbc::kMessages[dbc::kMsStation], 0);
    namespace s = dbc::MsStation;
    put(b, s::station, st.id);
    put(b, s::roles_held, st.roles);
    put(b, s::alive, st.alive);
    put(b, s::lost, st.lost);
    put(b, s::last_claim_granted, st.last_claim_granted);
    put(b, s::last_claim_role, st.last_claim_role);
    put(b, s::last_claim_holder, st.last_claim_holder);
    put(b, s::last_counter_low, static_cast<double>(st.last_counter & 0xFFFFFF));
    emit_frame(b);
  }
  return n;
}

void CanMasterOut::emit(const kernel::TickContext& ctx) noexcept {
  if (tx_ == nullptr || !cfg_.send_master) return;
  const int64_t t = ctx.sim_time_ns;
  const uint64_t gen = arbiter_.last_master().control_generation;
  const int64_t period_ns = static_cast<int64_t>(cfg_.master_period_ms) * 1'000'000;
  const int64_t gap_ns = static_cast<int64_t>(cfg_.min_gap_ms) * 1'000'000;
  const bool due = last_master_ns_ < 0 || t - last_master_ns_ >= period_ns;
  // A change of the controls, the holders or the bus state is sent at once (rate-limited).
  const hal::BusState shown = in_.shown_bus_state(t);
  const hal::BusState shown_remote = in_.shown_remote_bus_state(t);
  const bool changed = (gen != last_generation_ || shown != last_bus_state_ || shown_remote != last_remote_bus_state_) &&
                       (last_change_ns_ < 0 || t - last_change_ns_ >= gap_ns);
  if (!due && !changed) return;
  if (changed) last_change_ns_ = t;
  last_generation_ = gen;
  last_bus_state_ = shown;
  last_remote_bus_state_ = shown_remote;
  last_master_ns_ = t;
  std::array<hal::CanFrame, 27 + crew::kMaxStations + 1> frames{};
  const size_t n = encode_master(arbiter_.last_master(), frames);
  for (size_t i = 0; i < n; ++i) {
    if (tx_->transmit(frames[i])) {
      ++frames_out_;
    } else {
      ++tx_refused_;
    }
  }
  tx_->flush();
}

void CanMasterOut::status(kernel::StatusFigures& out) const noexcept {
  out.add("can_out", static_cast<double>(frames_out_), "%.0f");
}

void CanConsoles::hash_state(kernel::StateHasher& h) const noexcept {
  h.value(bus_state_);
  h.u64(frames_in_);
  h.u64(frames_accepted_);
  h.u64(error_frames_);
  h.u64(bus_off_events_);
  h.u64(frames_coalesced_);
  h.i64(last_bus_off_ns_);
  h.value(remote_bus_state_);
  h.value(remote_reason_);
  h.u64(remote_error_frames_);
  h.u64(remote_bus_off_reports_);
  h.i64(last_remote_bus_off_ns_);
}

void CanConsoles::status(kernel::StatusFigures& out) const noexcept {
  out.add("can_in", static_cast<double>(frames_in_), "%.0f");
}

}  // namespace keel::panels_can
