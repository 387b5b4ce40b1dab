// Reading the crew parts of a scenario file (station, role, tamper and replay_at_s of an
// [[orders]] entry; [[claims]]; [[faults]]: kernel/crew/scenario_crew.hpp documents the
// keys) into the plain structures kernel::crew::build_crew_inputs turns into inputs.
// Errors name file:line: key (config::Table). Configure phase only.
#pragma once

#include "config/toml_reader.hpp"
#include "kernel/crew/scenario_crew.hpp"

namespace keel::config {

// For the scenario loader: reads station/role/tamper/replay_at_s from one [[orders]]
// table into `o` (the loader fills t_s, line and fields).
void read_order_crew_keys(Table& t, kernel::crew::ScenarioCrewOrder& o);
// Reads every [[claims]] and [[faults]] entry of a scenario's root table.
void read_claims_and_faults(Table& root, kernel::crew::ScenarioCrew& out);

}  // namespace keel::config
