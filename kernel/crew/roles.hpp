// Crew roles and the authority table: which role owns which control field.
//
// Contract
//  - Roles are data. kRoles lists every role (id, name used by scenarios/CAN/DDS, panel
//    label); kAuthority says, for every kernel::Field, the one role that owns it. The
//    arbiter only ever iterates these tables, so adding a role (Diving Officer, Sonar) is:
//    one enumerator in Role, one row in kRoles, and moving the fields it owns in
//    kAuthority. Nothing in the arbiter changes.
//  - Every control field is owned by exactly one role: checked at compile time below.
//  - Range rules (how an out-of-range value is treated) are part of the authority row:
//    kClamp (clamped to [min, max] and counted as crew.clamped), kRefuse (the field is
//    refused and counted as crew.out_of_range), kWrap360 (angles: a value within
//    +-kMaxWrapDeg, ten turns, is wrapped into [0, 360), not counted; beyond that it is
//    refused as crew.out_of_range before any wrap: an order of -1e250 deg is an attack or
//    a fault, never a course). Non-finite values are always refused, and so is any value
//    outside a non-number field's range before it is converted (issue 15 item 7: no
//    float-to-integer conversion of an absurd value, which is undefined behaviour).
//  - Wire ids: a role's numeric id is its enumerator value (u8 on every wire: the kOrder
//    payload, crew wire messages, CAN signals, DDS). 0xFF means "no role given".
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "kernel/control_fields.hpp"

namespace keel::kernel::crew {

enum class Role : uint8_t {
  kHelmsman = 0,
  kOod = 1,
  kWeapons = 2,
  kCount
};
inline constexpr size_t kRoleCount = static_cast<size_t>(Role::kCount);
inline constexpr uint8_t kNoRole = 0xFF;  // "no role given" on the wire
inline constexpr size_t kMaxRoles = 8;    // RoleSet capacity (a byte of bits)
static_assert(kRoleCount <= kMaxRoles, "RoleSet holds at most kMaxRoles roles");

struct RoleInfo {
  Role role;
  std::string_view name;   // scenario/CAN/DDS name
  std::string_view label;  // panel title
};

inline constexpr std::array<RoleInfo, kRoleCount> kRoles{{
    {Role::kHelmsman, "helmsman", "Helmsman"},
    {Role::kOod, "ood", "Officer of the Deck"},
    {Role::kWeapons, "weapons", "Weapons Officer"},
}};

constexpr const RoleInfo& info(Role r) noexcept { return kRoles[static_cast<size_t>(r)]; }

constexpr std::optional<Role> role_by_name(std::string_view name) noexcept {
  for (const auto& ri : kRoles) {
    if (ri.name == name) return ri.role;
  }
  return std::nullopt;
}
// A wire role id to a Role; nullopt when out of range (including kNoRole).
constexpr std::optional<Role> role_from_wire(uint8_t id) noexcept {
  if (id >= kRoleCount) return std::nullopt;
  return static_cast<Role>(id);
}

// A set of roles, one bit per role id.
class RoleSet {
 public:
  constexpr RoleSet() noexcept = default;
  constexpr explicit RoleSet(uint8_t bits) noexcept : bits_(bits) {}
  static constexpr RoleSet all() noexcept {
    return RoleSet(static_cast<uint8_t>((1u << kRoleCount) - 1u));
  }
  [[nodiscard]] constexpr bool has(Role r) const noexcept { return (bits_ >> static_cast<unsigned>(r)) & 1u; }
  constexpr void add(Role r) noexcept { bits_ = static_cast<uint8_t>(bits_ | (1u << static_cast<unsigned>(r))); }
  constexpr void remove(Role r) noexcept {
    bits_ = static_cast<uint8_t>(bits_ & ~(1u << static_cast<unsigned>(r)));
  }
  [[nodiscard]] constexpr bool empty() const noexcept { return bits_ == 0; }
  [[nodiscard]] constexpr uint8_t bits() const noexcept { return bits_; }
  [[nodiscard]] constexpr int size() const noexcept { return std::popcount(bits_); }
  constexpr bool operator==(const RoleSet&) const noexcept = default;

