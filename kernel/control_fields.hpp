// The control fields: every control position on the three panels of the thesis
// (Figures 8-10), one name set used by scenarios, the CAN catalogue and DDS.
// Authority over each field (which role owns it) is crew data (kernel/crew); this table
// only says what a field is: its name, kind, range and unit.
//
// Values are held as doubles in ControlState (enums and booleans as small integers), so
// one state record, one hash and one master state cover every field.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "kernel/state_hash.hpp"

namespace keel::kernel {

enum class FieldKind : uint8_t {
  kNumber = 0,  // continuous, clamped or refused outside [min, max] by crew rule
  kBool = 1,    // 0 or 1 (a valve open, a mode engaged)
  kEnum = 2,    // index into `values`
  kEvent = 3,   // a momentary action: a rising edge (0 -> 1) acts once
};

enum class Field : uint8_t {
  // Helmsman
  kRudderDeg = 0,
  kSternPlanesDeg,
  kFairwaterPlanesDeg,
  kEot,
  kRpm,
  // Officer of the Deck
  kOrderedCourseDeg,
  kOrderedDepthM,
  kOrderedSpeedKn,
  kMbtVentFwd,
  kMbtVentAft,
  kBlow,
  kPeriscope,
  kPeriscopeAzimuthDeg,
  kPeriscopeElevationDeg,
  kPeriscopeMark,
  kAutohelm,
  // Weapons Officer
  kTube,
  kTorpedoCourseDeg,
  kTorpedoDepthM,
  kTorpedoSpeedKn,
  kTorpedoFire,
  kTomahawkMission,
  kTomahawkLaunch,
  kHarpoonBearingDeg,
  kHarpoonLaunch,
  // Officer of the Deck: optics, stadimeter, target motion analysis (kernel/sensors)
  kPeriscopeZoom,
  kStadimeterHeightM,
  kTmaTracker,
  kSolutionSend,
  // Weapons Officer: tube orders, the target solution the TDC works from, how a torpedo is aimed
  kLoadWeapon,
  kTubeLoad,
  kTubeFlood,
  kTubeDoorOpen,
  kTubeDoorShut,
  kTdcBearingDeg,
  kTdcRangeM,
  kTdcCourseDeg,
  kTdcSpeedKn,
  kTdcEnter,
  kTorpedoAim,
  kCount
};
inline constexpr size_t kFieldCount = static_cast<size_t>(Field::kCount);

// Engine order telegraph positions (the order of `eot` values).
enum class Eot : uint8_t {
  kStop = 0,
  kAhead13,
  kAhead23,
  kAheadStandard,
  kAheadFull,
  kAheadFlank,
  kBack13,
  kBack23,
  kBackFull,
};
inline constexpr std::array<std::string_view, 9> kEotNames{
    "stop",         "ahead_1_3", "ahead_2_3", "ahead_standard", "ahead_full",
    "ahead_flank",  "back_1_3",  "back_2_3",  "back_full"};
inline constexpr std::array<std::string_view, 2> kPeriscopeNames{"lower", "raise"};
inline constexpr std::array<std::string_view, 2> kZoomNames{"low", "high"};
inline constexpr std::array<std::string_view, 3> kLoadWeaponNames{"torpedo", "harpoon", "tomahawk"};
inline constexpr std::array<std::string_view, 2> kTorpedoAimNames{"gyro", "tdc"};

struct FieldInfo {
  Field field;
  std::string_view name;
  FieldKind kind;
  double min;
  double max;
  std::string_view unit;  // "" for bools, enums, events
  std::span<const std::string_view> values;  // enum value names
  double initial;
};

inline constexpr std::array<FieldInfo, kFieldCount> kFields{{
    {Field::kRudderDeg, "rudder_deg", FieldKind::kNumber, -30, 30, "deg", {}, 0},
    {Field::kSternPlanesDeg, "stern_planes_deg", FieldKind::kNumber, -25, 25, "deg", {}, 0},
    {Field::kFairwaterPlanesDeg, "fairwater_planes_deg", FieldKind::kNumber, -25, 25, "deg", {}, 0},
    {Field::kEot, "eot", FieldKind::kEnum, 0, 8, "", kEotNames, 0},
    {Field::kRpm, "rpm", FieldKind::kNumber, -200, 200, "rpm", {}, 0},
    {Field::kOrderedCourseDeg, "ordered_course_deg", FieldKind::kNumber, 0, 360, "deg", {}, 0},
    {Field::kOrderedDepthM, "ordered_depth_m", FieldKind::kNumber, 0, 400, "m", {}, 0},
    {Field::kOrderedSpeedKn, "ordered_speed_kn", FieldKind::kNumber, -10, 35, "kn", {}, 0},
    {Field::kMbtVentFwd, "mbt_vent_fwd", FieldKind::kBool, 0, 1, "", {}, 0},
    {Field::kMbtVentAft, "mbt_vent_aft", FieldKind::kBool, 0, 1, "", {}, 0},
    {Field::kBlow, "blow", FieldKind::kBool, 0, 1, "", {}, 0},
    {Field::kPeriscope, "periscope", FieldKind::kEnum, 0, 1, "", kPeriscopeNames, 0},
    {Field::kPeriscopeAzimuthDeg, "periscope_azimuth_deg", FieldKind::kNumber, 0, 360, "deg", {}, 0},
    {Field::kPeriscopeElevationDeg, "periscope_elevation_deg", FieldKind::kNumber, -15, 60, "deg", {}, 0},
    {Field::kPeriscopeMark, "periscope_mark", FieldKind::kEvent, 0, 1, "", {}, 0},
    {Field::kAutohelm, "autohelm", FieldKind::kBool, 0, 1, "", {}, 0},
    {Field::kTube, "tube", FieldKind::kNumber, 1, 4, "", {}, 1},
    {Field::kTorpedoCourseDeg, "torpedo_course_deg", FieldKind::kNumber, 0, 360, "deg", {}, 0},
    {Field::kTorpedoDepthM, "torpedo_depth_m", FieldKind::kNumber, 0, 400, "m", {}, 50},
    {Field::kTorpedoSpeedKn, "torpedo_speed_kn", FieldKind::kNumber, 20, 55, "kn", {}, 40},
    {Field::kTorpedoFire, "torpedo_fire", FieldKind::kEvent, 0, 1, "", {}, 0},
    {Field::kTomahawkMission, "tomahawk_mission", FieldKind::kNumber, 0, 8, "", {}, 0},
    {Field::kTomahawkLaunch, "tomahawk_launch", FieldKind::kEvent, 0, 1, "", {}, 0},
    {Field::kHarpoonBearingDeg, "harpoon_bearing_deg", FieldKind::kNumber, 0, 360, "deg", {}, 0},
    {Field::kHarpoonLaunch, "harpoon_launch", FieldKind::kEvent, 0, 1, "", {}, 0},
    {Field::kPeriscopeZoom, "periscope_zoom", FieldKind::kEnum, 0, 1, "", kZoomNames, 0},
    {Field::kStadimeterHeightM, "stadimeter_height_m", FieldKind::kNumber, 0, 60, "m", {}, 0},
    {Field::kTmaTracker, "tma_tracker", FieldKind::kNumber, 0, 16, "", {}, 0},
    {Field::kSolutionSend, "solution_send", FieldKind::kEvent, 0, 1, "", {}, 0},
    {Field::kLoadWeapon, "load_weapon", FieldKind::kEnum, 0, 2, "", kLoadWeaponNames, 0},
    {Field::kTubeLoad, "tube_load", FieldKind::kEvent, 0, 1, "", {}, 0},
    {Field::kTubeFlood, "tube_flood", FieldKind::kEvent, 0, 1, "", {}, 0},
    {Field::kTubeDoorOpen, "tube_door_open", FieldKind::kEvent, 0, 1, "", {}, 0},
    {Field::kTubeDoorShut, "tube_door_shut", FieldKind::kEvent, 0, 1, "", {}, 0},
    {Field::kTdcBearingDeg, "tdc_bearing_deg", FieldKind::kNumber, 0, 360, "deg", {}, 0},
    {Field::kTdcRangeM, "tdc_range_m", FieldKind::kNumber, 0, 60000, "m", {}, 0},
    {Field::kTdcCourseDeg, "tdc_course_deg", FieldKind::kNumber, 0, 360, "deg", {}, 0},
    {Field::kTdcSpeedKn, "tdc_speed_kn", FieldKind::kNumber, 0, 40, "kn", {}, 0},
    {Field::kTdcEnter, "tdc_enter", FieldKind::kEvent, 0, 1, "", {}, 0},
    {Field::kTorpedoAim, "torpedo_aim", FieldKind::kEnum, 0, 1, "", kTorpedoAimNames, 0},
}};

constexpr const FieldInfo& info(Field f) noexcept { return kFields[static_cast<size_t>(f)]; }

// Looks a field up by its name (scenarios, DBC signal names, DDS). nullopt when unknown.
constexpr std::optional<Field> field_by_name(std::string_view name) noexcept {
  for (const auto& fi : kFields) {
    if (fi.name == name) return fi.field;
  }
  return std::nullopt;
}

// Index of an enum value name for an enum field ("ahead_full" -> 4). nullopt when unknown.
constexpr std::optional<double> enum_value(Field f, std::string_view value) noexcept {
  const auto& vs = info(f).values;
  for (size_t i = 0; i < vs.size(); ++i) {
    if (vs[i] == value) return static_cast<double>(i);
  }
  return std::nullopt;
}

// The current setting of every control position.
struct ControlState {
  std::array<double, kFieldCount> value{};

  ControlState() noexcept {
    for (const auto& fi : kFields) value[static_cast<size_t>(fi.field)] = fi.initial;
  }
  [[nodiscard]] double get(Field f) const noexcept { return value[static_cast<size_t>(f)]; }
  void set(Field f, double v) noexcept { value[static_cast<size_t>(f)] = v; }
  void hash_state(StateHasher& h) const noexcept {
    for (double v : value) h.f64(v);
  }
};

}  // namespace keel::kernel
