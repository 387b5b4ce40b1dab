#include "net/dds/json.hpp"

#include <cstdio>
#include <string>

#include "net/dis/text.hpp"

namespace keel::net::dds {
namespace {

using J = nlohmann::ordered_json;

template <typename T, size_t N>
J arr(const T (&a)[N]) {
  J j = J::array();
  for (size_t i = 0; i < N; ++i) j.push_back(a[i]);
  return j;
}

template <size_t N>
std::string text(const uint8_t (&a)[N], size_t from = 0) {
  std::string s;
  for (size_t i = from; i < N && a[i] != 0; ++i) s.push_back(static_cast<char>(a[i]));
  return s;
}

std::string hex(const uint8_t* p, size_t n) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s;
  for (size_t i = 0; i < n; ++i) {
    s.push_back(kDigits[p[i] >> 4]);
    s.push_back(kDigits[p[i] & 0xf]);
  }
  return s;
}

}  // namespace

J to_json(const VehicleStateMsg& m) {
  J j;
  j["t_sample_ns"] = m.t_sample_ns;
  j["tick"] = m.tick;
  j["pos_ned_m"] = arr(m.pos_ned_m);
  j["lat_deg"] = m.lat_deg;
  j["lon_deg"] = m.lon_deg;
  j["alt_m"] = m.alt_m;
  j["pos_ecef_m"] = arr(m.pos_ecef_m);
  j["roll_rad"] = m.roll_rad;
  j["pitch_rad"] = m.pitch_rad;
  j["heading_rad"] = m.heading_rad;
  j["q_ned_body"] = arr(m.q_ned_body);
  j["vel_body_mps"] = arr(m.vel_body_mps);
  j["vel_ned_mps"] = arr(m.vel_ned_mps);
  j["accel_ned_mps2"] = arr(m.accel_ned_mps2);
  j["rate_body_rps"] = arr(m.rate_body_rps);
  j["rudder_rad"] = m.rudder_rad;
  j["stern_planes_rad"] = m.stern_planes_rad;
  j["fairwater_planes_rad"] = m.fairwater_planes_rad;
  j["rpm"] = m.rpm;
  j["mbt_fwd_level"] = m.mbt_fwd_level;
  j["mbt_aft_level"] = m.mbt_aft_level;
  j["buoyancy_n"] = m.buoyancy_n;
  j["weight_n"] = m.weight_n;
  j["speed_mps"] = m.speed_mps;
  j["surfaced"] = m.surfaced;
  j["fault"] = m.fault;
  j["alarms"] = m.alarms;
  return j;
}

