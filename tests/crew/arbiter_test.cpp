// The crew arbiter through the kernel: claims, field authority, authentication refusals,
// reliefs, heartbeat loss, the master state, determinism and the allocation contract.
#include <CppUTest/TestHarness.h>

#include <cstdlib>

#include "tests/crew/crew_rig.hpp"

using namespace keel::kernel;
using namespace keel::kernel::crew;

namespace {
constexpr uint8_t kHelm = static_cast<uint8_t>(Role::kHelmsman);
constexpr uint8_t kOodRole = static_cast<uint8_t>(Role::kOod);
constexpr uint8_t kWeap = static_cast<uint8_t>(Role::kWeapons);
constexpr auto kCI = InputKind::kControlInput;
}  // namespace

TEST_GROUP(CrewArbiter){};

TEST(CrewArbiter, WeaponsStationCannotMoveRudder) {
  CrewRig rig({1, 3});
  rig.add(1, rig.claim(3, {Role::kWeapons}));
  rig.add(2, rig.control(3, kWeap, {{Field::kRudderDeg, 15.0}, {Field::kTube, 2}}));
  rig.add(3, rig.control(3, kNoRole, {{Field::kRudderDeg, 15.0}}));
  rig.add(4, rig.control(3, kHelm, {{Field::kRudderDeg, 15.0}}));
  rig.start();
  rig.run(6);
  LONGS_EQUAL(3, rig.arb->holder(Role::kWeapons));
  DOUBLES_EQUAL(0.0, rig.ctl.get(Field::kRudderDeg), 0);
  DOUBLES_EQUAL(2.0, rig.ctl.get(Field::kTube), 0);  // its own field applied
  UNSIGNED_LONGS_EQUAL(1, rig.count("crew.field_not_owned"));  // labelled weapons, rudder field
  UNSIGNED_LONGS_EQUAL(2, rig.count("crew.not_holder"));       // unlabelled rudder; labelled helmsman
}

TEST(CrewArbiter, ScenarioStationHoldsEveryRoleAndStandsRelieved) {
  CrewRig rig({1});
  rig.add(1, InputKind::kOrder, rig.order(0, kNoRole, {{Field::kRudderDeg, 10}, {Field::kOrderedDepthM, 50}}));
  rig.add(3, rig.claim(1, {Role::kHelmsman}));
  rig.add(5, InputKind::kOrder, rig.order(0, kNoRole, {{Field::kRudderDeg, -5}}));
  rig.heartbeats(1, 4, 20);
  rig.sort_script();
  rig.start();
  rig.run(2);
  DOUBLES_EQUAL(10, rig.ctl.get(Field::kRudderDeg), 0);
  DOUBLES_EQUAL(50, rig.ctl.get(Field::kOrderedDepthM), 0);
  LONGS_EQUAL(0, rig.arb->holder(Role::kHelmsman));
  rig.run(5);
  LONGS_EQUAL(1, rig.arb->holder(Role::kHelmsman));  // relieved station 0 at once
  LONGS_EQUAL(0, rig.arb->holder(Role::kOod));
  DOUBLES_EQUAL(10, rig.ctl.get(Field::kRudderDeg), 0);  // station 0 no longer steers
  UNSIGNED_LONGS_EQUAL(1, rig.count("crew.not_holder"));
  UNSIGNED_LONGS_EQUAL(0, rig.arb->ticks_helm_free());
}

TEST(CrewArbiter, ClaimOnHeldRoleRefusedNamingTheHolder) {
  CrewRig rig({1, 2});
  rig.add(1, rig.claim(1, {Role::kHelmsman}));
  rig.add(3, rig.claim(2, {Role::kHelmsman}));
  rig.start();
  rig.run(5);
  LONGS_EQUAL(1, rig.arb->holder(Role::kHelmsman));
  UNSIGNED_LONGS_EQUAL(1, rig.count("crew.role_held"));
  Event e;
  bool found = false;
  while (rig.kernel->rejections().next_event(e)) {
    if (rig.kernel->rejections().name(e.reason) == "crew.role_held") {
      STRCMP_EQUAL("helmsman held by station 1 station-1", e.detail.data());
      LONGS_EQUAL(2, e.subject & 0xFF);          // claimant
      LONGS_EQUAL(1, (e.subject >> 16) & 0xFF);  // holder
      found = true;
    }
  }
  CHECK_TRUE(found);
  const MasterState& m = rig.arb->last_master();
  LONGS_EQUAL(2, m.stations[2].id);
  LONGS_EQUAL(0, m.stations[2].last_claim_granted);
  LONGS_EQUAL(1, m.stations[2].last_claim_holder);
}

