// Crew configuration as the kernel receives it: plain, validated values. Reading it
// (config/crew.toml, the [crew] overrides of the run configuration, the key file) is
// config/crew_config.hpp's job; the kernel reads no files.
#pragma once

#include <string>
#include <vector>

#include "kernel/crew/auth.hpp"
#include "kernel/crew/autohelm.hpp"
#include "kernel/crew/roles.hpp"

namespace keel::kernel::crew {

struct CrewConfig {
  std::string source;            // where crew.toml came from (a path, or "embedded")
  std::string keys_path;         // the key file (after ~ expansion); "" = none configured
  bool keys_loaded = false;      // false: the key file does not exist (no stations)
  std::vector<StationKey> keys;  // from the key file
  bool bench_mode = false;
  RoleSet scenario_roles = RoleSet::all();  // what station 0 holds at start
  double heartbeat_timeout_s = 1.0;
  double relief_timeout_s = 5.0;   // a refused claim stays a relief request this long
  double alarm_hold_s = 2.0;               // inputs-refused alarm stays on this long
  double scenario_heartbeat_period_s = 0.2;  // scenario stations' heartbeats (loader)
  std::array<double, 9> eot_speeds_kn{0, 2.96, 5.92, 9.87, 14.81, 19.75, -2.96, -5.92, -9.87};  // bell -> kn (SSN)
  AutohelmGains autohelm;
  std::vector<std::string> warnings;       // start-up notes (no key file, bench mode)
};

}  // namespace keel::kernel::crew
