// The torpedo data computer against the closed form of the collision triangle.
#include <CppUTest/TestHarness.h>

#include <cmath>
#include <cstdio>

#include "kernel/weapons/target_solution.hpp"

using namespace keel::kernel::weapons;

namespace {
constexpr double kDeg = kPi / 180.0;
constexpr double kKn = 1852.0 / 3600.0;

// A target at (range, bearing) from the origin with the given angle on the bow (starboard
// positive) and speed, as an order would enter it.
TargetSolution solution(double range_m, double bearing_deg, double aob_deg, double speed_kn) {
  TargetSolution s;
  s.valid = true;
  s.source = SolutionSource::kOrder;
  s.range_m = range_m;
  s.bearing_rad = bearing_deg * kDeg;
  s.course_rad = wrap_2pi(s.bearing_rad + kPi - aob_deg * kDeg);
  s.speed_mps = speed_kn * kKn;
  return s;
}
}  // namespace

TEST_GROUP(TargetSolution){};

TEST(TargetSolution, LeadEqualsClosedFormOverAobAndTargetSpeed) {
  double worst = 0, worst_aob = 0, worst_v = 0;
  int cases = 0;
  for (double v_torp_kn : {40.0, 55.0}) {
    for (int aob = 0; aob <= 180; ++aob) {
      for (int vt = 0; vt <= 30; ++vt) {
        const TargetSolution s = solution(5000, 37.0, aob, vt);
        const FireControl fc =
            compute_fire_control(s, 0, 0, 0, 10.0 * kDeg, 0.0, v_torp_kn * kKn, 1e9);
        CHECK(fc.valid);
        DOUBLES_EQUAL(static_cast<double>(aob), fc.aob_rad / kDeg, 1e-9);
        const double want = closed_form_lead_rad(aob * kDeg, vt * kKn, v_torp_kn * kKn);
        const double err = std::fabs(fc.lead_rad - want) / kDeg;
        if (err > worst) {
          worst = err;
          worst_aob = aob;
          worst_v = vt;
        }
        ++cases;
      }
    }
  }
  std::printf(
      "\nTDC lead vs closed form: %d cases (AOB 0..180 deg, 0..30 kn, 40/55 kn torpedo), worst "
      "%.3g deg at AOB %.0f, %.0f kn\n",
      cases, worst, worst_aob, worst_v);
  CHECK(worst < 0.1);
  CHECK(worst < 1e-9);  // the exact collision triangle: rounding only
}

TEST(TargetSolution, PortAobLeadsToPort) {
  const FireControl fc =
      compute_fire_control(solution(4000, 0, -60, 15), 0, 0, 0, 0, 0, 55 * kKn, 1e9);
  CHECK(fc.valid);
  CHECK(fc.lead_rad < 0);  // the target shows its port side: it crosses right to left
  DOUBLES_EQUAL(closed_form_lead_rad(-60 * kDeg, 15 * kKn, 55 * kKn), fc.lead_rad, 1e-12);
}

TEST(TargetSolution, GyroAngleIsRelativeToOwnHeadingAndRunTimeClosesTheTriangle) {
  const TargetSolution s = solution(6000, 90, 45, 20);
  const FireControl fc = compute_fire_control(s, 0, 0, 0, 30 * kDeg, 0, 55 * kKn, 1e9);
  CHECK(fc.valid);
  DOUBLES_EQUAL(wrap_pi(fc.course_rad - 30 * kDeg), fc.gyro_rad, 1e-12);
  // The torpedo and the target meet: both at the aim point after the run time.
  double tn = 0, te = 0;
  target_at(s, static_cast<int64_t>(fc.run_time_s * 1e9), tn, te);
  DOUBLES_EQUAL(fc.aim_north_m, tn, 1e-3);
  DOUBLES_EQUAL(fc.aim_east_m, te, 1e-3);
  DOUBLES_EQUAL(fc.run_m, std::hypot(fc.aim_north_m, fc.aim_east_m), 1e-6);
}

TEST(TargetSolution, TubeParallaxShiftsTheLineOfSight) {
  // Target abeam to starboard, 1000 m; tubes 20 m forward: the line of sight from the
  // tube points aft of the beam by atan(20 / 1000).
  const TargetSolution s = solution(1000, 90, 90, 0);
  const FireControl fc = compute_fire_control(s, 0, 0, 0, 0, 20.0, 55 * kKn, 1e9);
  CHECK(fc.valid);
  DOUBLES_EQUAL(90.0 + std::atan2(20.0, 1000.0) / kDeg, fc.bearing_rad / kDeg, 1e-9);
  DOUBLES_EQUAL(std::hypot(1000.0, 20.0), fc.range_m, 1e-9);
}

TEST(TargetSolution, AdvancesTheTargetFromTheSolutionTime) {
  TargetSolution s = solution(5000, 0, 90, 10);  // crossing left to right, course 090
  s.t_ns = 0;
  const FireControl later = compute_fire_control(s, 60'000'000'000, 0, 0, 0, 0, 55 * kKn, 1e9);
  DOUBLES_EQUAL(10 * kKn * 60, later.target_east_m, 1e-6);
  DOUBLES_EQUAL(5000, later.target_north_m, 1e-6);
}

TEST(TargetSolution, NoInterceptAndOutOfRange) {
  // A target running away faster than the torpedo: no intercept.
  const FireControl away =
      compute_fire_control(solution(5000, 0, 180, 30), 0, 0, 0, 0, 0, 25 * kKn, 1e9);
  CHECK_FALSE(away.valid);
  CHECK_FALSE(away.in_range);
  // An intercept beyond the weapon's run at that speed.
  const FireControl far =
      compute_fire_control(solution(45000, 0, 0, 5), 0, 0, 0, 0, 0, 55 * kKn, 38000);
  CHECK(far.valid);
  CHECK_FALSE(far.in_range);
  const FireControl none = compute_fire_control(TargetSolution{}, 0, 0, 0, 0, 0, 55 * kKn, 38000);
  CHECK_FALSE(none.valid);
}