namespace {
// Both stations claim the free helm in tick 2; `reverse` swaps their arrival order.
uint64_t race(bool reverse, StationId& winner, std::vector<StationKey>* keys_io,
              std::vector<ScriptedInput>* script_io) {
  CrewRig rig({1, 2});
  if (keys_io && !keys_io->empty()) {  // replay: same keys, same bytes
    rig.cfg.keys = *keys_io;
    rig.script.inputs = *script_io;
  } else {
    rig.add(1, InputKind::kClaim, rig.scenario_claim(0, {Role::kHelmsman}, MessageType::kRelease));
    auto a = rig.claim(1, {Role::kHelmsman});
    auto b = rig.claim(2, {Role::kHelmsman});
    rig.add(2, reverse ? b : a);
    rig.add(2, reverse ? a : b);
    rig.heartbeats(1, 3, 30);
    rig.heartbeats(2, 3, 30);
    rig.sign_pending();
    if (keys_io) {
      *keys_io = rig.keys;
      *script_io = rig.script.inputs;
    }
  }
  rig.start();
  rig.run(30);
  winner = rig.arb->holder(Role::kHelmsman);
  CHECK_EQUAL(1u, rig.count("crew.role_held"));
  return rig.kernel->state_hash();
}
}  // namespace

TEST(CrewArbiter, TwoStationsClaimingHelmInOneTickResolveByStationId) {
  StationId w1 = 0, w2 = 0;
  (void)race(false, w1, nullptr, nullptr);
  (void)race(true, w2, nullptr, nullptr);
  LONGS_EQUAL(1, w1);
  LONGS_EQUAL(1, w2);  // arrival order does not matter
}

TEST(CrewArbiter, RaceResolvesIdenticallyOnReplay) {
  std::vector<StationKey> keys;
  std::vector<ScriptedInput> script;
  StationId w1 = 0, w2 = 0;
  const uint64_t h1 = race(true, w1, &keys, &script);
  const uint64_t h2 = race(true, w2, &keys, &script);  // same keys, same bytes
  LONGS_EQUAL(w1, w2);
  UNSIGNED_LONGS_EQUAL(h1, h2);
}

TEST(CrewArbiter, ForgedReplayedAndUnknownEachRefusedAndCounted) {
  CrewRig rig({1});
  auto good = rig.wire(rig.control(1, kNoRole, {{Field::kOrderedCourseDeg, 90}}));
  auto forged = good;
  forged[forged.size() - 1] ^= 0x5A;  // last MAC byte
  forged[7] ^= 0x01;                  // and the counter, so it is not also a replay
  rig.add(1, kCI, good);
  rig.add(2, kCI, good);    // the same frame again
  rig.add(3, kCI, forged);
  // A station the key file does not know, signing with a key of its own.
  Signer stranger;
  std::string err;
  Key k{};
  CHECK_TRUE(random_key(k));
  CHECK_TRUE(stranger.configure(9, k, err));
  CrewMessage m;
  m.type = MessageType::kClaim;
  m.station = 9;
  m.counter = 1;
  m.roles.add(Role::kHelmsman);
  std::vector<uint8_t> b(kWireMaxBytes);
  b.resize(encode_wire(m, stranger, b));
  rig.add(4, kCI, b);
  rig.start();
  rig.run(6);
  UNSIGNED_LONGS_EQUAL(1, rig.count("crew.bad_mac"));
  UNSIGNED_LONGS_EQUAL(1, rig.count("crew.replay"));
  UNSIGNED_LONGS_EQUAL(1, rig.count("crew.unknown_station"));
  DOUBLES_EQUAL(0, rig.ctl.get(Field::kOrderedCourseDeg), 0);  // station 1 holds nothing
  UNSIGNED_LONGS_EQUAL(1, rig.count("crew.not_holder"));
  CHECK(rig.arb->last_master().alarms & kAlarmInputsRefused);
}

