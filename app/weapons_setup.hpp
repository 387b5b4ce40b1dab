// The [weapons] section of the run configuration and the weapon data it names.
//
//   [weapons]
//   enabled = true                                # tubes, torpedoes, missiles (kernel/weapons)
//   missions = ["config/missions/strike-1.toml"]  # tomahawk_mission 1, 2, ... in this order
//   own_lethal_m = 50                             # a remote Detonation this close damages the own
//   ship
//
// The tubes and the load come from the vehicle file's [weapons] (no [weapons] there: no
// tubes); the weapon files it names and the missions are read here, through the
// FileBundle (an input log carries them), falling back to the compiled-in copies
// (mk/weapons.mk) for the shipped paths.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "app/vehicle_setup.hpp"
#include "config/toml_reader.hpp"
#include "dynamics/frames.hpp"
#include "kernel/weapons/weapons_config.hpp"

namespace keel::app {

extern const EmbeddedFile kEmbeddedWeapons[];
extern const size_t kEmbeddedWeaponCount;

struct WeaponsSetup {
  bool enabled = true;
  std::vector<std::string> missions{"config/missions/strike-1.toml"};
  kernel::weapons::WeaponsConfig config;
};

// Reads [weapons] (optional) and, with the vehicle's [weapons], every weapon file and mission.
void read_weapons_section(config::Table& root, config::FileBundle& files, config::Diagnostics& diag,
                          const config::VehicleFile& vehicle, const dynamics::NedOrigin& origin,
                          WeaponsSetup& out);

}  // namespace keel::app
