#include "config/scenario_crew.hpp"

#include <string>
#include <string_view>

namespace keel::config {

using namespace kernel::crew;

namespace {

std::string role_names() {
  std::string s;
  for (const auto& ri : kRoles) s += (s.empty() ? "" : ", ") + std::string(ri.name);
  return s;
}

Tamper read_tamper(Table& t) {
  if (!t.has("tamper")) return Tamper::kNone;
  const size_t i = t.choice("tamper", {"forge_mac", "unknown_key"});
  return i == 0 ? Tamper::kForgeMac : Tamper::kUnknownKey;
}

RoleSet read_roles(Table& t, std::string_view key) {
  RoleSet rs;
  for (const auto& n : t.strings(key)) {
    if (auto r = role_by_name(n)) {
      rs.add(*r);
    } else {
      t.error(key, "unknown role '" + n + "'; allowed: " + role_names());
    }
  }
  if (rs.empty() && t.diagnostics().ok()) t.error(key, "names no role; allowed: " + role_names());
  return rs;
}

}  // namespace

void read_order_crew_keys(Table& t, ScenarioCrewOrder& o) {
  o.station = static_cast<StationId>(t.integer("station", 0, 253, 0));
  if (t.has("role")) {
    const std::string r = t.string("role");
    if (auto role = role_by_name(r)) {
      o.role = static_cast<uint8_t>(*role);
    } else {
      t.error("role", "unknown role '" + r + "'; allowed: " + role_names());
    }
  }
  o.tamper = read_tamper(t);
  if (t.has("replay_at_s")) o.replay_at_s = t.numbers("replay_at_s", 1, 64, 0.0, 1e7);
  if (o.station == kScenarioStation && (o.tamper != Tamper::kNone || !o.replay_at_s.empty())) {
    t.error(o.tamper != Tamper::kNone ? "tamper" : "replay_at_s",
            "only authenticated stations' inputs can be tampered with or replayed; give station = 1..253");
  }
}

void read_claims_and_faults(Table& root, ScenarioCrew& out) {
  for (auto& t : root.tables("claims")) {
    ScenarioClaim c;
    c.line = t.line();
    c.t_s = t.number("t_s", 0.0, 1e7);
    c.station = static_cast<StationId>(t.integer("station", 0, 253));
    const int n = (t.has("claim") ? 1 : 0) + (t.has("release") ? 1 : 0) + (t.has("assign") ? 1 : 0);
    if (n != 1) {
      t.error(t.has("release") ? "release" : t.has("assign") ? "assign" : "claim",
              "give exactly one of claim = [roles], release = [roles], assign = [roles] (with to = N)");
      for (const char* k : {"claim", "release", "assign", "to"}) t.accept(k);
    } else if (t.has("claim")) {
      c.op = MessageType::kClaim;
      c.roles = read_roles(t, "claim");
    } else if (t.has("release")) {
      c.op = MessageType::kRelease;
      c.roles = read_roles(t, "release");
    } else {
      c.op = MessageType::kAssign;
      c.roles = read_roles(t, "assign");
      c.target = static_cast<StationId>(t.integer("to", 0, 255));
    }
    c.tamper = read_tamper(t);
    if (c.station == kScenarioStation && c.tamper != Tamper::kNone) {
      t.error("tamper", "only authenticated stations' inputs can be tampered with; give station = 1..253");
    }
    t.finish();
    out.claims.push_back(c);
  }
  for (auto& t : root.tables("faults")) {
    ScenarioFault f;
    f.line = t.line();
    f.t_s = t.number("t_s", 0.0, 1e7);
    // Exactly one of: silence_station = N (1..253), inject = "non_finite_state".
    if (t.has("inject")) {
      const std::string what = t.string("inject");
      if (what != "non_finite_state") t.error("inject", "unknown fault '" + what + "', allowed: non_finite_state");
      if (t.has("silence_station")) t.error("silence_station", "give either silence_station or inject, not both");
      f.type = FaultType::kNonFiniteState;
    } else {
      f.silence_station = static_cast<StationId>(t.integer("silence_station", 1, 253));
    }
    t.finish();
    out.faults.push_back(f);
  }
}

}  // namespace keel::config