TEST(CrewArbiter, ReliefHandsHelmOverWithNoGap) {
  CrewRig rig({1, 2});
  rig.add(1, rig.claim(1, {Role::kHelmsman}));
  rig.add(10, rig.claim(2, {Role::kHelmsman}));   // "I relieve you": pending
  rig.add(20, rig.claim(1, {Role::kHelmsman}, MessageType::kRelease));  // "I stand relieved"
  rig.add(25, rig.control(2, kHelm, {{Field::kRudderDeg, -7}}));
  rig.add(26, rig.control(1, kHelm, {{Field::kRudderDeg, 7}}));  // the old helmsman: refused
  rig.heartbeats(1, 2, 40);
  rig.heartbeats(2, 11, 40);
  rig.sort_script();
  rig.start();
  rig.run(15);
  LONGS_EQUAL(1, rig.arb->holder(Role::kHelmsman));
  rig.run(10);
  LONGS_EQUAL(2, rig.arb->holder(Role::kHelmsman));
  rig.run(10);
  DOUBLES_EQUAL(-7, rig.ctl.get(Field::kRudderDeg), 0);
  UNSIGNED_LONGS_EQUAL(0, rig.arb->ticks_helm_free());   // never without a helmsman
  UNSIGNED_LONGS_EQUAL(0, rig.arb->ticks_autohelm());
  UNSIGNED_LONGS_EQUAL(2, rig.arb->handovers());          // 0 -> 1 and 1 -> 2
  UNSIGNED_LONGS_EQUAL(1, rig.count("crew.role_held"));
  UNSIGNED_LONGS_EQUAL(1, rig.count("crew.not_holder"));
}

// Issue 15 item 12: a claim refused long ago was granted on release (one slot, overwritten
// by the latest refused claim, 30 s). A request expires after relief_timeout_s; a later
// claim by another station does not displace a pending one; the relief names who asked
// and when.
TEST(CrewArbiter, StaleClaimExpiresAndALaterClaimDoesNotDisplaceAPendingOne) {
  CrewRig rig({1, 2, 3});  // 50 Hz: 1 tick = 20 ms
  rig.cfg.relief_timeout_s = 1.0;
  rig.add(1, rig.claim(1, {Role::kHelmsman}));
  rig.add(10, rig.claim(3, {Role::kHelmsman}));   // refused, pending until tick 60
  rig.add(100, rig.claim(2, {Role::kHelmsman}));  // refused, pending (3's expired)
  rig.add(105, rig.claim(3, {Role::kHelmsman}));  // refused, does not displace station 2
  rig.add(120, rig.claim(1, {Role::kHelmsman}, MessageType::kRelease));
  rig.heartbeats(1, 2, 200);
  rig.heartbeats(2, 2, 200);
  rig.heartbeats(3, 2, 200);
  rig.sort_script();
  rig.start();
  rig.run(130);
  LONGS_EQUAL(2, rig.arb->holder(Role::kHelmsman));
  UNSIGNED_LONGS_EQUAL(3, rig.count("crew.role_held"));
  UNSIGNED_LONGS_EQUAL(1, rig.arb->reliefs_expired());
  UNSIGNED_LONGS_EQUAL(0, rig.arb->ticks_helm_free());
  const auto& rr = rig.arb->last_relief(Role::kHelmsman);
  LONGS_EQUAL(1, rr.from);
  LONGS_EQUAL(2, rr.to);
  CHECK(rr.asked_ns < rr.granted_ns);
  LONGS_EQUAL(20, (rr.granted_ns - rr.asked_ns) / 20'000'000);  // asked at tick 100, granted at 120
}

