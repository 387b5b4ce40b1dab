// The weapons component: tubes and their orders, every refusal reason, the torpedo on a
// perfect solution, wire guidance, Harpoon and Tomahawk flights, remote detonations, the
// allocation contract and determinism.
#include <CppUTest/TestHarness.h>

#include <cstdlib>

#include "kernel/alloc_counter.hpp"
#include "kernel/crew/arbiter.hpp"
#include "tests/weapons/weapons_fixture.hpp"

using namespace weapons_test;

namespace {
// Solution by order from the own ship now, and aim on the TDC.
void enter_solution(Rig& r, double bearing_deg, double range_m, double course_deg,
                    double speed_kn) {
  r.ctl.set(Field::kTdcBearingDeg, bearing_deg);
  r.ctl.set(Field::kTdcRangeM, range_m);
  r.ctl.set(Field::kTdcCourseDeg, course_deg);
  r.ctl.set(Field::kTdcSpeedKn, speed_kn);
  r.press(Field::kTdcEnter);
}
void run_until_done(Rig& r, double max_s) {
  for (double t = 0; t < max_s && (r.w->in_flight() > 0); t += r.dt_s) r.step();
}
}  // namespace

TEST_GROUP(WeaponsTubes){};

TEST(WeaponsTubes, LoadFloodOpenFireShutReload) {
  Rig r;
  r.ctl.set(Field::kTube, 3);
  CHECK(r.w->tube_state(3) == TubeState::kEmpty);
  r.ctl.set(Field::kLoadWeapon, 0);  // torpedo
  r.press(Field::kTubeLoad);
  CHECK(r.w->tube_state(3) == TubeState::kReloading);
  UNSIGNED_LONGS_EQUAL(13, r.w->readout().stowed[1]);
  r.run_s(r.cfg.load.reload_s + 1);
  CHECK(r.w->tube_state(3) == TubeState::kLoaded);
  r.press(Field::kTubeFlood);
  CHECK(r.w->tube_state(3) == TubeState::kFlooding);
  r.run_s(r.cfg.load.flood_s + 1);
  CHECK(r.w->tube_state(3) == TubeState::kFlooded);
  r.press(Field::kTubeDoorOpen);
  r.run_s(r.cfg.load.door_s + 1);
  CHECK(r.w->tube_state(3) == TubeState::kDoorOpen);
  r.ctl.set(Field::kTorpedoCourseDeg, 90);
  r.press(Field::kTorpedoFire);
  CHECK(r.w->tube_state(3) == TubeState::kFired);
  UNSIGNED_LONGS_EQUAL(1, r.w->in_flight());
  LONGS_EQUAL(1, r.net.fires);
  r.press(Field::kTubeDoorShut);
  r.run_s(r.cfg.load.door_s + 1);
  CHECK(r.w->tube_state(3) == TubeState::kEmpty);  // drained once the door is shut
  r.press(Field::kTubeLoad);
  CHECK(r.w->tube_state(3) == TubeState::kReloading);
  UNSIGNED_LONGS_EQUAL(0, r.w->readout().refusals);
  // The readout shows every tube.
  UNSIGNED_LONGS_EQUAL(4, r.w->readout().tube_count);
  UNSIGNED_LONGS_EQUAL(static_cast<unsigned>(TubeState::kLoaded), r.w->readout().tubes[0].state);
}

TEST_GROUP(WeaponsRefusals){};

TEST(WeaponsRefusals, TubeEmpty) {
  Rig r;
  r.ctl.set(Field::kTube, 3);
  r.press(Field::kTorpedoFire);
  UNSIGNED_LONGS_EQUAL(1, r.count("weapons.tube_empty"));
  r.press(Field::kTubeFlood);
  UNSIGNED_LONGS_EQUAL(2, r.count("weapons.tube_empty"));
  UNSIGNED_LONGS_EQUAL(static_cast<unsigned>(Refusal::kTubeEmpty), r.w->readout().last_refusal);
  UNSIGNED_LONGS_EQUAL(0, r.w->in_flight());
}

