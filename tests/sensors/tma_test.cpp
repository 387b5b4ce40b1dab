// Target motion analysis: bearings only, a two-leg own-ship manoeuvre against a steady
// target, the solution against the truth (issue 11, acceptance 3), determinism and cost.
#include <chrono>
#include <cmath>
#include <cstdio>

#include "kernel/alloc_counter.hpp"
#include "kernel/rejections.hpp"
#include "kernel/sensors/periscope.hpp"
#include "kernel/sensors/sensors.hpp"
#include "kernel/sensors/tma.hpp"
#include "tests/sensors/sensors_fixture.hpp"

#include <CppUTest/TestHarness.h>

using namespace keel::kernel;
using namespace keel::kernel::sensors;
using namespace sensors_test;

namespace {
constexpr int64_t kS = 1'000'000'000;

// Own ship on a scripted two-leg track (course change at 3 deg/s), target steady; the
// sensors component at 10 Hz. Returns the solution error table rows via `each_minute`.
struct TmaRun {
  double leg1_course = 0, leg2_course = 60, own_kn = 8;
  double leg_s = 360;  // each leg
  double target_range_m = 8000, target_bearing_deg = 45, target_course = 270, target_kn = 12;
  uint64_t seed = 1;
  bool waterfall_reader = false;  // attach a reader (the DDS bridge's) and drain it
  uint64_t allocs = 0;
  uint64_t hash = 0;
  uint64_t rows_read = 0;
  template <typename F>
  void run(double total_s, F&& each_minute) {
    SensorsConfig cfg = shipped_config();
    cfg.environment.seed = seed;
    ControlState controls;
    OwnShip own = own_at(0, 0, 100.0, leg1_course, own_kn);
    FakeContacts contacts;
    contacts.add(contact_id(1, 9, 1), kMerchant, target_range_m * std::cos(target_bearing_deg * kDeg),
                 target_range_m * std::sin(target_bearing_deg * kDeg), target_course, target_kn);
    Rejections rej;
    const keel::dynamics::WaveField calm;
    SensorsComponent s(cfg, controls, own, &contacts, calm, rej);
    WaterfallRing* ring = waterfall_reader ? s.add_waterfall_reader() : nullptr;
    WaterfallRow row;
    const keel::alloc::Counts before = keel::alloc::this_thread();
    const auto ticks = static_cast<int64_t>(total_s * 10);
    for (int64_t k = 0; k < ticks; ++k) {
      const double t = static_cast<double>(k + 1) * 0.1;
      // Own ship: leg 1, then turn at 3 deg/s toward leg 2.
      const double want = t < leg_s ? leg1_course : leg2_course;
      double h = own.heading_rad / kDeg;
      const double d = want - h;
      h += std::fabs(d) <= 0.3 ? d : (d > 0 ? 0.3 : -0.3);
      own.heading_rad = h * kDeg;
      own.vel_ned_mps = {own.speed_mps * std::cos(own.heading_rad), own.speed_mps * std::sin(own.heading_rad), 0};
      own.pos_ned_m[0] += own.vel_ned_mps[0] * 0.1;
      own.pos_ned_m[1] += own.vel_ned_mps[1] * 0.1;
      own.t_sample_ns = (k + 1) * (kS / 10);
      contacts.advance(0.1);
      TickContext ctx;
      ctx.tick = static_cast<uint64_t>(k);
      ctx.sim_time_ns = k * (kS / 10);
      ctx.dt_ns = kS / 10;
      ctx.dt_s = 0.1;
      s.step(ctx);
      while (ring != nullptr && ring->pop(row)) ++rows_read;
      if ((k + 1) % 600 == 0) each_minute(t, s, own, contacts.c[0]);
    }
    allocs = keel::alloc::delta(before).allocs;
    StateHasher hs;
    s.hash_state(hs);
    hash = hs.digest();
  }
};

double course_error_deg(const TmaSolution& s, const Contact& c) {
  return std::fabs(wrap_pi(s.course_rad - std::atan2(c.vel_ned_mps[1], c.vel_ned_mps[0]))) / kDeg;
}
double range_error_pct(const TmaSolution& s, const OwnShip& own, const Contact& c) {
  const double r = std::hypot(c.pos_ned_m[0] - own.pos_ned_m[0], c.pos_ned_m[1] - own.pos_ned_m[1]);
  return std::fabs(s.range_m - r) / r * 100.0;
}
}  // namespace

TEST_GROUP(Tma){};

