// The run configuration: config/keel.toml's schema. Each module contributes its own
// section reader here; the embedded default is config/keel.toml compiled in.
#pragma once

#include <optional>
#include <string>

#include "app/vehicle_setup.hpp"
#include "app/scripted_ownship.hpp"
#include "app/sensors_setup.hpp"
#include "app/weapons_setup.hpp"
#include "config/toml_reader.hpp"
#include "dynamics/waves.hpp"
#include "hal/realtime.hpp"
#include "kernel/crew/crew_config.hpp"
#include "kernel/kernel.hpp"
#include "net/dis/config.hpp"
#include "net/dds/config.hpp"
#include "app/can_config.hpp"

namespace keel::app {

extern const char* const kEmbeddedConfig;
// config/demo.toml (mk/embed.mk): the scenario whose [[contacts]] keel run --demo uses.
extern const char* const kEmbeddedDemo;

// [world]: the NED origin every NED position in Keel is about (kernel/ownship.hpp).
struct WorldConfig {
  double origin_lat_deg = 36.9;   // off the Virginia Capes
  double origin_lon_deg = -75.0;
};

// [sea]: the sea surface (dynamics/waves.hpp), shared with keel-render:
//   state = 0            # WMO sea state 0..9 (0: calm; Hs and Tp from the NATO table)
//   seed = 1             # the realisation
//   wind_from_deg = 0    # where wind and waves come from, degrees true
//   gamma = 3.3          # JONSWAP peak enhancement, 1 = Pierson-Moskowitz
void read_sea(config::Table& t, dynamics::SeaConfig& c);

struct RunConfig {
  kernel::KernelConfig kernel;
  hal::RealtimeConfig realtime;
  WorldConfig world;
  dynamics::SeaConfig sea;                 // [sea]
  net::dis::DisConfig dis;                 // [dis]
  ScriptedOwnShipConfig scripted_ownship;  // [scripted_ownship] (tests)
  kernel::crew::CrewConfig crew;  // [crew] + config/crew.toml + the key file
  net::dds::DdsConfig dds;
  VehicleSetup vehicle;           // [vehicle]: the vehicle file and initial state
  CanConfig can;     // [can]: console bus, candump log/replay
  SensorsSetup sensors;          // [sensors]: sonar file, visibility, seed (+ the vehicle's [periscope])
  WeaponsSetup weapons;          // [weapons]: missions (+ the vehicle's [weapons] and the weapon files)
  std::string effective_text;  // the merged TOML this config was read from
};

// Reads `text` (named `name` in messages). Problems go to `diag`; check diag.ok().
RunConfig read_run_config(const std::string& text, const std::string& name,
                          config::FileBundle& files, config::Diagnostics& diag);

}  // namespace keel::app
