// What the weapons need of the exercise network (DIS), as an interface the kernel owns:
// net/dis/dis_weapons.hpp implements it over the DIS component (Fire, Entity State and
// Detonation PDUs; remote Detonations received this tick). Positions in the weapons' frame:
// north and east about the run's NED origin, height above the sea surface (up = -depth).
// Kernel thread only; run phase (no allocation).
#pragma once

#include <cstddef>
#include <cstdint>

#include "kernel/weapons/weapons_config.hpp"

namespace keel::kernel::weapons {

struct NetEntity {
  uint16_t site = 0, application = 0, entity = 0;
};

struct WeaponPose {
  double north_m = 0, east_m = 0, up_m = 0;
  double vel_north_mps = 0, vel_east_mps = 0, vel_up_mps = 0;
  double heading_rad = 0, pitch_rad = 0;
};

// DIS Detonation results (SISO-REF-010 UID 62, as Wireshark's DIS dissector lists them).
enum class DetonationResult : uint8_t {
  kEntityImpact = 1,
  kDetonation = 5,
  kDud = 6,  // none or no detonation
  kWaterImpact = 24,
};

struct RemoteDetonation {
  NetEntity firing;
  double north_m = 0, east_m = 0, up_m = 0;
  uint8_t result = 0;
};

class WeaponsNet {
 public:
  virtual ~WeaponsNet() = default;
  // The own simulation's site and application (weapon entity ids use them).
  [[nodiscard]] virtual NetEntity own_id() const noexcept = 0;
  // A Fire PDU; returns its event number.
  virtual uint16_t fire(const MunitionType& m, NetEntity munition, NetEntity target,
                        const WeaponPose& at, double range_m, int64_t t_ns) noexcept = 0;
  // An Entity State PDU for a weapon in flight (appearance 0; destroyed = true at its end).
  virtual void weapon_state(const MunitionType& m, NetEntity munition, const WeaponPose& at,
                            bool destroyed, int64_t t_ns) noexcept = 0;
  virtual void detonation(const MunitionType& m, NetEntity munition, NetEntity target,
                          uint16_t event, const WeaponPose& at, DetonationResult result,
                          int64_t t_ns) noexcept = 0;
  // The own ship's damage (DIS appearance damage: 0 none .. 3 destroyed), sent in its Entity State.
  virtual void own_damage(uint8_t level) noexcept = 0;
  // Detonations from other simulations received this tick.
  [[nodiscard]] virtual size_t remote_detonation_count() const noexcept = 0;
  [[nodiscard]] virtual bool remote_detonation(size_t i, RemoteDetonation& out) const noexcept = 0;
};

}  // namespace keel::kernel::weapons
