// The own ship as a DIS entity: builds its Entity State from kernel::OwnShip and decides
// when to send it (IEEE 1278.1 §5.3.2 / Annex E):
//  - the first time a valid own-ship state exists;
//  - when the dead-reckoned copy other simulators hold (same algorithm, same float-rounded
//    parameters, extrapolated from the last sent PDU) is more than position_threshold_m from
//    the true position, or its attitude more than orientation_threshold_rad from the true one
//    (the rotation-angle test of IEEE 1278.1-2012 E.7.5);
//  - when the heartbeat has elapsed since the last send;
//  - when the appearance changes (surfacing, freezing).
//
// Inputs (kernel::OwnShip, SI): pos_ecef_m (WGS-84), lat/lon (the local NED the attitude and
// velocities refer to), roll/pitch/heading relative to local NED, vel_ned_mps, accel_ned_mps2,
// vel_body_mps, rate_body_rps, surfaced, t_sample_ns. Outputs: an EntityState ready to encode:
// ECEF location, velocity and acceleration in ECEF (body axes for DRMs 6-9), Euler angles
// relative to ECEF, body angular velocity, relative timestamp of t_sample_ns.
// Run phase: no allocation; all state is in this object and hashed.
#pragma once

#include <cstdint>

#include "kernel/ownship.hpp"
#include "kernel/state_hash.hpp"
#include "net/dis/config.hpp"
#include "net/dis/dead_reckoning.hpp"
#include "net/dis/pdu.hpp"

namespace keel::net::dis {

// Subsurface platform appearance bits (SISO-REF-010, UID 388 and neighbours).
inline constexpr uint32_t kAppearanceHatchClosed = 1u << 9;  // bits 9-11: 1 = hatch closed
inline constexpr uint32_t kAppearanceRunningLights = 1u << 12;
inline constexpr uint32_t kAppearanceFrozen = 1u << 21;
inline constexpr uint32_t kAppearancePowerPlantOn = 1u << 22;

enum class SendReason : uint8_t { kNone = 0, kFirst, kPosition, kOrientation, kHeartbeat, kAppearance };

class OwnEntity {
 public:
  explicit OwnEntity(const DisConfig& cfg);

  // Builds the true Entity State for `own` into `out` and returns why it must be sent now
  // (kNone: not now). `frozen`: the kernel is frozen (appearance bit 21). `tick_time_ns`
  // (tick x dt) times the heartbeat, so a frozen simulation keeps heartbeating while its
  // simulated time (and own.t_sample_ns, which dead reckoning uses) stands still.
  [[nodiscard]] SendReason update(const kernel::OwnShip& own, bool frozen, int64_t tick_time_ns,
                                  EntityState& out) noexcept;
  // The caller sent `es` (as built by update() for `own`): the new dead-reckoning reference.
  void sent(const EntityState& es, int64_t t_sample_ns, int64_t tick_time_ns, SendReason why) noexcept;

  // The true-vs-dead-reckoned errors at the last update() (for tests and the status line).
  [[nodiscard]] double position_error_m() const noexcept { return pos_err_m_; }
  [[nodiscard]] double orientation_error_rad() const noexcept { return ori_err_rad_; }
  [[nodiscard]] uint64_t sent_count(SendReason r) const noexcept { return sent_by_reason_[static_cast<size_t>(r)]; }
  [[nodiscard]] uint64_t invalid_samples() const noexcept { return invalid_; }
  void hash_state(kernel::StateHasher& h) const noexcept;
  // Damage shown in the appearance (0 none, 1 slight, 2 moderate, 3 destroyed): a remote
  // Detonation within lethal range of the own ship (kernel/weapons). A change is sent at once.
  void set_damage(uint8_t level) noexcept { damage_ = level; }
  [[nodiscard]] uint8_t damage() const noexcept { return damage_; }

 private:
  DisConfig cfg_;
  bool have_sent_ = false;
  int64_t t_sent_ns_ = 0;       // sample time of the last send
  int64_t tick_sent_ns_ = 0;    // tick time of the last send
  uint32_t appearance_sent_ = 0;
  DrState dr_;
  double pos_err_m_ = 0, ori_err_rad_ = 0;
  uint64_t sent_by_reason_[6]{};
  uint64_t invalid_ = 0;
  uint8_t damage_ = 0;
};

}  // namespace keel::net::dis
