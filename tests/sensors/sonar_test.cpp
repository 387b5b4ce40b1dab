// Passive sonar: the sonar equation's terms against their closed forms, detection ranges of
// a merchant at 15 kn and a quiet submarine at 5 kn at several own-ship speeds (issue 11,
// acceptance 2), bearing noise, waterfall rows.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "kernel/sensors/periscope.hpp"
#include "kernel/sensors/sonar.hpp"
#include "tests/sensors/sensors_fixture.hpp"

#include <CppUTest/TestHarness.h>

using namespace keel::kernel;
using namespace keel::kernel::sensors;
using namespace sensors_test;

namespace {
// Range at first detection: the contact starts `start_m` east of the own ship and runs
// west at its speed; the own ship runs east at `own_kn` (closing). Bearings once a second.
double first_detection_range(const SensorsConfig& cfg, ContactType type, double speed_kn, double own_kn,
                             double start_m, double* predicted = nullptr) {
  Sonar sonar(cfg, 3);
  TrackerTable trackers;  // large: the test's own
  Rng rng(7);
  FakeContacts contacts;
  contacts.add(contact_id(1, 1, 1), type, 0, start_m, 270.0, speed_kn);
  OwnShip own = own_at(0, 0, 100.0, 90.0, own_kn);
  const auto t_max = static_cast<int64_t>(start_m / ((speed_kn + own_kn) * kKn)) + 10;
  for (int64_t t = 1; t <= t_max; ++t) {
    contacts.advance(1.0);
    own.pos_ned_m[1] += own.speed_mps;
    (void)sonar.step(contacts, own, t * 1'000'000'000, trackers, rng);
    if (const Tracker* tr = trackers.find_contact(contact_id(1, 1, 1))) {
      const Contact& c = contacts.c[0];
      if (predicted) *predicted = sonar.detection_range_m(sonar.source_level_db(type, speed_kn * kKn), own.speed_mps);
      (void)tr;
      return std::hypot(c.pos_ned_m[0] - own.pos_ned_m[0], c.pos_ned_m[1] - own.pos_ned_m[1],
                        c.pos_ned_m[2] - own.pos_ned_m[2]);
    }
  }
  return 0.0;
}
}  // namespace

TEST_GROUP(Sonar){};

TEST(Sonar, TermsFollowTheSonarEquation) {
  const SensorsConfig cfg = shipped_config();
  Sonar s(cfg, 3);
  // TL = 20 log10 R + alpha R: 10 km, 0.028 dB/km.
  DOUBLES_EQUAL(80.0 + 0.28, s.transmission_loss_db(10'000.0), 1e-9);
  // Sea state 3 ambient 69.5 dB, self noise at 15 kn 72 dB: 10 log10(10^6.95 + 10^7.2) = 73.94.
  DOUBLES_EQUAL(10.0 * std::log10(std::pow(10.0, 6.95) + std::pow(10.0, 7.2)), s.noise_db(15.0 * kKn), 1e-9);
  // Source level interpolated in the merchant's table: 12.5 kn -> (155 + 165) / 2.
  DOUBLES_EQUAL(160.0, s.source_level_db(kMerchant, 12.5 * kKn), 1e-9);
  // The most specific type wins: a quiet submarine (1.4.x.5) is not the generic submarine.
  DOUBLES_EQUAL(127.0, s.source_level_db(kQuietSub, 5.0 * kKn), 1e-9);
  DOUBLES_EQUAL(125.0, s.source_level_db(ContactType{1, 4, 225, 3, 0, 0, 0}, 5.0 * kKn), 1e-9);
  // SE = 0 at the detection range.
  const double r = s.detection_range_m(165.0, 5.0 * kKn);
  const double se = 165.0 - s.transmission_loss_db(r) - (s.noise_db(5.0 * kKn) - 20.0) - 15.0;
  DOUBLES_EQUAL(0.0, se, 1e-6);
}

TEST(Sonar, MerchantIsHeardAtSeveralTimesTheRangeOfAQuietSubmarineAndSpeedShortensBoth) {
  const SensorsConfig cfg = shipped_config();
  std::printf("\n  own kn  merchant 15 kn: first detection km (sonar eq.)  quiet sub 5 kn: km (sonar eq.)  ratio\n");
  double last_m = 1e12, last_s = 1e12;
  for (double own_kn : {5.0, 10.0, 15.0, 20.0, 25.0}) {
    double pm = 0, ps = 0;
    const double m = first_detection_range(cfg, kMerchant, 15.0, own_kn, 150'000.0, &pm);
    const double s = first_detection_range(cfg, kQuietSub, 5.0, own_kn, 20'000.0, &ps);
    std::printf("  %6.0f  %28.2f (%6.2f)  %26.3f (%6.3f)  %5.1f\n", own_kn, m / 1000, pm / 1000, s / 1000, ps / 1000,
                m / s);
    CHECK(m > 0);
    CHECK(s > 0);
    CHECK(m > 3.0 * s);      // several times the range
    CHECK(m < last_m);       // faster own ship: shorter
    CHECK(s < last_s);
    // The first detection lies within one second's closing of the sonar equation's range.
    DOUBLES_EQUAL(pm, m, 15.0 * kKn + own_kn * kKn + 1.0);
    DOUBLES_EQUAL(ps, s, 5.0 * kKn + own_kn * kKn + 1.0);
    last_m = m;
    last_s = s;
  }
}

TEST(Sonar, BearingsAreNoisyAtTheConfiguredSigmaAndOneASecond) {
  const SensorsConfig cfg = shipped_config();
  Sonar sonar(cfg, 3);
  TrackerTable trackers;
  Rng rng(3);
  FakeContacts contacts;
  contacts.add(contact_id(1, 1, 1), kMerchant, 20'000.0 * std::cos(60 * kDeg), 20'000.0 * std::sin(60 * kDeg));
  contacts.c[0].vel_ned_mps = {15 * kKn, 0, 0};  // source level at 15 kn, held in place
  const OwnShip own = own_at(0, 0, 100.0, 0.0, 5.0);
  for (int64_t k = 0; k < 5000; ++k) (void)sonar.step(contacts, own, k * 200'000'000, trackers, rng);  // 1000 s
  const Tracker* tr = trackers.find_contact(contact_id(1, 1, 1));
  CHECK(tr != nullptr);
  LONGS_EQUAL(1000, tr->observations);  // one a second
  double sum = 0, sum2 = 0;
  for (size_t i = 0; i < tr->kept(); ++i) {
    const double e = wrap_pi(tr->oldest(i).bearing_rad - 60 * kDeg);
    sum += e;
    sum2 += e * e;
  }
  const double n = static_cast<double>(tr->kept());
  const double sd = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  const double sigma = tr->last.bearing_sigma_rad;
  std::printf("\n  bearing sigma %.3f deg (model %.3f deg), mean error %.4f deg, SE %.1f dB\n", sd / kDeg,
              sigma / kDeg, sum / n / kDeg, tr->signal_excess_db);
  DOUBLES_EQUAL(sigma, sd, 0.1 * sigma);
  DOUBLES_EQUAL(0.0, sum / n, 4.0 * sigma / std::sqrt(n));
}

TEST(Sonar, WaterfallRowShowsTheContactAboveTheNoise) {
  const SensorsConfig cfg = shipped_config();
  Sonar sonar(cfg, 3);
  Rng rng(5);
  FakeContacts contacts;
  contacts.add(contact_id(1, 1, 1), kMerchant, 10'000.0 * std::cos(121 * kDeg), 10'000.0 * std::sin(121 * kDeg), 0, 15);
  const OwnShip own = own_at(0, 0, 100.0, 0.0, 5.0);
  WaterfallRow row;
  CHECK(sonar.waterfall(contacts, own, 0, rng, row));
  CHECK(!sonar.waterfall(contacts, own, 500'000'000, rng, row));  // one a second
  CHECK(sonar.waterfall(contacts, own, 1'000'000'000, rng, row));
  LONGS_EQUAL(2, row.seq);
  size_t peak = 0;
  for (size_t b = 1; b < kWaterfallBins; ++b) {
    if (row.level_db[b] > row.level_db[peak]) peak = b;
  }
  LONGS_EQUAL(60, peak);  // 120..122 deg
  CHECK(row.level_db[peak] > row.noise_db + 20.0f);
  CHECK(std::fabs(row.level_db[0] - row.noise_db) < 6.0f);  // opposite side: noise
}

// The row rate is the configured one at any tick rate: rows fall on the interval's grid (the
// first tick at or after each multiple), not one interval after the tick of the last row
// (which at 60 Hz, dt 16,666,667 ns, gave a row every 61 ticks: 0.984 rows a second).
// Bearings on the interval's grid as the waterfall's rows: at 60 Hz the old schedule (this
// tick + interval) took a bearing every 61 ticks, 0.984 a second, and drifted a tick late
// per bearing.
TEST(Sonar, BearingsKeepTheConfiguredRateAtAnyTickRate) {
  SensorsConfig cfg = shipped_config();
  for (const double interval_s : {1.0, 0.25}) {
    cfg.sonar.bearing_interval_s = interval_s;
    for (const int64_t dt_ns : {int64_t{16'666'667}, int64_t{20'000'000}, int64_t{100'000'000}, int64_t{1'000'000}}) {
      Sonar sonar(cfg, 3);
      TrackerTable trackers;
      Rng rng(5);
      FakeContacts contacts;
      const OwnShip own = own_at(0, 0, 100.0, 0.0, 5.0);
      const auto iv_ns = static_cast<int64_t>(interval_s * 1e9);
      int64_t rounds = 0, worst_late_ns = 0;
      for (int64_t t = dt_ns; t < 600'000'000'000 + dt_ns; t += dt_ns) {
        if (!sonar.step(contacts, own, t, trackers, rng)) continue;
        if (rounds++ > 0) worst_late_ns = std::max(worst_late_ns, t - (t / iv_ns) * iv_ns);
      }
      LONGS_EQUAL(static_cast<long>(600.0 / interval_s) + 1, static_cast<long>(rounds));
      CHECK(worst_late_ns < dt_ns);
    }
  }
}

TEST(Sonar, WaterfallRowsKeepTheConfiguredRateAtAnyTickRate) {
  SensorsConfig cfg = shipped_config();
  for (const double interval_s : {1.0, 0.25}) {
    cfg.sonar.waterfall_interval_s = interval_s;
    for (const int64_t dt_ns : {int64_t{16'666'667}, int64_t{20'000'000}, int64_t{100'000'000}, int64_t{1'000'000}}) {
      Sonar sonar(cfg, 3);
      Rng rng(5);
      FakeContacts contacts;
      const OwnShip own = own_at(0, 0, 100.0, 0.0, 5.0);
      WaterfallRow row;
      const auto iv_ns = static_cast<int64_t>(interval_s * 1e9);
      int64_t rows = 0, last_ns = -1, worst_late_ns = 0;
      for (int64_t t = dt_ns; t < 600'000'000'000 + dt_ns; t += dt_ns) {
        if (!sonar.waterfall(contacts, own, t, rng, row)) continue;
        ++rows;
        if (last_ns >= 0) {
          const int64_t due = (t / iv_ns) * iv_ns;  // the grid point this row is for
          worst_late_ns = std::max(worst_late_ns, t - due);
          CHECK(t - last_ns > 0);
        }
        last_ns = t;
      }
      // 600 s: one row per interval (plus the first, at the first tick).
      LONGS_EQUAL(static_cast<long>(600.0 / interval_s) + 1, static_cast<long>(rows));
      CHECK(worst_late_ns < dt_ns);
      LONGS_EQUAL(rows, static_cast<long>(row.seq));
      DOUBLES_EQUAL(interval_s, row.interval_s, 1e-6);
    }
  }
}

TEST(Sonar, DiscardLeavesTheGeneratorWhereTheDrawsWould) {
  Rng a(99), b(99);
  for (int i = 0; i < 1000; ++i) (void)a.next();
  b.discard(1000);
  UNSIGNED_LONGLONGS_EQUAL(a.next(), b.next());
  for (int i = 0; i < 180; ++i) (void)a.normal();
  b.discard(Sonar::kWaterfallDraws);
  UNSIGNED_LONGLONGS_EQUAL(a.next(), b.next());
}

// A skipped row (nobody reads it) moves the schedule, the row count and the error stream
// exactly as a computed one: same sonar state, same generator, row after row.
TEST(Sonar, SkippedWaterfallRowsAdvanceLikeComputedOnes) {
  const SensorsConfig cfg = shipped_config();
  Sonar computed(cfg, 3), skipped(cfg, 3);
  Rng rc(5), rs(5);
  FakeContacts contacts;
  contacts.add(contact_id(1, 1, 1), kMerchant, 8'000.0, 3'000.0, 200, 12);
  const OwnShip own = own_at(0, 0, 100.0, 30.0, 6.0);
  WaterfallRow row;
  int rows = 0;
  for (int64_t t = 0; t < 30'000'000'000; t += 100'000'000) {
    const bool a = computed.waterfall(contacts, own, t, rc, row);
    const bool b = skipped.skip_waterfall(t, rs);
    CHECK_EQUAL(a, b);
    rows += a ? 1 : 0;
    StateHasher ha, hb;
    computed.hash_state(ha);
    skipped.hash_state(hb);
    rc.hash_state(ha);
    rs.hash_state(hb);
    UNSIGNED_LONGLONGS_EQUAL(ha.digest(), hb.digest());
  }
  LONGS_EQUAL(30, rows);
  LONGS_EQUAL(30, row.seq);
}