TEST(WeaponsRefusals, NotFlooded) {
  Rig r;
  r.ctl.set(Field::kTube, 1);  // loaded, dry
  r.press(Field::kTorpedoFire);
  UNSIGNED_LONGS_EQUAL(1, r.count("weapons.not_flooded"));
  r.press(Field::kTubeDoorOpen);
  UNSIGNED_LONGS_EQUAL(2, r.count("weapons.not_flooded"));
  UNSIGNED_LONGS_EQUAL(static_cast<unsigned>(Refusal::kNotFlooded), r.w->readout().last_refusal);
}

TEST(WeaponsRefusals, DoorShut) {
  Rig r;
  r.ctl.set(Field::kTube, 1);
  r.press(Field::kTubeFlood);
  r.run_s(r.cfg.load.flood_s + 1);
  r.press(Field::kTorpedoFire);
  UNSIGNED_LONGS_EQUAL(1, r.count("weapons.door_shut"));
  UNSIGNED_LONGS_EQUAL(0, r.w->in_flight());
}

TEST(WeaponsRefusals, TooDeepAndTooFast) {
  Rig r;
  r.ready_tube(1);
  r.own.pos_ned_m[2] = 450;  // below the torpedo's launch depth
  r.press(Field::kTorpedoFire);
  UNSIGNED_LONGS_EQUAL(1, r.count("weapons.too_deep"));
  r.own.pos_ned_m[2] = 30;
  r.own.speed_mps = 12.0;  // above the 18 kn launch limit
  r.press(Field::kTorpedoFire);
  UNSIGNED_LONGS_EQUAL(1, r.count("weapons.too_fast"));
  UNSIGNED_LONGS_EQUAL(0, r.w->in_flight());
  r.own.speed_mps = 2.5;
  r.press(Field::kTorpedoFire);
  UNSIGNED_LONGS_EQUAL(1, r.w->in_flight());
}

TEST(WeaponsRefusals, TomahawkBelowPeriscopeDepthAndTooFast) {
  Rig r;
  r.ctl.set(Field::kTube, 3);
  r.ctl.set(Field::kLoadWeapon, 2);  // tomahawk
  r.press(Field::kTubeLoad);
  r.run_s(r.cfg.load.reload_s + 1);
  r.ready_tube(3);
  r.ctl.set(Field::kTomahawkMission, 1);
  r.press(Field::kTomahawkLaunch);  // at 30 m: deeper than the 25 m launch depth
  UNSIGNED_LONGS_EQUAL(1, r.count("weapons.too_deep"));
  r.own.pos_ned_m[2] = 18;
  r.own.speed_mps = 4.0;  // 7.8 kn: above the 5 kn launch speed
  r.press(Field::kTomahawkLaunch);
  UNSIGNED_LONGS_EQUAL(1, r.count("weapons.too_fast"));
  r.ctl.set(Field::kTomahawkMission, 5);
  r.own.speed_mps = 2.0;
  r.press(Field::kTomahawkLaunch);
  UNSIGNED_LONGS_EQUAL(1, r.count("weapons.no_mission"));
  r.ctl.set(Field::kTomahawkMission, 1);
  r.press(Field::kTomahawkLaunch);
  UNSIGNED_LONGS_EQUAL(1, r.w->in_flight());
}

TEST(WeaponsRefusals, NoSolutionAndOutOfRange) {
  Rig r;
  r.ready_tube(1);
  r.ctl.set(Field::kTorpedoAim, 1);  // on the TDC
  r.press(Field::kTorpedoFire);
  UNSIGNED_LONGS_EQUAL(1, r.count("weapons.no_solution"));
  enter_solution(r, 0, 45000, 0, 0);  // 45 km: beyond the 38 km run at 55 kn
  r.ctl.set(Field::kTorpedoSpeedKn, 55);
  r.step();
  r.press(Field::kTorpedoFire);
  UNSIGNED_LONGS_EQUAL(1, r.count("weapons.out_of_range"));
  UNSIGNED_LONGS_EQUAL(0, r.w->in_flight());
  CHECK(r.w->tube_state(1) == TubeState::kDoorOpen);  // still ready
}