TEST(CrewArbiter, AnExpiredClaimIsNotGrantedOnRelease) {
  CrewRig rig({1, 2});
  rig.cfg.relief_timeout_s = 1.0;
  rig.add(1, rig.claim(1, {Role::kHelmsman}));
  rig.add(10, rig.claim(2, {Role::kHelmsman}));  // refused; expires 50 ticks later
  rig.add(100, rig.claim(1, {Role::kHelmsman}, MessageType::kRelease));
  rig.heartbeats(1, 2, 200);
  rig.heartbeats(2, 2, 200);
  rig.sort_script();
  rig.start();
  rig.run(110);
  LONGS_EQUAL(kNoStation, rig.arb->holder(Role::kHelmsman));  // not station 2: it asked 1.8 s ago
  UNSIGNED_LONGS_EQUAL(1, rig.arb->reliefs_expired());
  LONGS_EQUAL(kNoStation, rig.arb->last_relief(Role::kHelmsman).from);
}

TEST(CrewArbiter, ReleaseAndClaimInOneTickHandOverEitherOrder) {
  for (int order = 0; order < 2; ++order) {
    CrewRig rig({1, 2});
    rig.add(1, rig.claim(2, {Role::kHelmsman}));  // 2 holds, 1 relieves it
    auto rel = rig.claim(2, {Role::kHelmsman}, MessageType::kRelease);
    auto clm = rig.claim(1, {Role::kHelmsman});
    rig.add(5, order ? rel : clm);
    rig.add(5, order ? clm : rel);
    rig.heartbeats(1, 2, 20);
    rig.heartbeats(2, 2, 20);
    rig.sort_script();
    rig.start();
    rig.run(10);
    LONGS_EQUAL(1, rig.arb->holder(Role::kHelmsman));
    UNSIGNED_LONGS_EQUAL(0, rig.arb->ticks_helm_free());
  }
}

TEST(CrewArbiter, HelmConsoleLostFallsToAutohelmWithAlarm) {
  CrewRig rig({1, 2});  // 50 Hz, heartbeat timeout 1 s = 50 ticks
  rig.add(1, rig.claim(1, {Role::kHelmsman}));
  rig.add(2, InputKind::kOrder, rig.order(0, kOodRole, {{Field::kOrderedCourseDeg, 45}, {Field::kOrderedDepthM, 30}}));
  rig.heartbeats(1, 2, 100);  // until tick 100, then silence
  rig.heartbeats(2, 1, 400);
  rig.add(200, rig.claim(2, {Role::kHelmsman}));
  rig.sort_script();
  rig.start();
  rig.run(120);
  LONGS_EQUAL(1, rig.arb->holder(Role::kHelmsman));
  CHECK_FALSE(rig.arb->autohelm_engaged());
  rig.run(40);  // last heartbeat at tick 90 + 50 ticks
  LONGS_EQUAL(kNoStation, rig.arb->holder(Role::kHelmsman));
  CHECK_TRUE(rig.arb->autohelm_engaged());
  const MasterState& m = rig.arb->last_master();
  CHECK(m.alarms & kAlarmConsoleLost);
  CHECK(m.alarms & kAlarmAutohelmEngaged);
  LONGS_EQUAL(1, m.lost_station);
  LONGS_EQUAL(kAutohelmHolder, m.holder[kHelm]);
  DOUBLES_EQUAL(45, m.ordered_course_deg, 0);  // last orders kept
  DOUBLES_EQUAL(30, m.ordered_depth_m, 0);
  UNSIGNED_LONGS_EQUAL(1, rig.arb->stations_lost());
  rig.run(50);
  LONGS_EQUAL(2, rig.arb->holder(Role::kHelmsman));  // a claim on the lost station's role: granted
  CHECK_FALSE(rig.arb->autohelm_engaged());
}

TEST(CrewArbiter, SilencedStationTimesOut) {
  CrewRig rig({1});
  rig.add(1, rig.claim(1, {Role::kHelmsman}));
  rig.heartbeats(1, 2, 300);
  std::vector<uint8_t> f(3);
  f.resize(encode_fault(Fault{FaultType::kSilenceStation, 1}, f));
  rig.add(50, InputKind::kFault, f);
  rig.sort_script();
  rig.start();
  rig.run(90);
  LONGS_EQUAL(1, rig.arb->holder(Role::kHelmsman));
  rig.run(30);
  LONGS_EQUAL(kNoStation, rig.arb->holder(Role::kHelmsman));
  CHECK(rig.count("crew.silenced") > 0);
}

