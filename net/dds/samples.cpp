#include "net/dds/samples.hpp"

#include <algorithm>
#include <cstring>
#include <numbers>

#include "dynamics/frames.hpp"

namespace keel::net::dds {
namespace {

template <size_t N>
void copy3(const std::array<double, N>& a, double (&out)[N]) noexcept {
  for (size_t i = 0; i < N; ++i) out[i] = a[i];
}

}  // namespace

void fill_vehicle_state(const kernel::OwnShip& s, uint64_t tick, VehicleStateMsg& o) noexcept {
  o.t_sample_ns = s.t_sample_ns;
  o.tick = tick;
  copy3(s.pos_ned_m, o.pos_ned_m);
  o.lat_deg = s.lat_deg;
  o.lon_deg = s.lon_deg;
  o.alt_m = s.alt_m;
  copy3(s.pos_ecef_m, o.pos_ecef_m);
  o.roll_rad = s.roll_rad;
  o.pitch_rad = s.pitch_rad;
  o.heading_rad = s.heading_rad;
  copy3(s.q_ned_body, o.q_ned_body);
  copy3(s.vel_body_mps, o.vel_body_mps);
  copy3(s.vel_ned_mps, o.vel_ned_mps);
  copy3(s.accel_ned_mps2, o.accel_ned_mps2);
  copy3(s.rate_body_rps, o.rate_body_rps);
  o.rudder_rad = s.rudder_rad;
  o.stern_planes_rad = s.stern_planes_rad;
  o.fairwater_planes_rad = s.fairwater_planes_rad;
  o.rpm = s.rpm;
  o.mbt_fwd_level = s.mbt_fwd_level;
  o.mbt_aft_level = s.mbt_aft_level;
  o.buoyancy_n = s.buoyancy_n;
  o.weight_n = s.weight_n;
  o.speed_mps = s.speed_mps;
  o.surfaced = s.surfaced;
  o.fault = s.fault;
  o.alarms = (s.fault ? keel_msgs_msg_VehicleState_Constants_ALARM_FAULT : 0u) |
             (s.surfaced ? keel_msgs_msg_VehicleState_Constants_ALARM_SURFACED : 0u);
}

void fill_master_state(const kernel::crew::MasterState& s, MasterStateMsg& o) noexcept {
  namespace crew = kernel::crew;
  static_assert(std::tuple_size_v<decltype(s.controls)> == keel_msgs_msg_MasterState_Constants_FIELD_COUNT,
                "MasterState_.controls: one per kernel::Field");
  static_assert(std::tuple_size_v<decltype(s.holder)> == keel_msgs_msg_MasterState_Constants_MAX_ROLES,
                "MasterState_.holder: kernel::crew::kMaxRoles");
  static_assert(std::tuple_size_v<decltype(s.stations)> == keel_msgs_msg_MasterState_Constants_MAX_STATIONS,
                "MasterState_.stations: kernel::crew::kMaxStations + 1");
  static_assert(crew::kNoStation == keel_msgs_msg_MasterState_Constants_NO_STATION &&
                    crew::kAutohelmHolder == keel_msgs_msg_MasterState_Constants_AUTOHELM_HOLDER,
                "holder values");
  static_assert(crew::kAlarmConsoleLost == keel_msgs_msg_MasterState_Constants_ALARM_CONSOLE_LOST &&
                    crew::kAlarmInputsRefused == keel_msgs_msg_MasterState_Constants_ALARM_INPUTS_REFUSED &&
                    crew::kAlarmAutohelmEngaged == keel_msgs_msg_MasterState_Constants_ALARM_AUTOHELM_ENGAGED &&
                    crew::kAlarmBenchMode == keel_msgs_msg_MasterState_Constants_ALARM_BENCH_MODE &&
                    crew::kAlarmNoKeys == keel_msgs_msg_MasterState_Constants_ALARM_NO_KEYS &&
                    crew::kAlarmLogWriteFailed == keel_msgs_msg_MasterState_Constants_ALARM_LOG_WRITE_FAILED &&
                    crew::kAlarmOwnShipHit == keel_msgs_msg_MasterState_Constants_ALARM_OWN_SHIP_HIT &&
                    crew::kAlarmDisSendFailed == keel_msgs_msg_MasterState_Constants_ALARM_DIS_SEND_FAILED &&
                    crew::kAlarmDeadlineMissed == keel_msgs_msg_MasterState_Constants_ALARM_DEADLINE_MISSED &&
                    crew::kAlarmCanBusOff == keel_msgs_msg_MasterState_Constants_ALARM_CAN_BUS_OFF,
                "alarm bits");
  o.tick = s.tick;
  o.t_sample_ns = s.t_sample_ns;
  o.control_generation = s.control_generation;
  for (size_t i = 0; i < s.controls.size(); ++i) o.controls[i] = s.controls[i];
  o.ordered_course_deg = s.ordered_course_deg;
  o.ordered_depth_m = s.ordered_depth_m;
  o.ordered_speed_kn = s.ordered_speed_kn;
  o.course_deg = s.course_deg;
  o.depth_m = s.depth_m;
  o.speed_kn = s.speed_kn;
  for (size_t i = 0; i < s.holder.size(); ++i) o.holder[i] = s.holder[i];
  o.alarms = s.alarms;
  o.lost_station = s.lost_station;
  o.station_count = s.station_count;
  o.refused_total = s.refused_total;
  for (size_t i = 0; i < s.stations.size(); ++i) {
    const crew::StationStatus& a = s.stations[i];
    StationStatusMsg& b = o.stations[i];
    b.id = a.id;
    b.roles = a.roles;
    b.alive = a.alive;
    b.lost = a.lost;
    b.last_claim_role = a.last_claim_role;
    b.last_claim_granted = a.last_claim_granted;
    b.last_claim_holder = a.last_claim_holder;
    b.last_counter = a.last_counter;
  }
  fill_sensor_readout(s.sensors, o.sensors);
  const kernel::weapons::WeaponsReadout& a = s.weapons;
  keel_msgs_msg_dds__WeaponsReadout_& b = o.weapons;
  static_assert(std::tuple_size_v<decltype(a.tubes)> == keel_msgs_msg_WeaponsReadout_Constants_MAX_TUBES,
                "WeaponsReadout_.tubes: kernel::weapons::kMaxTubes");
  static_assert(kernel::weapons::kAlarmOwnShipHit == keel_msgs_msg_WeaponsReadout_Constants_ALARM_OWN_SHIP_HIT &&
                    kernel::weapons::kAlarmWireCut == keel_msgs_msg_WeaponsReadout_Constants_ALARM_WIRE_CUT,
                "weapons alarm bits");
  b.tube_count = a.tube_count;
  b.last_refusal = a.last_refusal;
  b.solution_valid = a.solution_valid;
  b.solution_source = a.solution_source;
  b.fc_valid = a.fc_valid;
  b.fc_in_range = a.fc_in_range;
  b.damage = a.damage;
  b.reserved = 0;
  b.alarms = a.alarms;
  for (size_t i = 0; i < a.stowed.size(); ++i) b.stowed[i] = a.stowed[i];
  b.launched = a.launched;
  b.in_flight = a.in_flight;
  b.detonations = a.detonations;
  b.hits = a.hits;
  b.refusals = a.refusals;
  b.own_hits = a.own_hits;
  for (size_t i = 0; i < a.tubes.size(); ++i) {
    b.tubes[i].state = a.tubes[i].state;
    b.tubes[i].weapon = a.tubes[i].weapon;
    b.tubes[i].reserved = 0;
    b.tubes[i].reserved2 = 0;
    b.tubes[i].remaining_s = a.tubes[i].remaining_s;
  }
  b.solution_bearing_deg = a.solution_bearing_deg;
  b.solution_range_m = a.solution_range_m;
  b.solution_course_deg = a.solution_course_deg;
  b.solution_speed_kn = a.solution_speed_kn;
  b.target_bearing_deg = a.target_bearing_deg;
  b.target_range_m = a.target_range_m;
  b.aob_deg = a.aob_deg;
  b.lead_deg = a.lead_deg;
  b.gyro_deg = a.gyro_deg;
  b.torpedo_course_deg = a.torpedo_course_deg;
  b.run_time_s = a.run_time_s;
  static_assert(std::tuple_size_v<decltype(a.flights)> == keel_msgs_msg_WeaponsReadout_Constants_MAX_SHOWN_FLIGHTS &&
                    sizeof b.flights / sizeof b.flights[0] == kernel::weapons::kMaxShownFlights,
                "WeaponsReadout_.flights: kernel::weapons::kMaxShownFlights");
  b.flights_shown = a.flights_shown;
  for (size_t i = 0; i < a.flights.size(); ++i) {
    const kernel::weapons::WeaponTrack& f = a.flights[i];
    keel_msgs_msg_dds__WeaponTrack_& g = b.flights[i];
    g.site = f.site;
    g.application = f.application;
    g.entity = f.entity;
    g.kind = f.kind;
    g.tube = f.tube;
    g.north_m = f.north_m;
    g.east_m = f.east_m;
    g.up_m = f.up_m;
    g.heading_deg = f.heading_deg;
    g.speed_kn = f.speed_kn;
  }
}

void fill_sensor_readout(const kernel::sensors::SensorReadout& a, keel_msgs_msg_dds__SensorReadout_& b) noexcept {
  static_assert(std::tuple_size_v<decltype(a.trackers)> == sizeof b.trackers / sizeof b.trackers[0],
                "SensorReadout_.trackers: kernel::sensors::kReadoutTrackers");
  b.periscope_present = a.periscope_present;
  b.mast = a.mast;
  b.zoom = a.zoom;
  b.last_refusal = a.last_refusal;
  b.alarms = a.alarms;
  b.mast_position = a.mast_position;
  b.magnification = a.magnification;
  b.fov_deg = a.fov_deg;
  b.azimuth_rel_deg = a.azimuth_rel_deg;
  b.azimuth_true_deg = a.azimuth_true_deg;
  b.elevation_deg = a.elevation_deg;
  b.head_above_sea_m = a.head_above_sea_m;
  b.marks = a.marks;
  b.mark_refusals = a.mark_refusals;
  b.in_view = a.in_view;
  b.solutions_sent = a.solutions_sent;
  const auto& m = a.last_mark;
  auto& mo = b.last_mark;
  mo.valid = m.valid;
  mo.tracker = m.tracker;
  mo.source = m.source;
  mo.range_valid = m.range_valid;
  mo.t_ns = m.t_ns;
  mo.bearing_deg = m.bearing_deg;
  mo.bearing_sigma_deg = m.bearing_sigma_deg;
  mo.range_m = m.range_m;
  mo.range_sigma_m = m.range_sigma_m;
  mo.contact = m.contact;
  for (size_t i = 0; i < a.trackers.size(); ++i) {
    const auto& t = a.trackers[i];
    auto& to = b.trackers[i];
    to.number = t.number;
    to.sources = t.sources;
    to.held = t.held;
    to.reserved = 0;
    to.observations = t.observations;
    to.last_t_ns = t.last_t_ns;
    to.bearing_deg = t.bearing_deg;
    to.signal_excess_db = t.signal_excess_db;
  }
  const auto& so = a.solution;
  auto& sb = b.solution;
  sb.valid = so.valid;
  sb.converged = so.converged;
  sb.tracker = so.tracker;
  sb.reserved = 0;
  sb.observations = so.observations;
  sb.t_ns = so.t_ns;
  sb.range_m = so.range_m;
  sb.range_sigma_m = so.range_sigma_m;
  sb.bearing_deg = so.bearing_deg;
  sb.course_deg = so.course_deg;
  sb.course_sigma_deg = so.course_sigma_deg;
  sb.speed_kn = so.speed_kn;
  sb.speed_sigma_kn = so.speed_sigma_kn;
}

void copy_remote(const net::dis::EntityTable& table, size_t ei, int64_t t_sample_ns, RemoteRecord& r) noexcept {
  const net::dis::RemoteEntity& e = table[ei];
  const net::dis::Vec3 pos_ecef = table.pos_ecef(ei), pos_ned = table.pos_ned(ei);
  r.end_of_pass = false;
  r.t_sample_ns = t_sample_ns;
  r.site = e.id.site;
  r.application = e.id.application;
  r.entity = e.id.entity;
  r.t_update_ns = e.t_update_ns;
  r.updates = e.updates;
  r.exercise = e.exercise;
  r.force_id = e.force_id;
  r.kind = e.type.kind;
  r.domain = e.type.domain;
  r.country = e.type.country;
  r.category = e.type.category;
  r.subcategory = e.type.subcategory;
  r.specific = e.type.specific;
  r.extra = e.type.extra;
  r.marking_charset = e.marking.charset;
  for (size_t i = 0; i < r.marking.size(); ++i) r.marking[i] = static_cast<uint8_t>(e.marking.chars[i]);
  r.appearance = e.appearance;
  r.capabilities = e.capabilities;
  r.dr_algorithm = e.dr.algorithm;
  for (Eigen::Index i = 0; i < 3; ++i) {
    const auto k = static_cast<size_t>(i);
    r.pos_ecef_m[k] = pos_ecef(i);
    r.pos_ned_m[k] = pos_ned(i);
    r.v0[k] = e.dr.v0_mps(i);
    r.a0[k] = e.dr.a0_mps2(i);
    r.w[k] = e.dr.w_body_rps(i);
  }
  std::memcpy(r.r0.data(), e.dr.r0_ecef_from_body.data(), sizeof r.r0);
  std::memcpy(r.r0_w.data(), e.dr_cache.r0_w.data(), sizeof r.r0_w);
  std::memcpy(r.r0_w2.data(), e.dr_cache.r0_w2.data(), sizeof r.r0_w2);
  r.w_norm = e.dr_cache.w_norm;
  r.dr_elapsed_s = table.dr_elapsed_s(ei);
}

void fill_remote_entity(const RemoteRecord& r, RemoteEntityMsg& o) noexcept {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  o.site = r.site;
  o.application = r.application;
  o.entity = r.entity;
  o.t_sample_ns = r.t_sample_ns;
  o.t_update_ns = r.t_update_ns;
  o.updates = r.updates;
  o.exercise = r.exercise;
  o.force_id = r.force_id;
  o.entity_kind = r.kind;
  o.entity_domain = r.domain;
  o.entity_country = r.country;
  o.entity_category = r.category;
  o.entity_subcategory = r.subcategory;
  o.entity_specific = r.specific;
  o.entity_extra = r.extra;
  o.marking_charset = r.marking_charset;
  std::memcpy(o.marking, r.marking.data(), sizeof o.marking);
  o.appearance = r.appearance;
  o.capabilities = r.capabilities;
  o.dr_algorithm = r.dr_algorithm;
  const auto m3 = [](const std::array<double, 9>& a) { return dynamics::Mat3(Eigen::Map<const dynamics::Mat3>(a.data())); };
  const dynamics::Mat3 rot =
      net::dis::dead_reckon_orientation(r.dr_algorithm, m3(r.r0), m3(r.r0_w), m3(r.r0_w2), r.w_norm, r.dr_elapsed_s);
  dynamics::Vec3 ecef;
  for (size_t i = 0; i < 3; ++i) {
    o.pos_ecef_m[i] = r.pos_ecef_m[i];
    o.pos_ned_m[i] = r.pos_ned_m[i];
    o.dr_velocity_mps[i] = r.v0[i];
    o.dr_accel_mps2[i] = r.a0[i];
    o.dr_rate_body_rps[i] = r.w[i];
    ecef(static_cast<Eigen::Index>(i)) = r.pos_ecef_m[i];
  }
  const dynamics::Geodetic g = dynamics::ecef_to_geodetic(ecef);
  o.lat_deg = g.lat_rad * kDeg;
  o.lon_deg = g.lon_rad * kDeg;
  o.alt_m = g.alt_m;
  const dynamics::Euler dis = dynamics::euler_from_r_ned_from_body(rot);  // roll=phi, pitch=theta, heading=psi
  o.psi_rad = dis.heading_rad;
  o.theta_rad = dis.pitch_rad;
  o.phi_rad = dis.roll_rad;
  const dynamics::Euler ned = dynamics::ned_euler_from_dis(g.lat_rad, g.lon_rad, dis);
  o.heading_rad = ned.heading_rad;
  o.pitch_rad = ned.pitch_rad;
  o.roll_rad = ned.roll_rad;
}

void fill_health(const kernel::Kernel& k, const kernel::TickContext& ctx, const IoCounters& io,
                 KernelHealthMsg& o) noexcept {
  const kernel::TickStats& st = k.stats();
  o.t_sample_ns = ctx.sim_time_ns;
  o.tick = ctx.tick;
  o.rate_hz = k.rate_hz();
  o.overruns = st.overruns;
  o.skipped_slots = st.skipped_slots;
  o.max_lateness_ns = st.max_lateness_ns;
  o.last_lateness_ns = st.last_lateness_ns;
  o.max_tick_ns = st.max_tick_ns;
  o.max_tick_cpu_ns = st.max_tick_cpu_ns;
  o.max_inputs_per_tick = st.max_inputs_per_tick;
  static_assert(kernel::kPhaseCount == 5, "KernelHealth.phase_*: 5 phases");
  for (size_t p = 0; p < kernel::kPhaseCount; ++p) {
    o.phase_max_ns[p] = st.phase[p].max_ns;
    o.phase_total_ns[p] = st.phase[p].total_ns;
  }
  static_assert(std::tuple_size_v<decltype(st.lateness_hist)> == 16,
                "KernelHealth.lateness_hist: 16 buckets");
  for (size_t b = 0; b < st.lateness_hist.size(); ++b) o.lateness_hist[b] = st.lateness_hist[b];
  o.inputs = k.inputs();
  const kernel::Rejections& r = k.rejections();
  o.refused_total = r.total();
  constexpr size_t kMax = keel_msgs_msg_KernelHealth_Constants_MAX_REFUSALS;
  size_t n = 0;
  for (size_t i = 0; i < r.size() && n < kMax; ++i) {
    const auto id = static_cast<kernel::ReasonId>(i);
    const uint64_t c = r.count_of(id);
    if (c == 0) continue;
    RefusalCountMsg& rc = o.refusals[n++];
    std::memset(rc.reason, 0, sizeof rc.reason);
    const std::string_view name = r.name(id);
    std::memcpy(rc.reason, name.data(), std::min(name.size(), sizeof rc.reason - 1));
    rc.count = c;
  }
  for (size_t i = n; i < kMax; ++i) o.refusals[i] = RefusalCountMsg{};
  o.refusal_count = static_cast<uint8_t>(n);
  o.dds_samples_written = io.written;
  o.dds_ring_dropped = io.ring_dropped;
  o.dds_write_errors = io.write_errors;
  o.dds_control_received = io.control_received;
  o.dds_control_dropped = io.control_dropped;
  o.log_write_failed = io.log_write_failed;
  o.log_dropped_records = io.log_dropped_records;
}

void to_fields(const ControlInputMsg& in, ControlInputFields& out) noexcept {
  out.version = in.version;
  out.type = in.type;
  out.station = in.station;
  out.role = in.role;
  out.counter = in.counter;
  out.payload_size = static_cast<uint16_t>(std::min<size_t>(in.payload_size, kMaxPayload));
  std::memcpy(out.payload.data(), in.payload, out.payload_size);
  out.mac_size = static_cast<uint8_t>(std::min<size_t>(in.mac_size, kMaxMac));
  std::memcpy(out.mac.data(), in.mac, out.mac_size);
}

void to_msg(const ControlInputFields& in, ControlInputMsg& out) noexcept {
  std::memset(&out, 0, sizeof out);
  out.version = in.version;
  out.type = in.type;
  out.station = in.station;
  out.role = in.role;
  out.counter = in.counter;
  out.payload_size = static_cast<uint16_t>(std::min<size_t>(in.payload_size, kMaxPayload));
  std::memcpy(out.payload, in.payload.data(), out.payload_size);
  out.mac_size = static_cast<uint8_t>(std::min<size_t>(in.mac_size, kMaxMac));
  std::memcpy(out.mac, in.mac.data(), out.mac_size);
}

size_t wire_of(const ControlInputMsg& in, std::span<uint8_t> out) noexcept {
  static_assert(sizeof(in.payload) == kMaxPayload && sizeof(in.mac) == kMaxMac,
                "control_wire.hpp bounds match net/idl/control_input.idl");
  if (in.payload_size > kMaxPayload || in.mac_size > kMaxMac) {
    std::memcpy(out.data(), kMalformedWire.data(), kMalformedWire.size());
    return kMalformedWire.size();
  }
  ControlInputFields f;
  to_fields(in, f);
  return assemble_wire(f, out);
}


static_assert(kernel::sensors::kWaterfallBins == keel_msgs_msg_SonarWaterfall_Constants_BINS &&
                  sizeof(SonarWaterfallMsg::level_db) / sizeof(float) == kernel::sensors::kWaterfallBins,
              "net/idl/sonar_waterfall.idl BINS and level_db follow kernel/sensors/sonar.hpp kWaterfallBins");

void fill_sonar_waterfall(const kernel::sensors::WaterfallRow& r, const net::dis::EntityId& id,
                          SonarWaterfallMsg& o) noexcept {
  o.t_sample_ns = r.t_sample_ns;
  o.seq = r.seq;
  o.site = id.site;
  o.application = id.application;
  o.entity = id.entity;
  o.interval_s = r.interval_s;
  o.bin_width_deg = static_cast<float>(kernel::sensors::kWaterfallBinWidthDeg);
  o.beamwidth_deg = r.beamwidth_deg;
  o.own_heading_deg = r.own_heading_deg;
  o.noise_db = r.noise_db;
  std::copy(r.level_db.begin(), r.level_db.end(), o.level_db);
}

}  // namespace keel::net::dds
