// What the weapons show the crew: a fixed-size, trivially copyable record written by the
// weapons component at the end of every step phase and copied into the crew master state
// (kernel::crew::MasterState::weapons) in emit, so every panel (CAN catalogue, DDS
// MasterState, keel-console) sees each tube, the remaining load, the fire-control solution
// and the last refusal. Degrees, knots and seconds here (a display record). Mirrors
// net/idl/master_state.idl's WeaponsView.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "kernel/weapons/weapons_config.hpp"

namespace keel::kernel::weapons {

enum class TubeState : uint8_t {
  kEmpty = 0,
  kReloading = 1,
  kLoaded = 2,
  kFlooding = 3,
  kFlooded = 4,
  kDoorOpening = 5,
  kDoorOpen = 6,
  kFired = 7,
  kDoorShutting = 8,
};
inline constexpr std::array<std::string_view, 9> kTubeStateNames{
    "empty",        "reloading", "loaded", "flooding",     "flooded",
    "door_opening", "door_open", "fired",  "door_shutting"};
inline constexpr std::array<std::string_view, kWeaponKinds> kWeaponKindNames{"none", "torpedo",
                                                                             "harpoon", "tomahawk"};

// Why an order was refused (the last one is shown; each is a registered reason).
enum class Refusal : uint8_t {
  kNone = 0,
  kTubeEmpty,      // weapons.tube_empty: fire, flood or door with nothing in the tube
  kNotFlooded,     // weapons.not_flooded: door or fire on a dry tube
  kDoorShut,       // weapons.door_shut: fire with the muzzle door shut
  kTooDeep,        // weapons.too_deep: own depth outside the weapon's launch envelope
  kTooFast,        // weapons.too_fast: own speed above the weapon's launch limit
  kNoSolution,     // weapons.no_solution: fire on the TDC without a valid intercept
  kRoleNotHeld,    // weapons.role_not_held: nobody holds the Weapons Officer's role
  kLoadExhausted,  // weapons.load_exhausted: no weapon of that kind left in the racks
  kOutOfRange,     // weapons.out_of_range: the TDC's intercept is beyond the weapon's run
  kWrongWeapon,    // weapons.wrong_weapon: the tube holds another kind of weapon
  kTubeBusy,       // weapons.tube_busy: the order does not apply in the tube's state
  kNoMission,      // weapons.no_mission: Tomahawk launch without a loaded mission
  kPoolFull,       // weapons.pool_full: every slot of the in-flight pool is taken
  kCount
};
inline constexpr size_t kRefusalCount = static_cast<size_t>(Refusal::kCount);
inline constexpr std::array<std::string_view, kRefusalCount> kRefusalReasons{
    "",
    "weapons.tube_empty",
    "weapons.not_flooded",
    "weapons.door_shut",
    "weapons.too_deep",
    "weapons.too_fast",
    "weapons.no_solution",
    "weapons.role_not_held",
    "weapons.load_exhausted",
    "weapons.out_of_range",
    "weapons.wrong_weapon",
    "weapons.tube_busy",
    "weapons.no_mission",
    "weapons.pool_full",
};

enum WeaponsAlarm : uint32_t {
  kAlarmOwnShipHit = 1u << 0,  // a Detonation within lethal range of the own ship
  kAlarmWireCut = 1u << 1,     // a guidance wire parted in the last alarm period
};

struct TubeReadout {
  uint8_t state = 0;   // TubeState
  uint8_t weapon = 0;  // WeaponKind in the tube (or being loaded)
  uint8_t reserved = 0, reserved2 = 0;
  float remaining_s = 0;  // of the current transition (reload, flood, door)
};

// One own weapon in flight (for plan views: net/idl/weapons_readout.idl WeaponTrack_).
// Position about the NED origin; up positive (a missile's altitude, a torpedo's -depth).
struct WeaponTrack {
  uint16_t site = 0, application = 0, entity = 0;  // its DIS entity id
  uint8_t kind = 0;                                  // WeaponKind
  uint8_t tube = 0;                                  // launched from (1-based)
  double north_m = 0, east_m = 0, up_m = 0;
  double heading_deg = 0, speed_kn = 0;
};
// Weapons in flight shown in the readout (of the kPoolSize in the pool; `in_flight` counts
// them all, `flights_shown` the first kMaxShownFlights in pool order).
inline constexpr size_t kMaxShownFlights = 16;

struct WeaponsReadout {
  uint8_t tube_count = 0;
  uint8_t last_refusal = 0;  // Refusal
  uint8_t solution_valid = 0, solution_source = 0;
  uint8_t fc_valid = 0, fc_in_range = 0;
  uint8_t damage = 0;  // own ship: 0 none, 1 slight, 2 moderate, 3 destroyed (DIS appearance)
  uint8_t reserved = 0;
  uint32_t alarms = 0;                          // WeaponsAlarm bits
  std::array<uint16_t, kWeaponKinds> stowed{};  // remaining load by WeaponKind
  uint32_t launched = 0, in_flight = 0, detonations = 0, hits = 0, refusals = 0;
  uint32_t own_hits = 0;  // remote detonations within lethal range of the own ship
  std::array<TubeReadout, kMaxTubes> tubes{};
  // Target solution (as entered) and fire control (for the selected torpedo speed).
  double solution_bearing_deg = 0, solution_range_m = 0, solution_course_deg = 0,
         solution_speed_kn = 0;
  double target_bearing_deg = 0, target_range_m = 0, aob_deg = 0;
  double lead_deg = 0, gyro_deg = 0, torpedo_course_deg = 0, run_time_s = 0;
  // Own weapons in flight, where they are now (the first kMaxShownFlights of the pool).
  uint8_t flights_shown = 0;
  std::array<WeaponTrack, kMaxShownFlights> flights{};
};

}  // namespace keel::kernel::weapons
