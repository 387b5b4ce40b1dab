#include "config/scenario.hpp"

#include <algorithm>
#include <iterator>
#include <regex>

#include "config/scenario_crew.hpp"
#include "kernel/crew/wire.hpp"

namespace keel::config {

bool looks_like_scenario(const std::string& text) {
  static const std::regex re("(^|\n)[ \t]*duration_s[ \t]*=");
  return std::regex_search(text, re);
}

std::optional<Scenario> load_scenario(const std::string& text, const std::string& file, Diagnostics& diag) {
  const size_t before = diag.lines().size();
  auto doc = Document::parse_text(text, file, diag);
  if (!doc) return std::nullopt;
  Table root = doc->root();
  Scenario sc;
  sc.file = file;
  sc.vehicle = root.string("vehicle", std::string{});
  sc.description = root.string("description", std::string{});
  sc.duration_s = root.number("duration_s", 1e-3, 30.0 * 86400.0);
  sc.rate_hz = root.number("rate_hz", 10.0, 1000.0, 10.0);
  sc.output_interval_s = root.number("output_interval_s", 0.0, 86400.0, 0.0);
  if (auto in = root.table("initial", false)) {
    const std::pair<double, double> ranges[] = {{-1e7, 1e7}, {-1e7, 1e7}, {-50, 11000}, {-180, 180},
                                                {-90, 90},   {0, 360},    {-20, 30},    {-1e4, 1e4},
                                                {0, 1},      {0, 1}};
    size_t k = 0;
    for (const char* key : kInitialKeys) {
      if (in->has(key)) sc.initial.emplace_back(key, in->number(key, ranges[k].first, ranges[k].second));
      ++k;
    }
    in->finish();
  }
  if (auto sea = root.table("sea", false)) {
    if (sea->has("state")) sc.sea.emplace_back("state", static_cast<double>(sea->integer("state", 0, 9)));
    if (sea->has("seed")) {
      sc.sea.emplace_back("seed", static_cast<double>(sea->integer("seed", 0, int64_t{1} << 53)));
    }
    if (sea->has("wind_from_deg")) sc.sea.emplace_back("wind_from_deg", sea->number("wind_from_deg", 0.0, 360.0));
    if (sea->has("gamma")) sc.sea.emplace_back("gamma", sea->number("gamma", 1.0, 7.0));
    sea->finish();
  }
  bool previous_timed = true;
  double previous_t_s = 0.0;
  for (auto& o : root.tables("orders")) {
    ScenarioOrder ord;
    ord.line = o.line();
    if (o.has("when")) {
      if (o.has("t_s")) {
        o.error("t_s", "an order has t_s or when, not both");
        o.accept("t_s");
      }
      if (auto w = o.table("when")) {
        size_t n = 0;
        for (size_t k = 1; k < std::size(kTriggerNames); ++k) {
          if (!w->has(kTriggerNames[k])) continue;
          ++n;
          ord.when = static_cast<TriggerKind>(k);
          const double lim = ord.when == TriggerKind::kAfterS ? sc.duration_s : 1e6;
          ord.when_value = w->number(kTriggerNames[k], ord.when == TriggerKind::kAfterS ? 0.0 : -lim, lim);
        }
        if (n != 1) {
          o.error("when", "needs exactly one condition: heading_change_deg, pitch_deg, depth_m, "
                          "depth_change_m, speed_mps, yaw_rate_dps or after_s");
        }
        w->finish();
      }
    } else {
      ord.t_s = o.number("t_s", 0.0, sc.duration_s);
    }
    for (const auto& fi : kernel::kFields) {
      if (!o.has(fi.name)) continue;
      double v = 0;
      switch (fi.kind) {
        case kernel::FieldKind::kNumber:
          // The vehicle bounds rpm and the surfaces (issue 14: the arbiter takes their ranges
          // from the vehicle file; an order beyond them is clamped and counted at run time), so
          // the scenario accepts any finite order for those; the others keep their field range.
          if (fi.field == kernel::Field::kRpm || fi.field == kernel::Field::kRudderDeg ||
              fi.field == kernel::Field::kSternPlanesDeg || fi.field == kernel::Field::kFairwaterPlanesDeg) {
            v = o.number(fi.name, -1e6, 1e6);
          } else {
            v = o.number(fi.name, fi.min, fi.max);
          }
          break;
        case kernel::FieldKind::kBool:
          v = o.boolean(fi.name) ? 1.0 : 0.0;
          break;
        case kernel::FieldKind::kEvent:
          if (!o.boolean(fi.name)) o.error(fi.name, "an event is ordered with true (false orders nothing)");
          v = 1.0;
          break;
        case kernel::FieldKind::kEnum: {
          std::vector<std::string_view> allowed(fi.values.begin(), fi.values.end());
          v = static_cast<double>(o.choice(fi.name, allowed));
          break;
        }
      }
      ord.fields.emplace_back(fi.field, v);
    }
    if (ord.fields.empty()) {
      o.error("t_s", "an order needs at least one control field (rudder_deg, stern_planes_deg, "
                     "fairwater_planes_deg, rpm, eot, mbt_vent_fwd, mbt_vent_aft, blow, ...)");
    }
    read_order_crew_keys(o, ord.crew);
    o.finish();
    if (ord.when != TriggerKind::kNone) {
      if (ord.crew.station != kernel::crew::kScenarioStation) {
        o.error("station", "a triggered order (when) is station 0's (the scenario's own); "
                           "crew stations' orders are timed");
      }
      sc.triggered.push_back({ord, previous_timed, previous_t_s});
      previous_timed = false;
    } else {
      previous_timed = true;
      previous_t_s = ord.t_s;
      sc.orders.push_back(std::move(ord));
    }
  }
  for (auto& c : root.tables("contacts")) {
    ScenarioContact k;
    k.line = c.line();
    k.marking = c.string("marking");
    if (k.marking.empty() || k.marking.size() > 11) c.error("marking", "1..11 ASCII characters");
    const std::string type = c.string("entity_type");
    {
      static const std::regex re("^[0-9]{1,5}(\\.[0-9]{1,5}){1,6}$");
      if (!std::regex_match(type, re)) {
        c.error("entity_type", "'" + type + "': kind.domain.country.category[.sub[.specific[.extra]]] (SISO-REF-010)");
      } else {
        size_t i = 0, at = 0;
        const uint32_t maxv[7] = {255, 255, 65535, 255, 255, 255, 255};
        while (at <= type.size() && i < 7) {
          const size_t dot = type.find('.', at);
          const std::string part = type.substr(at, dot == std::string::npos ? std::string::npos : dot - at);
          const unsigned long v = std::stoul(part);
          if (v > maxv[i]) c.error("entity_type", "'" + type + "': field " + std::to_string(i + 1) + " out of range");
          k.type[i++] = static_cast<uint32_t>(v);
          if (dot == std::string::npos) break;
          at = dot + 1;
        }
      }
    }
    k.force_id = static_cast<uint8_t>(c.integer("force_id", 0, 255, 2));
    if (c.has("lat_deg") || c.has("lon_deg")) {
      k.has_latlon = true;
      k.lat_deg = c.number("lat_deg", -89.0, 89.0);
      k.lon_deg = c.number("lon_deg", -180.0, 180.0);
    } else {
      k.north_m = c.number("north_m", -2e6, 2e6);
      k.east_m = c.number("east_m", -2e6, 2e6);
    }
    k.depth_m = c.number("depth_m", 0.0, 1000.0, 0.0);
    k.course_deg = c.number("course_deg", 0.0, 360.0);
    k.speed_kn = c.number("speed_kn", 0.0, 60.0);
    k.turn_rate_deg_s = c.number("turn_rate_deg_s", 0.01, 30.0, 1.0);
    k.heartbeat_s = c.number("heartbeat_s", 0.1, 30.0, 1.0);
    for (auto& w : c.tables("waypoints")) {
      k.waypoints.emplace_back(w.number("north_m", -2e6, 2e6), w.number("east_m", -2e6, 2e6));
      w.finish();
    }
    c.finish();
    sc.contacts.push_back(std::move(k));
  }
  if (sc.contacts.size() > 1000) root.error("contacts", "at most 1000 scenario contacts");
  read_claims_and_faults(root, sc.crew);
  read_scenario_checks(root, file, sc.duration_s, sc.checks);
  root.finish();
  std::stable_sort(sc.orders.begin(), sc.orders.end(),
                   [](const ScenarioOrder& a, const ScenarioOrder& b) { return a.t_s < b.t_s; });
  if (diag.lines().size() != before) return std::nullopt;
  return sc;
}

std::vector<uint8_t> encode_scenario_order(const ScenarioOrder& order) {
  kernel::crew::CrewMessage msg;
  msg.type = kernel::crew::MessageType::kControl;
  msg.station = 0;
  msg.role = kernel::crew::kNoRole;
  msg.count = static_cast<uint8_t>(std::min(order.fields.size(), msg.fields.size()));
  for (size_t i = 0; i < msg.count; ++i) msg.fields[i] = {order.fields[i].first, order.fields[i].second};
  std::vector<uint8_t> out(4 + 9 * static_cast<size_t>(msg.count) + 16);
  const size_t n = kernel::crew::encode_order(msg, out);
  out.resize(n);
  return out;
}

}  // namespace keel::config
