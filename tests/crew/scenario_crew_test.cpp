// Scenario crew entries -> timed inputs: station 0 unauthenticated, other stations signed
// in time order with heartbeats, tampering for the refusal cases, parse errors.
#include <CppUTest/TestHarness.h>

#include "config/scenario_crew.hpp"
#include "kernel/crew/scenario_crew.hpp"
#include "tests/crew/crew_rig.hpp"

using namespace keel;
using namespace keel::kernel;
using namespace keel::kernel::crew;

namespace {
ScenarioCrewOrder order(double t, int station, uint8_t role, std::vector<FieldValue> f, Tamper tp = Tamper::kNone) {
  ScenarioCrewOrder o;
  o.t_s = t;
  o.station = static_cast<StationId>(station);
  o.role = role;
  o.fields = std::move(f);
  o.tamper = tp;
  return o;
}
ScenarioClaim claim(double t, int station, MessageType op, std::initializer_list<Role> roles) {
  ScenarioClaim c;
  c.t_s = t;
  c.station = static_cast<StationId>(station);
  c.op = op;
  for (auto r : roles) c.roles.add(r);
  return c;
}
// Feeds the timed inputs to a rig at 50 Hz (tick = first tick starting at or after at_ns).
void load(CrewRig& rig, const std::vector<TimedInput>& in) {
  for (const auto& ti : in) {
    const auto tick = static_cast<uint64_t>((ti.at_ns + 19'999'999) / 20'000'000);
    rig.add(tick, ti.kind, ti.bytes);
  }
  rig.sort_script();
}
}  // namespace

TEST_GROUP(CrewScenario) {
  std::string err;
};

TEST(CrewScenario, StationsActThroughTheAuthenticatedPath) {
  CrewRig rig({1, 2, 3});
  ScenarioCrew sc;
  sc.claims.push_back(claim(1, 0, MessageType::kRelease, {Role::kHelmsman}));
  sc.claims.push_back(claim(2, 2, MessageType::kClaim, {Role::kHelmsman}));
  sc.claims.push_back(claim(2, 1, MessageType::kClaim, {Role::kHelmsman}));
  sc.claims.push_back(claim(2, 3, MessageType::kClaim, {Role::kWeapons}));
  sc.orders.push_back(order(3, 3, static_cast<uint8_t>(Role::kWeapons), {{Field::kRudderDeg, 20}}));
  sc.orders.push_back(order(4, 1, kNoRole, {{Field::kRudderDeg, 5}}, Tamper::kForgeMac));
  auto replayed = order(5, 1, kNoRole, {{Field::kRudderDeg, 3}});
  replayed.replay_at_s = {6};
  sc.orders.push_back(replayed);
  sc.orders.push_back(order(7, 9, kNoRole, {{Field::kRudderDeg, 9}}, Tamper::kUnknownKey));
  sc.faults.push_back({10, 0, 1});
  std::vector<TimedInput> in;
  CHECK_TRUE_TEXT(build_crew_inputs(sc, rig.cfg, 15, "test.toml", in, err), err.c_str());
  for (size_t i = 1; i < in.size(); ++i) CHECK(in[i - 1].at_ns <= in[i].at_ns);
  load(rig, in);
  rig.start();
  rig.run(50 * 9);
  LONGS_EQUAL(1, rig.arb->holder(Role::kHelmsman));  // lower id won the race at t = 2
  LONGS_EQUAL(3, rig.arb->holder(Role::kWeapons));
  DOUBLES_EQUAL(3, rig.ctl.get(Field::kRudderDeg), 0);  // the authentic order
  UNSIGNED_LONGS_EQUAL(1, rig.count("crew.role_held"));
  UNSIGNED_LONGS_EQUAL(1, rig.count("crew.field_not_owned"));
  UNSIGNED_LONGS_EQUAL(1, rig.count("crew.bad_mac"));
  UNSIGNED_LONGS_EQUAL(1, rig.count("crew.replay"));
  UNSIGNED_LONGS_EQUAL(1, rig.count("crew.unknown_station"));
  rig.run(50 * 6);
  // Silenced at 10 s: lost one heartbeat timeout later; the helm falls to the autohelm.
  LONGS_EQUAL(kNoStation, rig.arb->holder(Role::kHelmsman));
  CHECK_TRUE(rig.arb->autohelm_engaged());
  CHECK(rig.arb->last_master().alarms & kAlarmConsoleLost);
  LONGS_EQUAL(3, rig.arb->holder(Role::kWeapons));  // still heartbeating
  UNSIGNED_LONGS_EQUAL(0, rig.count("crew.silenced"));  // its heartbeats stop at the source
}

