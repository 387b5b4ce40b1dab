#include "app/run_config.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>

#include "config/crew_config.hpp"

namespace keel::app {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

bool read_entity_type(config::Table& t, std::string_view key, net::dis::EntityType& out) {
  if (!t.has(key)) return false;
  const std::vector<double> v = t.numbers(key, 7, 7, 0, 65535);
  if (v.size() != 7) return false;
  for (size_t i = 0; i < 7; ++i) {
    const double lim = i == 2 ? 65535 : 255;
    if (v[i] != std::floor(v[i]) || v[i] > lim) {
      t.error(key, "entity type is 7 integers [kind, domain, country, category, subcategory, specific, extra], "
                   "country 0..65535, the others 0..255");
      return false;
    }
  }
  out = {static_cast<uint8_t>(v[0]), static_cast<uint8_t>(v[1]), static_cast<uint16_t>(v[2]),
         static_cast<uint8_t>(v[3]), static_cast<uint8_t>(v[4]), static_cast<uint8_t>(v[5]),
         static_cast<uint8_t>(v[6])};
  return true;
}

void read_dis(config::Table& d, net::dis::DisConfig& c) {
  using net::dis::TransportMode;
  c.enabled = d.boolean("enabled", c.enabled);
  const int64_t version = d.integer("version", 6, 7, c.version);
  c.version = static_cast<uint8_t>(version);
  c.exercise = static_cast<uint8_t>(d.integer("exercise", 1, 255, c.exercise));
  c.id.site = static_cast<uint16_t>(d.integer("site", 1, 65534, c.id.site));
  c.id.application = static_cast<uint16_t>(d.integer("application", 1, 65534, c.id.application));
  c.id.entity = static_cast<uint16_t>(d.integer("entity", 1, 65533, c.id.entity));
  c.force_id = static_cast<uint8_t>(d.integer("force_id", 0, 255, c.force_id));
  const bool have_type = read_entity_type(d, "entity_type", c.type);
  if (!read_entity_type(d, "alt_entity_type", c.alt_type) && have_type) c.alt_type = c.type;
  c.marking = d.string("marking", c.marking);
  if (c.marking.size() > 11) d.error("marking", "at most 11 characters (DIS Entity Marking)");
  for (char ch : c.marking) {
    if (static_cast<unsigned char>(ch) < 0x20 || static_cast<unsigned char>(ch) > 0x7e) {
      d.error("marking", "printable ASCII only (character set 1)");
      break;
    }
  }
  c.capabilities = static_cast<uint32_t>(d.integer("capabilities", 0, 0xFFFFFFFF, c.capabilities));
  c.lights_when_surfaced = d.boolean("lights_when_surfaced", c.lights_when_surfaced);
  c.dr_algorithm = static_cast<uint8_t>(d.integer("dr_algorithm", 1, 9, c.dr_algorithm));
  c.position_threshold_m = d.number("position_threshold_m", 0.01, 1000.0, c.position_threshold_m);
  c.orientation_threshold_rad =
      d.number("orientation_threshold_deg", 0.01, 180.0, c.orientation_threshold_rad / kDeg) * kDeg;
  c.heartbeat_s = d.number("heartbeat_s", 0.1, 3600.0, c.heartbeat_s);
  c.timeout_multiplier = d.number("timeout_multiplier", 1.0, 100.0, c.timeout_multiplier);
  c.remote_capacity = static_cast<uint32_t>(d.integer("remote_capacity", 10'000, 1 << 20, c.remote_capacity));
  c.max_pdus_per_tick = static_cast<uint32_t>(d.integer("max_pdus_per_tick", 1, 4096, c.max_pdus_per_tick));
  if (d.has("simulation_manager")) {
    const std::vector<double> m = d.numbers("simulation_manager", 2, 2, 1, 65535);
    if (m.size() == 2 && (m[0] != std::floor(m[0]) || m[1] != std::floor(m[1]) || m[0] > 65534)) {
      d.error("simulation_manager", "[site, application] of the simulation manager: site 1..65534, "
                                    "application 1..65535 (65535: any application of that site)");
    } else if (m.size() == 2) {
      c.siman_manager_set = true;
      c.siman_site = static_cast<uint16_t>(m[0]);
      c.siman_application = static_cast<uint16_t>(m[1]);
    }
  }
  c.resync_s = d.number("resync_s", 0.05, 3600.0, c.resync_s);
  c.resync_updates = static_cast<uint32_t>(d.integer("resync_updates", 1, 100, c.resync_updates));
  c.mode = static_cast<TransportMode>(d.choice("mode", {"unicast", "broadcast", "multicast"}, 0));
  const std::string address = d.string("address", "127.0.0.1:3000");
  if (!net::dis::parse_endpoint(address, c.destination)) {
    d.error("address", "'" + address + "' is not HOST:PORT with a numeric IPv4 host and a port 1..65535");
  }
  if (c.mode == TransportMode::kMulticast && (c.destination.ipv4 >> 28) != 0xE) {
    d.error("address", "multicast mode needs a group address in 224.0.0.0/4");
  }
  const std::string listen = d.string("listen", "");
  if (listen.empty()) {
    // Loopback exercises listen on loopback; others (and every group or broadcast) on all.
    const bool loop = (c.destination.ipv4 >> 24) == 127 && c.mode == TransportMode::kUnicast;
    c.listen = {loop ? 0x7F000001u : 0u, c.destination.port};
  } else if (!net::dis::parse_endpoint(listen, c.listen)) {
    d.error("listen", "'" + listen + "' is not HOST:PORT with a numeric IPv4 host and a port 1..65535");
  }
  const std::string iface = d.string("interface", "");
  if (!iface.empty() && !net::dis::parse_ipv4(iface, c.interface_ipv4)) {
    d.error("interface", "'" + iface + "' is not a numeric IPv4 address (the multicast interface's address)");
  }
  c.ttl = static_cast<uint8_t>(d.integer("ttl", 1, 255, c.ttl));
  c.multicast_loop = d.boolean("multicast_loop", c.multicast_loop);
  d.finish();
}

void read_scripted(config::Table& t, ScriptedOwnShipConfig& c) {
  c.enabled = t.boolean("enabled", c.enabled);
  c.north_m = t.number("north_m", -1e7, 1e7, c.north_m);
  c.east_m = t.number("east_m", -1e7, 1e7, c.east_m);
  c.depth_m = t.number("depth_m", -100.0, 11000.0, c.depth_m);
  c.heading_rad = t.number("heading_deg", -360.0, 360.0, c.heading_rad / kDeg) * kDeg;
  for (config::Table leg : t.tables("leg")) {
    ScriptedLeg l;
    l.duration_s = leg.number("duration_s", 0.001, 1e6);
    l.speed_mps = leg.number("speed_mps", -50.0, 50.0);
    l.turn_rate_rps = leg.number("turn_rate_dps", -90.0, 90.0, 0.0) * kDeg;
    leg.finish();
    c.legs.push_back(l);
  }
  t.finish();
}

}  // namespace

void read_sea(config::Table& t, dynamics::SeaConfig& c) {
  c.state = static_cast<int>(t.integer("state", 0, dynamics::kMaxSeaState, c.state));
  c.seed = static_cast<uint64_t>(t.integer("seed", 0, INT64_MAX, static_cast<int64_t>(c.seed)));
  c.wind_from_deg = t.number("wind_from_deg", 0.0, 360.0, c.wind_from_deg);
  c.gamma = t.number("gamma", 1.0, 7.0, c.gamma);
  t.finish();
}

RunConfig read_run_config(const std::string& text, const std::string& name,
                          config::FileBundle& files, config::Diagnostics& diag) {
  RunConfig rc;
  rc.effective_text = text;
  auto doc = config::Document::parse_text(text, name, diag);
  if (!doc) return rc;
  config::Table root = doc->root();

  if (auto k = root.table("kernel", false)) {
    rc.kernel.rate_hz = k->number("rate_hz", 10.0, 1000.0, rc.kernel.rate_hz);
    rc.kernel.max_catchup_ticks = static_cast<uint32_t>(
        k->integer("max_catchup_ticks", 0, 100, rc.kernel.max_catchup_ticks));
    if (auto err = kernel::validate(rc.kernel)) k->error("rate_hz", *err);
    k->finish();
  }
  if (auto r = root.table("realtime", false)) {
    rc.realtime.lock_memory = r->boolean("lock_memory", rc.realtime.lock_memory);
    rc.realtime.fifo_priority =
        static_cast<int>(r->integer("fifo_priority", 0, 99, rc.realtime.fifo_priority));
    rc.realtime.cpu = static_cast<int>(r->integer("cpu", -1, 1023, rc.realtime.cpu));
    r->finish();
  }
  if (auto w = root.table("world", false)) {
    rc.world.origin_lat_deg = w->number("origin_lat_deg", -89.0, 89.0, rc.world.origin_lat_deg);
    rc.world.origin_lon_deg = w->number("origin_lon_deg", -180.0, 180.0, rc.world.origin_lon_deg);
    w->finish();
  }
  if (auto s = root.table("sea", false)) read_sea(*s, rc.sea);
  if (auto d = root.table("dis", false)) read_dis(*d, rc.dis);
  if (auto s = root.table("scripted_ownship", false)) read_scripted(*s, rc.scripted_ownship);
  {
    auto c = root.table("crew", false);
    rc.crew = config::read_crew_config(c ? &*c : nullptr, files, diag);
  }
  if (auto d = root.table("dds", false)) {
    rc.dds.enabled = d->boolean("enabled", rc.dds.enabled);
    rc.dds.domain_id = static_cast<uint32_t>(d->integer("domain_id", 0, 232, rc.dds.domain_id));
    rc.dds.master_state_hz = d->number("master_state_hz", 0.0, 1000.0, rc.dds.master_state_hz);
    rc.dds.health_hz = d->number("health_hz", 0.0, 1000.0, rc.dds.health_hz);
    rc.dds.remote_entities_per_tick = static_cast<uint32_t>(
        d->integer("remote_entities_per_tick", 0, 1024, rc.dds.remote_entities_per_tick));
    rc.dds.publisher_cpu = static_cast<net::dds::PublisherCpu>(
        d->choice("publisher_cpu", {"kernel", "any"}, static_cast<size_t>(rc.dds.publisher_cpu)));
    d->finish();
  }
  read_vehicle_section(root, files, diag, rc.vehicle);
  read_sensors_section(root, files, diag, rc.sensors);
  rc.sensors.config.periscope = rc.vehicle.vehicle.periscope;
  {
    const dynamics::NedOrigin origin(rc.world.origin_lat_deg * kDeg, rc.world.origin_lon_deg * kDeg);
    read_weapons_section(root, files, diag, rc.vehicle.vehicle, origin, rc.weapons);
  }
  if (auto c = root.table("can", false)) read_can_config(*c, rc.can);
  root.finish();
  return rc;
}

}  // namespace keel::app