 private:
  uint8_t bits_ = 0;
};

enum class RangeRule : uint8_t {
  kClamp = 0,
  kRefuse = 1,
  kWrap360 = 2,
};

struct Authority {
  Field field;
  Role owner;
  RangeRule rule;
};

// The authority table (issue 4, Deliver 1). One row per kernel::Field, in Field order.
inline constexpr std::array<Authority, kFieldCount> kAuthority{{
    // Helmsman: control surfaces, engine order telegraph, shaft rpm.
    {Field::kRudderDeg, Role::kHelmsman, RangeRule::kClamp},
    {Field::kSternPlanesDeg, Role::kHelmsman, RangeRule::kClamp},
    {Field::kFairwaterPlanesDeg, Role::kHelmsman, RangeRule::kClamp},
    {Field::kEot, Role::kHelmsman, RangeRule::kRefuse},
    {Field::kRpm, Role::kHelmsman, RangeRule::kRefuse},  // issue 14: above the boat's MAX_RPM is refused
    // Officer of the Deck: orders, ballast, periscope, autohelm.
    {Field::kOrderedCourseDeg, Role::kOod, RangeRule::kWrap360},
    {Field::kOrderedDepthM, Role::kOod, RangeRule::kRefuse},
    {Field::kOrderedSpeedKn, Role::kOod, RangeRule::kClamp},
    {Field::kMbtVentFwd, Role::kOod, RangeRule::kRefuse},
    {Field::kMbtVentAft, Role::kOod, RangeRule::kRefuse},
    {Field::kBlow, Role::kOod, RangeRule::kRefuse},
    {Field::kPeriscope, Role::kOod, RangeRule::kRefuse},
    {Field::kPeriscopeAzimuthDeg, Role::kOod, RangeRule::kWrap360},
    {Field::kPeriscopeElevationDeg, Role::kOod, RangeRule::kClamp},
    {Field::kPeriscopeMark, Role::kOod, RangeRule::kRefuse},
    {Field::kAutohelm, Role::kOod, RangeRule::kRefuse},
    // Weapons Officer: torpedoes, Tomahawk, Harpoon.
    {Field::kTube, Role::kWeapons, RangeRule::kRefuse},
    {Field::kTorpedoCourseDeg, Role::kWeapons, RangeRule::kWrap360},
    {Field::kTorpedoDepthM, Role::kWeapons, RangeRule::kClamp},
    {Field::kTorpedoSpeedKn, Role::kWeapons, RangeRule::kClamp},
    {Field::kTorpedoFire, Role::kWeapons, RangeRule::kRefuse},
    {Field::kTomahawkMission, Role::kWeapons, RangeRule::kRefuse},
    {Field::kTomahawkLaunch, Role::kWeapons, RangeRule::kRefuse},
    {Field::kHarpoonBearingDeg, Role::kWeapons, RangeRule::kWrap360},
    {Field::kHarpoonLaunch, Role::kWeapons, RangeRule::kRefuse},
    // Officer of the Deck: periscope power, stadimeter masthead height (0: the type
    // table's), the tracker the target motion analysis shows, sending its solution to fire control.
    {Field::kPeriscopeZoom, Role::kOod, RangeRule::kRefuse},
    {Field::kStadimeterHeightM, Role::kOod, RangeRule::kClamp},
    {Field::kTmaTracker, Role::kOod, RangeRule::kRefuse},
    {Field::kSolutionSend, Role::kOod, RangeRule::kRefuse},
    // Weapons Officer: tube orders (on the selected tube), the TDC's target solution, aim.
    {Field::kLoadWeapon, Role::kWeapons, RangeRule::kRefuse},
    {Field::kTubeLoad, Role::kWeapons, RangeRule::kRefuse},
    {Field::kTubeFlood, Role::kWeapons, RangeRule::kRefuse},
    {Field::kTubeDoorOpen, Role::kWeapons, RangeRule::kRefuse},
    {Field::kTubeDoorShut, Role::kWeapons, RangeRule::kRefuse},
    {Field::kTdcBearingDeg, Role::kWeapons, RangeRule::kWrap360},
    {Field::kTdcRangeM, Role::kWeapons, RangeRule::kClamp},
    {Field::kTdcCourseDeg, Role::kWeapons, RangeRule::kWrap360},
    {Field::kTdcSpeedKn, Role::kWeapons, RangeRule::kClamp},
    {Field::kTdcEnter, Role::kWeapons, RangeRule::kRefuse},
    {Field::kTorpedoAim, Role::kWeapons, RangeRule::kRefuse},
}};

constexpr const Authority& authority(Field f) noexcept { return kAuthority[static_cast<size_t>(f)]; }
constexpr Role owner(Field f) noexcept { return authority(f).owner; }

// The fields one role owns, as a bit mask over Field ids.
constexpr uint64_t fields_of(Role r) noexcept {
  uint64_t m = 0;
  for (const auto& a : kAuthority) {
    if (a.owner == r) m |= uint64_t{1} << static_cast<unsigned>(a.field);
  }
  return m;
}

namespace detail {
constexpr bool authority_is_complete() {
  // Row i describes Field i, so every field appears exactly once; every owner is a real
  // role; every role row sits at its own index.
  for (size_t i = 0; i < kAuthority.size(); ++i) {
    if (static_cast<size_t>(kAuthority[i].field) != i) return false;
    if (static_cast<size_t>(kAuthority[i].owner) >= kRoleCount) return false;
  }
  for (size_t i = 0; i < kRoles.size(); ++i) {
    if (static_cast<size_t>(kRoles[i].role) != i) return false;
  }
  uint64_t all = 0;
  for (const auto& ri : kRoles) {
    if ((all & fields_of(ri.role)) != 0) return false;  // owned twice
    all |= fields_of(ri.role);
  }
  return all == (kFieldCount == 64 ? ~uint64_t{0} : (uint64_t{1} << kFieldCount) - 1);
}
}  // namespace detail
static_assert(kFieldCount <= 64, "field masks are 64 bits");
static_assert(detail::authority_is_complete(),
              "kAuthority: every control field must be owned by exactly one role, in Field order");

// Outcome of applying a range rule to a value.
enum class RangeOutcome : uint8_t { kInRange, kClamped, kRefused };

// Applies field f's range rule to `v`; on kInRange/kClamped `out` holds the value to set.
// Bools, enums and events must be integral and within [min, max] (else refused).
inline constexpr double kMaxWrapDeg = 3600.0;  // kWrap360: larger magnitudes are refused

// `min`, `max`: the range in force (the field's own, or the vehicle's: Arbiter::set_range).
constexpr RangeOutcome apply_range(Field f, double v, double& out, double min, double max) noexcept {
  struct Bounds {
    FieldKind kind;
    double min, max;
  };
  const Bounds fi{kernel::info(f).kind, min, max};
  if (!(v == v) || v > 1e300 || v < -1e300) return RangeOutcome::kRefused;  // NaN, inf
  if (fi.kind != FieldKind::kNumber) {
    if (v < fi.min || v > fi.max) return RangeOutcome::kRefused;  // before the integer cast
    const double r = static_cast<double>(static_cast<int64_t>(v));
    if (r != v) return RangeOutcome::kRefused;
    out = v;
    return RangeOutcome::kInRange;
  }
  switch (authority(f).rule) {
    case RangeRule::kWrap360: {
      if (v < -kMaxWrapDeg || v > kMaxWrapDeg) return RangeOutcome::kRefused;  // before the wrap
      double w = v;
      if (w < 0.0 || w >= 360.0) {
        const double turns = static_cast<double>(static_cast<int64_t>(w / 360.0));
        w -= turns * 360.0;
        if (w < 0.0) w += 360.0;
        if (w >= 360.0) w -= 360.0;
      }
      out = w;
      return RangeOutcome::kInRange;
    }
    case RangeRule::kRefuse:
      if (v < fi.min || v > fi.max) return RangeOutcome::kRefused;
      out = v;
      return RangeOutcome::kInRange;
    case RangeRule::kClamp:
      if (v < fi.min) {
        out = fi.min;
        return RangeOutcome::kClamped;
      }
      if (v > fi.max) {
        out = fi.max;
        return RangeOutcome::kClamped;
      }
      out = v;
      return RangeOutcome::kInRange;
  }
  return RangeOutcome::kRefused;
}
constexpr RangeOutcome apply_range(Field f, double v, double& out) noexcept {
  return apply_range(f, v, out, kernel::info(f).min, kernel::info(f).max);
}

}  // namespace keel::kernel::crew
