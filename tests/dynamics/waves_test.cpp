// The wave model against its definition: the sea state table, significant height measured
// over a patch, zero mean, deep-water dispersion, derivatives, determinism.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include "dynamics/waves.hpp"

// CppUTest last: its leak-detection macros redefine new.
#include <CppUTest/TestHarness.h>

using keel::dynamics::SeaConfig;
using keel::dynamics::WaveField;

namespace {

uint64_t bits(double d) {
  uint64_t u = 0;
  std::memcpy(&u, &d, sizeof u);
  return u;
}

struct PatchStats {
  double mean = 0, hs = 0;
};

// 4 x standard deviation of eta over a square patch (side_m, spacing_m) at times t_s.
PatchStats patch(const WaveField& w, double side_m, double spacing_m, std::initializer_list<double> times) {
  double sum = 0, sum2 = 0;
  long n = 0;
  for (double t : times) {
    for (double x = 0; x < side_m; x += spacing_m) {
      for (double y = 0; y < side_m; y += spacing_m) {
        const double h = w.height_m(x, y, t);
        sum += h;
        sum2 += h * h;
        ++n;
      }
    }
  }
  PatchStats s;
  s.mean = sum / static_cast<double>(n);
  s.hs = 4.0 * std::sqrt(sum2 / static_cast<double>(n) - s.mean * s.mean);
  return s;
}

}  // namespace

TEST_GROUP(WaveSeaStateTable){};

TEST(WaveSeaStateTable, SeaStateFourIsHs188Tp88WithASource) {
  const auto& r = keel::dynamics::sea_state_row(4);
  DOUBLES_EQUAL(1.88, r.hs_m, 0.0);
  DOUBLES_EQUAL(8.8, r.tp_s, 0.0);
  CHECK(std::strlen(r.source) > 10);
  double last = -1;
  for (int s = 0; s <= keel::dynamics::kMaxSeaState; ++s) {
    const auto& row = keel::dynamics::sea_state_row(s);
    CHECK(row.hs_m > last);  // heights rise with the state
    CHECK(std::strlen(row.source) > 0);
    last = row.hs_m;
  }
  DOUBLES_EQUAL(14.0, keel::dynamics::sea_state_row(42).hs_m, 0.0);  // clamped
}

TEST(WaveSeaStateTable, SeaStateZeroIsCalmAndFlat) {
  SeaConfig c;
  c.state = 0;
  WaveField w(c);
  CHECK(w.calm());
  DOUBLES_EQUAL(0.0, w.height_m(123.0, -45.0, 6.0), 0.0);
  DOUBLES_EQUAL(0.0, w.max_height_m(), 0.0);
}

TEST_GROUP(WaveDeterministicMaths){};

TEST(WaveDeterministicMaths, SinCosExpLogAgreeWithTheCLibrary) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> wide(-2e5, 2e5), narrow(-10, 10), pos(1e-3, 1e3);
  double worst_trig = 0, worst_exp = 0, worst_log = 0;
  for (int i = 0; i < 200000; ++i) {
    const double x = i % 2 ? wide(rng) : narrow(rng);
    double s = 0, c = 0;
    keel::dynamics::det_sincos(x, s, c);
    worst_trig = std::max({worst_trig, std::fabs(s - std::sin(x)), std::fabs(c - std::cos(x))});
    const double xe = narrow(rng) * 30.0;
    worst_exp = std::max(worst_exp, std::fabs(keel::dynamics::det_exp(xe) / std::exp(xe) - 1.0));
    const double xl = pos(rng);
    worst_log = std::max(worst_log, std::fabs(keel::dynamics::det_log(xl) - std::log(xl)));
  }
  std::printf("\n  worst |sin/cos - libm| %.3g, exp relative %.3g, log %.3g\n", worst_trig, worst_exp, worst_log);
  CHECK(worst_trig < 1e-10);  // large arguments: the reduction's last bits
  CHECK(worst_exp < 4e-16);
  CHECK(worst_log < 4e-15);
}

TEST_GROUP(WaveField){};

