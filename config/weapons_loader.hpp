// Weapons files -> kernel::weapons::WeaponsConfig (SI). Configure phase only.
//
//  - The vehicle file's [weapons]: tubes (1..4, default 4), stowed = { torpedo, harpoon,
//    tomahawk } (counts), preloaded = ["torpedo", ...] (one per tube at most, the rest
//    empty), reload_time, flood_time, door_time, tube_parallax ({ value, unit, source }),
//    and the weapon files: torpedo, harpoon, tomahawk (paths; shipped defaults).
//  - config/weapons/heavyweight-torpedo.toml ([torpedo]), harpoon.toml and tomahawk.toml
//    ([missile]): every performance figure a { value, unit, source } quantity (public,
//    approximate), the DIS munition type "kind.domain.country.category.sub.specific.extra"
//    with warhead and fuse (SISO-REF-010), and a top-level `source`.
//  - config/missions/*.toml: name, [[waypoints]] lat_deg, lon_deg, alt_m (>= 8), [target]
//    lat_deg, lon_deg, alt_m; converted to north/east about the run's NED origin.
// Errors: "file:line: key: what is wrong, what is allowed".
#pragma once

#include <string>

#include "config/toml_reader.hpp"
#include "dynamics/frames.hpp"
#include "kernel/weapons/weapons_config.hpp"

namespace keel::config {

struct WeaponFiles {
  std::string torpedo = "config/weapons/heavyweight-torpedo.toml";
  std::string harpoon = "config/weapons/harpoon.toml";
  std::string tomahawk = "config/weapons/tomahawk.toml";
};

// The vehicle file's [weapons] table.
void read_weapons_table(Table& t, kernel::weapons::LoadOut& out, WeaponFiles& files);

bool load_torpedo_file(const std::string& text, const std::string& file, Diagnostics& diag,
                       kernel::weapons::TorpedoSpec& out);
bool load_missile_file(const std::string& text, const std::string& file, Diagnostics& diag,
                       kernel::weapons::MissileSpec& out, bool harpoon);
bool load_mission_file(const std::string& text, const std::string& file, Diagnostics& diag,
                       const dynamics::NedOrigin& origin, kernel::weapons::Mission& out);

// North/east about `origin` of a point on the sea at lat/lon (the tangent plane).
void ned_of(const dynamics::NedOrigin& origin, double lat_deg, double lon_deg, double& north_m,
            double& east_m);

}  // namespace keel::config
