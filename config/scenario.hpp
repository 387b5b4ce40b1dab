// Scenario files (config/scenarios/*.toml) for `keel batch --scenario FILE`.
//
//   vehicle = "config/vehicles/ssn.toml"   # optional: the run configuration's otherwise
//   duration_s = 600                       # simulated seconds
//   rate_hz = 10                           # kernel rate (10..1000), default 10
//   output_interval_s = 1.0                # CSV row interval, default every tick
//   description = "..."                    # optional
//   [initial]                              # optional, the keys of [vehicle.initial]:
//   depth_m, heading_deg, speed_mps, rpm, mbt_fwd_level, mbt_aft_level, north_m, east_m,
//   roll_deg, pitch_deg
//   [sea]                                  # optional, the keys of the run configuration's [sea]:
//   state = 4, seed = 7, wind_from_deg = 270, gamma = 3.3
//   [[orders]]                             # any number, in any order of t_s
//   t_s = 30
//   rudder_deg = 20                        # control fields by name (kernel/control_fields.hpp):
//   eot = "ahead_full"                     # numbers in range, booleans, enum names,
//   blow = true                            # events as true
//
// Each [[orders]] entry becomes one kOrder v1 input (station 0, no role) that a scenario
// InputSource pushes in the drain phase of the first tick starting at or after t_s; it is
// logged and arbitrated like any other input. Errors: "file:line: key: what is wrong".
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "config/scenario_expect.hpp"
#include "config/toml_reader.hpp"
#include "kernel/control_fields.hpp"
#include "kernel/crew/scenario_crew.hpp"

namespace keel::config {

struct ScenarioOrder {
  double t_s = 0;
  uint32_t line = 0;
  std::vector<std::pair<kernel::Field, double>> fields;
  // Crew keys of the entry (station, role, tamper, replay_at_s; kernel/crew/scenario_crew.hpp).
  kernel::crew::ScenarioCrewOrder crew;
};

struct Scenario {
  std::string file;
  std::string vehicle;  // "" = the run configuration's vehicle
  std::string description;
  double duration_s = 0;
  double rate_hz = 10;
  double output_interval_s = 0;  // 0: every tick
  std::vector<std::pair<std::string, double>> initial;  // [vehicle.initial] key, value
  std::vector<std::pair<std::string, double>> sea;      // [sea] key, value (state, seed integers)
  std::vector<ScenarioOrder> orders;                    // sorted by t_s (stable)
  kernel::crew::ScenarioCrew crew;                      // [[claims]], [[faults]] (crew's)
  ScenarioChecks checks;                                // [[expect]], [[reference]] (keel batch --check)
};

inline constexpr const char* kInitialKeys[] = {"north_m",   "east_m",      "depth_m",   "roll_deg",
                                               "pitch_deg", "heading_deg", "speed_mps", "rpm",
                                               "mbt_fwd_level", "mbt_aft_level"};

std::optional<Scenario> load_scenario(const std::string& text, const std::string& file, Diagnostics& diag);

// True when the text looks like a scenario (has duration_s at the top level).
bool looks_like_scenario(const std::string& text);

// The kOrder v1 payload of one order (station 0, no role).
std::vector<uint8_t> encode_scenario_order(const ScenarioOrder& order);

}  // namespace keel::config