TEST(WaveField, SignificantHeightOverAPatchIsTheSeaStatesWithinTenPercent) {
  for (int state : {2, 4, 6, 8}) {
    SeaConfig c;
    c.state = state;
    c.seed = 11;
    c.wind_from_deg = 30;
    WaveField w(c);
    const double hs = keel::dynamics::sea_state_row(state).hs_m;
    DOUBLES_EQUAL(hs * hs / 16.0, w.variance_m2(), 1e-12 * hs * hs);
    // A patch several peak wavelengths across (lambda_p = g Tp^2 / 2 pi).
    const double lp = WaveField::kG * w.tp_s() * w.tp_s() / (2.0 * 3.14159265358979323846);
    const PatchStats s = patch(w, 8.0 * lp, lp / 24.0, {0.0, 37.0});
    std::printf("\n  sea state %d: Hs table %.2f m, measured over %.0f m patch %.3f m (%+.1f %%), mean %.4f m", state,
                hs, 8.0 * lp, s.hs, 100.0 * (s.hs / hs - 1.0), s.mean);
    CHECK(std::fabs(s.hs / hs - 1.0) < 0.10);
    CHECK(std::fabs(s.mean) < 0.03 * hs);  // zero mean
  }
}

TEST(WaveField, ZeroMeanAndTableHeightInATimeSeriesAtAPoint) {
  SeaConfig c;
  c.state = 5;
  c.seed = 3;
  WaveField w(c);
  double sum = 0, sum2 = 0;
  const int n = 3 * 3600 * 4;  // three hours at 4 Hz
  for (int i = 0; i < n; ++i) {
    const double h = w.height_m(10.0, -20.0, 0.25 * i);
    sum += h;
    sum2 += h * h;
  }
  const double mean = sum / n, hs = 4.0 * std::sqrt(sum2 / n - mean * mean);
  std::printf("\n  3 h record: Hs %.3f m (table 3.25), mean %.4f m\n", hs, mean);
  DOUBLES_EQUAL(3.25, hs, 0.1 * 3.25);
  CHECK(std::fabs(mean) < 0.02 * 3.25);
}

TEST(WaveField, EveryComponentObeysDeepWaterDispersionAndTheWavesTravelDownwind) {
  SeaConfig c;
  c.state = 6;
  c.wind_from_deg = 270.0;  // west wind: waves travel east
  WaveField w(c);
  CHECK_EQUAL(keel::dynamics::kWaveComponents, w.size());
  double mean_e = 0, peak_e = 0, peak_w = 0;
  for (size_t i = 0; i < w.size(); ++i) {
    const auto& k = w.component(i);
    DOUBLES_EQUAL(k.omega_rps * k.omega_rps, WaveField::kG * k.k_radpm, 1e-12 * k.omega_rps * k.omega_rps);
    DOUBLES_EQUAL(1.0, k.dir_n * k.dir_n + k.dir_e * k.dir_e, 1e-15);
    CHECK(k.dir_e >= -1e-12);  // cos^2 spreading: within +-90 deg of east
    mean_e += k.amplitude_m * k.amplitude_m * k.dir_e;
    if (k.amplitude_m > peak_e) {
      peak_e = k.amplitude_m;
      peak_w = k.omega_rps;
    }
  }
  CHECK(mean_e > 0);
  // The most energetic component lies within one frequency bin of the peak 2 pi / Tp.
  const double wp = 2.0 * 3.14159265358979323846 / w.tp_s();
  DOUBLES_EQUAL(wp, peak_w, 2.4 * wp / keel::dynamics::kWaveFrequencies);
}