TEST(CrewArbiter, OodReassignsHeldRole) {
  CrewRig rig({1, 2, 3});
  rig.add(1, rig.claim(1, {Role::kHelmsman}));
  rig.add(1, rig.claim(3, {Role::kOod}));
  rig.add(5, rig.claim(2, {Role::kHelmsman}, MessageType::kAssign, 2));   // not OOD: refused
  rig.add(6, rig.claim(3, {Role::kHelmsman}, MessageType::kAssign, 2));   // OOD: granted
  rig.heartbeats(1, 2, 20);
  rig.heartbeats(2, 2, 20);
  rig.heartbeats(3, 2, 20);
  rig.sort_script();
  rig.start();
  rig.run(10);
  LONGS_EQUAL(2, rig.arb->holder(Role::kHelmsman));
  UNSIGNED_LONGS_EQUAL(1, rig.count("crew.not_ood"));
}

TEST(CrewArbiter, OneStationMayHoldEveryRole) {
  CrewRig rig({5});
  rig.add(1, rig.claim(5, {Role::kHelmsman, Role::kOod, Role::kWeapons}));
  rig.add(2, rig.control(5, kNoRole, {{Field::kRudderDeg, 3}, {Field::kOrderedDepthM, 80}, {Field::kTube, 3}}));
  rig.start();
  rig.run(4);
  for (const auto& ri : kRoles) LONGS_EQUAL(5, rig.arb->holder(ri.role));
  DOUBLES_EQUAL(3, rig.ctl.get(Field::kRudderDeg), 0);
  DOUBLES_EQUAL(80, rig.ctl.get(Field::kOrderedDepthM), 0);
  DOUBLES_EQUAL(3, rig.ctl.get(Field::kTube), 0);
  LONGS_EQUAL(RoleSet::all().bits(), rig.arb->last_master().stations[1].roles);
}

TEST(CrewArbiter, ClaimTakesEffectAtTheTickBoundaryWhateverTheArrivalOrder) {
  CrewRig rig({1});
  rig.add(1, InputKind::kClaim, rig.scenario_claim(0, {Role::kHelmsman}, MessageType::kRelease));
  auto ctl = rig.control(1, kHelm, {{Field::kRudderDeg, 12}});
  auto clm = rig.claim(1, {Role::kHelmsman});
  // The control's counter is lower, so it must arrive first to be fresh; claims are
  // resolved before the tick's controls in any case.
  rig.add(3, ctl);
  rig.add(3, clm);
  rig.start();
  rig.run(5);
  LONGS_EQUAL(1, rig.arb->holder(Role::kHelmsman));
  DOUBLES_EQUAL(12, rig.ctl.get(Field::kRudderDeg), 0);
}

TEST(CrewArbiter, RangeRulesClampRefuseAndCount) {
  CrewRig rig({1});
  rig.add(1, InputKind::kOrder,
          rig.order(0, kNoRole, {{Field::kRudderDeg, 99}, {Field::kOrderedDepthM, 9999}, {Field::kEot, 42},
                                  {Field::kOrderedCourseDeg, -90}}));
  rig.start();
  rig.run(2);
  DOUBLES_EQUAL(30, rig.ctl.get(Field::kRudderDeg), 0);
  DOUBLES_EQUAL(0, rig.ctl.get(Field::kOrderedDepthM), 0);
  DOUBLES_EQUAL(0, rig.ctl.get(Field::kEot), 0);
  DOUBLES_EQUAL(270, rig.ctl.get(Field::kOrderedCourseDeg), 1e-12);
  UNSIGNED_LONGS_EQUAL(1, rig.count("crew.clamped"));
  UNSIGNED_LONGS_EQUAL(2, rig.count("crew.out_of_range"));
}

