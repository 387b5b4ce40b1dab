// The sea surface: one wave model shared by the kernel (buoyancy and pitch of a surfaced or
// broaching boat, the periscope head washed under) and keel-render (the wave carpet).
//
// Pure maths, no Keel dependencies. Linear (Airy) deep-water waves realised as a sum of
// kWaveComponents long-crested components drawn from a directional JONSWAP spectrum
// (gamma = 1: Pierson-Moskowitz) whose significant height Hs and peak period Tp come from
// the WMO/NATO sea state table (sea_state_row). Spreading cos^2 about the mean direction
// (waves travel away from the wind: toward wind_from + 180 deg), deep-water dispersion
// omega^2 = g k. The realisation is defined entirely by (seed, sea state, wind direction,
// gamma) and the simulated time: no global random generator, no wall clock.
//
// Bit-identical in every process: every value (set-up and evaluation) is computed with
// IEEE +, -, *, /, sqrt and Keel's own range-reduced polynomials for sin, cos, exp and log
// (waves.cpp), never the C library's transcendental functions, so two processes (or two
// machines with different libm) that run this code on the same inputs get the same bits.
// Keel builds without -ffast-math and with FP contraction off (ISO C++ mode), so the
// compiler does not fuse or reorder these operations.
//
// Frames: world North-East-Down positions (m) about the configured origin; the surface
// elevation eta is UP (m above the mean sea level, which is NED z = 0). Time in seconds of
// simulated time.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace keel::dynamics {

// One row of the sea state table: significant wave height and modal (peak) period.
struct SeaStateRow {
  int state = 0;
  double hs_m = 0;   // significant wave height (mean of the state's range)
  double tp_s = 0;   // most probable modal period
  const char* source = "";
};
inline constexpr int kMaxSeaState = 9;
// Rows 0..9; an out-of-range state is clamped.
[[nodiscard]] const SeaStateRow& sea_state_row(int state) noexcept;

struct SeaConfig {
  int state = 0;              // WMO sea state 0..9 (0: calm, no waves)
  uint64_t seed = 1;          // realisation
  double wind_from_deg = 0;   // the direction the wind and waves come FROM, degrees true
  double gamma = 3.3;         // JONSWAP peak enhancement (1.0: Pierson-Moskowitz)
};

inline constexpr size_t kWaveFrequencies = 16;
inline constexpr size_t kWaveDirections = 4;
inline constexpr size_t kWaveComponents = kWaveFrequencies * kWaveDirections;

struct WaveComponent {
  double amplitude_m = 0;
  double omega_rps = 0;         // circular frequency
  double k_radpm = 0;           // wavenumber, omega^2 / g
  double dir_n = 1, dir_e = 0;  // unit direction of travel (north, east)
  double k_n = 0, k_e = 0;      // wavenumber vector k (dir_n, dir_e), rad/m
  double phase_rad = 0;
};

struct WaveSample {
  double height_m = 0;        // eta, up
  double slope_n = 0;         // d eta / d north
  double slope_e = 0;         // d eta / d east
  double dheight_dt_mps = 0;  // d eta / d t (vertical velocity of the surface, up)
};

class WaveField {
 public:
  static constexpr double kG = 9.80665;

  WaveField() = default;  // calm
  explicit WaveField(const SeaConfig& cfg) noexcept;

  [[nodiscard]] bool calm() const noexcept { return n_ == 0; }
  [[nodiscard]] const SeaConfig& config() const noexcept { return cfg_; }
  [[nodiscard]] double hs_m() const noexcept { return hs_m_; }
  [[nodiscard]] double tp_s() const noexcept { return tp_s_; }
  // Upper bound of |eta| anywhere at any time (sum of amplitudes).
  [[nodiscard]] double max_height_m() const noexcept { return max_height_m_; }
  [[nodiscard]] size_t size() const noexcept { return n_; }
  [[nodiscard]] const WaveComponent& component(size_t i) const noexcept { return c_[i]; }
  // Variance of eta (m^2) of the realisation: sum a^2 / 2 = (Hs / 4)^2.
  [[nodiscard]] double variance_m2() const noexcept;

  // Surface elevation (m, up) at a horizontal NED point and simulated time.
  [[nodiscard]] double height_m(double north_m, double east_m, double t_s) const noexcept;
  // Elevation, slopes and surface vertical velocity in one pass.
  [[nodiscard]] WaveSample sample(double north_m, double east_m, double t_s) const noexcept;
  // Water particle velocity (m/s, NED: down positive) at depth_m below the mean surface
  // (linear theory, deep water: each component decays as exp(-k depth)); depth_m < 0 is
  // taken as 0.
  [[nodiscard]] std::array<double, 3> velocity_ned_mps(double north_m, double east_m, double depth_m,
                                                       double t_s) const noexcept;

 private:
  SeaConfig cfg_{};
  double hs_m_ = 0, tp_s_ = 0, max_height_m_ = 0;
  size_t n_ = 0;
  std::array<WaveComponent, kWaveComponents> c_{};
};

// Keel's deterministic elementary functions (the ones the wave model uses), exposed for
// tests: |error| below 2 ulp of the C library's for the ranges the wave model uses.
void det_sincos(double x, double& s, double& c) noexcept;
[[nodiscard]] double det_exp(double x) noexcept;
[[nodiscard]] double det_log(double x) noexcept;  // x > 0

}  // namespace keel::dynamics
