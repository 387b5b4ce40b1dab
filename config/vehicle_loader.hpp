// Vehicle files (config/vehicles/*.toml) -> dynamics::VehicleParams in SI.
//
// Schema: [vehicle] name, origin; [appendix] every value of the legacy UUVmodel.H file
// under its legacy name, each `{ value, unit, source }`; [stations] xx, hh, bb (arrays);
// [tanks], [actuators], [integrator] (Keel's additions); optional [propeller] C_t1 (the
// thrust loading epsilon(n) needs where the set has Healey & Lienard's propeller-wake
// terms X_qdsn ... M_dsn; without it those must be 0). Every key is required, unknown
// keys are refused, units must match the dimension, values must be finite and possible
// (positive masses and lengths, increasing stations, coefficients the model does not
// use equal to zero, m = Weight / g, ...). Each problem is one line
// "file:line: key: what is wrong, what is allowed". Configure phase only.
//
// A classified coefficient set is another file of the same schema: swap it in by path.
#pragma once

#include <optional>
#include <string>

#include "config/toml_reader.hpp"
#include "dynamics/params.hpp"
#include "config/weapons_loader.hpp"
#include "kernel/sensors/sensors_config.hpp"
#include "kernel/weapons/weapons_config.hpp"

namespace keel::config {

struct VehicleFile {
  std::string name;
  std::string origin;
  dynamics::VehicleParams params;
  kernel::sensors::PeriscopeConfig periscope;  // [periscope] (optional: present = false)
  bool has_weapons = false;                    // [weapons] (optional: no tubes)
  kernel::weapons::LoadOut weapons;
  WeaponFiles weapon_files;
};

// Reads a vehicle file held in memory (`file` names it in messages).
std::optional<VehicleFile> load_vehicle(const std::string& text, const std::string& file,
                                        Diagnostics& diag);
// Reads it from `table` (the root of an already parsed document).
std::optional<VehicleFile> load_vehicle(Table root, Diagnostics& diag);

// True when the text looks like a vehicle file (has [appendix] and [stations]).
bool looks_like_vehicle(const std::string& text);

}  // namespace keel::config