// Issue 15 item 7: an authenticated OOD ordering a course of -1e250 (and an azimuth of
// 1e19) had it wrapped through undefined behaviour and accepted. Now each is refused and
// counted as crew.out_of_range, and the last good order stands.
TEST(CrewArbiter, AbsurdCourseFromAnAuthenticatedOodIsRefusedAndCounted) {
  CrewRig rig({2});
  rig.add(1, rig.claim(2, {Role::kOod}));
  rig.add(3, rig.control(2, kOodRole, {{Field::kOrderedCourseDeg, 45}}));
  rig.add(5, rig.control(2, kOodRole, {{Field::kOrderedCourseDeg, -1e250}}));
  rig.add(6, rig.control(2, kOodRole, {{Field::kPeriscopeAzimuthDeg, 1e19}}));
  rig.add(7, rig.control(2, kOodRole, {{Field::kOrderedCourseDeg, 3610}}));
  rig.heartbeats(2, 2, 20);
  rig.sort_script();
  rig.start();
  rig.run(10);
  LONGS_EQUAL(2, rig.arb->holder(Role::kOod));
  DOUBLES_EQUAL(45, rig.ctl.get(Field::kOrderedCourseDeg), 0);
  DOUBLES_EQUAL(0, rig.ctl.get(Field::kPeriscopeAzimuthDeg), 0);
  UNSIGNED_LONGS_EQUAL(3, rig.count("crew.out_of_range"));
}

TEST(CrewArbiter, ScenarioInputsFromOtherStationsNeedBenchMode) {
  {
    CrewRig rig({1});
    rig.add(1, InputKind::kClaim, rig.scenario_claim(1, {Role::kHelmsman}, MessageType::kClaim));
    rig.start();
    rig.run(3);
    UNSIGNED_LONGS_EQUAL(1, rig.count("crew.unauthenticated"));
    LONGS_EQUAL(0, rig.arb->holder(Role::kHelmsman));
    CHECK_FALSE(rig.arb->last_master().alarms & kAlarmBenchMode);
  }
  {
    CrewRig rig({1}, /*bench=*/true);
    rig.add(1, InputKind::kClaim, rig.scenario_claim(1, {Role::kHelmsman}, MessageType::kClaim));
    rig.start();
    rig.run(3);
    LONGS_EQUAL(1, rig.arb->holder(Role::kHelmsman));
    CHECK(rig.arb->last_master().alarms & kAlarmBenchMode);
  }
}

TEST(CrewArbiter, AutohelmEngagedByOodRefusesHelmInputs) {
  CrewRig rig({1, 2});
  rig.add(1, rig.claim(1, {Role::kHelmsman}));
  rig.add(1, rig.claim(2, {Role::kOod}));
  rig.add(3, rig.control(2, kOodRole, {{Field::kAutohelm, 1}, {Field::kOrderedCourseDeg, 10}}));
  rig.add(5, rig.control(1, kHelm, {{Field::kRudderDeg, 20}}));
  rig.heartbeats(1, 2, 20);
  rig.heartbeats(2, 2, 20);
  rig.sort_script();
  rig.start();
  rig.run(8);
  CHECK_TRUE(rig.arb->autohelm_engaged());
  LONGS_EQUAL(1, rig.arb->holder(Role::kHelmsman));
  UNSIGNED_LONGS_EQUAL(1, rig.count("crew.autohelm_engaged"));
  CHECK(rig.ctl.get(Field::kRudderDeg) != 20.0);
}

TEST(CrewArbiter, MasterStateReachesEveryReaderEachTick) {
  CrewRig rig({1});
  rig.start();
  // Readers are added at configure; the rig has already frozen, so use a fresh arbiter.
  CrewRig rig2({1});
  rig2.arb = nullptr;
  rig2.add(1, InputKind::kOrder, rig2.order(0, kNoRole, {{Field::kOrderedSpeedKn, 12}}));
  rig2.arb = std::make_unique<Arbiter>(rig2.cfg, rig2.ctl, rig2.own, rig2.kernel->rejections());
  std::string err;
  CHECK_TRUE(rig2.arb->configure(err));
  MasterRing* can = rig2.arb->add_master_reader();
  MasterRing* dds = rig2.arb->add_master_reader();
  CHECK(can && dds);
  rig2.kernel->add_source(&rig2.script);
  rig2.kernel->add_component(rig2.arb.get());
  rig2.kernel->freeze();
  rig2.run(5);
  MasterState m;
  int n = 0;
  uint64_t last_gen = 0;
  while (can->pop(m)) {
    ++n;
    last_gen = m.control_generation;
  }
  LONGS_EQUAL(5, n);
  DOUBLES_EQUAL(12, m.ordered_speed_kn, 0);
  DOUBLES_EQUAL(12, m.controls[static_cast<size_t>(Field::kOrderedSpeedKn)], 0);
  CHECK(last_gen > 0);
  n = 0;
  while (dds->pop(m)) ++n;
  LONGS_EQUAL(5, n);
  MasterState box;
  CHECK(rig2.arb->master().read(box) > 0);
  UNSIGNED_LONGS_EQUAL(4, box.tick);
  LONGS_EQUAL(0, box.holder[kHelm]);
}