TEST(WeaponsRefusals, WeaponsRoleNotHeld) {
  WeaponsConfig cfg = shipped_config();
  ControlState ctl;
  OwnShip own;
  own.pos_ned_m = {0, 0, 30};
  Rejections rej;
  crew::CrewConfig cc;
  cc.scenario_roles = crew::RoleSet();  // nobody holds any role
  crew::Arbiter arb(cc, ctl, own, rej);
  std::string err;
  (void)arb.configure(err);
  CHECK(arb.holder(crew::Role::kWeapons) == crew::kNoStation);
  WeaponsComponent w(cfg, ctl, own, nullptr, nullptr, nullptr, nullptr, &arb, rej);
  TickContext c;
  c.dt_ns = 100'000'000;
  c.dt_s = 0.1;
  ctl.set(Field::kTube, 1);
  ctl.set(Field::kTorpedoFire, 1);
  w.step(c);
  UNSIGNED_LONGS_EQUAL(1, rej.count_of("weapons.role_not_held"));
  UNSIGNED_LONGS_EQUAL(0, w.in_flight());
}

TEST(WeaponsRefusals, LoadExhaustedAndTubeBusy) {
  WeaponsConfig cfg = shipped_config();
  cfg.load.stowed[static_cast<size_t>(WeaponKind::kHarpoon)] = 1;
  cfg.load.reload_s = 1;
  Rig r(cfg);
  r.ctl.set(Field::kLoadWeapon, 1);  // harpoon
  r.ctl.set(Field::kTube, 3);
  r.press(Field::kTubeLoad);
  r.ctl.set(Field::kTube, 4);
  r.press(Field::kTubeLoad);
  UNSIGNED_LONGS_EQUAL(1, r.count("weapons.load_exhausted"));
  r.ctl.set(Field::kTube, 1);  // loaded with a torpedo
  r.press(Field::kTubeLoad);
  UNSIGNED_LONGS_EQUAL(1, r.count("weapons.tube_busy"));
  // A Harpoon order on a torpedo tube: the wrong weapon.
  r.ready_tube(1);
  r.press(Field::kHarpoonLaunch);
  UNSIGNED_LONGS_EQUAL(1, r.count("weapons.wrong_weapon"));
  UNSIGNED_LONGS_EQUAL(3, r.w->readout().refusals);
}

// A weapon's DIS entity id is the own simulation's site and application with an entity number
// of its own: never the own ship's, whatever entity number the run configuration gives the
// boat (weapon numbers start at 1000; an own entity of 1000 or 1001 collided before).
TEST(WeaponsTubes, WeaponIdsNeverTakeTheOwnShipsId) {
  for (uint16_t own_entity : {uint16_t{1000}, uint16_t{1001}}) {
    Rig r;
    r.net.own = {1, 3101, own_entity};
    r.ctl.set(Field::kTorpedoCourseDeg, 90);
    for (int tube = 1; tube <= 2; ++tube) {
      r.ready_tube(tube);
      r.press(Field::kTorpedoFire);
      CHECK(r.net.last_munition_id.site == 1 && r.net.last_munition_id.application == 3101);
      CHECK_TEXT(r.net.last_munition_id.entity != own_entity,
                 "a weapon took the own ship's entity id");
    }
    LONGS_EQUAL(2, r.net.fires);
    UNSIGNED_LONGS_EQUAL(2, r.w->in_flight());
    uint16_t a = 0, b = 0;
    for (const auto& w : r.w->pool()) {
      if (!w.active) continue;
      (a == 0 ? a : b) = w.id.entity;
    }
    CHECK(a != 0 && b != 0 && a != b && a != own_entity && b != own_entity);
  }
}

