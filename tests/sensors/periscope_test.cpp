// The periscope: mast travel, alarms, what the head sees, marks and the stadimeter, and
// every refusal counted (issue 11, acceptance 1).
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "kernel/alloc_counter.hpp"
#include "kernel/control_fields.hpp"
#include "kernel/rejections.hpp"
#include "kernel/sensors/periscope.hpp"
#include "kernel/sensors/sensors.hpp"
#include "tests/sensors/sensors_fixture.hpp"

#include <CppUTest/TestHarness.h>

using namespace keel::kernel;
using namespace keel::kernel::sensors;
using namespace sensors_test;

namespace {
constexpr int64_t kDtNs = 100'000'000;  // 10 Hz

struct Rig {
  explicit Rig(const SensorsConfig& cfg, int sea_state = 0)
      : waves(keel::dynamics::SeaConfig{sea_state, 1, 0.0, 3.3}), sensors(cfg, controls, own, &contacts, waves, rej) {}
  keel::dynamics::WaveField waves;
  ControlState controls;
  OwnShip own = own_at(0, 0, 14.0, 10.0, 4.0);  // periscope depth, heading 010, 4 kn
  FakeContacts contacts;
  Rejections rej;
  SensorsComponent sensors;
  uint64_t tick = 0;
  void run(double seconds) {
    const auto n = static_cast<uint64_t>(std::llround(seconds * 10.0));
    for (uint64_t i = 0; i < n; ++i) {
      TickContext ctx;
      ctx.tick = tick;
      ctx.sim_time_ns = static_cast<int64_t>(tick) * kDtNs;
      ctx.dt_ns = kDtNs;
      ctx.dt_s = 0.1;
      own.t_sample_ns = ctx.sim_time_ns + kDtNs;
      sensors.step(ctx);
      ++tick;
    }
  }
  void raise_and_wait() {
    controls.set(Field::kPeriscope, 1);
    run(cfg().periscope.travel_time_s + 0.2);
  }
  // One mark: the event's rising edge, then release.
  void mark() {
    controls.set(Field::kPeriscopeMark, 1);
    run(0.1);
    controls.set(Field::kPeriscopeMark, 0);
    run(0.1);
  }
  void point_at_true(double bearing_deg) {
    double rel = bearing_deg - own.heading_rad / kDeg;
    while (rel < 0) rel += 360;
    controls.set(Field::kPeriscopeAzimuthDeg, std::fmod(rel, 360.0));
  }
  [[nodiscard]] const SensorsConfig& cfg() const { return sensors.config(); }
};
}  // namespace

TEST_GROUP(Periscope){};

TEST(Periscope, OpticalHorizonIsBowditchsFormula) {
  // d = 3.57 (sqrt h1 + sqrt h2) km: 2 m head, 35 m masthead -> 26.17 km.
  DOUBLES_EQUAL(3570.0 * (std::sqrt(2.0) + std::sqrt(35.0)), optical_horizon_m(2.0, 35.0), 1e-9);
  DOUBLES_EQUAL(0.0, optical_horizon_m(0.0, 35.0), 0);
  DOUBLES_EQUAL(0.0, optical_horizon_m(2.0, -1.0), 0);
}

TEST(Periscope, MastTravelsInItsTravelTimeOnSimulatedTime) {
  Rig r(shipped_config());
  const double travel = r.cfg().periscope.travel_time_s;
  CHECK(r.sensors.periscope().mast() == Mast::kLowered);
  r.controls.set(Field::kPeriscope, 1);
  r.run(travel / 2);
  CHECK(r.sensors.periscope().mast() == Mast::kRaising);
  DOUBLES_EQUAL(0.5, r.sensors.periscope().mast_position(), 0.02);
  r.run(travel / 2 + 0.1);
  CHECK(r.sensors.periscope().mast() == Mast::kRaised);
  // Head at periscope depth: head_height - (depth + keel_below_axis), 21 - (14 + 4.88) = 2.12 m.
  DOUBLES_EQUAL(21.0 - (14.0 + 0.3048 * 16.0), r.sensors.periscope().head_above_sea_m(), 1e-6);
  r.controls.set(Field::kPeriscope, 0);
  r.run(0.5);
  CHECK(r.sensors.periscope().mast() == Mast::kLowering);
  r.run(travel);
  CHECK(r.sensors.periscope().mast() == Mast::kLowered);
  LONGS_EQUAL(0, r.sensors.readout().mast);
}

TEST(Periscope, TooFastWithTheMastUpRaisesTheAlarm) {
  Rig r(shipped_config());
  r.raise_and_wait();
  LONGS_EQUAL(0, r.sensors.readout().alarms & kAlarmMastTooFast);
  r.own.speed_mps = 12 * kKn;  // max 10 kn
  r.run(0.1);
  CHECK((r.sensors.readout().alarms & kAlarmMastTooFast) != 0);
  r.controls.set(Field::kPeriscope, 0);
  r.run(r.cfg().periscope.travel_time_s + 0.2);
  LONGS_EQUAL(0, r.sensors.readout().alarms & kAlarmMastTooFast);
}

