// Standard manoeuvring trials (ITTC / IMO MSC.137(76) definitions, as a trials engineer
// runs them) on a vehicle's model: turning circle, horizontal zig-zag, vertical zig-zag
// with the stern planes, pull-out, direct spiral. Each runs dynamics::Model exactly as
// kernel::Vehicle does (actuate, tanks, advance at the kernel rate, 10 Hz by default),
// deep (no free surface), from a steady straight run at the approach rpm.
//
// Used by tools/keel-trials (table and JSON) and its tests. Allocates (results); not for
// the run phase.
#pragma once

#include <string>
#include <vector>

#include "dynamics/params.hpp"

namespace keel::app {

struct TrialSettings {
  double rpm = 0;           // approach rpm (0: 75 % of MAX_RPM)
  double depth_m = 150;     // deep enough that the surface never matters
  double rate_hz = 10;      // the kernel rate
  double turn_rudder_deg = 20;
  double spiral_hold_s = 0;  // time at each spiral rudder angle (0: 30 L / U)
};

struct TurningCircle {
  double rudder_deg = 0;
  double approach_speed_mps = 0;
  double advance_90_m = 0, transfer_90_m = 0;    // at 90 deg of heading change
  double advance_180_m = 0, tactical_diameter_m = 0;  // transfer at 180 deg
  double steady_diameter_m = 0;                  // 2 U / r on the steady circle (after 720 deg)
  double steady_speed_mps = 0;
  double speed_loss_pct = 0;                     // 1 - U_steady / U_approach
  double drift_angle_deg = 0;                    // atan2(-v, u), steady
  double steady_yaw_rate_dps = 0;
  double heel_deg = 0, pitch_deg = 0;            // steady
  double depth_change_m = 0;                     // at 720 deg (planes at 0: submarines sink in turns)
  double time_90_s = 0, time_180_s = 0;
};

struct ZigZag {
  double rudder_deg = 0, heading_deg = 0;        // e.g. 20/20
  double first_overshoot_deg = 0, first_overshoot_time_s = 0;    // after the first reversal
  double second_overshoot_deg = 0, second_overshoot_time_s = 0;  // after the second
  double initial_turning_time_s = 0;             // execute to the first reversal
};

struct VerticalZigZag {
  double planes_deg = 0, pitch_deg = 0;          // stern planes, pitch switch angle
  double first_pitch_overshoot_deg = 0, second_pitch_overshoot_deg = 0;
  double first_depth_overshoot_m = 0, second_depth_overshoot_m = 0;  // beyond the depth at each reversal
  double first_overshoot_time_s = 0;
};

struct PullOut {
  double rudder_deg = 0;
  double steady_yaw_rate_dps = 0;                // before the rudder is centred
  double residual_yaw_rate_dps = 0;              // 120 L / U after centring (0: stable)
  double residual_yaw_rate_port_dps = 0;         // the same from a port turn (sign as measured)
};

struct SpiralPoint {
  double rudder_deg = 0, yaw_rate_dps = 0;
};

struct TrialResults {
  std::string vehicle;
  double length_m = 0, approach_rpm = 0, approach_speed_mps = 0, depth_m = 0, rate_hz = 0;
  TurningCircle turn;
  TurningCircle turn_max;  // at the rudder limit
  ZigZag zz10, zz20;
  VerticalZigZag vzz;
  PullOut pull_out;
  std::vector<SpiralPoint> spiral;  // direct spiral: +limit .. -limit .. +limit
  int faults = 0;
};

[[nodiscard]] TrialResults run_trials(const dynamics::VehicleParams& p, const std::string& name,
                                      const TrialSettings& settings);

// The table (plain text, aligned) and the JSON of the results.
[[nodiscard]] std::string trials_table(const TrialResults& r);
[[nodiscard]] std::string trials_json(const TrialResults& r);

}  // namespace keel::app
