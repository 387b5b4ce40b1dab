// Scenarios speak crew (issue 4, Deliver 8): the crew parts of a scenario file, turned
// into the very inputs consoles and panels produce.
//
//   [[orders]]                 # the scenario loader's orders, plus (all optional):
//   station = 3                # default 0: the scenario station, which holds every role
//   role = "weapons"           # the role the input is labelled with (default: none)
//   tamper = "forge_mac"       # test only: "forge_mac" (one MAC bit flipped) or
//                              # "unknown_key" (signed with a key Keel does not have)
//   replay_at_s = [40.0]       # test only: the same bytes are sent again at these times
//   [[claims]]
//   t_s = 10
//   station = 1
//   claim = ["helmsman"]       # or release = [...], or assign = [...] with to = N (OOD)
//   [[faults]]
//   t_s = 120
//   silence_station = 1        # the station's heartbeats and messages stop
//   # or: inject = "non_finite_state"   a NaN into the own ship's dynamics (test only:
//   #     the vehicle's guard must catch it, hold the boat and raise the alarm)
//
// Station 0's orders and claims become kOrder v1 / kClaim v1 inputs (trusted, internal).
// Every other station's become crew wire v1 messages (kControlInput) signed with that
// station's key from the crew key file, with its freshness counter increasing in time
// order: exactly what a network panel sends. Each such station also sends a heartbeat
// every scenario_heartbeat_period_s from its first message until it is silenced or the
// scenario ends. A fault also enters as a kFault input (logged: the arbiter drops the
// silenced station's inputs, as if its link were cut).
// Reading these keys from a scenario file is config/scenario_crew.hpp (the kernel reads
// no files); this part builds the signed inputs from the plain structures.
// Configure phase only (allocates freely).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "kernel/crew/crew_config.hpp"
#include "kernel/crew/wire.hpp"
#include "kernel/input.hpp"

namespace keel::kernel::crew {

enum class Tamper : uint8_t { kNone = 0, kForgeMac, kUnknownKey };

struct ScenarioCrewOrder {
  double t_s = 0;
  uint32_t line = 0;
  StationId station = kScenarioStation;
  uint8_t role = kNoRole;
  std::vector<FieldValue> fields;
  Tamper tamper = Tamper::kNone;
  std::vector<double> replay_at_s;
};

struct ScenarioClaim {
  double t_s = 0;
  uint32_t line = 0;
  StationId station = kScenarioStation;
  MessageType op = MessageType::kClaim;
  RoleSet roles;
  StationId target = kNoStation;
  Tamper tamper = Tamper::kNone;
};

struct ScenarioFault {
  double t_s = 0;
  uint32_t line = 0;
  StationId silence_station = kNoStation;  // kSilenceStation only
  FaultType type = FaultType::kSilenceStation;
};

struct ScenarioCrew {
  std::vector<ScenarioCrewOrder> orders;
  std::vector<ScenarioClaim> claims;
  std::vector<ScenarioFault> faults;
};

// One timed input (the scenario source's entry).
struct TimedInput {
  int64_t at_ns = 0;
  InputKind kind = InputKind::kOrder;
  std::vector<uint8_t> bytes;
};

// Builds the timed inputs (sorted by time, stable) for a scenario of `duration_s`.
// False and `error` (naming file:line) when a station other than 0 has no key in the
// crew key file (unless tamper = "unknown_key" or bench mode).
[[nodiscard]] bool build_crew_inputs(const ScenarioCrew& sc, const CrewConfig& crew, double duration_s,
                                     const std::string& file, std::vector<TimedInput>& out,
                                     std::string& error);

}  // namespace keel::kernel::crew