TEST(Periscope, MarkGivesBearingWithinHalfADegreeAndStadimeterRangeWithinFivePercentAt3km) {
  // A merchant (masthead 35 m) at 3 km, true bearing 047, own heading 010. 200 marks at
  // each power: every bearing within 0.5 deg; at 6x every stadimeter range within 5 %.
  Rig r(shipped_config());
  r.contacts.add_polar(contact_id(1, 2, 3), kMerchant, r.own, 3000.0, 47.0);
  r.raise_and_wait();
  r.point_at_true(47.0);
  std::printf("\n  power  max |bearing err| deg  max |range err| %%  mean range sigma m\n");
  for (int zoom = 0; zoom < 2; ++zoom) {
    r.controls.set(Field::kPeriscopeZoom, zoom);
    r.run(0.1);
    double max_b = 0, max_r = 0, sum_sigma = 0;
    const uint64_t before = r.sensors.marks();
    for (int i = 0; i < 200; ++i) {
      r.mark();
      const Observation& m = r.sensors.last_mark();
      max_b = std::max(max_b, std::fabs(wrap_pi(m.bearing_rad - 47.0 * kDeg)) / kDeg);
      CHECK(m.has_range());
      max_r = std::max(max_r, std::fabs(m.range_m - 3000.0) / 3000.0 * 100.0);
      sum_sigma += m.range_sigma_m;
      LONGS_EQUAL(contact_id(1, 2, 3), m.contact);
      LONGS_EQUAL(1, m.tracker);
    }
    LONGS_EQUAL(before + 200, r.sensors.marks());
    std::printf("  %4.1fx  %22.3f  %18.2f  %18.1f\n", r.sensors.periscope().magnification(), max_b, max_r,
                sum_sigma / 200);
    CHECK(max_b < 0.5);
    if (zoom == 1) CHECK(max_r < 5.0);
  }
  LONGS_EQUAL(0, r.sensors.mark_refusals());
  // The readout carries the last mark for the panels.
  const SensorReadout& ro = r.sensors.readout();
  LONGS_EQUAL(1, ro.last_mark.valid);
  LONGS_EQUAL(1, ro.last_mark.range_valid);
  DOUBLES_EQUAL(3000.0, ro.last_mark.range_m, 150.0);
  DOUBLES_EQUAL(47.0, ro.last_mark.bearing_deg, 0.5);
  LONGS_EQUAL(1, ro.in_view);
}

TEST(Periscope, RangeErrorGrowsWithRangeAndShrinksWithMagnification) {
  Rig r(shipped_config());
  r.contacts.add_polar(contact_id(1, 2, 3), kMerchant, r.own, 2000.0, 10.0);
  r.contacts.add_polar(contact_id(1, 2, 4), kMerchant, r.own, 8000.0, 100.0);
  r.raise_and_wait();
  auto sigma = [&](double bearing, int zoom) {
    r.point_at_true(bearing);
    r.controls.set(Field::kPeriscopeZoom, zoom);
    r.run(0.1);
    double sum = 0;
    for (int i = 0; i < 40; ++i) {
      r.mark();
      sum += r.sensors.last_mark().range_sigma_m;
    }
    return sum / 40;
  };
  const double near_low = sigma(10, 0), near_high = sigma(10, 1), far_low = sigma(100, 0), far_high = sigma(100, 1);
  // sigma_R = R^2 sigma_alpha / H: x16 for 4x the range, /4 for 6x vs 1.5x.
  DOUBLES_EQUAL(16.0, far_low / near_low, 1.5);
  DOUBLES_EQUAL(4.0, near_low / near_high, 0.3);
  DOUBLES_EQUAL(4.0, far_low / far_high, 0.3);
}

TEST(Periscope, OodSetMastheadHeightScalesTheRange) {
  // The stadimeter range is H_set / tan(alpha): a masthead set 10 % high reads 10 % long.
  Rig r(shipped_config());
  r.contacts.add_polar(contact_id(1, 2, 3), kMerchant, r.own, 3000.0, 10.0);
  r.raise_and_wait();
  r.point_at_true(10.0);
  r.controls.set(Field::kPeriscopeZoom, 1);
  r.controls.set(Field::kStadimeterHeightM, 38.5);
  double sum = 0;
  for (int i = 0; i < 50; ++i) {
    r.mark();
    sum += r.sensors.last_mark().range_m;
  }
  DOUBLES_EQUAL(3300.0, sum / 50, 30.0);
}

