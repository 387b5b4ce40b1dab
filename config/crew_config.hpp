// Reading the crew configuration: config/crew.toml (embedded default) plus the [crew]
// overrides in the run configuration, and the key file it names. Configure only; the
// result is the plain kernel::crew::CrewConfig the arbiter is built with.
//
// [crew] in keel.toml (all optional):
//   file       = "path/to/crew.toml"   # default: the embedded config/crew.toml
//   keys       = "path"                # overrides crew.toml's keys
//   bench_mode = true                  # overrides crew.toml's bench_mode (--crew-bench-mode)
// crew.toml: see the file itself (every key documented there).
#pragma once

#include <string>

#include "config/toml_reader.hpp"
#include "kernel/crew/crew_config.hpp"

namespace keel::config {

extern const char* const kEmbeddedCrewConfig;  // config/crew.toml, compiled in (mk/crew.mk)

// Reads the crew configuration. `overrides` is the [crew] table of the run configuration
// (may be null). Problems go to `diag` (file:line: key: what, allowed). Reading crew.toml
// goes through `files` (it is recorded in input logs); the key file does not (it is secret:
// a replay reads it from disk again).
kernel::crew::CrewConfig read_crew_config(Table* overrides, FileBundle& files,
                            Diagnostics& diag);

// Reads a crew.toml table into `out` (check-config, tests).
void read_crew_table(Table& t, kernel::crew::CrewConfig& out);
// True when a file looks like a crew configuration ([autohelm], or a crew key such as
// heartbeat_timeout_s or keys at the top level).
bool looks_like_crew_config(const std::string& text);
// True when a file looks like a crew key file (format = "keel-crew-keys-1" or [[station]]).
bool looks_like_key_file(const std::string& text);
// check-config for a crew.toml: every key checked; the key file it names is checked too
// when it exists (permissions, format), and its absence is not an error.
void check_crew_config(const std::string& text, const std::string& file, Diagnostics& diag);

}  // namespace keel::config
