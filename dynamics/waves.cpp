#include "dynamics/waves.hpp"

#include <cmath>
#include <limits>

namespace keel::dynamics {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The NATO sea state table for the open North Atlantic (Lee & Bales 1984, as tabulated in
// STANAG 4194 and in Fossen, Handbook of Marine Craft Hydrodynamics and Motion Control,
// 2011, table 8.3): Hs is the mean of the state's WMO code 3700 height range, Tp the most
// probable modal period. Sea state 1 (not separately tabulated) takes Hs 0.05 m and Tp from
// the fully developed Pierson-Moskowitz relation Hs = 0.0401 Tp^2; sea state 9 (">14 m")
// takes 14 m and the table's 20 s.
constexpr const char* kTableSource =
    "NATO/Bales open-ocean North Atlantic sea state table (Lee & Bales 1984; STANAG 4194; "
    "Fossen 2011 table 8.3): mean Hs, most probable modal period";
constexpr SeaStateRow kTable[kMaxSeaState + 1] = {
    {0, 0.0, 0.0, "calm (glassy), WMO code 3700 state 0"},
    {1, 0.05, 1.1, "WMO 0-0.1 m; Tp from Pierson-Moskowitz Hs = 0.0401 Tp^2"},
    {2, 0.3, 7.5, kTableSource},
    {3, 0.88, 7.5, kTableSource},
    {4, 1.88, 8.8, kTableSource},
    {5, 3.25, 9.7, kTableSource},
    {6, 5.0, 12.4, kTableSource},
    {7, 7.5, 15.0, kTableSource},
    {8, 11.5, 16.4, kTableSource},
    {9, 14.0, 20.0, "NATO/Bales table, state >8 (Hs > 14 m): 14 m, modal period 20 s"},
};

// splitmix64 (Steele, Lea & Flood 2014): the realisation's only random source.
struct SplitMix64 {
  uint64_t x;
  uint64_t next() noexcept {
    uint64_t z = (x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
};

// Kernels on [-pi/4, pi/4] (fdlibm's minimax coefficients, k_sin.c / k_cos.c).
double kernel_sin(double x) noexcept {
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const double z = x * x;
  return x + x * z * (S1 + z * (S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)))));
}
double kernel_cos(double x) noexcept {
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double z = x * x;
  const double r = z * z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
  const double hz = 0.5 * z;
  const double w = 1.0 - hz;
  return w + (((1.0 - w) - hz) + r);
}

double spectrum(double w, double wp, double hs, double ln_gamma) noexcept {
  const double r4 = (wp / w) * (wp / w) * (wp / w) * (wp / w);
  const double w5 = w * w * w * w * w;
  const double pm = 5.0 / 16.0 * hs * hs * wp * wp * wp * wp / w5 * det_exp(-1.25 * r4);
  const double sigma = w <= wp ? 0.07 : 0.09;
  const double d = (w - wp) / (sigma * wp);
  return pm * det_exp(det_exp(-0.5 * d * d) * ln_gamma);
}

}  // namespace