TEST(WaveField, CrossingPeriodInTimeAndCrossingLengthInSpaceFollowDeepWaterDispersion) {
  // Rice: zero up-crossings come at a rate sqrt(m2 / m0) / 2 pi. In time m2 = sum omega^2
  // a^2 / 2; along a line in the mean direction m2 = sum (k cos dtheta)^2 a^2 / 2 with
  // k = omega^2 / g (deep water). The field's measured crossings must match both.
  SeaConfig c;
  c.state = 5;
  c.seed = 5;
  c.wind_from_deg = 180.0;  // waves travel north
  WaveField w(c);
  double m0 = 0, m2t = 0, m2x = 0;
  for (size_t i = 0; i < w.size(); ++i) {
    const auto& k = w.component(i);
    const double e = 0.5 * k.amplitude_m * k.amplitude_m;
    const double kx = k.omega_rps * k.omega_rps / WaveField::kG * k.dir_n;
    m0 += e;
    m2t += e * k.omega_rps * k.omega_rps;
    m2x += e * kx * kx;
  }
  const double tz = 2.0 * 3.14159265358979323846 * std::sqrt(m0 / m2t);
  const double lz = 2.0 * 3.14159265358979323846 * std::sqrt(m0 / m2x);
  auto crossings = [](auto&& f, int n) {
    int up = 0;
    double prev = f(0);
    for (int i = 1; i < n; ++i) {
      const double h = f(i);
      if (prev < 0 && h >= 0) ++up;
      prev = h;
    }
    return up;
  };
  const double dt = 0.1, dx = 1.0;
  const int nt = 6 * 3600 * 10, nx = 200000;
  const int ut = crossings([&](int i) { return w.height_m(0, 0, dt * i); }, nt);
  const int ux = crossings([&](int i) { return w.height_m(dx * i, 0, 0); }, nx);
  const double tz_meas = dt * nt / ut, lz_meas = dx * nx / ux;
  std::printf("\n  Tz %.3f s (spectrum %.3f), Lz %.2f m (spectrum with k = omega^2/g %.2f)\n", tz_meas, tz, lz_meas, lz);
  DOUBLES_EQUAL(tz, tz_meas, 0.05 * tz);
  DOUBLES_EQUAL(lz, lz_meas, 0.05 * lz);
}

TEST(WaveField, SlopesAndSurfaceVelocityAreTheDerivativesOfTheHeight) {
  SeaConfig c;
  c.state = 5;
  c.seed = 99;
  WaveField w(c);
  const double h = 1e-4;
  for (double x : {0.0, 150.0, -2345.0}) {
    const double y = 0.7 * x + 10, t = 12.5 + x * 1e-3;
    const auto s = w.sample(x, y, t);
    DOUBLES_EQUAL(w.height_m(x, y, t), s.height_m, 1e-12);
    DOUBLES_EQUAL((w.height_m(x + h, y, t) - w.height_m(x - h, y, t)) / (2 * h), s.slope_n, 1e-6);
    DOUBLES_EQUAL((w.height_m(x, y + h, t) - w.height_m(x, y - h, t)) / (2 * h), s.slope_e, 1e-6);
    DOUBLES_EQUAL((w.height_m(x, y, t + h) - w.height_m(x, y, t - h)) / (2 * h), s.dheight_dt_mps, 1e-6);
    const auto v = w.velocity_ned_mps(x, y, 0.0, t);
    DOUBLES_EQUAL(-s.dheight_dt_mps, v[2], 1e-9);  // kinematic surface condition
    const auto deep = w.velocity_ned_mps(x, y, 300.0, t);
    CHECK(std::fabs(deep[0]) + std::fabs(deep[1]) + std::fabs(deep[2]) <
          0.05 * (std::fabs(v[0]) + std::fabs(v[1]) + std::fabs(v[2]) + 1e-3));
  }
}

TEST(WaveField, DefinedEntirelyBySeedStateAndWindToTheLastBit) {
  SeaConfig c;
  c.state = 4;
  c.seed = 12345;
  c.wind_from_deg = 45;
  WaveField a(c), b(c);
  for (int i = 0; i < 100; ++i) {
    const double x = 37.0 * i - 1000.0, y = 11.0 * i, t = 0.1 * i;
    CHECK_EQUAL(bits(a.height_m(x, y, t)), bits(b.height_m(x, y, t)));
  }
  SeaConfig d = c;
  d.seed = 12346;
  CHECK(WaveField(d).height_m(5, 5, 5) != a.height_m(5, 5, 5));
  d = c;
  d.wind_from_deg = 46;
  CHECK(WaveField(d).height_m(500, 5, 5) != a.height_m(500, 5, 5));
  // The exact bits at one point: the same on any machine (no libm in the model), and the
  // value keel-render and the kernel print (tests/render/render_wave_agree_test.sh).
  const double h = a.height_m(100.0, 200.0, 30.0);
  std::printf("\n  height at (100, 200) m, t 30 s, state 4, seed 12345, wind 45: %a (%.17g m)\n", h, h);
  CHECK_EQUAL(0xbfe8d91c1f88812bull, bits(h));  // -0x1.8d91c1f88812bp-1
}

