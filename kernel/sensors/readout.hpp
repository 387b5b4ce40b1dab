// What the sensors show the crew: a fixed-size, trivially copyable record written by the
// sensors component at the end of every step phase and copied into the crew master state
// (kernel::crew::MasterState::sensors) in the emit phase, so every panel (CAN catalogue,
// DDS MasterState, keel-console) sees the periscope, the last mark, the trackers and the
// current solution. Degrees and knots here (a display record); SI inside the sensors.
// Mirrors net/idl/sensor_readout.idl.
#pragma once

#include <array>
#include <cstdint>

#include "kernel/sensors/observation.hpp"

namespace keel::kernel::sensors {

inline constexpr size_t kReadoutTrackers = 8;  // the most recent trackers shown

struct MarkReadout {
  uint8_t valid = 0;
  uint8_t tracker = 0;
  uint8_t source = 0;     // Source
  uint8_t range_valid = 0;
  int64_t t_ns = 0;
  double bearing_deg = 0, bearing_sigma_deg = 0;
  double range_m = 0, range_sigma_m = 0;
  uint64_t contact = 0;
};

struct TrackerReadout {
  uint8_t number = 0;   // 0: unused row
  uint8_t sources = 0;  // bit 1 periscope, bit 2 sonar
  uint8_t held = 0;     // the sonar holds it now
  uint8_t reserved = 0;
  uint32_t observations = 0;
  int64_t last_t_ns = 0;
  double bearing_deg = 0;       // the last observation's
  double signal_excess_db = 0;  // the sonar's last figure
};

struct SolutionReadout {
  uint8_t valid = 0;
  uint8_t converged = 0;
  uint8_t tracker = 0;
  uint8_t reserved = 0;
  uint32_t observations = 0;
  int64_t t_ns = 0;
  double range_m = 0, range_sigma_m = 0;
  double bearing_deg = 0;
  double course_deg = 0, course_sigma_deg = 0;
  double speed_kn = 0, speed_sigma_kn = 0;
};

struct SensorReadout {
  uint8_t periscope_present = 0;
  uint8_t mast = 0;  // Mast: 0 lowered, 1 raising, 2 raised, 3 lowering
  uint8_t zoom = 0;  // 0 low, 1 high
  uint8_t last_refusal = 0;  // Sight of the last refused mark
  uint32_t alarms = 0;       // PeriscopeAlarm bits
  double mast_position = 0;  // 0 lowered .. 1 raised
  double magnification = 0, fov_deg = 0;
  double azimuth_rel_deg = 0, azimuth_true_deg = 0, elevation_deg = 0;
  double head_above_sea_m = 0;
  uint32_t marks = 0, mark_refusals = 0;
  uint32_t in_view = 0;  // visible contacts inside the field of view
  uint32_t solutions_sent = 0;
  MarkReadout last_mark;
  std::array<TrackerReadout, kReadoutTrackers> trackers{};
  SolutionReadout solution;
};

}  // namespace keel::kernel::sensors
