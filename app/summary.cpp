#include "app/summary.hpp"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <regex>
#include <system_error>

#include <nlohmann/json.hpp>

#include "app/vehicle_setup.hpp"
#include "config/crew_config.hpp"
#include "config/key_file.hpp"
#include "net/dis/dis_contacts.hpp"
#include "config/scenario.hpp"
#include "config/sensors_loader.hpp"
#include "config/weapons_loader.hpp"
#include "net/dis/dis_component.hpp"
#include "net/dis/text.hpp"
#include "net/dis/udp_transport.hpp"
#include "config/vehicle_loader.hpp"

namespace keel::app {
namespace {

int64_t wall_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::string hex64(uint64_t v) {
  char buf[19];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, v);
  return buf;
}

}  // namespace

std::string status_line(const kernel::StatusSnapshot& s) {
  char buf[512];
  int n = std::snprintf(buf, sizeof buf, "keel: tick %" PRIu64 " t=%.1fs overruns %" PRIu64
                        " max_lateness %" PRId64 "us inputs %" PRIu64 " rejected %" PRIu64 "%s",
                        s.tick, static_cast<double>(s.sim_time_ns) / 1e9, s.overruns,
                        s.max_lateness_ns / 1000, s.inputs, s.rejected, s.frozen ? " FROZEN" : "");
  std::string line(buf, static_cast<size_t>(n));
  for (int i = 0; i < s.figures.count; ++i) {
    const auto& f = s.figures.figures[i];
    char v[64];
    std::snprintf(v, sizeof v, f.format, f.value);
    line += " | ";
    line += f.name;
    line += ' ';
    line += v;
  }
  return line;
}

bool StatusPrinter::kernel_done() const noexcept { return k_.stopped(); }