TEST(Periscope, MarkTakesTheContactNearestTheCrosshair) {
  Rig r(shipped_config());
  r.contacts.add_polar(contact_id(1, 1, 1), kMerchant, r.own, 4000.0, 40.0);
  r.contacts.add_polar(contact_id(1, 1, 2), kFrigate, r.own, 5000.0, 44.0);
  r.contacts.add_polar(contact_id(1, 1, 3), kMerchant, r.own, 3000.0, 52.0);
  r.raise_and_wait();
  r.point_at_true(45.0);
  r.mark();
  LONGS_EQUAL(contact_id(1, 1, 2), r.sensors.last_mark().contact);
  r.point_at_true(50.0);
  r.mark();
  LONGS_EQUAL(contact_id(1, 1, 3), r.sensors.last_mark().contact);
  LONGS_EQUAL(3, r.sensors.readout().in_view);  // all three in the 32 deg field
  // The mark joins its contact's tracker (the sonar opened them, in contact-list order).
  LONGS_EQUAL(r.sensors.trackers().find_contact(contact_id(1, 1, 3))->number, r.sensors.last_mark().tracker);
  CHECK((r.sensors.trackers().find_contact(contact_id(1, 1, 2))->sources & (1u << 1)) != 0);
}

TEST(Periscope, BeyondTheOpticalHorizonCannotBeMarked) {
  SensorsConfig cfg = shipped_config();
  cfg.environment.visibility_m = 60'000;  // clear air: the horizon limits
  Rig r(cfg);
  // Calm sea, head 2.12 m, merchant masthead 35 m: 3.57 (sqrt 2.12 + sqrt 35) = 26.3 km.
  const double horizon = optical_horizon_m(21.0 - (14.0 + 0.3048 * 16.0), 35.0);
  r.contacts.add_polar(contact_id(1, 2, 3), kMerchant, r.own, horizon + 500.0, 30.0);
  r.raise_and_wait();
  r.point_at_true(30.0);
  r.mark();
  LONGS_EQUAL(0, r.sensors.marks());
  LONGS_EQUAL(1, r.sensors.refusals(Sight::kBeyondHorizon));
  LONGS_EQUAL(1, r.rej.count_of("periscope.beyond_horizon"));
  LONGS_EQUAL(static_cast<int>(Sight::kBeyondHorizon), r.sensors.readout().last_refusal);
  // Just inside the horizon it can.
  r.contacts.c[0] = r.contacts.add_polar(contact_id(1, 2, 3), kMerchant, r.own, horizon - 500.0, 30.0);
  r.contacts.n = 1;
  r.mark();
  LONGS_EQUAL(1, r.sensors.marks());
}

TEST(Periscope, OutsideTheFieldOfViewCannotBeMarked) {
  Rig r(shipped_config());
  r.contacts.add_polar(contact_id(1, 2, 3), kMerchant, r.own, 3000.0, 190.0);  // astern
  r.raise_and_wait();
  r.controls.set(Field::kPeriscopeAzimuthDeg, 0);  // looking ahead
  r.mark();
  LONGS_EQUAL(0, r.sensors.marks());
  LONGS_EQUAL(1, r.rej.count_of("periscope.outside_fov"));
  // 15 deg off the crosshair: inside the 32 deg low-power field, outside the 8 deg high-power one.
  r.point_at_true(175.0);
  r.mark();
  LONGS_EQUAL(1, r.sensors.marks());
  r.controls.set(Field::kPeriscopeZoom, 1);
  r.mark();
  LONGS_EQUAL(1, r.sensors.marks());
  LONGS_EQUAL(2, r.rej.count_of("periscope.outside_fov"));
  // Elevated 20 deg: the horizon is out of the field.
  r.point_at_true(190.0);
  r.controls.set(Field::kPeriscopeElevationDeg, 20);
  r.mark();
  LONGS_EQUAL(3, r.rej.count_of("periscope.outside_fov"));
}

TEST(Periscope, MastLoweredCannotBeMarked) {
  Rig r(shipped_config());
  r.contacts.add_polar(contact_id(1, 2, 3), kMerchant, r.own, 3000.0, 10.0);
  r.point_at_true(10.0);
  r.mark();
  LONGS_EQUAL(1, r.rej.count_of("periscope.mast_not_raised"));
  r.controls.set(Field::kPeriscope, 1);
  r.run(1.0);  // still raising
  r.mark();
  LONGS_EQUAL(2, r.rej.count_of("periscope.mast_not_raised"));
  r.run(r.cfg().periscope.travel_time_s);
  r.mark();
  LONGS_EQUAL(1, r.sensors.marks());
  LONGS_EQUAL(2, r.sensors.mark_refusals());
}

