// Validated weapons configuration, plain data (SI units). Read at configure by config/
// (config/weapons_loader.hpp: the vehicle file's [weapons], config/weapons/*.toml,
// config/missions/*.toml); the kernel reads no files. Every figure is a public,
// approximate value; the files carry its source.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace keel::kernel::weapons {

inline constexpr size_t kMaxTubes = 8;
inline constexpr size_t kPoolSize = 64;  // weapons in flight at once (issue: >= 32)
inline constexpr size_t kMaxSpeedSettings = 4;
inline constexpr size_t kMaxMissions = 8;
inline constexpr size_t kMaxWaypoints = 32;

enum class WeaponKind : uint8_t { kNone = 0, kTorpedo = 1, kHarpoon = 2, kTomahawk = 3 };
inline constexpr size_t kWeaponKinds = 4;

// A DIS munition type (SISO-REF-010 entity type: kind.domain.country.category.sub.specific.extra).
struct MunitionType {
  uint8_t kind = 2, domain = 0;
  uint16_t country = 0;
  uint8_t category = 0, subcategory = 0, specific = 0, extra = 0;
  uint16_t warhead = 1000, fuse = 1000;  // SISO-REF-010: 1000 HE; 1000 contact, 3000 proximity
};

struct SpeedSetting {
  double speed_mps = 0;
  double range_m = 0;  // run length at this speed (fuel)
};

// config/weapons/heavyweight-torpedo.toml
struct TorpedoSpec {
  std::array<SpeedSetting, kMaxSpeedSettings> speeds{};
  size_t speed_count = 0;
  double max_depth_m = 0;  // depth limit of the weapon (ordered depth clamped to it)
  double min_depth_m = 0;
  double turn_rate_rps = 0;
  double depth_rate_mps = 0;
  double enable_m = 0;  // run to enable
  double seeker_half_angle_rad = 0;
  double acquisition_m = 0;
  double search_half_angle_rad = 0;  // snake search after enable: +- this about the gyro course
  double search_period_s = 0;
  double wire_length_m = 0;
  double wire_own_turn_rate_rps = 0;  // own ship turning faster parts the wire
  double wire_own_speed_mps = 0;      // own ship faster than this parts the wire
  double lethal_radius_m = 0;
  double launch_max_depth_m = 0;  // tube launch limits
  double launch_max_speed_mps = 0;
  double es_interval_s = 1.0;
  MunitionType munition;
};

// config/weapons/harpoon.toml and tomahawk.toml: encapsulated, tube-launched missiles.
struct MissileSpec {
  double launch_max_depth_m = 0, launch_min_depth_m = 0;
  double launch_max_speed_mps = 0;
  double capsule_rise_mps = 0;  // eject and rise to the surface in the capsule
  double broach_s = 0;          // capsule broaches, nose cap off, motor lights
  double booster_s = 0;         // booster burn: climb
  double booster_climb_mps = 0;
  double booster_speed_mps = 0;  // speed at booster burn-out
  double transition_s = 0;       // wings and inlet out, sustainer starts, descent
  double cruise_speed_mps = 0;
  double cruise_alt_m = 0;
  double terminal_m = 0;  // terminal phase from this distance to the target
  double terminal_alt_m = 0;
  double turn_rate_rps = 0;
  double climb_rate_mps = 0;
  double range_m = 0;
  double seeker_enable_m = 0;  // Harpoon: distance from launch at which the seeker enables
  double seeker_half_angle_rad = 0;
  double seeker_range_m = 0;
  double lethal_radius_m = 0;
  double es_interval_s = 0.5;
  MunitionType munition;
};

struct Waypoint {
  double north_m = 0, east_m = 0, alt_m = 0;  // about the run's NED origin (alt above the sea)
  double lat_deg = 0, lon_deg = 0;            // as written
};

// config/missions/*.toml
struct Mission {
  uint8_t number = 0;  // tomahawk_mission value (1..kMaxMissions)
  std::array<char, 24> name{};
  std::array<Waypoint, kMaxWaypoints> waypoints{};
  size_t waypoint_count = 0;
  Waypoint target;
};

// The vehicle file's [weapons].
struct LoadOut {
  size_t tubes = 4;
  std::array<uint16_t, kWeaponKinds> stowed{};    // by WeaponKind
  std::array<WeaponKind, kMaxTubes> preloaded{};  // tube i loaded at start
  double reload_s = 0;
  double flood_s = 0;
  double door_s = 0;
  double tube_parallax_m = 0;  // tubes forward of the attack centre (periscope)
};

struct WeaponsConfig {
  bool enabled = false;
  LoadOut load;
  TorpedoSpec torpedo;
  MissileSpec harpoon;
  MissileSpec tomahawk;
  std::array<Mission, kMaxMissions> missions{};
  size_t mission_count = 0;
  double own_lethal_m = 50.0;  // a remote Detonation this close to the own ship damages it
};

}  // namespace keel::kernel::weapons