// The readout lists the weapons in flight where the pool has them (for plan views over DDS:
// MasterState weapons.flights), and drops them when they are gone.
TEST(WeaponsTubes, ReadoutListsWeaponsInFlight) {
  Rig r;
  UNSIGNED_LONGS_EQUAL(0, r.w->readout().flights_shown);
  r.ctl.set(Field::kTorpedoCourseDeg, 90);
  for (int tube = 1; tube <= 2; ++tube) {
    r.ready_tube(tube);
    r.press(Field::kTorpedoFire);
  }
  r.run_s(5);
  const auto& ro = r.w->readout();
  UNSIGNED_LONGS_EQUAL(2, ro.flights_shown);
  UNSIGNED_LONGS_EQUAL(ro.in_flight, ro.flights_shown);
  size_t k = 0;
  for (const auto& w : r.w->pool()) {
    if (!w.active) continue;
    const auto& f = ro.flights[k++];
    UNSIGNED_LONGS_EQUAL(w.id.entity, f.entity);
    UNSIGNED_LONGS_EQUAL(static_cast<unsigned>(WeaponKind::kTorpedo), f.kind);
    DOUBLES_EQUAL(w.north_m, f.north_m, 0.0);
    DOUBLES_EQUAL(w.east_m, f.east_m, 0.0);
    DOUBLES_EQUAL(w.up_m, f.up_m, 0.0);
    CHECK(f.tube == 1 || f.tube == 2);
  }
  CHECK(ro.flights[0].east_m > 1.0);  // running east
  UNSIGNED_LONGS_EQUAL(0, ro.flights[2].entity);
  run_until_done(r, 3600);
  UNSIGNED_LONGS_EQUAL(0, r.w->readout().flights_shown);
  UNSIGNED_LONGS_EQUAL(0, r.w->readout().flights[0].entity);
}

TEST_GROUP(WeaponsTorpedo){};

// Issue 10 acceptance: a torpedo fired on a perfect solution at a non-manoeuvring target hits
// every time (AOB 0..175 deg every 25 deg, target 0..30 kn every 5 kn).
TEST(WeaponsTorpedo, PerfectSolutionHitsEveryTime) {
  int shots = 0, hits = 0;
  double worst_miss = 0;
  for (int aob = 0; aob <= 175; aob += 25) {
    for (int vt = 0; vt <= 30; vt += 5) {
      Rig r;
      const double bearing = 20.0, range = 5000.0;
      const double course = std::fmod(bearing + 180.0 - aob + 360.0, 360.0);
      r.contacts.add(7, true, range * std::cos(bearing * kDeg), range * std::sin(bearing * kDeg),
                     course, vt);
      r.ready_tube(1);
      // The contact kept running while the tube was readied: the attack centre's solution now.
      const Contact& c = r.contacts.c[0];
      const double b = std::atan2(c.pos_ned_m[1], c.pos_ned_m[0]) / kDeg;
      enter_solution(r, std::fmod(b + 360.0, 360.0), std::hypot(c.pos_ned_m[0], c.pos_ned_m[1]),
                     course, vt);
      r.ctl.set(Field::kTorpedoAim, 1);
      r.ctl.set(Field::kTorpedoSpeedKn, 55);
      r.ctl.set(Field::kTorpedoDepthM, 10);
      r.press(Field::kTorpedoFire);
      ++shots;
      if (r.w->in_flight() != 1) {
        std::printf("\nAOB %d, %d kn: not fired (refusal %u)\n", aob, vt,
                    r.w->readout().last_refusal);
        continue;
      }
      run_until_done(r, 1200);
      const bool hit = r.w->detonation_count() == 1 &&
                       r.w->detonation(0).result == DetonationResult::kEntityImpact;
      if (hit) {
        ++hits;
        worst_miss = std::max(worst_miss, r.w->detonation(0).miss_m);
        CHECK(r.contacts.c[0].destroyed);
      } else {
        const auto& l = r.w->launch(0);
        std::printf(
            "\nAOB %d, %d kn: missed (%zu detonations, result %d, t %.1f s; search %.1f home "
            "%.1f)\n",
            aob, vt, r.w->detonation_count(),
            r.w->detonation_count() ? static_cast<int>(r.w->detonation(0).result) : -1,
            r.w->detonation_count() ? static_cast<double>(r.w->detonation(0).t_ns - l.t_ns) * 1e-9
                                    : -1.0,
            static_cast<double>(l.phase_t_ns[static_cast<size_t>(Phase::kSearch)] - l.t_ns) * 1e-9,
            static_cast<double>(l.phase_t_ns[static_cast<size_t>(Phase::kHome)] - l.t_ns) * 1e-9);
      }
    }
  }
  std::printf("\nperfect solution: %d/%d hits, worst miss %.2f m (lethal radius 10 m)\n", hits,
              shots, worst_miss);
  LONGS_EQUAL(shots, hits);
  LONGS_EQUAL(56, shots);
}