TEST(Periscope, TooDeepTheHeadIsUnderAndSeesNothing) {
  Rig r(shipped_config());
  r.contacts.add_polar(contact_id(1, 2, 3), kMerchant, r.own, 3000.0, 10.0);
  r.own.pos_ned_m[2] = 17.0;  // head 21 - 21.88 < 0
  r.raise_and_wait();
  r.point_at_true(10.0);
  CHECK((r.sensors.readout().alarms & kAlarmHeadUnder) != 0);
  r.mark();
  LONGS_EQUAL(1, r.rej.count_of("periscope.head_under"));
}

TEST(Periscope, AHeadWashedUnderByAWaveSeesNothing) {
  // Sea state 6 (Hs 5 m, sigma of eta 1.25 m) over a 1.1 m exposure: crests wash the
  // head under. Over two minutes the head is under on some ticks and clear on others, the
  // alarm follows the local wave height, and a mark while under is refused.
  Rig s(shipped_config(), 6);
  s.own.pos_ned_m[2] = 15.0;  // a metre deeper than periscope depth: 1.1 m of exposure
  s.contacts.add_polar(contact_id(1, 2, 3), kMerchant, s.own, 3000.0, 10.0);
  s.raise_and_wait();
  s.point_at_true(10.0);
  int under = 0, clear = 0, refused_under = 0, marked = 0;
  for (int i = 0; i < 1200; ++i) {
    s.run(0.1);
    const double eta = s.waves.height_m(0, 0, static_cast<double>(s.tick) * 0.1);
    const double head = 21.0 - (15.0 + 0.3048 * 16.0) - eta;
    DOUBLES_EQUAL(head, s.sensors.periscope().head_above_sea_m(), 1e-9);
    const bool is_under = (s.sensors.readout().alarms & kAlarmHeadUnder) != 0;
    CHECK(is_under == (head <= 0));
    (is_under ? under : clear)++;
    if (i % 10 == 0) {
      const uint64_t before = s.rej.count_of("periscope.head_under");
      s.controls.set(Field::kPeriscopeMark, 1);
      s.run(0.1);
      s.controls.set(Field::kPeriscopeMark, 0);
      if (s.rej.count_of("periscope.head_under") > before) ++refused_under;
      else ++marked;
    }
  }
  std::printf("\n  sea state 6: head under %d of %d ticks; marks refused (head under) %d, made or other %d\n", under,
              under + clear, refused_under, marked);
  CHECK(under > 0);
  CHECK(clear > under);
  CHECK(refused_under > 0);
  CHECK(marked > 0);
}

TEST(Periscope, BeyondVisibilityAndHiddenBySeaCannotBeMarked) {
  Rig r(shipped_config());  // 20 km visibility
  r.contacts.add_polar(contact_id(1, 2, 3), kMerchant, r.own, 22'000.0, 10.0);
  r.raise_and_wait();
  r.point_at_true(10.0);
  r.mark();
  LONGS_EQUAL(1, r.rej.count_of("periscope.beyond_visibility"));
  // A submerged submarine shows nothing above the sea.
  r.contacts.n = 0;
  r.contacts.add(contact_id(1, 2, 4), kQuietSub, r.own.pos_ned_m[0] + 2000.0 * std::cos(10 * kDeg),
                 r.own.pos_ned_m[1] + 2000.0 * std::sin(10 * kDeg), 0, 5, 50.0);
  r.mark();
  LONGS_EQUAL(1, r.rej.count_of("periscope.hidden_by_sea"));
  LONGS_EQUAL(2, r.sensors.mark_refusals());
}

TEST(Periscope, NoAllocationAndIdenticalReplay) {
  auto run = [](uint64_t seed, uint64_t& allocs) {
    SensorsConfig cfg = shipped_config();
    cfg.environment.seed = seed;
    Rig r(cfg);
    for (int i = 0; i < 20; ++i) r.contacts.add_polar(contact_id(1, 1, static_cast<uint16_t>(i + 1)), kMerchant, r.own, 2000.0 + 900.0 * i, 18.0 * i);
    const keel::alloc::Counts before = keel::alloc::this_thread();
    r.raise_and_wait();
    StateHasher h;
    for (int k = 0; k < 10'000; ++k) {
      r.point_at_true(18.0 * (k % 20));
      r.controls.set(Field::kPeriscopeMark, (k % 4) < 2 ? 1 : 0);
      r.run(0.1);
    }
    allocs = keel::alloc::delta(before).allocs;
    r.sensors.hash_state(h);
    return std::pair{h.digest(), r.sensors.marks()};
  };
  uint64_t a1 = 0, a2 = 0, a3 = 0;
  const auto first = run(1, a1);
  const auto second = run(1, a2);
  const auto other = run(2, a3);
  CHECK(keel::alloc::active());
  LONGS_EQUAL(0, a1);
  LONGS_EQUAL(0, a2);
  CHECK(first.second > 1000);
  CHECK(first.first == second.first);
  CHECK(first.first != other.first);
}