J to_json(const MasterStateMsg& m) {
  J j;
  j["tick"] = m.tick;
  j["t_sample_ns"] = m.t_sample_ns;
  j["control_generation"] = m.control_generation;
  j["controls"] = arr(m.controls);
  j["ordered_course_deg"] = m.ordered_course_deg;
  j["ordered_depth_m"] = m.ordered_depth_m;
  j["ordered_speed_kn"] = m.ordered_speed_kn;
  j["course_deg"] = m.course_deg;
  j["depth_m"] = m.depth_m;
  j["speed_kn"] = m.speed_kn;
  j["holder"] = arr(m.holder);
  j["alarms"] = m.alarms;
  j["lost_station"] = m.lost_station;
  j["station_count"] = m.station_count;
  j["refused_total"] = m.refused_total;
  J st = J::array();
  for (size_t i = 0; i < m.station_count + 1u && i < sizeof m.stations / sizeof m.stations[0]; ++i) {
    const auto& a = m.stations[i];
    st.push_back({{"id", a.id},
                  {"roles", a.roles},
                  {"alive", a.alive},
                  {"lost", a.lost},
                  {"last_claim_role", a.last_claim_role},
                  {"last_claim_granted", a.last_claim_granted},
                  {"last_claim_holder", a.last_claim_holder},
                  {"last_counter", a.last_counter}});
  }
  j["stations"] = st;  // slot 0 (scenario) and the station_count configured stations
  const auto& se = m.sensors;
  J tr = J::array();
  for (const auto& t : se.trackers) {
    if (t.number == 0) continue;
    tr.push_back({{"number", t.number}, {"sources", t.sources}, {"held", t.held}, {"observations", t.observations},
                  {"last_t_ns", t.last_t_ns}, {"bearing_deg", t.bearing_deg}, {"signal_excess_db", t.signal_excess_db}});
  }
  const auto& mk = se.last_mark;
  const auto& so = se.solution;
  j["sensors"] = {
      {"periscope_present", se.periscope_present}, {"mast", se.mast}, {"zoom", se.zoom},
      {"last_refusal", se.last_refusal}, {"alarms", se.alarms}, {"mast_position", se.mast_position},
      {"magnification", se.magnification}, {"fov_deg", se.fov_deg}, {"azimuth_rel_deg", se.azimuth_rel_deg},
      {"azimuth_true_deg", se.azimuth_true_deg}, {"elevation_deg", se.elevation_deg},
      {"head_above_sea_m", se.head_above_sea_m}, {"marks", se.marks}, {"mark_refusals", se.mark_refusals},
      {"in_view", se.in_view}, {"solutions_sent", se.solutions_sent},
      {"last_mark",
       {{"valid", mk.valid}, {"tracker", mk.tracker}, {"source", mk.source}, {"range_valid", mk.range_valid},
        {"t_ns", mk.t_ns}, {"bearing_deg", mk.bearing_deg}, {"bearing_sigma_deg", mk.bearing_sigma_deg},
        {"range_m", mk.range_m}, {"range_sigma_m", mk.range_sigma_m}, {"contact", mk.contact}}},
      {"trackers", tr},
      {"solution",
       {{"valid", so.valid}, {"converged", so.converged}, {"tracker", so.tracker}, {"observations", so.observations},
        {"t_ns", so.t_ns}, {"range_m", so.range_m}, {"range_sigma_m", so.range_sigma_m},
        {"bearing_deg", so.bearing_deg}, {"course_deg", so.course_deg}, {"course_sigma_deg", so.course_sigma_deg},
        {"speed_kn", so.speed_kn}, {"speed_sigma_kn", so.speed_sigma_kn}}}};
  const auto& we = m.weapons;
  J tubes = J::array();
  for (uint32_t i = 0; i < we.tube_count && i < 8; ++i) {
    tubes.push_back({{"state", we.tubes[i].state}, {"weapon", we.tubes[i].weapon}, {"remaining_s", we.tubes[i].remaining_s}});
  }
  J flights = J::array();
  for (uint32_t i = 0; i < we.flights_shown && i < 16; ++i) {
    const auto& f = we.flights[i];
    flights.push_back({{"id", std::to_string(f.site) + ":" + std::to_string(f.application) + ":" + std::to_string(f.entity)},
                       {"kind", f.kind}, {"tube", f.tube}, {"north_m", f.north_m}, {"east_m", f.east_m},
                       {"up_m", f.up_m}, {"heading_deg", f.heading_deg}, {"speed_kn", f.speed_kn}});
  }
  j["weapons"] = {{"tube_count", we.tube_count}, {"last_refusal", we.last_refusal},
                  {"solution_valid", we.solution_valid}, {"solution_source", we.solution_source},
                  {"fc_valid", we.fc_valid}, {"fc_in_range", we.fc_in_range}, {"damage", we.damage},
                  {"alarms", we.alarms},
                  {"stowed", {{"torpedo", we.stowed[1]}, {"harpoon", we.stowed[2]}, {"tomahawk", we.stowed[3]}}},
                  {"launched", we.launched}, {"in_flight", we.in_flight}, {"detonations", we.detonations},
                  {"hits", we.hits}, {"refusals", we.refusals}, {"own_hits", we.own_hits}, {"tubes", tubes},
                  {"solution_bearing_deg", we.solution_bearing_deg}, {"solution_range_m", we.solution_range_m},
                  {"solution_course_deg", we.solution_course_deg}, {"solution_speed_kn", we.solution_speed_kn},
                  {"target_bearing_deg", we.target_bearing_deg}, {"target_range_m", we.target_range_m},
                  {"aob_deg", we.aob_deg}, {"lead_deg", we.lead_deg}, {"gyro_deg", we.gyro_deg},
                  {"torpedo_course_deg", we.torpedo_course_deg}, {"run_time_s", we.run_time_s},
                  {"flights", flights}};
  return j;
}