TEST(WeaponsTorpedo, DudAtTheEndOfItsRun) {
  Rig r;
  r.ready_tube(1);
  r.ctl.set(Field::kTorpedoSpeedKn, 55);
  r.ctl.set(Field::kTorpedoCourseDeg, 180);
  r.press(Field::kTorpedoFire);
  run_until_done(r, 2000);
  UNSIGNED_LONGS_EQUAL(1, r.w->detonation_count());
  CHECK(r.w->detonation(0).result == DetonationResult::kDud);
  LONGS_EQUAL(1, r.net.detonations);
  CHECK(r.net.last_result == DetonationResult::kDud);
  // About 38 km at 55 kn: 1,343 s.
  DOUBLES_EQUAL(38000.0 / (55 * kKn),
                static_cast<double>(r.w->detonation(0).t_ns - r.w->launch(0).t_ns) * 1e-9, 1.0);
  CHECK(r.net.states > 1000);  // an Entity State a second
  LONGS_EQUAL(1, r.net.final_states);
}

TEST(WeaponsTorpedo, WireSteersUntilItParts) {
  Rig r;
  r.ready_tube(1);
  r.ctl.set(Field::kTorpedoCourseDeg, 0);
  r.press(Field::kTorpedoFire);
  r.run_s(20);
  r.ctl.set(Field::kTorpedoCourseDeg, 90);  // the Weapons Officer steers by wire
  r.run_s(20);
  const Weapon* t = nullptr;
  for (const auto& w : r.w->pool())
    if (w.active) t = &w;
  CHECK(t != nullptr);
  DOUBLES_EQUAL(90.0, t->heading_rad / kDeg, 0.5);
  CHECK(t->wire);
  // The boat speeds up past the wire's limit: it parts, later orders do nothing.
  r.own.speed_mps = 8.0;
  r.step();
  CHECK_FALSE(t->wire);
  UNSIGNED_LONGS_EQUAL(1, r.w->wires_cut());
  CHECK((r.w->readout().alarms & kAlarmWireCut) != 0);
  r.ctl.set(Field::kTorpedoCourseDeg, 180);
  r.run_s(20);
  CHECK(std::fabs(wrap_pi(t->heading_rad - 90 * kDeg)) < 0.6);  // snaking about 090, never 180
}

