// Target motion analysis: a constant-velocity target track from one tracker's observations
// (sonar bearings, periscope marks with their stadimeter ranges) and the own ship's track.
//
// Method (deterministic, bounded):
//  1. Pseudo-linear least squares (Lindgren and Gong 1978; Aidala and Nardone 1982): for a
//     target at p0 + v tau (tau = t - t_ref, t_ref the newest observation), each bearing b
//     gives the linear equation  -sin b (n - o_n) + cos b (e - o_e) = 0  and each range R
//     cos b (n - o_n) + sin b (e - o_e) = R. Weighted by 1/sigma^2 (bearings also by
//     1/range^2 from the first pass) and solved as a 4x4 normal system: no initial guess.
//     Collapsed onto the own ship (range < kTmaMinRange_m, unobservable geometry) or
//     implausibly fast: start instead from a stationary target on the newest bearing at the
//     newest stadimeter range (else kTmaDefaultRange_m).
//  2. Gauss-Newton on the true residuals (bearing, range) from that start, kMaxIterations
//     at most, a step halved while the cost grows (maximum likelihood for Gaussian errors).
//  3. Covariance (J' W J)^-1; range, course and speed sigmas by first-order propagation.
// Bearings alone do not fix the range until the own ship manoeuvres (two legs): before
// that the normal matrix is near singular, the range sigma is huge and `converged` is false.
// Cost: at most kTmaMaxBearings bearings (an even stride over the history, ending at the
// newest) plus every range, x (2 + 5 kTmaMaxIterations) passes: about 10k atan2 per solve.
#pragma once

#include <cstdint>

#include "kernel/ownship.hpp"
#include "kernel/sensors/observation.hpp"
#include "kernel/sensors/sensors_config.hpp"
#include "kernel/state_hash.hpp"

namespace keel::kernel::sensors {

struct TmaSolution {
  bool valid = false;      // a solution was computed (enough observations)
  bool converged = false;  // range sigma below a quarter of the range: good enough to shoot
  uint8_t tracker = 0;
  uint64_t contact = 0;    // the tracker's contact (scoring, plots)
  int64_t t_ns = 0;        // the time the solution is for
  uint32_t observations = 0;
  double span_s = 0;       // time covered by the observations
  double north_m = 0, east_m = 0;      // target position at t
  double vel_north_mps = 0, vel_east_mps = 0;
  double range_m = 0, range_sigma_m = 0;       // from the own ship at t
  double bearing_rad = 0;                      // true, from the own ship at t
  double course_rad = 0, course_sigma_rad = 0;
  double speed_mps = 0, speed_sigma_mps = 0;
  double rms_bearing_residual_rad = 0;
  void hash(StateHasher& h) const noexcept {
    h.boolean(valid);
    h.boolean(converged);
    h.value(tracker);
    h.u64(contact);
    h.i64(t_ns);
    h.u64(observations);
    h.f64(north_m);
    h.f64(east_m);
    h.f64(vel_north_mps);
    h.f64(vel_east_mps);
    h.f64(range_m);
    h.f64(range_sigma_m);
    h.f64(course_rad);
    h.f64(speed_mps);
  }
};

inline constexpr int kTmaMaxIterations = 8;
// Plausibility: a solution nearer than kTmaMinRange_m or faster than kTmaMaxSpeed_mps is
// not a solution (the unobservable collapse onto the own ship); the fallback start range.
inline constexpr double kTmaMinRange_m = 300.0;
inline constexpr double kTmaMaxSpeed_mps = 40.0 * 1852.0 / 3600.0;
inline constexpr double kTmaDefaultRange_m = 10'000.0;
inline constexpr size_t kTmaMaxBearings = 240;  // bearings a solve uses (an even stride over the history)

// Solves one tracker at t_ns with the own ship at (own_north_m, own_east_m).
[[nodiscard]] TmaSolution solve_tma(const Tracker& tracker, const TmaConfig& cfg, int64_t t_ns,
                                    double own_north_m, double own_east_m) noexcept;

}  // namespace keel::kernel::sensors