// The kernel's use of the waves: a surfaced boat's buoyancy and pitch respond to them.
#include "tests/dynamics/sim.hpp"

namespace {

struct Motion {
  double heave_std_m = 0, pitch_std_deg = 0;
  keel::dynamics::State end;
};

// SSN on the surface (tanks blown), at rest, for `seconds` after a settling run in calm water.
Motion surfaced_in(int sea_state, double seconds, double start_depth_m = 5.5, double tanks = 0.0) {
  using namespace keel;
  using namespace keel::test;
  Sim s(vehicle("config/vehicles/ssn.toml"));
  s.state.pos_ned_m = {0, 0, start_depth_m};
  s.state.mbt_fwd_level = s.state.mbt_aft_level = tanks;
  s.run(200.0, 10.0);  // settle in calm water
  SeaConfig c;
  c.state = sea_state;
  c.seed = 4;
  c.wind_from_deg = 0.0;  // head seas for a boat heading north
  WaveField w(c);
  s.model.set_waves(&w);
  double sz = 0, sz2 = 0, sp = 0, sp2 = 0;
  int n = 0;
  const double dt = 0.1;
  for (int i = 0; i < static_cast<int>(seconds / dt); ++i) {
    s.model.sample_surface(s.state, s.t_s + 0.5 * dt);
    s.tick(dt);
    const double z = s.state.pos_ned_m.z(), p = s.euler().pitch_rad / kDeg;
    sz += z, sz2 += z * z, sp += p, sp2 += p * p, ++n;
  }
  Motion m;
  m.heave_std_m = std::sqrt(std::max(0.0, sz2 / n - (sz / n) * (sz / n)));
  m.pitch_std_deg = std::sqrt(std::max(0.0, sp2 / n - (sp / n) * (sp / n)));
  m.end = s.state;
  CHECK_EQUAL(0, s.faults);
  s.model.set_waves(nullptr);
  return m;
}

}  // namespace

TEST_GROUP(WaveVehicle){};

TEST(WaveVehicle, SurfacedBoatHeavesAndPitchesInSeaStateFiveAndNotInCalm) {
  const Motion calm = surfaced_in(0, 300.0);
  const Motion rough = surfaced_in(5, 300.0);
  std::printf("\n  surfaced SSN, 300 s: calm heave std %.4f m pitch std %.4f deg; sea state 5 heave std %.3f m "
              "pitch std %.3f deg\n",
              calm.heave_std_m, calm.pitch_std_deg, rough.heave_std_m, rough.pitch_std_deg);
  CHECK(calm.heave_std_m < 0.01);
  CHECK(calm.pitch_std_deg < 0.02);
  // Hs 3.25 m: a 100 m hull heaves a sizeable fraction of the wave's sigma (0.81 m) and pitches.
  CHECK(rough.heave_std_m > 0.1);
  CHECK(rough.heave_std_m < 1.5);
  CHECK(rough.pitch_std_deg > 0.1);
  CHECK(rough.pitch_std_deg < 10.0);
}

TEST(WaveVehicle, DeepBoatIsUntouchedByTheWavesToTheLastBit) {
  // Neutral (tanks flooded) at 100 m: far below the highest crest of sea state 6.
  const Motion calm = surfaced_in(0, 60.0, 100.0, 1.0);
  const Motion rough = surfaced_in(6, 60.0, 100.0, 1.0);
  DOUBLES_EQUAL(100.0, rough.end.pos_ned_m.z(), 1.0);
  for (int i = 0; i < 3; ++i) CHECK_EQUAL(bits(calm.end.pos_ned_m[i]), bits(rough.end.pos_ned_m[i]));
  for (int i = 0; i < 6; ++i) CHECK_EQUAL(bits(calm.end.nu[i]), bits(rough.end.nu[i]));
}