TEST(WeaponsTorpedo, WirePartsWhenTheBoatTurnsHard) {
  Rig r;
  r.ready_tube(1);
  r.press(Field::kTorpedoFire);
  r.run_s(5);
  const Weapon* t = nullptr;
  for (const auto& w : r.w->pool())
    if (w.active) t = &w;
  CHECK(t != nullptr && t->wire);
  for (int i = 0; i < 5; ++i) {  // 2 deg/s: past the 1 deg/s the spool stands
    r.own.heading_rad += 2.0 * kDeg * r.dt_s;
    r.step();
  }
  CHECK_FALSE(t->wire);
  UNSIGNED_LONGS_EQUAL(1, r.w->wires_cut());
}

TEST_GROUP(WeaponsMissiles){};

TEST(WeaponsMissiles, HarpoonFliesTheBearingAndHitsTheNearestSurfaceContact) {
  Rig r;
  r.own.speed_mps = 2.0;
  r.contacts.add(1, true, 40000, 3000, 270, 10);  // near the bearing
  r.contacts.add(2, true, 60000, 0, 0, 10);       // farther, on the bearing
  r.contacts.add(3, false, 30000, 0, 0, 5, 100);  // a submarine: not the Harpoon's
  r.ctl.set(Field::kTube, 3);
  r.ctl.set(Field::kLoadWeapon, 1);
  r.press(Field::kTubeLoad);
  r.run_s(r.cfg.load.reload_s + 1);
  r.ready_tube(3);
  r.ctl.set(Field::kHarpoonBearingDeg, 0);
  r.press(Field::kHarpoonLaunch);
  UNSIGNED_LONGS_EQUAL(1, r.w->in_flight());
  run_until_done(r, 600);
  UNSIGNED_LONGS_EQUAL(1, r.w->detonation_count());
  CHECK(r.w->detonation(0).result == DetonationResult::kEntityImpact);
  UNSIGNED_LONGS_EQUAL(1, r.w->detonation(0).target.entity);
  const LaunchRecord& l = r.w->launch(0);
  for (Phase p : {Phase::kEject, Phase::kBroach, Phase::kBooster, Phase::kTransition,
                  Phase::kCruise, Phase::kTerminal}) {
    CHECK(l.phase_t_ns[static_cast<size_t>(p)] >= 0);
  }
  CHECK(r.net.last_munition.domain == 6 && r.net.last_munition.category == 1);
}

TEST(WeaponsMissiles, TomahawkFliesEveryWaypointAndStrikesTheTarget) {
  Rig r(shipped_config(), 50.0);
  r.own.pos_ned_m[2] = 18;
  r.own.speed_mps = 2.0;
  CHECK(r.w->launch_free(WeaponKind::kTomahawk, 0, 0, 0, 1, r.ctx()));
  run_until_done(r, 2000);
  UNSIGNED_LONGS_EQUAL(1, r.w->detonation_count());
  const DetonationRecord& d = r.w->detonation(0);
  const LaunchRecord& l = r.w->launch(0);
  const Mission& m = r.cfg.missions[0];
  UNSIGNED_LONGS_EQUAL(m.waypoint_count, l.wp_reached);
  double worst = 0;
  for (size_t i = 0; i < m.waypoint_count; ++i) worst = std::max(worst, l.wp_miss_m[i]);
  std::printf("\nTomahawk: %zu waypoints, worst miss %.2f m; target miss %.2f m; flight %.1f s\n",
              m.waypoint_count, worst, d.miss_m, static_cast<double>(d.t_ns - l.t_ns) * 1e-9);
  CHECK(worst <= 50.0);
  CHECK(d.result == DetonationResult::kDetonation);
  CHECK(d.miss_m <= 10.0);
  for (size_t p = static_cast<size_t>(Phase::kEject); p <= static_cast<size_t>(Phase::kTerminal);
       ++p) {
    CHECK(l.phase_t_ns[p] >= 0);
    if (p > static_cast<size_t>(Phase::kEject)) CHECK(l.phase_t_ns[p] >= l.phase_t_ns[p - 1]);
  }
}

TEST_GROUP(WeaponsNetwork){};