void det_sincos(double x, double& s, double& c) noexcept {
  if (!std::isfinite(x)) {
    s = c = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  // Cody-Waite reduction by pi/2 in three parts (fdlibm e_rem_pio2.c's constants; the first
  // part has 33 bits, so fn * kPio2_1 is exact for |fn| < 2^20).
  constexpr double kInvPio2 = 6.36619772367581382433e-01;
  constexpr double kPio2_1 = 1.57079632673412561417e+00;
  constexpr double kPio2_2 = 6.07710050630396597660e-11;
  constexpr double kPio2_3 = 2.02226624879595063154e-21;
  const double fn = std::floor(x * kInvPio2 + 0.5);
  const double r = ((x - fn * kPio2_1) - fn * kPio2_2) - fn * kPio2_3;
  const double sr = kernel_sin(r), cr = kernel_cos(r);
  const double q = fn - 4.0 * std::floor(fn * 0.25);  // fn mod 4, exact
  if (q == 0.0) {
    s = sr;
    c = cr;
  } else if (q == 1.0) {
    s = cr;
    c = -sr;
  } else if (q == 2.0) {
    s = -sr;
    c = -cr;
  } else {
    s = -cr;
    c = sr;
  }
}

double det_exp(double x) noexcept {
  if (std::isnan(x)) return x;
  if (x > 709.0) return std::numeric_limits<double>::infinity();
  if (x < -745.0) return 0.0;
  constexpr double kLog2e = 1.44269504088896338700e+00;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // 32 bits: k * kLn2Hi exact
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  const double k = std::floor(x * kLog2e + 0.5);
  const double r = (x - k * kLn2Hi) - k * kLn2Lo;  // |r| <= 0.35
  // Taylor series to r^14 / 14!: truncation below 1e-17 relative.
  double p = 1.0 / 87178291200.0;
  constexpr double kInvFact[] = {1.0 / 6227020800.0, 1.0 / 479001600.0, 1.0 / 39916800.0, 1.0 / 3628800.0,
                                 1.0 / 362880.0,     1.0 / 40320.0,     1.0 / 5040.0,     1.0 / 720.0,
                                 1.0 / 120.0,        1.0 / 24.0,        1.0 / 6.0,        0.5,
                                 1.0,                1.0};
  for (double f : kInvFact) p = p * r + f;
  return std::ldexp(p, static_cast<int>(k));
}

double det_log(double x) noexcept {
  if (!(x > 0.0)) return x == 0.0 ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::quiet_NaN();
  if (std::isinf(x)) return x;
  int e = 0;
  double m = std::frexp(x, &e);  // exact: x = m 2^e, m in [0.5, 1)
  if (m < 0.70710678118654752440) {
    m *= 2.0;
    --e;
  }
  const double s = (m - 1.0) / (m + 1.0);  // |s| <= 0.172
  const double s2 = s * s;
  double p = 1.0 / 25.0;
  for (int n = 23; n >= 1; n -= 2) p = p * s2 + 1.0 / static_cast<double>(n);
  constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10;
  const double de = static_cast<double>(e);
  return de * kLn2Hi + (2.0 * s * p + de * kLn2Lo);
}

const SeaStateRow& sea_state_row(int state) noexcept {
  if (state < 0) state = 0;
  if (state > kMaxSeaState) state = kMaxSeaState;
  return kTable[state];
}

WaveField::WaveField(const SeaConfig& cfg) noexcept : cfg_(cfg) {
  const SeaStateRow& row = sea_state_row(cfg.state);
  hs_m_ = row.hs_m;
  tp_s_ = row.tp_s;
  if (hs_m_ <= 0.0 || tp_s_ <= 0.0) return;  // calm
  const double gamma = cfg.gamma >= 1.0 ? cfg.gamma : 1.0;
  const double ln_gamma = det_log(gamma);
  const double wp = 2.0 * kPi / tp_s_;
  const double w_lo = 0.6 * wp, w_hi = 3.0 * wp;
  const double dw = (w_hi - w_lo) / static_cast<double>(kWaveFrequencies);
  const double dth = kPi / static_cast<double>(kWaveDirections);
  // Mean direction of travel: away from the wind (wind_from + 180 deg), clockwise from north.
  const double mean_rad = (cfg.wind_from_deg + 180.0) * (kPi / 180.0);
  SplitMix64 rng{cfg.seed};
  double total = 0.0;
  for (size_t i = 0; i < kWaveFrequencies; ++i) {
    for (size_t j = 0; j < kWaveDirections; ++j) {
      WaveComponent& c = c_[i * kWaveDirections + j];
      const double u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform();
      c.omega_rps = w_lo + (static_cast<double>(i) + u1) * dw;
      const double rel = -0.5 * kPi + (static_cast<double>(j) + u2) * dth;
      double sr = 0, cr = 0;
      det_sincos(rel, sr, cr);
      const double spread = 2.0 / kPi * cr * cr;  // cos^2 spreading, integrates to 1 over +-90 deg
      const double energy = spectrum(c.omega_rps, wp, hs_m_, ln_gamma) * dw * spread * dth;
      c.amplitude_m = energy;  // variance for now; amplitudes below
      total += energy;
      c.k_radpm = c.omega_rps * c.omega_rps / kG;  // deep water
      det_sincos(mean_rad + rel, c.dir_e, c.dir_n);
      c.k_n = c.k_radpm * c.dir_n;
      c.k_e = c.k_radpm * c.dir_e;
      c.phase_rad = 2.0 * kPi * u3;
    }
  }
  // The discrete spectrum carries exactly the sea state's variance (Hs / 4)^2.
  const double scale = total > 0.0 ? (hs_m_ / 4.0) * (hs_m_ / 4.0) / total : 0.0;
  n_ = kWaveComponents;
  for (size_t i = 0; i < n_; ++i) {
    c_[i].amplitude_m = std::sqrt(2.0 * c_[i].amplitude_m * scale);
    max_height_m_ += c_[i].amplitude_m;
  }
}

double WaveField::variance_m2() const noexcept {
  double v = 0;
  for (size_t i = 0; i < n_; ++i) v += 0.5 * c_[i].amplitude_m * c_[i].amplitude_m;
  return v;
}

double WaveField::height_m(double north_m, double east_m, double t_s) const noexcept {
  double eta = 0.0;
  for (size_t i = 0; i < n_; ++i) {
    const WaveComponent& c = c_[i];
    double s = 0, co = 0;
    det_sincos(c.k_n * north_m + c.k_e * east_m - c.omega_rps * t_s + c.phase_rad, s, co);
    eta += c.amplitude_m * co;
  }
  return eta;
}

WaveSample WaveField::sample(double north_m, double east_m, double t_s) const noexcept {
  WaveSample ws;
  for (size_t i = 0; i < n_; ++i) {
    const WaveComponent& c = c_[i];
    double s = 0, co = 0;
    det_sincos(c.k_n * north_m + c.k_e * east_m - c.omega_rps * t_s + c.phase_rad, s, co);
    ws.height_m += c.amplitude_m * co;
    const double as = c.amplitude_m * s;
    ws.slope_n -= as * c.k_n;
    ws.slope_e -= as * c.k_e;
    ws.dheight_dt_mps += as * c.omega_rps;
  }
  return ws;
}

std::array<double, 3> WaveField::velocity_ned_mps(double north_m, double east_m, double depth_m,
                                                  double t_s) const noexcept {
  const double d = depth_m > 0.0 ? depth_m : 0.0;
  std::array<double, 3> v{0.0, 0.0, 0.0};
  for (size_t i = 0; i < n_; ++i) {
    const WaveComponent& c = c_[i];
    double s = 0, co = 0;
    det_sincos(c.k_n * north_m + c.k_e * east_m - c.omega_rps * t_s + c.phase_rad, s, co);
    const double aw = c.amplitude_m * c.omega_rps * det_exp(-c.k_radpm * d);
    v[0] += aw * co * c.dir_n;
    v[1] += aw * co * c.dir_e;
    v[2] -= aw * s;  // up is -z
  }
  return v;
}

}  // namespace keel::dynamics
