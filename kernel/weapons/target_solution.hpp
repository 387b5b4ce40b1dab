// The torpedo data computer (TDC): from a target solution (what the crew observed: bearing,
// range, course, speed at a time) to the fire-control figures the Weapons Officer sets.
//
//  - The target is advanced from the solution's time to now on its course and speed.
//  - The tube sits tube_parallax_m forward of the attack centre (the periscope) on the own
//    heading; bearings and ranges are taken from the tube (parallax).
//  - The intercept is the collision triangle solved exactly: |D + V t| = v_torpedo t, D the
//    target from the tube, V its velocity; the smallest positive t is the run time, the
//    torpedo course points at D + V t. The lead angle (course minus line of sight) then
//    obeys sin L = v_target sin(AOB) / v_torpedo (AOB: the angle on the target's bow,
//    starboard positive); tests/weapons/target_solution_test.cpp checks it against this
//    closed form over AOB 0..180 deg and target speeds 0..30 kn.
//  - Gyro angle: the torpedo course relative to the own heading, in (-pi, pi].
//  - In range: the run (v_torpedo t) within the weapon's range at the selected speed.
// Pure functions, plain data, SI units (angles in radians, true north, clockwise).
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

#include "kernel/state_hash.hpp"

namespace keel::kernel::weapons {

inline constexpr double kPi = std::numbers::pi;

inline double wrap_pi(double a) noexcept {
  a = std::fmod(a, 2.0 * kPi);
  if (a <= -kPi) a += 2.0 * kPi;
  if (a > kPi) a -= 2.0 * kPi;
  return a;
}
inline double wrap_2pi(double a) noexcept {
  a = std::fmod(a, 2.0 * kPi);
  if (a < 0) a += 2.0 * kPi;
  return a;
}

enum class SolutionSource : uint8_t { kNone = 0, kOrder = 1, kSensors = 2 };

struct TargetSolution {
  bool valid = false;
  SolutionSource source = SolutionSource::kNone;
  int64_t t_ns = 0;        // when it held
  double ref_north_m = 0;  // the attack centre it was taken from, at t_ns
  double ref_east_m = 0;
  double bearing_rad = 0;  // true, from the attack centre
  double range_m = 0;
  double course_rad = 0;  // the target's
  double speed_mps = 0;
  void hash(StateHasher& h) const noexcept {
    h.boolean(valid);
    h.u64(static_cast<uint64_t>(source));
    h.i64(t_ns);
    h.f64(ref_north_m);
    h.f64(ref_east_m);
    h.f64(bearing_rad);
    h.f64(range_m);
    h.f64(course_rad);
    h.f64(speed_mps);
  }
};

struct FireControl {
  bool valid = false;                            // an intercept exists
  bool in_range = false;                         // and the run is within the weapon's range
  double target_north_m = 0, target_east_m = 0;  // the target now
  double bearing_rad = 0;                        // line of sight from the tube, now
  double range_m = 0;                            // from the tube, now
  double aob_rad = 0;                            // angle on the bow, starboard positive, (-pi, pi]
  double lead_rad = 0;                           // torpedo course minus line of sight
  double course_rad = 0;                         // torpedo (gyro) course, true
  double gyro_rad = 0;                           // relative to own heading
  double run_time_s = 0;
  double run_m = 0;
  double aim_north_m = 0, aim_east_m = 0;  // the intercept point
  void hash(StateHasher& h) const noexcept {
    h.boolean(valid);
    h.boolean(in_range);
    h.f64(range_m);
    h.f64(course_rad);
    h.f64(run_time_s);
  }
};

// The target's position at t_ns from a solution.
inline void target_at(const TargetSolution& s, int64_t t_ns, double& north_m,
                      double& east_m) noexcept {
  const double dt = static_cast<double>(t_ns - s.t_ns) * 1e-9;
  north_m = s.ref_north_m + s.range_m * std::cos(s.bearing_rad) +
            s.speed_mps * std::cos(s.course_rad) * dt;
  east_m = s.ref_east_m + s.range_m * std::sin(s.bearing_rad) +
           s.speed_mps * std::sin(s.course_rad) * dt;
}

// Fire control for a torpedo of speed v_torpedo_mps and range weapon_range_m fired now
// (t_ns) from the tube of an own ship at (own_north_m, own_east_m) heading own_heading_rad.
inline FireControl compute_fire_control(const TargetSolution& s, int64_t t_ns, double own_north_m,
                                        double own_east_m, double own_heading_rad,
                                        double tube_parallax_m, double v_torpedo_mps,
                                        double weapon_range_m) noexcept {
  FireControl fc;
  if (!s.valid || !(v_torpedo_mps > 0)) return fc;
  target_at(s, t_ns, fc.target_north_m, fc.target_east_m);
  const double tube_n = own_north_m + tube_parallax_m * std::cos(own_heading_rad);
  const double tube_e = own_east_m + tube_parallax_m * std::sin(own_heading_rad);
  const double dn = fc.target_north_m - tube_n, de = fc.target_east_m - tube_e;
  const double vn = s.speed_mps * std::cos(s.course_rad), ve = s.speed_mps * std::sin(s.course_rad);
  fc.range_m = std::hypot(dn, de);
  fc.bearing_rad = wrap_2pi(std::atan2(de, dn));
  // Angle on the bow: the bearing of the firer from the target, relative to its heading.
  fc.aob_rad = wrap_pi(fc.bearing_rad + kPi - s.course_rad);
  // |D + V t|^2 = (s t)^2  ->  a t^2 + b t + c = 0
  const double a = vn * vn + ve * ve - v_torpedo_mps * v_torpedo_mps;
  const double b = 2.0 * (dn * vn + de * ve);
  const double c = dn * dn + de * de;
  double t = -1;
  if (std::fabs(a) < 1e-12) {
    if (b < 0) t = -c / b;
  } else {
    const double disc = b * b - 4 * a * c;
    if (disc >= 0) {
      const double r = std::sqrt(disc);
      // Numerically stable roots.
      const double q = -0.5 * (b + std::copysign(r, b));
      const double t1 = q / a, t2 = q != 0 ? c / q : -1;
      const double lo = std::fmin(t1, t2), hi = std::fmax(t1, t2);
      t = lo > 0 ? lo : (hi > 0 ? hi : -1);
    }
  }
  if (c == 0) t = 0;
  if (!(t >= 0)) return fc;
  fc.valid = true;
  fc.run_time_s = t;
  fc.run_m = v_torpedo_mps * t;
  fc.aim_north_m = tube_n + dn + vn * t;
  fc.aim_east_m = tube_e + de + ve * t;
  fc.course_rad = t > 0 ? wrap_2pi(std::atan2(de + ve * t, dn + vn * t)) : fc.bearing_rad;
  fc.lead_rad = wrap_pi(fc.course_rad - fc.bearing_rad);
  fc.gyro_rad = wrap_pi(fc.course_rad - own_heading_rad);
  fc.in_range = fc.run_m <= weapon_range_m;
  return fc;
}

// The closed form the TDC must agree with: sin L = v_t sin(AOB) / v_torpedo. AOB starboard
// positive (target's starboard side seen); the lead is toward the target's motion.
inline double closed_form_lead_rad(double aob_rad, double v_target_mps,
                                   double v_torpedo_mps) noexcept {
  return std::asin(v_target_mps * std::sin(aob_rad) / v_torpedo_mps);
}

}  // namespace keel::kernel::weapons