TEST(WeaponsNetwork, RemoteDetonationNearOwnShipDamagesIt) {
  Rig r;
  r.net.remote.reserve(4);
  r.net.remote.push_back({{2, 7, 1}, 300, 0, -30, 1});  // 300 m off: counted, no damage
  r.step();
  UNSIGNED_LONGS_EQUAL(1, r.w->remote_detonations());
  UNSIGNED_LONGS_EQUAL(0, r.w->own_hits());
  r.net.remote.clear();
  r.net.remote.push_back({{2, 7, 1}, 40, 0, -30, 1});  // 40 m: within 50 m
  r.step();
  UNSIGNED_LONGS_EQUAL(1, r.w->own_hits());
  LONGS_EQUAL(2, r.net.damage);
  CHECK((r.w->readout().alarms & kAlarmOwnShipHit) != 0);
  r.net.remote.clear();
  r.net.remote.push_back({{1, 3101, 1000}, 0, 0, -30, 1});  // our own weapon's: ignored
  r.step();
  UNSIGNED_LONGS_EQUAL(2, r.w->remote_detonations());
}

TEST(WeaponsNetwork, FirePduNamesTheTdcTarget) {
  Rig r;
  r.contacts.add(9, true, 4000, 0, 90, 10);
  r.ready_tube(1);
  const Contact& c = r.contacts.c[0];
  enter_solution(r, std::atan2(c.pos_ned_m[1], c.pos_ned_m[0]) / kDeg,
                 std::hypot(c.pos_ned_m[0], c.pos_ned_m[1]), 90, 10);
  r.ctl.set(Field::kTorpedoAim, 1);
  r.press(Field::kTorpedoFire);
  LONGS_EQUAL(1, r.net.fires);
  UNSIGNED_LONGS_EQUAL(9, r.net.last_target.entity);
  CHECK(r.net.last_munition.domain == 7 && r.net.last_munition.category == 1 &&
        r.net.last_munition.subcategory == 10);
  run_until_done(r, 600);
  UNSIGNED_LONGS_EQUAL(9, r.net.last_det_target.entity);
  LONGS_EQUAL(1, r.net.last_event);  // the Detonation carries the Fire's event
}

TEST_GROUP(WeaponsContract){};

// 32 weapons in flight, 16 contacts, 10,000 ticks: no allocation; same inputs, same hash.
TEST(WeaponsContract, ThirtyTwoInFlightNoAllocationDeterministic) {
  auto run = [](uint64_t& allocs, uint64_t& hash) {
    Rig r(shipped_config(), 50.0);
    for (int i = 0; i < 16; ++i)
      r.contacts.add(static_cast<uint16_t>(i + 1), i % 2 == 0, 3000.0 + 500.0 * i,
                     -4000.0 + 600.0 * i, 45.0 * i, 10);
    const keel::alloc::Counts before = keel::alloc::this_thread();
    for (int i = 0; i < 32; ++i) {
      const WeaponKind k = i % 8 == 0 ? WeaponKind::kHarpoon
                                      : (i % 8 == 1 ? WeaponKind::kTomahawk : WeaponKind::kTorpedo);
      CHECK(r.w->launch_free(k, i * 11.25 * kDeg, 20, 28, 1, r.ctx()));
    }
    size_t max_flying = 0;
    for (int t = 0; t < 10000; ++t) {
      r.step();
      max_flying = std::max(max_flying, r.w->in_flight());
    }
    allocs = keel::alloc::delta(before).allocs;
    StateHasher h;
    r.w->hash_state(h);
    hash = h.digest();
    CHECK(max_flying >= 32);
  };
  uint64_t a1 = 1, a2 = 1, h1 = 0, h2 = 0;
  run(a1, h1);
  run(a2, h2);
  CHECK(keel::alloc::active());
  UNSIGNED_LONGS_EQUAL(0, a1);
  CHECK(h1 == h2);
}
