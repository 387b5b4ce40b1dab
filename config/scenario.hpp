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
//   [[orders]]                             # a triggered order: instead of t_s,
//   when = { heading_change_deg = 10 }     # fires in the first tick after the condition
//   rudder_deg = -10                       # first holds (below)
//
// Triggered orders (`when`, issue 14): each is armed when the entry before it in the
// file has fired (a timed entry at its t_s), and fires in the drain phase of the first
// tick whose own-ship state (the previous tick's) has reached the value: the quantity
// crosses it from the side it was on when the order was armed (so a zig-zag's
// `heading_change_deg = -10` after `= 10` waits for the swing back). One condition each:
//   heading_change_deg   heading minus the heading at the start, unwrapped (540 = 1.5 turns)
//   pitch_deg, depth_m, depth_change_m (from the start), speed_mps, yaw_rate_dps
//   after_s              seconds after the previous entry fired (always "reached")
// An event field (periscope_mark = true, torpedo_fire, solution_send, ...) is a button: a
// timed order's is released one tick later (app/topology.cpp), a triggered order's one tick
// after it fired (kernel/triggered_source.hpp), so each such order acts once and the next
// acts again (a triggered press due while the previous release is pending waits a tick).
//
// Each [[orders]] entry becomes one kOrder v1 input (station 0, no role) that a scenario
// InputSource pushes in the drain phase of the first tick starting at or after t_s; it is
// logged and arbitrated like any other input. Errors: "file:line: key: what is wrong".
#pragma once

#include <array>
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

// The condition of a triggered order (`when`).
enum class TriggerKind : uint8_t {
  kNone = 0,  // a timed order (t_s)
  kHeadingChangeDeg,
  kPitchDeg,
  kDepthM,
  kDepthChangeM,
  kSpeedMps,
  kYawRateDps,
  kAfterS,
};
inline constexpr const char* kTriggerNames[] = {"",        "heading_change_deg", "pitch_deg",
                                                "depth_m", "depth_change_m",     "speed_mps",
                                                "yaw_rate_dps", "after_s"};

struct ScenarioOrder {
  double t_s = 0;             // timed: when it fires; triggered: unused (0)
  TriggerKind when = TriggerKind::kNone;
  double when_value = 0;
  uint32_t line = 0;
  std::vector<std::pair<kernel::Field, double>> fields;
  // Crew keys of the entry (station, role, tamper, replay_at_s; kernel/crew/scenario_crew.hpp).
  kernel::crew::ScenarioCrewOrder crew;
};

// A scenario contact ([[contacts]]): another ship or submarine that Keel itself simulates and
// puts on the exercise as DIS Entity State PDUs (app/scenario_contacts.hpp), so batch and
// live runs see it through the same decode path as any remote simulator's entity.
//
//   [[contacts]]
//   marking = "MERCHANT"        # up to 11 ASCII characters
//   entity_type = "1.3.0.17"    # DIS kind.domain.country.category[.sub[.specific[.extra]]]
//   force_id = 3                # 1 friendly, 2 opposing, 3 neutral (default 2)
//   north_m = 4000              # start, about the [world] origin (or lat_deg, lon_deg)
//   east_m = 0
//   depth_m = 0                 # optional (a submarine contact)
//   course_deg = 90
//   speed_kn = 12
//   turn_rate_deg_s = 1.0       # optional: how fast it turns onto a route leg
//   heartbeat_s = 1.0           # optional: Entity State period
//   [[contacts.waypoints]]      # optional route, flown in order, then on the last leg's course
//   north_m = 4000
//   east_m = 8000
struct ScenarioContact {
  uint32_t line = 0;
  std::string marking;
  std::array<uint32_t, 7> type{};  // kind, domain, country, category, sub, specific, extra
  uint8_t force_id = 2;
  bool has_latlon = false;
  double lat_deg = 0, lon_deg = 0;
  double north_m = 0, east_m = 0, depth_m = 0;
  double course_deg = 0, speed_kn = 0;
  double turn_rate_deg_s = 1.0;
  double heartbeat_s = 1.0;
  std::vector<std::pair<double, double>> waypoints;  // north_m, east_m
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
  std::vector<ScenarioOrder> orders;                    // timed, sorted by t_s (stable)
  // Triggered orders in file order; `armed_after` of each is the t_s of the last timed
  // entry before it in the file (0 if none) when the entry before it is timed.
  struct Triggered {
    ScenarioOrder order;
    bool after_timed = false;  // the entry before it in the file is a timed one (or none)
    double armed_at_s = 0;     // ... at this time
  };
  std::vector<Triggered> triggered;
  kernel::crew::ScenarioCrew crew;                      // [[claims]], [[faults]] (crew's)
  ScenarioChecks checks;                                // [[expect]], [[reference]] (keel batch --check)
  std::vector<ScenarioContact> contacts;                // [[contacts]]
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