TEST(Tma, TwoLegManoeuvreGivesRangeWithinTenPercentAndCourseWithinTenDegrees) {
  // Stated time: 4 minutes into the second leg (10 min of bearings), and from then on.
  TmaRun r;
  bool ok_after = true;
  double first_ok_s = -1;
  std::printf("\n  t min  leg  obs  range km (true)   err %%  sigma km  course deg (true)  err deg  speed kn  converged\n");
  r.run(16 * 60, [&](double t, const SensorsComponent& s, const OwnShip& own, const Contact& c) {
    const TmaSolution& so = s.solution();
    const double tr = std::hypot(c.pos_ned_m[0] - own.pos_ned_m[0], c.pos_ned_m[1] - own.pos_ned_m[1]);
    const double re = so.valid ? range_error_pct(so, own, c) : 999, ce = so.valid ? course_error_deg(so, c) : 999;
    std::printf("  %5.0f  %3d  %4u  %7.2f (%5.2f)  %6.1f  %8.2f  %8.1f (%5.1f)  %7.1f  %8.1f  %d\n", t / 60,
                t <= r.leg_s ? 1 : 2, so.observations, so.range_m / 1000, tr / 1000, re, so.range_sigma_m / 1000,
                so.course_rad / kDeg, 270.0, ce, so.speed_mps / kKn, so.converged ? 1 : 0);
    const bool good = so.valid && re < 10.0 && ce < 10.0;
    if (good && first_ok_s < 0) first_ok_s = t;
    if (t >= r.leg_s + 240) ok_after = ok_after && good && so.converged;
  });
  std::printf("  first within 10 %% / 10 deg at %.0f min\n", first_ok_s / 60);
  CHECK(ok_after);
  CHECK(first_ok_s > 0 && first_ok_s <= r.leg_s + 240);
  LONGS_EQUAL(0, r.allocs);
}

TEST(Tma, SingleLegLeavesTheRangeUnobservable) {
  // No manoeuvre: bearings alone do not fix the range; the solution must say so.
  TmaRun r;
  r.leg2_course = r.leg1_course;
  bool any_converged = false;
  r.run(10 * 60, [&](double, const SensorsComponent& s, const OwnShip&, const Contact&) {
    any_converged = any_converged || s.solution().converged;
  });
  CHECK(!any_converged);
}

TEST(Tma, SameInputsSameSolutionOtherSeedOtherErrors) {
  TmaRun a, b, c;
  c.seed = 99;
  TmaSolution sa, sb, sc;
  a.run(12 * 60, [&](double, const SensorsComponent& s, const OwnShip&, const Contact&) { sa = s.solution(); });
  b.run(12 * 60, [&](double, const SensorsComponent& s, const OwnShip&, const Contact&) { sb = s.solution(); });
  c.run(12 * 60, [&](double, const SensorsComponent& s, const OwnShip&, const Contact&) { sc = s.solution(); });
  CHECK(a.hash == b.hash);
  CHECK(a.hash != c.hash);
  CHECK(sa.range_m == sb.range_m && sa.course_rad == sb.course_rad);
  CHECK(sa.range_m != sc.range_m);
}

TEST(Tma, OneSolveOfAFullHistoryIsBounded) {
  // The worst case the kernel meets: a full ring (kHistory bearings). Reported, and bounded
  // loosely (a wall-clock figure; the ratio belongs in make bench).
  TrackerTable table;
  Tracker* t = table.for_contact(7, 0);
  Rng rng(1);
  for (size_t i = 0; i < 2 * kHistory; ++i) {
    Observation o;
    o.t_ns = static_cast<int64_t>(i) * kS;
    const double ti = static_cast<double>(i);
    const double on = ti < 600 ? 4.0 * ti : 2400.0 + 2.0 * (ti - 600), oe = ti < 600 ? 0.0 : 3.4 * (ti - 600);
    const double tn = 6000.0, te = 6000.0 - 6.0 * ti;
    o.bearing_sigma_rad = 0.5 * kDeg;
    o.bearing_rad = wrap_2pi(std::atan2(te - oe, tn - on) + o.bearing_sigma_rad * rng.normal());
    o.own_north_m = on;
    o.own_east_m = oe;
    o.source = Source::kSonar;
    table.append(*t, o);
  }
  TmaConfig cfg;
  const auto t0 = std::chrono::steady_clock::now();
  TmaSolution s{};
  for (int i = 0; i < 20; ++i) s = solve_tma(*t, cfg, static_cast<int64_t>(2 * kHistory - 1) * kS, 2400.0 + 2.0 * (2 * kHistory - 601.0), 3.4 * (2 * kHistory - 601.0));
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / 20;
  std::printf("\n  one solve over %zu kept observations: %.0f us (range %.0f m, speed %.1f m/s)\n", t->kept(), us,
              s.range_m, s.speed_mps);
  CHECK(s.valid);
  CHECK(us < 20'000.0);  // wide headroom on a loaded 2-core host
}

// Waterfall rows are computed only for a reader; without one their schedule and error
// stream advance identically, so the state hash is the same with a display attached or not
// (a live run with DDS replays to the same state as a batch run).
TEST(Tma, StateHashDoesNotDependOnAWaterfallReader) {
  TmaRun without, with;
  with.waterfall_reader = true;
  without.run(5 * 60, [](double, const SensorsComponent&, const OwnShip&, const Contact&) {});
  with.run(5 * 60, [](double, const SensorsComponent&, const OwnShip&, const Contact&) {});
  LONGS_EQUAL(301, with.rows_read);  // the first tick, then one a second to 300 s, each read
  LONGS_EQUAL(0, without.rows_read);
  UNSIGNED_LONGLONGS_EQUAL(with.hash, without.hash);
  LONGS_EQUAL(0, with.allocs);
  LONGS_EQUAL(0, without.allocs);
}
