// The [sensors] section of the run configuration: the sensors file and the environment.
//
//   [sensors]
//   file = "config/sensors/sonar.toml"  # sonar figures, contact types (compiled in)
//   visibility_km = 20                  # meteorological visibility for the periscope
//   seed = 1                            # observation errors (deterministic)
//   tma_solve_interval_s = 5            # target motion analysis
//   tma_min_observations = 30
//   tma_min_span_s = 120
//
// The periscope comes from the vehicle file's [periscope] (config/sensors_loader.hpp); the
// sea (its state for the ambient noise, the waves over the head) from [sea].
// Read at configure; the file goes through the FileBundle so a replay needs none.
#pragma once

#include <string>

#include "config/toml_reader.hpp"
#include "kernel/sensors/observation.hpp"
#include "kernel/sensors/sensors_config.hpp"

namespace keel::app {

inline constexpr const char* kDefaultSensorsFile = "config/sensors/sonar.toml";
extern const char* const kEmbeddedSensorsFile;  // config/sensors/sonar.toml, compiled in

struct SensorsSetup {
  bool enabled = true;
  std::string file = kDefaultSensorsFile;
  kernel::sensors::SensorsConfig config;
};

void read_sensors_section(config::Table& root, config::FileBundle& files, config::Diagnostics& diag,
                          SensorsSetup& out);

}  // namespace keel::app