void StatusPrinter::poll(bool final) {
  auto& rej = k_.rejections();
  kernel::Event e;
  while (rej.next_event(e)) {
    uint64_t& shown = last_events_shown_[e.reason];
    if (++shown <= kEventsPerReason) {
      std::cerr << "keel: " << kernel::format_event(rej, e) << '\n';
      if (shown == kEventsPerReason) {
        std::cerr << "keel: further '" << rej.name(e.reason)
                  << "' refusals are counted, not printed (see the summary)\n";
      }
    }
  }
  // An input log the disk refuses is an alarm now (not at exit), even with --quiet.
  if (alarms_ != nullptr && alarms_->has(kernel::kIoAlarmLogWrite) && !log_alarm_shown_) {
    log_alarm_shown_ = true;
    std::cerr << "keel: ALARM: input log write failed ("
              << std::generic_category().message(alarms_->log_errno.load(std::memory_order_relaxed))
              << "): records are being dropped and counted; the run goes on, the log will replay as partial\n";
  }
  const int64_t now = wall_ns();
  // DIS sends failing: an alarm at once, even with --quiet (each time it is raised again,
  // at most once per 10 s).
  if (alarms_ != nullptr) {
    const uint64_t raised = alarms_->dis_send_failures.load(std::memory_order_relaxed);
    if (raised != dis_alarms_shown_ && now - dis_alarm_ns_ >= 10'000'000'000) {
      dis_alarms_shown_ = raised;
      dis_alarm_ns_ = now;
      std::cerr << "keel: ALARM: DIS send failed ("
                << std::generic_category().message(alarms_->dis_send_errno.load(std::memory_order_relaxed))
                << "): datagrams are dropped and counted (dis.transport.tx_errors); the run goes on\n";
    }
  }
  // A tick that overran its deadline (read from the status snapshot): an alarm line when
  // the overrun count grows, at most once per 5 s, even with --quiet.
  {
    kernel::StatusSnapshot s;
    if (k_.status().read(s) != 0 && s.overruns + s.skipped_slots != deadline_misses_shown_ &&
        now - deadline_alarm_ns_ >= 5'000'000'000) {
      deadline_misses_shown_ = s.overruns + s.skipped_slots;
      deadline_alarm_ns_ = now;
      std::cerr << "keel: ALARM: deadline missed: " << s.overruns << " tick(s) overran, " << s.skipped_slots
                << " grid slot(s) skipped, worst lateness " << s.max_lateness_ns / 1000
                << " us; the kernel keeps its grid\n";
    }
  }
  if (quiet_) return;
  if (last_print_ns_ == 0) last_print_ns_ = now;
  if (!final && now - last_print_ns_ < 1'000'000'000) return;
  last_print_ns_ = now;
  kernel::StatusSnapshot s;
  if (k_.status().read(s) == 0) return;
  std::string line = status_line(s);
  if (alarms_ != nullptr && alarms_->has(kernel::kIoAlarmLogWrite)) {
    line += " | LOG WRITE FAILED, dropped " + std::to_string(alarms_->log_dropped_records.load(std::memory_order_relaxed));
  }
  std::cerr << line << '\n';
}

namespace {

// DIS: the remote entity count, what was sent and received, and the first remote entities.
void add_dis(nlohmann::ordered_json& j, Topology& topo) {
  net::dis::DisComponent* dis = topo.dis();
  if (!dis) return;
  using net::dis::SendReason;
  const auto& st = dis->stats();
  const auto& table = dis->remote_entities();
  const auto& own = dis->own_entity();
  j["dis_remote_entities"] = table.size();
  nlohmann::ordered_json d;
  d["es_sent"] = st.es_sent;
  d["es_sent_by_reason"] = {{"first", own.sent_count(SendReason::kFirst)},
                            {"position", own.sent_count(SendReason::kPosition)},
                            {"orientation", own.sent_count(SendReason::kOrientation)},
                            {"heartbeat", own.sent_count(SendReason::kHeartbeat)},
                            {"appearance", own.sent_count(SendReason::kAppearance)}};
  d["own_invalid_samples"] = own.invalid_samples();
  d["datagrams"] = st.datagrams;
  d["pdus"] = st.pdus;
  d["refused"] = st.refused;
  nlohmann::ordered_json rx = nlohmann::ordered_json::object(), skipped = nlohmann::ordered_json::object();
  for (size_t t = 0; t < 256; ++t) {
    if (st.received_by_type[t]) rx[std::to_string(t)] = st.received_by_type[t];
    if (st.skipped_by_type[t]) skipped[std::to_string(t)] = st.skipped_by_type[t];
  }
  d["received_by_type"] = rx;
  d["skipped_by_type"] = skipped;
  d["entity_updates"] = st.entity_updates;
  d["own_echoes"] = st.own_echoes;
  d["other_exercise"] = st.other_exercise;
  d["out_of_order"] = st.out_of_order;
  d["resynced"] = table.resynced();
  d["siman_refused"] = st.siman_refused;
  d["timed_out"] = table.timed_out();
  d["siman_not_addressed"] = st.siman_not_addressed;
  d["freezes"] = st.freezes;
  d["resumes"] = st.resumes;
  d["acks_sent"] = st.acks_sent;
  d["fire_received"] = st.fire_received;
  d["detonation_received"] = st.detonation_received;
  d["datum_pdus"] = st.datum_pdus;
  d["tx_refused"] = st.tx_refused;
  if (auto* t = topo.dis_transport()) {
    const net::dis::TransportStats ts = t->stats();
    d["transport"] = {{"rx_datagrams", ts.rx_datagrams},     {"rx_ring_drops", ts.rx_ring_drops},
                      {"rx_oversize", ts.rx_oversize},       {"rx_socket_drops", ts.rx_socket_drops},
                      {"rx_errors", ts.rx_errors},           {"tx_datagrams", ts.tx_datagrams},
                      {"tx_ring_drops", ts.tx_ring_drops},   {"tx_errors", ts.tx_errors},
                      {"last_errno", ts.last_errno}};
  }
  j["dis"] = d;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  const int64_t now = dis->last_step_ns();
  for (size_t i = 0; i < table.size() && i < 32; ++i) {
    const net::dis::RemoteEntity& e = table[i];
    const net::dis::Vec3 pos_ecef = table.pos_ecef(i), pos_ned = table.pos_ned(i);
    list.push_back({{"id", {e.id.site, e.id.application, e.id.entity}},
                    {"marking", net::dis::printable_marking(e.marking)},  // wire text: escaped
                    {"marking_charset", e.marking.charset},
                    {"marking_charset_name", net::dis::marking_charset_name(e.marking.charset)},
                    {"type", {e.type.kind, e.type.domain, e.type.country, e.type.category, e.type.subcategory,
                              e.type.specific, e.type.extra}},
                    {"ecef_m", {pos_ecef.x(), pos_ecef.y(), pos_ecef.z()}},
                    {"ned_m", {pos_ned.x(), pos_ned.y(), pos_ned.z()}},
                    {"age_s", static_cast<double>(now - e.t_update_ns) * 1e-9},
                    {"sender_time_s", e.sender_time_s(now)},
                    {"dr_algorithm", e.dr.algorithm},
                    {"updates", e.updates}});
  }
  j["dis_remote"] = list;
}

}  // namespace

namespace {
double deg(double rad) { return rad * 180.0 / 3.14159265358979323846; }
std::string contact_text(uint64_t id) {
  return std::to_string((id >> 32) & 0xFFFF) + ":" + std::to_string((id >> 16) & 0xFFFF) + ":" +
         std::to_string(id & 0xFFFF);
}
nlohmann::ordered_json solution_json(const kernel::sensors::TmaSolution& s) {
  return {{"valid", s.valid},
          {"converged", s.converged},
          {"tracker", s.tracker},
          {"contact", contact_text(s.contact)},
          {"t_s", static_cast<double>(s.t_ns) * 1e-9},
          {"observations", s.observations},
          {"span_s", s.span_s},
          {"north_m", s.north_m},
          {"east_m", s.east_m},
          {"range_m", s.range_m},
          {"range_sigma_m", s.range_sigma_m},
          {"bearing_deg", deg(s.bearing_rad)},
          {"course_deg", deg(s.course_rad)},
          {"course_sigma_deg", deg(s.course_sigma_rad)},
          {"speed_kn", s.speed_mps * 3600.0 / 1852.0},
          {"speed_sigma_kn", s.speed_sigma_mps * 3600.0 / 1852.0},
          {"rms_bearing_residual_deg", deg(s.rms_bearing_residual_rad)}};
}
std::string entity_text(const kernel::weapons::NetEntity& e) {
  if (e.site == 0 && e.application == 0 && e.entity == 0) return "";
  return std::to_string(e.site) + ":" + std::to_string(e.application) + ":" + std::to_string(e.entity);
}

const char* result_name(kernel::weapons::DetonationResult r) {
  switch (r) {
    case kernel::weapons::DetonationResult::kEntityImpact: return "entity_impact";
    case kernel::weapons::DetonationResult::kDetonation: return "detonation";
    case kernel::weapons::DetonationResult::kDud: return "none";
    case kernel::weapons::DetonationResult::kWaterImpact: return "water_impact";
  }
  return "other";
}

const char* munition_name(kernel::weapons::WeaponKind k) {
  switch (k) {
    case kernel::weapons::WeaponKind::kTorpedo: return "heavyweight-torpedo";
    case kernel::weapons::WeaponKind::kHarpoon: return "harpoon";
    case kernel::weapons::WeaponKind::kTomahawk: return "tomahawk";
    case kernel::weapons::WeaponKind::kNone: break;
  }
  return "none";
}

double round_to(double v, double q) { return std::round(v / q) * q; }

nlohmann::ordered_json weapons_object(Topology& topo) {
  namespace w = kernel::weapons;
  const w::WeaponsComponent& wc = *topo.weapons();
  const w::WeaponsReadout& r = wc.readout();
  nlohmann::ordered_json j;
  j["launched"] = wc.launched();
  j["in_flight"] = wc.in_flight();
  j["hits"] = r.hits;
  nlohmann::ordered_json dets = nlohmann::ordered_json::array();
  for (size_t i = 0; i < wc.detonation_count(); ++i) {
    const w::DetonationRecord& d = wc.detonation(i);
    std::string target(d.marking.data());
    if (target.empty()) target = entity_text(d.target);
    if (target.empty() && d.kind == w::WeaponKind::kTomahawk && d.launch_index < wc.launch_count()) {
      const uint8_t m = wc.launch(d.launch_index).mission;
      for (size_t k = 0; k < wc.config().mission_count; ++k) {
        if (wc.config().missions[k].number == m) target = std::string(wc.config().missions[k].name.data()) + " target";
      }
    }
    dets.push_back({{"t_s", round_to(static_cast<double>(d.t_ns) * 1e-9, 0.001)},
                    {"munition", munition_name(d.kind)},
                    {"result", result_name(d.result)},
                    {"target", target},
                    {"target_entity", entity_text(d.target)},
                    {"miss_m", round_to(d.miss_m, 0.01)},
                    {"tube", d.tube}});
  }
  j["detonations"] = dets;
  nlohmann::ordered_json launches = nlohmann::ordered_json::array();
  for (size_t i = 0; i < wc.launch_count(); ++i) {
    const w::LaunchRecord& l = wc.launch(i);
    nlohmann::ordered_json lj;
    lj["t_s"] = round_to(static_cast<double>(l.t_ns) * 1e-9, 0.001);
    lj["munition"] = munition_name(l.kind);
    lj["tube"] = l.tube;
    lj["entity"] = entity_text(l.id);
    lj["event"] = l.event;
    lj["course_deg"] = round_to(l.course_deg, 0.01);
    nlohmann::ordered_json ph = nlohmann::ordered_json::object();
    for (size_t p = 1; p < w::kPhaseCount; ++p) {
      if (l.phase_t_ns[p] >= 0) ph[std::string(w::kPhaseNames[p])] = round_to(static_cast<double>(l.phase_t_ns[p]) * 1e-9, 0.001);
    }
    lj["phases"] = ph;
    if (l.kind == w::WeaponKind::kTomahawk) {
      lj["mission"] = l.mission;
      nlohmann::ordered_json wp = nlohmann::ordered_json::array();
      double worst = 0;
      for (size_t k = 0; k < l.wp_reached && k < w::kMaxWaypoints; ++k) {
        wp.push_back(round_to(l.wp_miss_m[k], 0.01));
        worst = std::max(worst, l.wp_miss_m[k]);
      }
      lj["waypoint_miss_m"] = wp;
      lj["waypoints_flown"] = l.wp_reached;
      lj["worst_waypoint_miss_m"] = round_to(worst, 0.01);
    }
    launches.push_back(lj);
  }
  j["launches"] = launches;
  nlohmann::ordered_json tubes = nlohmann::ordered_json::array();
  for (size_t i = 0; i < r.tube_count; ++i) {
    tubes.push_back({{"tube", i + 1},
                     {"state", std::string(w::kTubeStateNames[r.tubes[i].state])},
                     {"weapon", std::string(w::kWeaponKindNames[r.tubes[i].weapon])}});
  }
  j["tubes"] = tubes;
  j["stowed"] = {{"torpedo", r.stowed[1]}, {"harpoon", r.stowed[2]}, {"tomahawk", r.stowed[3]}};
  nlohmann::ordered_json refused = nlohmann::ordered_json::object();
  for (size_t i = 1; i < w::kRefusalCount; ++i) {
    const uint64_t n = wc.refusals(static_cast<w::Refusal>(i));
    if (n > 0) refused[std::string(w::kRefusalReasons[i])] = n;
  }
  j["refused"] = refused;
  j["last_refusal"] = std::string(w::kRefusalReasons[r.last_refusal]);
  if (r.solution_valid) {
    const w::FireControl& fc = wc.fire_control();
    j["fire_control"] = {{"solution_source", r.solution_source == 2 ? "sensors" : "order"},
                         {"valid", fc.valid},
                         {"in_range", fc.in_range},
                         {"target_range_m", round_to(fc.range_m, 0.1)},
                         {"target_bearing_deg", round_to(r.target_bearing_deg, 0.01)},
                         {"aob_deg", round_to(r.aob_deg, 0.01)},
                         {"lead_deg", round_to(r.lead_deg, 0.001)},
                         {"gyro_deg", round_to(r.gyro_deg, 0.01)},
                         {"torpedo_course_deg", round_to(r.torpedo_course_deg, 0.01)},
                         {"run_time_s", round_to(r.run_time_s, 0.1)}};
  }
  j["remote_detonations"] = wc.remote_detonations();
  j["own_hits"] = wc.own_hits();
  j["own_damage"] = r.damage;
  j["wires_cut"] = wc.wires_cut();
  // Every contact on the exercise now, with its damage (a scenario contact a weapon hit shows destroyed).
  if (topo.dis() != nullptr) {
    nlohmann::ordered_json cs = nlohmann::ordered_json::array();
    const auto& table = topo.dis()->remote_entities();
    for (size_t i = 0; i < table.size(); ++i) {
      kernel::Contact c;
      net::dis::contact_of(table, i, dynamics::NedOrigin(), c);
      cs.push_back({{"marking", std::string(c.marking_view())},
                    {"entity", std::to_string(c.site) + ":" + std::to_string(c.application) + ":" + std::to_string(c.entity)},
                    {"destroyed", c.destroyed}});
    }
    j["contacts"] = cs;
  }
  return j;
}

nlohmann::ordered_json sensors_object(Topology& topo, bool history) {
  namespace se = kernel::sensors;
  const se::SensorsComponent& s = *topo.sensors();
  nlohmann::ordered_json j;
  j["marks"] = s.marks();
  nlohmann::ordered_json refused = nlohmann::ordered_json::object();
  for (size_t i = 1; i < se::kSightCount; ++i) refused[std::string(se::kSightReasons[i])] = s.refusals(static_cast<se::Sight>(i));
  j["mark_refusals"] = refused;
  j["sonar_bearings"] = s.sonar().bearings();
  nlohmann::ordered_json trackers = nlohmann::ordered_json::array();
  for (size_t n = 1; n <= se::kMaxTrackers; ++n) {
    const se::Tracker* t = s.trackers().number(n);
    if (t == nullptr) continue;
    nlohmann::ordered_json tj = {{"number", t->number},
                                 {"contact", contact_text(t->contact)},
                                 {"periscope", (t->sources & 2u) != 0},
                                 {"sonar", (t->sources & 4u) != 0},
                                 {"observations", t->observations},
                                 {"first_t_s", static_cast<double>(t->first_t_ns) * 1e-9},
                                 {"last_t_s", static_cast<double>(t->last_t_ns) * 1e-9},
                                 {"held", t->held},
                                 {"signal_excess_db", t->signal_excess_db}};
    if (history) {
      nlohmann::ordered_json h = nlohmann::ordered_json::array();
      for (size_t i = 0; i < t->kept(); ++i) {
        const se::Observation& o = t->oldest(i);
        h.push_back({static_cast<double>(o.t_ns) * 1e-9, deg(o.bearing_rad), deg(o.bearing_sigma_rad),
                     o.has_range() ? nlohmann::ordered_json(o.range_m) : nlohmann::ordered_json(nullptr),
                     o.range_sigma_m, o.source == se::Source::kPeriscope ? "periscope" : "sonar", o.own_north_m,
                     o.own_east_m});
      }
      tj["history_columns"] = {"t_s", "bearing_deg", "bearing_sigma_deg", "range_m", "range_sigma_m", "source",
                               "own_north_m", "own_east_m"};
      tj["history"] = h;
    }
    trackers.push_back(tj);
  }
  j["trackers"] = trackers;
  j["solution"] = solution_json(s.solution());
  j["solutions_sent"] = s.sent_count();
  if (s.sent_count() > 0) j["sent"] = solution_json(s.sent_solution());
  return j;
}
}  // namespace

std::string sensors_json(Topology& topo, bool history) {
  if (topo.sensors() == nullptr) return "{}";
  return sensors_object(topo, history).dump();
}

std::string summary_json(Topology& topo) {
  const auto& k = topo.kernel();
  nlohmann::ordered_json j;
  j["ticks"] = k.ticks();
  j["sim_time_s"] = static_cast<double>(k.sim_time_ns()) / 1e9;
  j["rate_hz"] = k.rate_hz();
  j["overruns"] = k.stats().overruns;
  j["skipped_slots"] = k.stats().skipped_slots;
  j["max_lateness_us"] = k.stats().max_lateness_ns / 1000;
  j["mean_lateness_us"] = k.ticks() ? std::round(static_cast<double>(k.stats().lateness_total_ns) /
                                                 static_cast<double>(k.ticks()) / 10.0) / 100.0
                                    : 0.0;
  // Percentiles beside cyclictest's (whole microseconds; 6 % bins above 32 us).
  j["lateness_us"] = {{"p50", k.stats().lateness_quantile_us(0.50)},
                      {"p99", k.stats().lateness_quantile_us(0.99)},
                      {"p999", k.stats().lateness_quantile_us(0.999)},
                      {"max", k.stats().max_lateness_ns / 1000}};
  j["max_tick_us"] = k.stats().max_tick_ns / 1000;
  j["max_tick_cpu_us"] = k.stats().max_tick_cpu_ns / 1000;
  j["allocs_after_freeze"] = k.allocs_after_freeze().allocs;
  j["frees_after_freeze"] = k.allocs_after_freeze().frees;
  j["inputs"] = k.inputs();
  j["max_inputs_per_tick"] = k.stats().max_inputs_per_tick;
  nlohmann::ordered_json rejected = nlohmann::ordered_json::object();
  const auto& r = k.rejections();
  for (size_t i = 0; i < r.size(); ++i) {
    const auto id = static_cast<kernel::ReasonId>(i);
    if (r.count_of(id) > 0) rejected[std::string(r.name(id))] = r.count_of(id);
  }
  j["rejected"] = rejected;
  nlohmann::ordered_json phases = nlohmann::ordered_json::object();
  for (size_t p = 0; p < kernel::kPhaseCount; ++p) {
    phases[std::string(kernel::kPhaseNames[p])] = {
        {"max_us", static_cast<double>(k.stats().phase[p].max_ns) / 1000.0},
        {"mean_us", k.ticks() ? static_cast<double>(k.stats().phase[p].total_ns) / 1000.0 /
                                    static_cast<double>(k.ticks())
                              : 0.0}};
  }
  j["phase_time"] = phases;
  // CPU per phase (thread CPU clock) on the sampled ticks (one in kCpuSampleEvery): the
  // cost of each phase on a simulated clock too, where phase_time has no wall time to show.
  const auto& ks = k.stats();
  nlohmann::ordered_json phase_cpu = nlohmann::ordered_json::object();
  for (size_t p = 0; p < kernel::kPhaseCount; ++p) {
    phase_cpu[std::string(kernel::kPhaseNames[p])] = {
        {"max_us", static_cast<double>(ks.phase_cpu[p].max_ns) / 1000.0},
        {"mean_us", ks.cpu_samples ? static_cast<double>(ks.phase_cpu[p].total_ns) / 1000.0 /
                                         static_cast<double>(ks.cpu_samples)
                                   : 0.0}};
  }
  j["phase_cpu"] = phase_cpu;
  j["cpu_sampled_ticks"] = ks.cpu_samples;
  j["mean_tick_cpu_us"] = ks.cpu_samples ? static_cast<double>(ks.cpu_sampled_total_ns) / 1000.0 /
                                               static_cast<double>(ks.cpu_samples)
                                         : 0.0;
  // The kernel thread's whole CPU time over the run (sleeps and wake-ups included) per tick.
  j["kernel_cpu_per_tick_us"] =
      k.ticks() ? static_cast<double>(k.run_cpu_ns()) / 1000.0 / static_cast<double>(k.ticks()) : 0.0;
  nlohmann::ordered_json hist = nlohmann::ordered_json::array();
  for (size_t b = 0; b < k.stats().lateness_hist.size(); ++b) {
    const uint64_t n = k.stats().lateness_hist[b];
    if (n == 0) continue;
    std::string label = b < kernel::kLatenessBucketsUs.size()
                            ? "<" + std::to_string(kernel::kLatenessBucketsUs[b]) + "us"
                            : ">=" + std::to_string(kernel::kLatenessBucketsUs.back()) + "us";
    hist.push_back({{"bucket", label}, {"ticks", n}});
  }
  j["lateness_histogram"] = hist;
  // Always present (a stable name): all false when real-time set-up was not asked for
  // (batch, replay, --no-realtime), with "requested" saying which.
  {
    const hal::RealtimeResult none;
    const hal::RealtimeResult& rt = topo.realtime ? *topo.realtime : none;
    j["realtime"] = {{"requested", topo.realtime.has_value()},
                     {"memory_locked", rt.memory_locked},
                     {"fifo", rt.fifo},
                     {"pinned", rt.pinned},
                     {"host_interference", rt.host_interference}};
  }
  {
    const hal::MemoryUse mem = hal::memory_use();
    j["startup_ms"] = std::round(topo.startup_ms * 100.0) / 100.0;
    j["rss_mb"] = std::round(mem.rss_mb * 10.0) / 10.0;
    j["peak_rss_mb"] = std::round(mem.peak_rss_mb * 10.0) / 10.0;
  }
  if (auto* v = topo.verifier()) {
    j["replay_checked_ticks"] = v->checked_ticks();
    j["replay_diverged"] = v->diverged();
    // A log cut short replays its complete ticks; the summary says so and where it ended.
    j["replay_partial"] = !v->log().complete;
    if (!v->log().end_note.empty()) j["replay_log_end"] = v->log().end_note;
  }
  if (auto* log = topo.log()) {
    j["log_dropped_records"] = log->dropped_records();
    j["log_write_failed"] = log->write_failed();
  }
  add_dis(j, topo);
  {
    namespace crew = kernel::crew;
    auto& arb = topo.crew();
    const crew::MasterState& m = arb.last_master();
    nlohmann::ordered_json c;
    nlohmann::ordered_json holders = nlohmann::ordered_json::object();
    for (const auto& ri : crew::kRoles) {
      const crew::StationId h = m.holder[static_cast<size_t>(ri.role)];
      if (h == crew::kAutohelmHolder) {
        holders[std::string(ri.name)] = "autohelm";
      } else if (h == crew::kNoStation) {
        holders[std::string(ri.name)] = nullptr;
      } else {
        holders[std::string(ri.name)] = h;
      }
    }
    c["holders"] = holders;
    c["bench_mode"] = arb.bench_mode();
    c["keys"] = arb.config().keys_loaded ? arb.config().keys_path : "";
    c["stations"] = arb.config().keys.size();
    c["autohelm_engaged"] = arb.autohelm_engaged();
    c["autohelm_ticks"] = arb.ticks_autohelm();
    c["helm_free_ticks"] = arb.ticks_helm_free();
    c["handovers"] = arb.handovers();
    c["stations_lost"] = arb.stations_lost();
    c["reliefs_expired"] = arb.reliefs_expired();
    nlohmann::ordered_json reliefs = nlohmann::ordered_json::object();
    for (const auto& ri : crew::kRoles) {
      const auto& rr = arb.last_relief(ri.role);
      if (rr.from == crew::kNoStation) continue;
      reliefs[std::string(ri.name)] = {{"from", rr.from},
                                       {"to", rr.to},
                                       {"asked_at_s", static_cast<double>(rr.asked_ns) * 1e-9},
                                       {"granted_at_s", static_cast<double>(rr.granted_ns) * 1e-9}};
    }
    c["reliefs"] = reliefs;  // the last relief of each role: who asked and when
    nlohmann::ordered_json alarms = nlohmann::ordered_json::array();
    if (m.alarms & crew::kAlarmConsoleLost) alarms.push_back("console_lost");
    if (m.alarms & crew::kAlarmInputsRefused) alarms.push_back("inputs_refused");
    if (m.alarms & crew::kAlarmAutohelmEngaged) alarms.push_back("autohelm_engaged");
    if (m.alarms & crew::kAlarmBenchMode) alarms.push_back("bench_mode");
    if (m.alarms & crew::kAlarmNoKeys) alarms.push_back("no_keys");
    if (m.alarms & crew::kAlarmLogWriteFailed) alarms.push_back("log_write_failed");
    if (m.alarms & crew::kAlarmOwnShipHit) alarms.push_back("own_ship_hit");
    if (m.alarms & crew::kAlarmDisSendFailed) alarms.push_back("dis_send_failed");
    if (m.alarms & crew::kAlarmDeadlineMissed) alarms.push_back("deadline_missed");
    if (m.alarms & crew::kAlarmCanBusOff) alarms.push_back("can_bus_off");
    c["alarms"] = alarms;
    c["ordered"] = {{"course_deg", m.ordered_course_deg}, {"depth_m", m.ordered_depth_m},
                    {"speed_kn", m.ordered_speed_kn}};
    c["actual"] = {{"course_deg", m.course_deg}, {"depth_m", m.depth_m}, {"speed_kn", m.speed_kn}};
    nlohmann::ordered_json controls = nlohmann::ordered_json::object();
    for (const auto& fi : kernel::kFields) {
      const double v = m.controls[static_cast<size_t>(fi.field)];
      if (fi.kind == kernel::FieldKind::kEnum && v >= 0 && static_cast<size_t>(v) < fi.values.size()) {
        controls[std::string(fi.name)] = std::string(fi.values[static_cast<size_t>(v)]);
      } else {
        controls[std::string(fi.name)] = v;
      }
    }
    c["controls"] = controls;
    j["crew"] = c;
  }
  {
    // CAN consoles: the decoder's figures (deterministic) and, on a live bus, the I/O
    // thread's counters (not part of the state hash).
    const auto& cc = topo.can();
    nlohmann::ordered_json c;
    c["frames_in"] = cc.frames_in();
    c["frames_accepted"] = cc.frames_accepted();
    c["frames_coalesced"] = cc.frames_coalesced();
    c["frames_out"] = topo.can_out().frames_out();
    c["error_frames"] = cc.error_frames();
    c["bus_off_events"] = cc.bus_off_events();
    c["bus_state"] = hal::bus_state_name(cc.bus_state());
    // A remote bridge's own report of its bus (cannelloni error frames): advisory.
    c["remote_bus"] = {{"advisory", true},
                       {"state", hal::bus_state_name(cc.remote_bus_state())},
                       {"reason", panels_can::remote_bus_reason_name(cc.remote_bus_reason())},
                       {"error_frames", cc.remote_error_frames()},
                       {"bus_off_reports", cc.remote_bus_off_reports()}};
    nlohmann::ordered_json st = nlohmann::ordered_json::object();
    for (uint8_t id = 1; id < 16; ++id) {
      const auto& s = cc.station(id);
      if (s.frames == 0 && s.refused == 0) continue;
      st[std::to_string(id)] = {{"frames", s.frames}, {"refused", s.refused}, {"heartbeats", s.heartbeats},
                                {"console_kind", s.console_kind}};
    }
    c["stations"] = st;
    if (auto* rp = topo.can_replay()) c["replay"] = {{"frames", rp->size()}, {"released", rp->released()}};
    if (auto* bus = topo.can_bus()) {
      const auto& p = bus->port().counters();
      const auto& b = bus->counters();
      c["bus"] = {{"spec", topo.config().can.bus},
                  {"interface", bus->port().name()},
                  {"state", hal::bus_state_name(bus->port().state())},
                  {"rx_frames", p.rx_frames.load()},
                  {"rx_error_frames", p.rx_error_frames.load()},
                  {"rx_remote_error_frames", p.rx_remote_error_frames.load()},
                  {"remote_state", hal::bus_state_name(bus->port().remote_state())},
                  {"remote_bus_off", p.remote_bus_off.load()},
                  {"rx_filtered", p.rx_filtered.load()},
                  {"rx_malformed", p.rx_malformed.load()},
                  {"rx_os_dropped", p.rx_os_dropped.load()},
                  {"rx_seq_gaps", p.rx_seq_gaps.load()},
                  {"rx_foreign", p.rx_foreign.load()},
                  {"rx_ring_dropped", b.rx_ring_dropped.load()},
                  {"tx_frames", p.tx_frames.load()},
                  {"tx_queue_full", p.tx_queue_full.load()},
                  {"tx_errors", p.tx_errors.load()},
                  {"tx_ring_dropped", b.tx_ring_dropped.load()},
                  {"tx_dropped", b.tx_dropped.load()},
                  {"tx_replaced", b.tx_replaced.load()},
                  {"tx_policy", hal::tx_policy_name(bus->config().tx_policy)},
                  {"bus_off", p.bus_off.load()},
                  {"restarts", p.restarts.load()},
                  {"log_lines", b.log_lines.load()}};
    }
    j["can"] = c;
  }
  if (topo.sensors() != nullptr) j["sensors"] = sensors_object(topo, false);
  if (topo.weapons() != nullptr) j["weapons"] = weapons_object(topo);
  if (auto* dds = topo.dds()) {
    const auto s = dds->stats();
    nlohmann::ordered_json d;
    nlohmann::ordered_json topics = nlohmann::ordered_json::object();
    for (const auto& ti : net::dds::kTopics) {
      const auto i = static_cast<size_t>(ti.topic);
      if (ti.topic == net::dds::Topic::kControlInput) continue;
      topics[std::string(ti.short_name)] = {{"handed_off", s.handed_off[i]},
                                            {"written", s.written[i]},
                                            {"ring_dropped", s.ring_dropped[i]}};
    }
    d["domain_id"] = dds->config().domain_id;
    d["topics"] = topics;
    d["write_errors"] = s.write_errors;
    d["control_received"] = s.control_received;
    d["control_delivered"] = s.control_delivered;
    d["control_dropped"] = s.control_dropped;
    // Each publisher's (DDS writer's) share of the ControlInput ring (issue 15 item 6).
    d["control_dropped_share"] = s.control_dropped_share;
    d["control_publishers"] = s.control_publishers;
    d["control_publishers_overflow"] = s.control_publishers_overflow;
    nlohmann::ordered_json pubs = nlohmann::ordered_json::array();
    for (size_t slot = 0; slot < s.publisher.size(); ++slot) {
      const auto& p = s.publisher[slot];
      if (p.received == 0) continue;
      pubs.push_back({{"slot", slot},
                      {"received", p.received},
                      {"delivered", p.delivered},
                      {"dropped_share", p.dropped_share},
                      {"dropped_ring", p.dropped_ring},
                      {"pending", p.pending},
                      {"max_latency_ms", static_cast<double>(p.max_latency_ns) * 1e-6},
                      {"max_gap_ms", static_cast<double>(p.max_gap_ns) * 1e-6}});
    }
    d["control_by_publisher"] = pubs;
    d["remote_disposed"] = s.remote_disposed;
    // How dds-pub was released (issue 16 item 4): at the kernel's deadline on its CPU
    // (pub_released, no system call in emit) or by a wake from emit (pub_wakes, the fallback).
    d["publisher_cpu"] = dds->config().publisher_cpu == net::dds::PublisherCpu::kKernel ? "kernel" : "any";
    d["pub_cpu"] = s.pub_cpu;
    d["pub_released"] = s.pub_released;
    d["pub_wakes"] = s.pub_wakes;
    d["pub_repins"] = s.pub_repins;
    j["dds"] = d;
  }
  if (auto* v = topo.vehicle()) {
    const auto& st = v->state();
    const auto e = dynamics::euler_zyx(st.q_ned_body);
    constexpr double kDeg = 3.14159265358979323846 / 180.0;
    j["vehicle"] = {{"name", topo.config().vehicle.vehicle.name},
                    {"file", topo.config().vehicle.file},
                    {"embedded", topo.config().vehicle.embedded},
                    {"north_m", st.pos_ned_m.x()},
                    {"east_m", st.pos_ned_m.y()},
                    {"depth_m", st.pos_ned_m.z()},
                    {"heading_deg", e.heading_rad / kDeg},
                    {"pitch_deg", e.pitch_rad / kDeg},
                    {"roll_deg", e.roll_rad / kDeg},
                    {"speed_mps", st.nu.head<3>().norm()},
                    {"rpm", st.rpm},
                    {"mbt_fwd_level", st.mbt_fwd_level},
                    {"mbt_aft_level", st.mbt_aft_level},
                    {"freeboard_m", v->model().freeboard_m(st)},
                    {"fault", v->fault()}};
  }
  j["state_hash"] = hex64(k.state_hash());
  // Every string above is ours or escaped; replace (never throw) if one ever is not.
  return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

std::string check_file(const std::string& path, const std::string& text, config::FileBundle& files,
                       config::Diagnostics& diag) {
  if (config::looks_like_vehicle(text)) {
    (void)config::load_vehicle(text, path, diag);
    return "vehicle";
  }
  if (config::looks_like_scenario(text)) {
    auto sc = config::load_scenario(text, path, diag);
    if (sc && !sc->vehicle.empty()) (void)load_vehicle_file(sc->vehicle, files, diag);
    return "scenario";
  }
  if (config::looks_like_key_file(text)) {  // issue 15 items 13 and 15: checked as a key file
    std::vector<kernel::crew::StationKey> keys;
    std::string err;
    if (!config::read_key_file(path, keys, err)) diag.error(path, 0, "", err);
    return "crew key file";
  }
  if (config::looks_like_crew_config(text)) {
    config::check_crew_config(text, path, diag);
    return "crew configuration";
  }
  // The data files a vehicle or run names (issue 10, 11): each by the table only it has.
  const auto has_table = [&text](const char* name, bool array) {
    const std::regex re(std::string("(^|\n)[ \t]*\\[") + (array ? "\\[" : "") + name + (array ? "\\]" : "") +
                        "\\]");
    return std::regex_search(text, re);
  };
  if (config::looks_like_sensors(text)) {
    kernel::sensors::SensorsConfig cfg;
    (void)config::load_sensors_file(text, path, diag, cfg);
    return "sensors file";
  }
  if (has_table("torpedo", false)) {
    kernel::weapons::TorpedoSpec spec;
    (void)config::load_torpedo_file(text, path, diag, spec);
    return "torpedo file";
  }
  if (has_table("missile", false)) {
    // A Harpoon has a seeker (seeker_enable, ...); a Tomahawk flies a mission's waypoints.
    const bool harpoon = std::regex_search(text, std::regex("(^|\n)[ \t]*seeker_enable[ \t]*="));
    kernel::weapons::MissileSpec spec;
    (void)config::load_missile_file(text, path, diag, spec, harpoon);
    return harpoon ? "missile file (Harpoon)" : "missile file (Tomahawk)";
  }
  if (has_table("waypoints", true)) {
    kernel::weapons::Mission m;
    (void)config::load_mission_file(text, path, diag, dynamics::NedOrigin(), m);
    return "mission file";
  }
  (void)read_run_config(text, path, files, diag);
  return "run configuration";
}

}  // namespace keel::app
