// The DIS component as the weapons' network (kernel/weapons/weapons_net.hpp): Fire,
// Entity State and Detonation PDUs of Keel's weapons, the remote Detonations of this tick,
// and the own ship's damage appearance. Converts the weapons' frame (north/east about the
// run's NED origin, height above the local sea) to WGS-84 ECEF: the sea surface lies
// (n^2 + e^2) / 2R below the flat NED plane. Kernel thread only; no allocation.
#pragma once

#include "dynamics/frames.hpp"
#include "kernel/weapons/weapons_net.hpp"
#include "net/dis/dis_component.hpp"

namespace keel::net::dis {

class DisWeapons final : public kernel::weapons::WeaponsNet {
 public:
  DisWeapons(DisComponent& dis, const dynamics::NedOrigin& origin) noexcept
      : dis_(dis), origin_(origin) {}

  [[nodiscard]] kernel::weapons::NetEntity own_id() const noexcept override;
  uint16_t fire(const kernel::weapons::MunitionType& m, kernel::weapons::NetEntity munition,
                kernel::weapons::NetEntity target, const kernel::weapons::WeaponPose& at,
                double range_m, int64_t t_ns) noexcept override;
  void weapon_state(const kernel::weapons::MunitionType& m, kernel::weapons::NetEntity munition,
                    const kernel::weapons::WeaponPose& at, bool destroyed,
                    int64_t t_ns) noexcept override;
  void detonation(const kernel::weapons::MunitionType& m, kernel::weapons::NetEntity munition,
                  kernel::weapons::NetEntity target, uint16_t event,
                  const kernel::weapons::WeaponPose& at, kernel::weapons::DetonationResult result,
                  int64_t t_ns) noexcept override;
  void own_damage(uint8_t level) noexcept override { dis_.set_own_damage(level); }
  [[nodiscard]] size_t remote_detonation_count() const noexcept override {
    return dis_.remote_detonation_count();
  }
  [[nodiscard]] bool remote_detonation(
      size_t i, kernel::weapons::RemoteDetonation& out) const noexcept override;

  // The weapons' frame <-> ECEF.
  [[nodiscard]] dynamics::Vec3 ecef_of(double north_m, double east_m, double up_m) const noexcept;
  void frame_of(const dynamics::Vec3& ecef, double& north_m, double& east_m,
                double& up_m) const noexcept;

 private:
  DisComponent& dis_;
  dynamics::NedOrigin origin_;
  EntityState es_{};
};

}  // namespace keel::net::dis