TEST(CrewScenario, MissingKeyIsAConfigurationError) {
  CrewRig rig({1});
  ScenarioCrew sc;
  sc.claims.push_back(claim(2, 4, MessageType::kClaim, {Role::kOod}));
  std::vector<TimedInput> in;
  CHECK_FALSE(build_crew_inputs(sc, rig.cfg, 10, "s.toml", in, err));
  STRCMP_CONTAINS("s.toml: station 4 has no key", err.c_str());
  STRCMP_CONTAINS("keel keygen", err.c_str());
}

TEST(CrewScenario, HeartbeatsEveryPeriodUntilSilenced) {
  CrewRig rig({1});
  rig.cfg.scenario_heartbeat_period_s = 0.5;
  ScenarioCrew sc;
  sc.claims.push_back(claim(1, 1, MessageType::kClaim, {Role::kOod}));
  sc.faults.push_back({6, 0, 1});
  std::vector<TimedInput> in;
  CHECK_TRUE(build_crew_inputs(sc, rig.cfg, 20, "s.toml", in, err));
  int wire = 0, faults = 0;
  for (const auto& ti : in) {
    wire += ti.kind == InputKind::kControlInput;
    faults += ti.kind == InputKind::kFault;
    if (ti.kind == InputKind::kControlInput) CHECK(ti.at_ns < 6'000'000'000);
  }
  LONGS_EQUAL(1 + 10, wire);  // the claim, then heartbeats at 1.25, 1.75 .. 5.75 s
  LONGS_EQUAL(1, faults);
}

TEST(CrewScenario, ParsesClaimsAndFaultsWithFileLineErrors) {
  config::Diagnostics diag;
  auto doc = config::Document::parse_text(
      "[[claims]]\nt_s = 1\nstation = 2\nclaim = [\"helmsman\", \"ood\"]\n"
      "[[claims]]\nt_s = 2\nstation = 3\nassign = [\"weapons\"]\nto = 2\n"
      "[[claims]]\nt_s = 3\nstation = 2\nclaim = [\"sonar\"]\n"
      "[[claims]]\nt_s = 3\nstation = 2\nclaim = [\"ood\"]\nrelease = [\"ood\"]\n"
      "[[faults]]\nt_s = 9\nsilence_station = 2\n",
      "sc.toml", diag);
  auto root = doc->root();
  ScenarioCrew sc;
  read_claims_and_faults(root, sc);
  LONGS_EQUAL(4, sc.claims.size());
  CHECK(sc.claims[0].roles.has(Role::kOod) && sc.claims[0].roles.has(Role::kHelmsman));
  CHECK(sc.claims[1].op == MessageType::kAssign);
  LONGS_EQUAL(2, sc.claims[1].target);
  LONGS_EQUAL(1, sc.faults.size());
  LONGS_EQUAL(2, sc.faults[0].silence_station);
  const std::string t = diag.text();
  STRCMP_CONTAINS("sc.toml:13: claims[2].claim", t.c_str());  // the sonar claim
  STRCMP_CONTAINS("unknown role 'sonar'", t.c_str());
  STRCMP_CONTAINS("exactly one of", t.c_str());
}

TEST(CrewScenario, OrderKeysStationRoleTamper) {
  config::Diagnostics diag;
  auto doc = config::Document::parse_text(
      "[[orders]]\nstation = 3\nrole = \"weapons\"\ntamper = \"forge_mac\"\nreplay_at_s = [4, 5]\n"
      "[[orders]]\nrole = \"captain\"\ntamper = \"forge_mac\"\n",
      "o.toml", diag);
  auto root = doc->root();
  auto ts = root.tables("orders");
  ScenarioCrewOrder a, b;
  read_order_crew_keys(ts[0], a);
  read_order_crew_keys(ts[1], b);
  LONGS_EQUAL(3, a.station);
  LONGS_EQUAL(static_cast<int>(Role::kWeapons), a.role);
  CHECK(a.tamper == Tamper::kForgeMac);
  LONGS_EQUAL(2, a.replay_at_s.size());
  STRCMP_CONTAINS("unknown role 'captain'", diag.text().c_str());
  STRCMP_CONTAINS("only authenticated stations", diag.text().c_str());
}
