// Sensor files -> kernel::sensors configuration (SI), configure phase only.
//
//  - [periscope] of a vehicle file (read by config/vehicle_loader.cpp): travel_time,
//    head_height (above the keel), keel_below_axis (optional: half the hull height H),
//    periscope_depth, fov_low, fov_high, magnification_low, magnification_high,
//    max_speed_raised, bearing_sigma_1x, stadimeter_sigma_1x; each a {value, unit, source}
//    quantity. Checked: the head clears the sea at periscope depth; the high power's field
//    is narrower than the low power's.
//  - The sensors file (config/sensors/sonar.toml): [sonar], [[contact_types]]
//    (see the file). Every problem is "file:line: key: what is wrong, what is allowed".
#pragma once

#include <string>

#include "config/toml_reader.hpp"
#include "kernel/sensors/sensors_config.hpp"

namespace keel::config {

void read_periscope(Table t, double hull_height_m, kernel::sensors::PeriscopeConfig& out);

// Reads a sensors file held in memory (`file` names it in messages) into `out` (its sonar
// and contact types). False when it has errors (in `diag`).
bool load_sensors_file(const std::string& text, const std::string& file, Diagnostics& diag,
                       kernel::sensors::SensorsConfig& out);

// True when the text looks like a sensors file (has [sonar]).
bool looks_like_sensors(const std::string& text);

}  // namespace keel::config