TEST(CrewArbiter, TenThousandTicksOfCrewTrafficAllocateNothing) {
  CrewRig rig({1, 2, 3});
  rig.add(1, rig.claim(1, {Role::kHelmsman}));
  rig.add(1, rig.claim(2, {Role::kOod}));
  rig.add(1, rig.claim(3, {Role::kWeapons}));
  for (uint64_t t = 2; t < 10'000; t += 3) {
    rig.add(t, rig.control(1, kHelm, {{Field::kRudderDeg, static_cast<double>(t % 40) - 20}}));
    rig.add(t, rig.control(2, kOodRole, {{Field::kOrderedCourseDeg, static_cast<double>(t % 360)}}));
    rig.add(t + 1, rig.control(3, kWeap, {{Field::kRudderDeg, 1}}));  // refused each time
    if (t % 300 == 2) {
      rig.add(t + 1, rig.claim(3, {Role::kHelmsman}));  // refused, pending relief
      auto bad = rig.wire(rig.heartbeat(2));
      bad[bad.size() - 1] ^= 1;
      rig.add(t + 2, kCI, bad);
    }
  }
  rig.sort_script();
  rig.start();
  rig.run(10'000);
  UNSIGNED_LONGS_EQUAL(0, rig.run_allocs);
  UNSIGNED_LONGS_EQUAL(0, rig.run_frees);
  CHECK(rig.count("crew.field_not_owned") > 3000);
  CHECK(rig.count("crew.bad_mac") > 30);
  CHECK(rig.count("crew.role_held") > 30);
}

namespace {
// A component that allocates on every tick: proves the rig's allocation count can fail.
class Leaky final : public Component {
 public:
  std::string_view name() const noexcept override { return "leaky"; }
  void step(const TickContext&) noexcept override {
    void* volatile p = std::malloc(16);
    std::free(p);
  }
};
}  // namespace

TEST(CrewArbiter, RigAllocationCountDetectsARunPhaseAllocation) {
  CHECK_TRUE(keel::alloc::active());
  CrewRig rig({1});
  Leaky leaky;
  rig.extra.push_back(&leaky);
  rig.start();
  rig.run(10);
  UNSIGNED_LONGS_EQUAL(10, rig.run_allocs);
  UNSIGNED_LONGS_EQUAL(10, rig.run_frees);
}

TEST(CrewArbiter, AssignToAStationNotHeardFromIsRefused) {
  CrewRig rig({1, 2});
  rig.add(1, rig.claim(1, {Role::kOod}));
  rig.add(3, rig.claim(1, {Role::kWeapons}, MessageType::kAssign, 2));  // station 2 never sent anything
  rig.heartbeats(1, 2, 20);
  rig.start();
  rig.run(10);
  LONGS_EQUAL(0, rig.arb->holder(Role::kWeapons));  // still station 0's
  UNSIGNED_LONGS_EQUAL(1, rig.count("crew.station_not_alive"));
}

TEST(CrewArbiter, BenchModeAdmitsAKeylessStation) {
  CrewRig rig({1}, /*bench=*/true);
  rig.add(1, InputKind::kClaim, rig.scenario_claim(42, {Role::kWeapons}, MessageType::kClaim));
  rig.add(2, InputKind::kOrder, rig.order(42, kWeap, {{Field::kTube, 4}}));
  rig.start();
  rig.run(4);
  LONGS_EQUAL(42, rig.arb->holder(Role::kWeapons));
  DOUBLES_EQUAL(4, rig.ctl.get(Field::kTube), 0);
  CHECK(rig.arb->last_master().alarms & kAlarmBenchMode);
  rig.run(60);  // it sends no heartbeats: lost after the timeout like any station
  LONGS_EQUAL(kNoStation, rig.arb->holder(Role::kWeapons));
}
