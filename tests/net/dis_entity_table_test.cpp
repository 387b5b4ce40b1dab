// Remote entity table: insert/refresh/timeout, capacity, ordering, index integrity under
// churn (against std::map), dead reckoning on step, and no allocation in the run phase.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <numbers>

#include "kernel/alloc_counter.hpp"
#include "net/dis/entity_table.hpp"

#include <CppUTest/TestHarness.h>

using namespace keel::net::dis;

namespace {
constexpr int64_t kS = 1'000'000'000;
const keel::dynamics::NedOrigin kOrigin(36.9 * std::numbers::pi / 180, -75.0 * std::numbers::pi / 180);

EntityState es(uint16_t site, uint16_t app, uint16_t ent, int64_t sender_t_ns = 0) {
  EntityState p;
  p.header.timestamp = timestamp_from_ns(sender_t_ns, false);
  p.id = {site, app, ent};
  p.type = {1, 4, 225, 3, 0, 0, 0};
  const keel::dynamics::Vec3 e = kOrigin.ecef_from_ned({100.0 * ent, 0, 50});
  p.location_m = {e.x(), e.y(), e.z()};
  const keel::dynamics::Vec3 v = kOrigin.vec_ecef_from_ned({2.0, 1.0, 0});
  p.velocity_mps = {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
  p.dr.algorithm = 2;
  p.marking.set("R");
  return p;
}
}  // namespace

TEST_GROUP(DisEntityTable){};

TEST(DisEntityTable, InsertsRefreshesAndDeadReckons) {
  EntityTable t(10'000, 12 * kS, kOrigin);
  CHECK(t.update(es(1, 2, 3), 0) == keel::Status::kOk);
  LONGS_EQUAL(1, t.size());
  CHECK(t.update(es(1, 2, 3, kS), kS) == keel::Status::kOk);
  LONGS_EQUAL(1, t.size());
  const RemoteEntity* e = t.find({1, 2, 3});
  CHECK(e != nullptr);
  LONGS_EQUAL(2, e->updates);
  t.step(3 * kS);  // 2 s after the last update at 2 m/s north, 1 m/s east
  DOUBLES_EQUAL(300.0 + 4.0, t.pos_ned(*e).x(), 1e-3);
  DOUBLES_EQUAL(2.0, t.pos_ned(*e).y(), 1e-3);
  DOUBLES_EQUAL(50.0, t.pos_ned(*e).z(), 1e-3);
  DOUBLES_EQUAL(3.0, e->sender_time_s(3 * kS), 1e-5);
  CHECK(t.find({1, 2, 4}) == nullptr);
}

TEST(DisEntityTable, DropsEntitiesAfterTheTimeout) {
  EntityTable t(10'000, 12 * kS, kOrigin);
  (void)t.update(es(1, 1, 1), 0);
  (void)t.update(es(1, 1, 2), 5 * kS);
  t.step(12 * kS);
  LONGS_EQUAL(2, t.size());
  t.step(12 * kS + 1);
  LONGS_EQUAL(1, t.size());
  CHECK(t.find({1, 1, 1}) == nullptr);
  CHECK(t.find({1, 1, 2}) != nullptr);
  LONGS_EQUAL(1, t.timed_out());
}

TEST(DisEntityTable, RefusesNewEntitiesWhenFullButRefreshesKnownOnes) {
  EntityTable t(10, 12 * kS, kOrigin);
  for (uint16_t i = 1; i <= 10; ++i) CHECK(t.update(es(1, 1, i), 0) == keel::Status::kOk);
  CHECK(t.update(es(1, 1, 11), 0) == keel::Status::kFull);
  CHECK(t.update(es(1, 1, 5, kS), kS) == keel::Status::kOk);
  LONGS_EQUAL(10, t.size());
}

TEST(DisEntityTable, IgnoresOlderPdusOfAKnownEntity) {
  EntityTable t(100, 12 * kS, kOrigin);
  (void)t.update(es(1, 1, 1, 10 * kS), 0);
  // (Arriving within resync_ns, 1 s by default, of the last accepted update: past it the
  // older timeline would be taken back, see DisComponent.RestartedPeer...)
  CHECK(t.update(es(1, 1, 1, 9 * kS), kS / 2) == keel::Status::kInvalid);
  LONGS_EQUAL(1, t.out_of_order());
  CHECK(t.update(es(1, 1, 1, 10 * kS), kS / 2) == keel::Status::kOk);  // same time: accepted
  // Across the top of the hour the timestamp wraps: still newer.
  (void)t.update(es(1, 1, 2, 3599 * kS), 0);
  CHECK(t.update(es(1, 1, 2, 3601 * kS), kS) == keel::Status::kOk);
}

TEST(DisEntityTable, IndexSurvivesChurnAgainstAReferenceMap) {
  EntityTable t(2000, 5 * kS, kOrigin);
  std::map<uint32_t, int64_t> ref;  // key -> last update time
  uint64_t s = 12345;
  auto rnd = [&]() {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<uint32_t>(s >> 33);
  };
  int64_t now = 0;
  for (int round = 0; round < 200; ++round) {
    now += kS / 10;
    for (int k = 0; k < 50; ++k) {
      const uint16_t site = static_cast<uint16_t>(1 + rnd() % 3), ent = static_cast<uint16_t>(1 + rnd() % 1500);
      const keel::Status st = t.update(es(site, 7, ent, now), now);
      if (st == keel::Status::kOk) ref[(uint32_t{site} << 16) | ent] = now;
    }
    t.step(now);
    for (auto it = ref.begin(); it != ref.end();) {
      it = now - it->second > 5 * kS ? ref.erase(it) : std::next(it);
    }
    LONGS_EQUAL(ref.size(), t.size());
    for (const auto& [k, when] : ref) {
      const RemoteEntity* e = t.find({static_cast<uint16_t>(k >> 16), 7, static_cast<uint16_t>(k & 0xFFFF)});
      CHECK(e != nullptr);
      LONGS_EQUAL(when, e->t_update_ns);
    }
  }
}

TEST(DisEntityTable, UpdateAndStepNeverAllocate) {
  EntityTable t(10'000, 12 * kS, kOrigin);
  const keel::alloc::Counts before = keel::alloc::this_thread();
  for (uint16_t i = 1; i <= 10'000; ++i) (void)t.update(es(1, 1, i), 0);
  for (int k = 1; k <= 20; ++k) t.step(k * kS / 50);
  t.clear();
  UNSIGNED_LONGLONGS_EQUAL(0, keel::alloc::delta(before).allocs);
}

// The table's structure-of-arrays step gives the same bits as the full formulas
// (dead_reckon() with its cache, then NedOrigin::ned_from_ecef()) for every algorithm 0..9
// and an unknown one, through updates, steps and a removal that moves entities.
// `base`: the time of the first update (the step's per-entity time is computed from doubles
// below 2^53 ns and by an exact integer conversion beyond); `timeout_ns` short enough
// removes entities (the last one moves into the hole) part way through.
static bool same_bits(const double* a, const double* b, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    if (std::bit_cast<uint64_t>(a[i]) != std::bit_cast<uint64_t>(b[i])) return false;
  }
  return true;
}
struct BitIdentity {
  size_t compared = 0, differ = 0;
};
static BitIdentity step_against_full_formulas(int64_t base, int64_t timeout_ns) {
  BitIdentity res;
  size_t& compared = res.compared;
  size_t& differ = res.differ;
  EntityTable t(10'000, timeout_ns, kOrigin);
  auto make = [](uint16_t ent, uint8_t alg) {
    EntityState p = es(1, 1, ent);
    p.dr.algorithm = alg;
    p.velocity_mps = {1.5f + static_cast<float>(ent) * 0.01f, -2.25f, 0.1f};
    p.dr.accel_mps2 = {0.01f, 0.02f, -0.003f};
    p.dr.ang_vel_rps = {0.001f * static_cast<float>(ent % 7), 0.002f, 0.05f + (ent % 3 == 0 ? 1.0f : 0.0f)};
    p.orientation = {0.5f + 0.1f * static_cast<float>(ent % 5), -0.1f, 0.05f};
    return p;
  };
  uint16_t ent = 1;
  for (int rep = 0; rep < 3; ++rep) {
    for (uint8_t alg = 0; alg <= 10; ++alg) (void)t.update(make(ent++, alg), base);
  }
  (void)t.update(make(3, 4), base + kS / 2);  // a refresh at another time
  for (int64_t now = base + kS / 50; now <= base + 5 * kS; now += kS / 3) {
    t.step(now);
    if (now > 2 * kS) (void)t.update(make(40, 8), now);  // an update between steps
    for (size_t i = 0; i < t.size(); ++i) {
      const RemoteEntity& e = t[i];
      // What the old per-entity step computed: at the step's time, or at the update's for an
      // entity updated after the step (t may be negative for an update stamped later).
      const bool fresh = e.t_update_ns == now && e.updates > 1;
      const double dt = fresh ? 0.0 : static_cast<double>(now - e.t_update_ns) * 1e-9;
      Vec3 pos;
      Mat3 r;
      dead_reckon(e.dr, e.dr_cache, dt, pos, r);
      const Vec3 ned = kOrigin.ned_from_ecef(pos);
      const Vec3 gp = t.pos_ecef(i), gn = t.pos_ned(i);
      const Mat3 gr = t.r_ecef_from_body(e);
      ++compared;
      const bool dp = !same_bits(gp.data(), pos.data(), 3), dn = !same_bits(gn.data(), ned.data(), 3),
                 dr = !same_bits(gr.data(), r.data(), 9);
      if (dp || dn || dr) {
        if (++differ <= 5) {
          std::printf("entity %u algorithm %u at %lld ns: [%d %d %d] ecef %.17g %.17g %.17g vs %.17g %.17g %.17g, ned %.17g vs %.17g\n",
                      e.id.entity, e.dr.algorithm, static_cast<long long>(now),
                      dp, dn, dr, gp.x(), gp.y(), gp.z(), pos.x(),
                      pos.y(), pos.z(), gn.x(), ned.x());
        }
      }
    }
  }
  return res;
}

TEST(DisEntityTable, StepIsBitIdenticalToTheFullFormulasForEveryAlgorithm) {
  const BitIdentity r = step_against_full_formulas(0, 30 * kS);
  CHECK(r.compared > 300);
  LONGS_EQUAL(0, r.differ);
}

TEST(DisEntityTable, StepIsBitIdenticalWithLargeTimesAndRemovals) {
  // Just below 2^53 ns (the double path, exact), beyond it (the integer conversion), and a
  // timeout that removes the entities not refreshed after 3 s.
  for (const int64_t base : {(int64_t{1} << 53) - 10 * kS, (int64_t{1} << 53) + 12'345, int64_t{-7} * kS}) {
    const BitIdentity r = step_against_full_formulas(base, 30 * kS);
    CHECK(r.compared > 300);
    LONGS_EQUAL(0, r.differ);
  }
  const BitIdentity r = step_against_full_formulas(0, 3 * kS);
  CHECK(r.compared > 200);
  LONGS_EQUAL(0, r.differ);
}
