#include "app/weapons_setup.hpp"

#include "config/weapons_loader.hpp"

namespace keel::app {

namespace {
std::optional<std::string> read_shipped(const std::string& path, config::FileBundle& files,
                                        config::Diagnostics& diag, const char* what) {
  auto text = files.get(path);
  const std::string why = text ? std::string() : files.last_error();
  if (!text) {
    for (size_t i = 0; i < kEmbeddedWeaponCount; ++i) {
      if (path == kEmbeddedWeapons[i].path) {
        text = std::string(kEmbeddedWeapons[i].text);
        files.put(path, *text);
        break;
      }
    }
  }
  if (!text) {
    std::string shipped;
    for (size_t i = 0; i < kEmbeddedWeaponCount; ++i)
      shipped += std::string(i ? ", " : "") + kEmbeddedWeapons[i].path;
    diag.error(path, 0, "",
               std::string("cannot read ") + what + ": " + why + " (shipped: " + shipped + ")");
  }
  return text;
}
}  // namespace

void read_weapons_section(config::Table& root, config::FileBundle& files, config::Diagnostics& diag,
                          const config::VehicleFile& vehicle, const dynamics::NedOrigin& origin,
                          WeaponsSetup& out) {
  if (auto s = root.table("weapons", false)) {
    out.enabled = s->boolean("enabled", out.enabled);
    if (s->has("missions")) out.missions = s->strings("missions", false);
    out.config.own_lethal_m = s->number("own_lethal_m", 0.0, 10000.0, out.config.own_lethal_m);
    s->finish();
  }
  out.config.enabled = out.enabled && vehicle.has_weapons;
  if (!out.config.enabled) return;
  out.config.load = vehicle.weapons;
  if (auto t = read_shipped(vehicle.weapon_files.torpedo, files, diag, "torpedo file")) {
    (void)config::load_torpedo_file(*t, vehicle.weapon_files.torpedo, diag, out.config.torpedo);
  }
  if (auto t = read_shipped(vehicle.weapon_files.harpoon, files, diag, "Harpoon file")) {
    (void)config::load_missile_file(*t, vehicle.weapon_files.harpoon, diag, out.config.harpoon,
                                    true);
  }
  if (auto t = read_shipped(vehicle.weapon_files.tomahawk, files, diag, "Tomahawk file")) {
    (void)config::load_missile_file(*t, vehicle.weapon_files.tomahawk, diag, out.config.tomahawk,
                                    false);
  }
  if (out.missions.size() > kernel::weapons::kMaxMissions) {
    diag.error("[weapons]", 0, "missions",
               "at most " + std::to_string(kernel::weapons::kMaxMissions) + " missions");
  }
  out.config.mission_count = 0;
  for (size_t i = 0; i < out.missions.size() && i < kernel::weapons::kMaxMissions; ++i) {
    if (auto t = read_shipped(out.missions[i], files, diag, "mission file")) {
      auto& m = out.config.missions[out.config.mission_count];
      if (config::load_mission_file(*t, out.missions[i], diag, origin, m)) {
        m.number = static_cast<uint8_t>(i + 1);
        ++out.config.mission_count;
      }
    }
  }
}

}  // namespace keel::app