J to_json(const RemoteEntityMsg& m) {
  J j;
  j["site"] = m.site;
  j["application"] = m.application;
  j["entity"] = m.entity;
  j["t_sample_ns"] = m.t_sample_ns;
  j["t_update_ns"] = m.t_update_ns;
  j["updates"] = m.updates;
  j["exercise"] = m.exercise;
  j["force_id"] = m.force_id;
  j["entity_kind"] = m.entity_kind;
  j["entity_domain"] = m.entity_domain;
  j["entity_country"] = m.entity_country;
  j["entity_category"] = m.entity_category;
  j["entity_subcategory"] = m.entity_subcategory;
  j["entity_specific"] = m.entity_specific;
  j["entity_extra"] = m.entity_extra;
  j["marking_charset"] = m.marking_charset;
  j["marking"] = dis::printable_text(m.marking);  // wire text: escaped (invalid UTF-8 -> \xNN)
  j["marking_charset_name"] = dis::marking_charset_name(m.marking_charset);
  j["appearance"] = m.appearance;
  j["capabilities"] = m.capabilities;
  j["dr_algorithm"] = m.dr_algorithm;
  j["pos_ecef_m"] = arr(m.pos_ecef_m);
  j["pos_ned_m"] = arr(m.pos_ned_m);
  j["lat_deg"] = m.lat_deg;
  j["lon_deg"] = m.lon_deg;
  j["alt_m"] = m.alt_m;
  j["psi_rad"] = m.psi_rad;
  j["theta_rad"] = m.theta_rad;
  j["phi_rad"] = m.phi_rad;
  j["heading_rad"] = m.heading_rad;
  j["pitch_rad"] = m.pitch_rad;
  j["roll_rad"] = m.roll_rad;
  j["dr_velocity_mps"] = arr(m.dr_velocity_mps);
  j["dr_accel_mps2"] = arr(m.dr_accel_mps2);
  j["dr_rate_body_rps"] = arr(m.dr_rate_body_rps);
  return j;
}

J disposal_json(const RemoteEntityMsg& m, bool disposed) {
  J j;
  j[disposed ? "disposed" : "unregistered"] = true;
  j["site"] = m.site;
  j["application"] = m.application;
  j["entity"] = m.entity;
  return j;
}

J to_json(const ControlInputMsg& m) {
  J j;
  j["version"] = m.version;
  j["type"] = m.type;
  j["station"] = m.station;
  j["role"] = m.role;
  j["counter"] = m.counter;
  j["payload_size"] = m.payload_size;
  j["payload"] = hex(m.payload, m.payload_size <= sizeof m.payload ? m.payload_size : sizeof m.payload);
  j["mac_size"] = m.mac_size;
  j["mac"] = hex(m.mac, m.mac_size <= sizeof m.mac ? m.mac_size : sizeof m.mac);
  return j;
}

J to_json(const KernelHealthMsg& m) {
  J j;
  j["t_sample_ns"] = m.t_sample_ns;
  j["tick"] = m.tick;
  j["rate_hz"] = m.rate_hz;
  j["overruns"] = m.overruns;
  j["skipped_slots"] = m.skipped_slots;
  j["max_lateness_ns"] = m.max_lateness_ns;
  j["last_lateness_ns"] = m.last_lateness_ns;
  j["max_tick_ns"] = m.max_tick_ns;
  j["max_tick_cpu_ns"] = m.max_tick_cpu_ns;
  j["max_inputs_per_tick"] = m.max_inputs_per_tick;
  j["phase_max_ns"] = arr(m.phase_max_ns);
  j["phase_total_ns"] = arr(m.phase_total_ns);
  j["lateness_hist"] = arr(m.lateness_hist);
  j["inputs"] = m.inputs;
  j["refused_total"] = m.refused_total;
  j["refusal_count"] = m.refusal_count;
  J refusals = J::array();
  for (size_t i = 0; i < m.refusal_count && i < sizeof m.refusals / sizeof m.refusals[0]; ++i) {
    refusals.push_back({{"reason", text(m.refusals[i].reason)}, {"count", m.refusals[i].count}});
  }
  j["refusals"] = refusals;
  j["dds_samples_written"] = m.dds_samples_written;
  j["dds_ring_dropped"] = m.dds_ring_dropped;
  j["dds_write_errors"] = m.dds_write_errors;
  j["dds_control_received"] = m.dds_control_received;
  j["dds_control_dropped"] = m.dds_control_dropped;
  j["log_write_failed"] = m.log_write_failed;
  j["log_dropped_records"] = m.log_dropped_records;
  return j;
}

J to_json(const SonarWaterfallMsg& m) {
  J j;
  j["t_sample_ns"] = m.t_sample_ns;
  j["seq"] = m.seq;
  j["site"] = m.site;
  j["application"] = m.application;
  j["entity"] = m.entity;
  j["interval_s"] = m.interval_s;
  j["bin_width_deg"] = m.bin_width_deg;
  j["beamwidth_deg"] = m.beamwidth_deg;
  j["own_heading_deg"] = m.own_heading_deg;
  j["noise_db"] = m.noise_db;
  j["level_db"] = arr(m.level_db);
  return j;
}

}  // namespace keel::net::dds
